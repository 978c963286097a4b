"""Solution.plot and reproduce."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import flexhelix
from conftest import ROOT, assert_exact


def test_plot_draws_dz_of_s_and_returns_the_axes() -> None:
    sol = flexhelix.solve(ROOT / "cases" / "open-coil-rotation.toml")
    ax = sol.plot()
    line = ax.get_lines()[0]
    prof = flexhelix.solve(ROOT / "cases" / "open-coil-rotation.toml", profile=True).profile
    assert prof is not None
    assert np.array_equal(line.get_xdata(), prof["s_m"]) and np.array_equal(line.get_ydata(), prof["drz_m"])
    fig, ax2 = plt.subplots()
    assert sol.plot(ax=ax2) is ax2
    plt.close("all")


def test_plot_draws_centrelines_when_the_report_has_them() -> None:
    sol = flexhelix.solve(ROOT / "cases" / "weight.toml")
    sol.report["centreline"] = {"rest": [[0, 0, 0], [1, 0, 1]], "deformed": [[0, 0, 0], [1.1, 0, 0.9]]}
    ax = sol.plot()
    assert [line.get_label() for line in ax.get_lines()] == ["rest", "deformed"]
    plt.close("all")


def test_reproduce_returns_summary_json_and_matches_the_cli(cli: Any, tmp_path: Path) -> None:
    summary = flexhelix.reproduce(tmp_path / "py", progress=False)
    assert summary == json.loads((tmp_path / "py" / "summary.json").read_text())
    cli("reproduce", "--out", str(tmp_path / "cli"), "--quiet")
    want = json.loads((tmp_path / "cli" / "summary.json").read_text())
    summary.pop("wall_time_s")
    want.pop("wall_time_s")
    assert_exact(summary, want)
    assert (tmp_path / "py" / "report.md").is_file()
    # force writes into the non-empty directory again
    again = flexhelix.reproduce(tmp_path / "py", force=True, progress=False)
    again.pop("wall_time_s")
    assert_exact(again, want)
