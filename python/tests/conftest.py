"""Shared fixtures: the repository, the CLI binary built from the same checkout, exact comparison."""

from __future__ import annotations

import json
import math
import os
import struct
import subprocess
from pathlib import Path
from typing import Any, List

import pytest

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "cases").glob("*.toml"))
# The cases `flexhelix solve` takes (the others are resistance-only shapes, e.g. a straight rod).
HELIX_CASES = [c for c in CASES if 'shape = "straight"' not in c.read_text()]


def cli_path() -> Path:
    """The `flexhelix` binary of this checkout: $FLEXHELIX_CLI, else target/release/flexhelix
    (scripts/test builds it and sets the variable)."""
    env = os.environ.get("FLEXHELIX_CLI")
    p = Path(env) if env else ROOT / "target" / "release" / "flexhelix"
    if not p.is_file():
        pytest.fail(
            f"the flexhelix CLI binary is missing at {p}: build it from this checkout "
            "(cargo build --release -p flexhelix-cli) or set FLEXHELIX_CLI; scripts/test does both"
        )
    return p


@pytest.fixture(scope="session")
def cli() -> Any:
    exe = cli_path()

    def run(*args: str, check: bool = True, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
        r = subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"flexhelix {' '.join(args)} failed ({r.returncode}): {r.stderr}")
        return r

    return run


@pytest.fixture(scope="session")
def cli_json(cli: Any) -> Any:
    def run(*args: str) -> Any:
        return json.loads(cli(*args).stdout)

    return run


def bits(x: float) -> int:
    return int(struct.unpack("<q", struct.pack("<d", x))[0])


def assert_exact(a: Any, b: Any, path: str = "") -> None:
    """Equal structure, equal strings, floats equal to the last bit (and the same sign of zero)."""
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        assert list(a.keys()) == list(b.keys()), f"{path}: keys {list(a)} != {list(b)}"
        for k in a:
            assert_exact(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_exact(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), path
        assert type(a) is type(b), f"{path}: {a!r} ({type(a).__name__}) vs {b!r} ({type(b).__name__})"
        assert bits(float(a)) == bits(float(b)) or (math.isnan(a) and math.isnan(b)), f"{path}: {a!r} != {b!r}"
    else:
        assert a == b and type(a) is type(b), f"{path}: {a!r} != {b!r}"


def float_cells(text: str) -> List[List[str]]:
    import csv
    import io

    return list(csv.reader(io.StringIO(text)))
