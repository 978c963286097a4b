"""The axial displacement dz(s) along the filament for RFT and SBT loads, to a PNG.

    pip install '.[plot]'
    python examples/python/plot_profile.py [out.png]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import flexhelix

CASES = Path(__file__).resolve().parents[2] / "cases"


def main(out: str) -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in ["open-coil-rotation", "open-coil-rotation-sbt"]:
        flexhelix.solve(CASES / f"{name}.toml", profile=True).plot(ax=ax)
    ax.set_title("E. coli filament at 100 Hz: dz(s), RFT and SBT")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "dz-profile.png")
