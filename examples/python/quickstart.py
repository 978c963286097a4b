"""Solve a shipped case, get the resistance matrix of your own centreline, sweep a parameter.

    python examples/python/quickstart.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import flexhelix

CASES = Path(__file__).resolve().parents[2] / "cases"


def main() -> None:
    # The E. coli filament rotating at 100 Hz (resistive-force theory).
    sol = flexhelix.solve(CASES / "open-coil-rotation.toml")
    print(f"dz(L) = {sol.dz:.4e} m, f = {sol.f:.4f}, warnings: {sol.warnings or 'none'}")

    # The same case as a dict, with a stiffer filament: unit strings or SI floats.
    case = flexhelix.load_case(CASES / "open-coil-rotation.toml")
    case["elasticity"]["bending_stiffness"] = "3.5 pN um^2"
    print(f"stiffer: dz(L) = {flexhelix.solve(case).dz:.4e} m")

    # A slender-body resistance matrix of a centreline array (two turns of a helix, in m).
    t = np.linspace(0.0, 4.0 * np.pi, 81)
    centreline = np.column_stack([0.2e-6 * np.cos(t), 0.2e-6 * np.sin(t), 0.3e-6 * t / (2.0 * np.pi)])
    r = flexhelix.resistance_matrix(centreline, filament_radius="10 nm", viscosity="1 mPa s")
    print(f"R_zz = {r[2, 2]:.4e} N s/m, rotation-translation coupling R_Wz,Uz = {r[5, 2]:.4e} N s")

    # A sweep: dz(L) against the pitch, one row per case as in the CLI's results.csv.
    table = flexhelix.sweep(
        CASES / "open-coil-rotation.toml",
        {"filament.pitch": np.linspace(1e-6, 4e-6, 7)},
        progress=False,
    )
    print(table[["filament.pitch", "extension.dz", "extension.f"]].to_string(index=False))


if __name__ == "__main__":
    main()
