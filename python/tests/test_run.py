"""flexhelix.run: the same trajectory as `flexhelix run`, to the last digit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

import flexhelix

from conftest import ROOT

RELAXATION = ROOT / "cases" / "relaxation.toml"
COLUMNS = ["t", "tip_x", "tip_y", "tip_z", "dz", "tip_rotation_angle", "elastic_energy", "dissipation_rate"]


def test_run_equals_the_cli_csv_bit_for_bit(cli: Any, tmp_path: Path) -> None:
    traj = flexhelix.run(RELAXATION)
    assert isinstance(traj, flexhelix.Trajectory)
    assert list(traj.frame.columns) == COLUMNS
    out = tmp_path / "relax"
    cli("run", str(RELAXATION), "--out", str(out), "--quiet")
    # Parsed by Python's float (correctly rounded), not pandas' fast parser, whose
    # float_precision="round_trip" option is deprecated.
    csv = pd.read_csv(out / "trajectory.csv", dtype=str).apply(lambda col: col.map(float))
    assert list(csv.columns) == COLUMNS
    assert len(csv) == len(traj.frame) == 31
    # Exact equality: the CSV holds shortest round-trip digits of the same f64 values.
    pd.testing.assert_frame_equal(csv, traj.frame, check_exact=True)
    summary = json.loads((out / "summary.json").read_text())
    assert traj.steps == summary["steps"] and traj.rejected == summary["rejected"]
    assert traj.completed and traj.steps > 10
    assert traj.final is not None
    assert traj.final["dz"] == csv["dz"].iloc[-1]
    # Relaxation: the energy never increases.
    e = traj.frame["elastic_energy"].to_numpy()
    assert (e[1:] <= e[:-1] * (1 + 1e-12)).all()


def test_run_takes_a_dict_and_names_bad_keys() -> None:
    case = flexhelix.load_case(RELAXATION)
    case["dynamics"] = {"duration": "0.02 s", "output_interval": "0.01 s", "initial": "static"}
    traj = flexhelix.run(case)
    assert len(traj.frame) == 3
    assert traj.frame["t"].iloc[-1] == pytest.approx(0.02, rel=1e-12)
    case["dynamics"] = {"duration": "0.02 s", "tolerance": 0.5}
    with pytest.raises(flexhelix.CaseError, match="dynamics.tolerance"):
        flexhelix.run(case)
    plain = flexhelix.load_case(ROOT / "cases" / "weight.toml")
    with pytest.raises(flexhelix.CaseError, match=r"\[dynamics\]"):
        flexhelix.run(plain)


def test_strict_makes_a_warning_an_error_before_the_run(tmp_path: Path) -> None:
    # A bare number for a duration is read as seconds, with a warning.
    text = RELAXATION.read_text().replace('duration = "0.3 s"', "duration = 0.01")
    case = tmp_path / "bare.toml"
    case.write_text(text)
    traj = flexhelix.run(case)
    assert any("dynamics.duration" in w and "bare number" in w for w in traj.summary["warnings"])
    with pytest.raises(flexhelix.CaseError, match=r"strict mode: 1 warning treated as error: .*dynamics\.duration"):
        flexhelix.run(case, strict=True)
