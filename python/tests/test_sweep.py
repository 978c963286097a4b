"""sweep equals the CLI's results.csv, locally and on a Dask LocalCluster."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pandas as pd
import pytest

import flexhelix
from conftest import ROOT, bits, float_cells

BASE = ROOT / "cases" / "open-coil-rotation.toml"
PITCHES = [float(x) for x in np.linspace(0.5e-6, 5e-6, 7)]
GRID: Dict[str, Any] = {
    "filament.pitch": np.array(PITCHES),
    "filament.filament_radius": ["10 nm", "20 nm"],
    "hydrodynamics.model": ["rft", "sbt"],
}
STRICT_GRID: Dict[str, Any] = {"elasticity.bending_stiffness": ["1e-20 N m^2", "1e-24 N m^2"]}


def sweep_file(tmp_path: Path, grid_toml: str, zip: bool = False) -> Path:
    p = tmp_path / "s.toml"
    p.write_text(f'base = "{BASE}"\nzip = {str(zip).lower()}\n[sweep]\n{grid_toml}')
    return p


def cli_results(cli: Any, tmp_path: Path, sweep: Path) -> List[List[str]]:
    out = tmp_path / "out"
    cli("sweep", str(sweep), "--out", str(out), "--quiet")
    return float_cells((out / "results.csv").read_text())


def assert_frame_is_csv(df: pd.DataFrame, rows: List[List[str]]) -> None:
    header, body = rows[0], rows[1:]
    assert list(df.columns) == header
    assert len(df) == len(body)
    for j, name in enumerate(header):
        col = df[name]
        cells = [r[j] for r in body]
        if name == "case":
            assert col.dtype == np.int64 and col.tolist() == [int(c) for c in cells]
        elif col.dtype == np.float64:
            for got, cell in zip(col.tolist(), cells):
                if cell == "":
                    assert math.isnan(got), name
                else:
                    assert bits(got) == bits(float(cell)), f"{name}: {got!r} != {cell}"
        else:
            assert col.tolist() == cells, name


def test_sweep_equals_the_cli_results_csv(cli: Any, tmp_path: Path) -> None:
    # With units in both: a bare number in a sweep file is warned about, a Python float is not
    # (floats are SI by the package's convention).
    pitches = [f"{p!r} m" for p in PITCHES]
    toml = (
        '"filament.pitch" = [' + ", ".join(f'"{p}"' for p in pitches) + "]\n"
        '"filament.filament_radius" = ["10 nm", "20 nm"]\n'
        '"hydrodynamics.model" = ["rft", "sbt"]\n'
    )
    rows = cli_results(cli, tmp_path, sweep_file(tmp_path, toml))
    df = flexhelix.sweep(BASE, {**GRID, "filament.pitch": pitches}, progress=False)
    assert_frame_is_csv(df, rows)
    assert (df["error"] == "").all()
    assert df["extension.dz"].dtype == np.float64 and df["hydrodynamics.model"].dtype == object


def test_ranges_zip_and_failed_cases_equal_the_cli(cli: Any, tmp_path: Path) -> None:
    # The last turns value is refused by the library: the row keeps the message, the sweep goes on.
    toml = (
        '"filament.turns" = [1, 4, -2]\n'
        '"filament.radius" = { from = "0.1 um", to = "0.4 um", steps = 3, log = true }\n'
    )
    rows = cli_results(cli, tmp_path, sweep_file(tmp_path, toml, zip=True))
    df = flexhelix.sweep(
        BASE,
        {"filament.turns": [1, 4, -2], "filament.radius": {"from": "0.1 um", "to": "0.4 um", "steps": 3, "log": True}},
        zip=True,
        progress=False,
    )
    assert_frame_is_csv(df, rows)
    assert df["error"].iloc[0] == "" and "filament.turns" in df["error"].iloc[2]


def test_strict_fails_the_cases_that_warn_as_the_cli_does(cli: Any, tmp_path: Path) -> None:
    # At A = 1e-24 N m^2 the linear theory warns (deflection not small); at 1e-20 it does not.
    toml = '"elasticity.bending_stiffness" = ["1e-20 N m^2", "1e-24 N m^2"]\n'
    out = tmp_path / "out"
    r = cli("--strict", "sweep", str(sweep_file(tmp_path, toml)), "--out", str(out), "--quiet", check=False)
    assert r.returncode == 2, r.stderr
    rows = float_cells((out / "results.csv").read_text())
    grid = {"elasticity.bending_stiffness": ["1e-20 N m^2", "1e-24 N m^2"]}
    df = flexhelix.sweep(BASE, grid, progress=False, strict=True)
    assert_frame_is_csv(df, rows)
    assert df["error"].iloc[0] == "" and df["error"].iloc[1].startswith("strict mode:")
    lenient = flexhelix.sweep(BASE, grid, progress=False)
    assert (lenient["error"] == "").all() and lenient["warnings"].iloc[1] != ""


def test_dict_base_equals_file_base() -> None:
    grid = {"filament.pitch": ["1 um", "2 um", "3 um"]}
    a = flexhelix.sweep(BASE, grid, progress=False)
    b = flexhelix.sweep(flexhelix.load_case(BASE), grid, progress=False)
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_bad_grids_raise_case_errors() -> None:
    with pytest.raises(flexhelix.CaseError, match="filament.pich"):
        flexhelix.sweep(BASE, {"filament.pich": [1e-6]}, progress=False)
    with pytest.raises(flexhelix.CaseError, match="equal length"):
        flexhelix.sweep(BASE, {"filament.pitch": [1e-6, 2e-6], "filament.turns": [1, 2, 3]}, zip=True, progress=False)
    with pytest.raises(flexhelix.CaseError, match="2-d"):
        flexhelix.sweep(BASE, {"filament.pitch": np.zeros((2, 2))}, progress=False)
    with pytest.raises(flexhelix.CaseError, match="grid"):
        flexhelix.sweep(BASE, {}, progress=False)


def test_progress_goes_to_stderr(capsys: Any) -> None:
    flexhelix.sweep(BASE, {"filament.pitch": ["1 um", "2 um"]}, progress=True)
    assert "sweep 2/2 cases" in capsys.readouterr().err


def test_dask_local_cluster_sweep_equals_the_local_one() -> None:
    import distributed
    local = flexhelix.sweep(BASE, GRID, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = flexhelix.sweep(BASE, GRID, progress=False, client=client)
            from_dict = flexhelix.sweep(flexhelix.load_case(BASE), GRID, progress=False, client=client)
            strict = flexhelix.sweep(BASE, STRICT_GRID, progress=False, client=client, strict=True)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    pd.testing.assert_frame_equal(from_dict, local, check_exact=True)
    # The workers rebuild the sweep with strict mode.
    pd.testing.assert_frame_equal(
        strict, flexhelix.sweep(BASE, STRICT_GRID, progress=False, strict=True), check_exact=True
    )
    assert strict["error"].iloc[1].startswith("strict mode:")
