"""The examples run, pass mypy --strict with the package's stubs, and docs/python.md's example runs."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples" / "python").glob("*.py"))


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.stem for e in EXAMPLES])
def test_example_runs(example: Path, tmp_path: Path) -> None:
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(example)], cwd=tmp_path, capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr


def test_examples_pass_mypy_strict() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", *map(str, EXAMPLES)], cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_notebook_example_of_docs_python_md_runs(tmp_path: Path) -> None:
    text = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no ```python blocks"
    code = "\n".join(blocks)
    old = os.getcwd()
    os.chdir(ROOT)  # the example names the shipped cases relative to the repository
    try:
        import matplotlib

        matplotlib.use("Agg")
        exec(compile(code, "docs/python.md", "exec"), {"__name__": "__docs__"})
    finally:
        os.chdir(old)
