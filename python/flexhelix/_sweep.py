"""Sweeps: one case over a grid of case-file values, locally or on a Dask cluster."""

from __future__ import annotations

import csv
import io
import math
import os
import re
import sys
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Tuple, Union

from . import _core
from ._api import Case, _case_arg
from ._errors import CaseError, MissingDependencyError

if TYPE_CHECKING:
    import numpy.typing as npt
    import pandas

#: The values of one swept key: a list or 1-d array of values, or a range dict
#: ``{"from": ..., "to": ..., "steps": N, "log": bool}``.
GridValues = Union["npt.ArrayLike", Mapping[str, Any]]

__all__ = ["sweep"]

Row = Tuple[int, List[str], List[Tuple[str, str]], str]
# What a worker needs to rebuild the sweep: (base, [(key, values)], zip, base_dir, strict).
Spec = Tuple[Any, List[Tuple[str, Any]], bool, str, bool]

# A number as serde_json writes it (the report's numbers) or a plain decimal (swept values).
_NUMBER = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?\Z")


def _plain(values: Any, key: str) -> Any:
    """A grid entry as plain Python values (lists of str/float/int/bool, or a range dict)."""
    if isinstance(values, Mapping):
        return dict(values)
    if isinstance(values, (str, bytes)):
        return [values]
    tolist = getattr(values, "tolist", None)
    if tolist is not None:
        ndim = getattr(values, "ndim", 1)
        if ndim != 1:
            raise CaseError(f"grid[{key!r}]: a {ndim}-d array; expected a list or a 1-d array of values", key)
        return tolist()
    try:
        return list(values)
    except TypeError:
        return [values]


def _spec(case: Case, grid: Mapping[str, Any], zip: bool, strict: bool) -> Spec:
    if not isinstance(grid, Mapping) or not grid:
        raise CaseError(
            "grid: expected a dict from dotted case keys to lists of values, e.g. "
            "{\"filament.pitch\": [\"1 um\", \"2 um\"]}",
            None,
        )
    entries = []
    for key, values in grid.items():
        if not isinstance(key, str):
            raise CaseError(f"grid key {key!r}: expected a dotted case-file key such as \"filament.pitch\"", None)
        entries.append((key, _plain(values, key)))
    base = _case_arg(case)
    if isinstance(base, str):
        base = os.path.abspath(base)
    return (base, entries, bool(zip), os.getcwd(), bool(strict))


def _build(spec: Spec) -> _core.Sweep:
    base, entries, zip, base_dir, strict = spec
    return _core.Sweep(base, entries, zip, base_dir, strict)


def _run_chunk(indices: List[int], spec: Spec) -> List[Row]:
    """One task: rebuild the sweep (cheap) and run some of its cases."""
    return _build(spec).run(indices)


def _chunks(n: int, parts: int) -> List[List[int]]:
    size = max(1, math.ceil(n / max(1, parts)))
    return [list(range(i, min(n, i + size))) for i in range(0, n, size)]


class _Progress:
    def __init__(self, total: int, on: bool) -> None:
        self.total, self.done, self.on = total, 0, on and total > 0

    def add(self, k: int) -> None:
        self.done += k
        if self.on:
            sys.stderr.write(f"\rsweep {self.done}/{self.total} cases")
            sys.stderr.flush()

    def close(self) -> None:
        if self.on:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _frame(text: str) -> "pandas.DataFrame":
    """results.csv as a DataFrame: `case` int, columns of numbers float (empty = NaN), the rest
    (and the report's `units.*` entries, text such as "1") str."""
    import numpy as np
    import pandas as pd

    records = list(csv.reader(io.StringIO(text)))
    header, rows = records[0], records[1:]
    data: Dict[str, Any] = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        filled = [c for c in cells if c != ""]
        if name == "case":
            data[name] = np.array([int(c) for c in cells], dtype=np.int64)
        elif name != "error" and not name.startswith("units.") and filled and all(_NUMBER.match(c) for c in filled):
            data[name] = np.array([float(c) if c != "" else math.nan for c in cells], dtype=np.float64)
        else:
            data[name] = pd.Series(cells, dtype=object)
    return pd.DataFrame(data, columns=header)


def sweep(
    case: Case,
    grid: Mapping[str, GridValues],
    *,
    zip: bool = False,
    progress: bool = True,
    client: Optional[Any] = None,
    strict: bool = False,
) -> "pandas.DataFrame":
    """Solves ``case`` over a grid of values: ``flexhelix sweep`` without the files.

    ``grid`` maps dotted case-file keys (``"filament.pitch"``) to lists or 1-d arrays of values
    (SI numbers or unit strings), or to a range dict ``{"from": ..., "to": ..., "steps": N,
    "log": bool}`` as in a sweep file. Keys are crossed with the first key outermost, or with
    ``zip=True`` advance together. The result has the rows and columns of the CLI's
    results.csv for the same sweep: ``case``, the swept keys, the flattened ``solve --json``
    report, ``error`` (empty where the case solved; a failed case keeps its message and the
    sweep goes on). Columns of numbers are float64 (empty cells NaN), ``case`` is int64, the
    rest are str.

    With ``client`` (a ``dask.distributed.Client``) the cases are mapped over the cluster in
    chunks and gathered in order: the same DataFrame. The workers need flexhelix installed
    and the case files at the same paths. ``progress`` writes a progress line to stderr.

    ``strict=True`` is the CLI's ``flexhelix --strict sweep``: a case with a warning fails, its
    ``error`` cell holding ``strict mode: ...``; the sweep goes on and the DataFrame is returned
    (the CLI writes the same results.csv and exits 2).
    """
    spec = _spec(case, grid, zip, strict)
    sw = _build(spec)
    n = sw.cases()
    bar = _Progress(n, progress)
    rows: List[Row] = []
    try:
        if client is None:
            threads = os.cpu_count() or 1
            for chunk in _chunks(n, max(1, min(100, math.ceil(n / (4 * threads))))):
                rows.extend(sw.run(chunk))
                bar.add(len(chunk))
        else:
            try:
                from distributed import as_completed
            except ImportError as e:  # pragma: no cover - depends on the environment
                raise MissingDependencyError(
                    "sweep(client=...) needs dask.distributed: pip install 'flexhelix[dask]'"
                ) from e
            workers = sum(client.nthreads().values()) or 1
            chunks = _chunks(n, 4 * workers)
            futures = client.map(_run_chunk, chunks, spec=spec, pure=False)
            for fut in as_completed(futures):
                bar.add(len(chunks[futures.index(fut)]))
            for part in client.gather(futures):
                rows.extend(part)
    finally:
        bar.close()
    return _frame(sw.results_csv(rows))
