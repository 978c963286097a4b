"""The Keller-Rubinow model comes through the same `solve` (no binding code of its own): a case with
[hydrodynamics] model = "keller-rubinow", as a file and as a dict, equals the CLI to the last bit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest

import flexhelix
from conftest import ROOT, assert_exact, float_cells

BASE = (ROOT / "cases" / "open-coil-rotation.toml").read_text().replace('model = "rft"', 'model = "keller-rubinow"')
VARIANTS: Dict[str, str] = {
    "default-caps": "",
    "spheroid": 'ends = "spheroid"\n',
    "caps-panels": 'cap_length = "0.05 um"\npanels = 8\norder = 8\ntolerance = 1e-6\n',
}


def write(tmp_path: Path, extra: str) -> Path:
    p = tmp_path / "kr.toml"
    p.write_text(BASE + extra)
    return p


@pytest.mark.parametrize("name", list(VARIANTS))
def test_keller_rubinow_file_and_dict_equal_the_cli(name: str, cli: Any, tmp_path: Path) -> None:
    case = write(tmp_path, VARIANTS[name])
    want = json.loads(cli("solve", str(case), "--json").stdout)
    assert want["model"] == "keller-rubinow" and want["keller_rubinow"] is not None
    sol = flexhelix.solve(case)
    assert_exact(sol.report, want)
    d = flexhelix.load_case(case)
    assert d["hydrodynamics"]["model"] == "keller-rubinow"
    assert_exact(flexhelix.solve(d).report, want)


def test_keller_rubinow_profile_equals_the_cli_csv(cli: Any, tmp_path: Path) -> None:
    case = write(tmp_path, "")
    out = tmp_path / "p.csv"
    cli("solve", str(case), "--profile", str(out), "--samples", "32")
    rows = float_cells(out.read_text())
    prof = flexhelix.solve(case, profile=True, samples=32).profile
    assert prof is not None and list(prof.columns) == rows[0]
    want = np.array([[float(c) for c in r] for r in rows[1:]])
    assert np.array_equal(prof.to_numpy().view(np.int64), want.view(np.int64))


def test_keller_rubinow_bad_key_is_a_case_error(cli: Any, tmp_path: Path) -> None:
    case = write(tmp_path, "tolerance = 0.5\n")
    r = cli("solve", str(case), "--json", check=False)
    assert r.returncode == 2
    with pytest.raises(flexhelix.CaseError) as e:
        flexhelix.solve(case)
    assert "hydrodynamics.tolerance" in str(e.value)
    assert e.value.key == "hydrodynamics.tolerance"
