"""resistance and resistance_matrix equal `flexhelix resistance --json` bit for bit."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import flexhelix
from conftest import ROOT


def helix_points(n: int = 41, turns: float = 2.0) -> "np.ndarray":
    t = np.linspace(0.0, 2 * np.pi * turns, n)
    return np.stack([0.2e-6 * np.cos(t), 0.2e-6 * np.sin(t), 0.3e-6 * t / (2 * np.pi)], axis=1)


def polyline_case(tmp_path: Path, pts: "np.ndarray", closed: bool, extra: str = "") -> Path:
    csv = "x,y,z\n" + "".join(f"{x!r},{y!r},{z!r}\n" for x, y, z in pts.tolist())
    (tmp_path / "points.csv").write_text(csv)
    case = tmp_path / "poly.toml"
    case.write_text(
        f'[filament]\nshape = "polyline"\npoints = "points.csv"\nclosed = {str(closed).lower()}\n'
        'filament_radius = "10 nm"\n[elasticity]\nbending_stiffness = 1e-22\n[fluid]\nviscosity = "1 mPa s"\n'
        f'[load]\nkind = "rotation"\nangular_velocity = "10 Hz"\n[hydrodynamics]\nmodel = "sbt"\n{extra}'
    )
    return case


def cli_matrix(cli_json: Any, case: Path) -> "np.ndarray":
    return np.array(cli_json("resistance", str(case), "--json")["resistance_matrix"])


def same_bits(a: "np.ndarray", b: "np.ndarray") -> bool:
    return a.shape == b.shape and bool(np.array_equal(np.ascontiguousarray(a).view(np.int64), b.view(np.int64)))


@pytest.mark.parametrize("name", ["open-coil-rotation-sbt", "straight-rod-sbt", "close-coil-axial-flow-sbt"])
def test_resistance_of_a_case_equals_the_cli(name: str, cli_json: Any) -> None:
    case = ROOT / "cases" / f"{name}.toml"
    r = flexhelix.resistance(case)
    assert r.shape == (6, 6) and r.dtype == np.float64 and r.flags.writeable
    assert same_bits(r, cli_matrix(cli_json, case))


def test_polyline_resistance_matrix_equals_the_cli(cli_json: Any, tmp_path: Path) -> None:
    pts = helix_points()
    want = cli_matrix(cli_json, polyline_case(tmp_path, pts, closed=False))
    got = flexhelix.resistance_matrix(pts, filament_radius="10 nm", viscosity="1 mPa s")
    assert same_bits(got, want)
    # SI floats for the quantities, a list of lists for the points.
    got = flexhelix.resistance_matrix(pts.tolist(), filament_radius=1e-8, viscosity=1e-3)
    assert same_bits(got, want)


def test_any_strides_and_dtypes(cli_json: Any, tmp_path: Path) -> None:
    pts = helix_points(31)
    want = flexhelix.resistance_matrix(pts, filament_radius="10 nm", viscosity="1 mPa s")
    wide = np.zeros((31, 7))
    wide[:, 1:7:2] = pts  # column stride 2
    every_other = np.repeat(pts, 2, axis=0)[::2]  # row stride 2
    fortran = np.asfortranarray(pts)
    reversed_twice = pts[::-1][::-1]
    backwards = np.flipud(pts)[::-1]  # negative strides
    for view in [wide[:, 1:7:2], every_other, fortran, reversed_twice, backwards]:
        assert same_bits(flexhelix.resistance_matrix(view, filament_radius="10 nm", viscosity="1 mPa s"), want)
    f32 = pts.astype(np.float32)
    a = flexhelix.resistance_matrix(f32, filament_radius="10 nm", viscosity="1 mPa s")
    assert same_bits(a, flexhelix.resistance_matrix(f32.astype(np.float64), filament_radius="10 nm", viscosity="1 mPa s"))


def test_closed_segments_and_averaged_collocation_equal_the_cli(cli_json: Any, tmp_path: Path) -> None:
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.stack([1e-6 * np.cos(t), 1e-6 * np.sin(t), 0 * t], axis=1)
    extra = 'segments = 48\ncollocation = "averaged"\n'
    want = cli_matrix(cli_json, polyline_case(tmp_path, ring, closed=True, extra=extra))
    got = flexhelix.resistance_matrix(
        ring, filament_radius="10 nm", viscosity="1 mPa s", closed=True, segments=48, collocation="averaged"
    )
    assert same_bits(got, want)


def test_about_moves_the_torque_reference() -> None:
    pts = helix_points()
    p = np.array([1e-6, -2e-6, 0.5e-6])
    r0 = flexhelix.resistance_matrix(pts, filament_radius="10 nm", viscosity="1 mPa s")
    rp = flexhelix.resistance_matrix(pts, filament_radius="10 nm", viscosity="1 mPa s", about=tuple(p))
    # Translation blocks do not depend on the reference point; the torque about p for a
    # translation U is T_0 - p x F.
    assert np.array_equal(rp[:3, :3], r0[:3, :3])
    cross = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    np.testing.assert_allclose(rp[3:, :3], r0[3:, :3] - cross @ r0[:3, :3], rtol=1e-9, atol=1e-30)


def test_bad_centrelines_raise_case_errors() -> None:
    with pytest.raises(flexhelix.CaseError, match=r"\(N, 3\)") as e:
        flexhelix.resistance_matrix(np.zeros((5, 2)), filament_radius="10 nm", viscosity="1 mPa s")
    assert e.value.key == "centreline"
    bad = helix_points()
    bad[3, 1] = np.nan
    with pytest.raises(flexhelix.CaseError, match=r"centreline\[3\]"):
        flexhelix.resistance_matrix(bad, filament_radius="10 nm", viscosity="1 mPa s")
    with pytest.raises(flexhelix.CaseError, match="filament_radius") as e:
        flexhelix.resistance_matrix(helix_points(), filament_radius="10 Pa", viscosity="1 mPa s")
    assert e.value.key == "filament_radius"
    with pytest.raises(flexhelix.CaseError, match="collocation"):
        flexhelix.resistance_matrix(helix_points(), filament_radius="10 nm", viscosity="1 mPa s", collocation="mid")
    with pytest.raises(flexhelix.CaseError, match="about"):
        flexhelix.resistance_matrix(helix_points(), filament_radius="10 nm", viscosity="1 mPa s", about=(0, 0))
    with pytest.raises(ValueError):  # CaseError is a ValueError
        flexhelix.resistance_matrix(helix_points(), filament_radius="10 nm", viscosity=-1.0)
