"""Bad input raises CaseError with the CLI's message, naming the key."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Dict

import pytest

import flexhelix
from conftest import ROOT

CASE = ROOT / "cases" / "open-coil-rotation.toml"


def base() -> Dict[str, Any]:
    return copy.deepcopy(flexhelix.load_case(CASE))


def cli_message(cli: Any, path: Path) -> str:
    r = cli("solve", str(path), "--json", check=False)
    assert r.returncode == 2, r.stderr
    first = r.stderr.strip()
    assert first.startswith("error: ")
    return first[len("error: "):]


@pytest.mark.parametrize(
    "text, key",
    [
        ('[filament]\nradius = "0.22 um"\npich = "2 um"\n', "filament.pich"),
        (
            '[filament]\nradius = "0.22 Pa"\npitch = "2 um"\nturns = 4\nfilament_radius = "10 nm"\n'
            '[elasticity]\nbending_stiffness = 1e-22\n[load]\nkind = "weight"\nforce_per_length = 1e-12\n',
            "filament.radius",
        ),
        ("[filament]\nradius = 1e-7\npitch = 1e-6\nturns = 4\nfilament_radius = 1e-8\n", "elasticity"),
    ],
)
def test_bad_files_give_the_cli_message(text: str, key: str, cli: Any, tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(flexhelix.CaseError) as e:
        flexhelix.solve(p)
    assert str(e.value) == cli_message(cli, p)
    assert e.value.key == key and key in str(e.value)


def test_library_refusals_give_the_cli_message(cli: Any, tmp_path: Path) -> None:
    # The filament radius exceeds the helix radius: refused by the library, message names keys.
    p = tmp_path / "fat.toml"
    p.write_text(CASE.read_text().replace('filament_radius = "0.01 um"', 'filament_radius = "0.3 um"'))
    with pytest.raises(flexhelix.CaseError) as e:
        flexhelix.solve(p)
    assert str(e.value) == cli_message(cli, p)
    assert e.value.key is not None and e.value.key.startswith("filament.")


def test_bad_dicts_name_the_key() -> None:
    d = base()
    d["filament"]["pitch"] = "2 kg"
    with pytest.raises(flexhelix.CaseError, match="filament.pitch") as e:
        flexhelix.solve(d)
    assert e.value.key == "filament.pitch"
    assert "line" not in str(e.value)  # no locations in a text the user did not write

    d = base()
    d["load"]["sped"] = 1.0
    with pytest.raises(flexhelix.CaseError, match="load.sped"):
        flexhelix.solve(d)

    d = base()
    del d["elasticity"]
    with pytest.raises(flexhelix.CaseError, match=r"\[elasticity\]") as e:
        flexhelix.solve(d)
    assert e.value.key == "elasticity"

    d = base()
    d["filament"]["turns"] = object()
    with pytest.raises(flexhelix.CaseError, match="filament.turns"):
        flexhelix.solve(d)


def test_missing_files_and_wrong_types() -> None:
    with pytest.raises(flexhelix.CaseError, match="cannot read case file"):
        flexhelix.solve("no/such/case.toml")
    with pytest.raises(flexhelix.CaseError, match="not a case"):
        flexhelix.solve(42)  # type: ignore[arg-type]
    with pytest.raises(flexhelix.CaseError):
        flexhelix.load_case("no/such/case.toml")


def test_the_hierarchy() -> None:
    assert issubclass(flexhelix.CaseError, flexhelix.FlexhelixError)
    assert issubclass(flexhelix.CaseError, ValueError)
    for cls in (flexhelix.OutputError, flexhelix.InternalError, flexhelix.MissingDependencyError):
        assert issubclass(cls, flexhelix.FlexhelixError)
    assert issubclass(flexhelix.MissingDependencyError, ImportError)
    import pickle

    e = pickle.loads(pickle.dumps(flexhelix.CaseError("m", "filament.pitch")))
    assert (str(e), e.key) == ("m", "filament.pitch")


def test_reproduce_refuses_a_non_empty_directory(tmp_path: Path) -> None:
    (tmp_path / "x").write_text("keep")
    with pytest.raises(flexhelix.OutputError, match="--force"):
        flexhelix.reproduce(tmp_path, progress=False)
