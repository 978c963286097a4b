"""Threads give the same answers as serial calls, and the GIL is released while computing."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, List

import numpy as np

import flexhelix
from conftest import HELIX_CASES, ROOT, assert_exact


def work(case: Path) -> Any:
    sol = flexhelix.solve(case, profile=True, samples=50)
    assert sol.profile is not None
    return sol.report, sol.profile.to_numpy()


def test_threads_give_the_serial_answers() -> None:
    jobs = HELIX_CASES * 2
    serial = [work(c) for c in jobs]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(work, jobs))
    for (r1, p1), (r2, p2) in zip(serial, threaded):
        assert_exact(r1, r2)
        assert np.array_equal(p1.view(np.int64), p2.view(np.int64))


def test_threaded_resistance_and_sweeps() -> None:
    sbt = ROOT / "cases" / "open-coil-rotation-sbt.toml"
    grid = {"filament.pitch": ["1 um", "2 um", "3 um"]}
    serial = [flexhelix.resistance(sbt) for _ in range(4)]
    sweeps = [flexhelix.sweep(HELIX_CASES[0], grid, progress=False) for _ in range(2)]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda _: flexhelix.resistance(sbt), range(4)))
        tsweeps = list(pool.map(lambda _: flexhelix.sweep(HELIX_CASES[0], grid, progress=False), range(2)))
    for a, b in zip(serial, threaded):
        assert np.array_equal(a.view(np.int64), b.view(np.int64))
    for a, b in zip(sweeps, tsweeps):
        assert a.equals(b)


def test_the_gil_is_released_during_a_computation() -> None:
    # A Python thread ticks every millisecond while the main thread is inside one long call into
    # the core (60 slender-body cases of a sweep). With the GIL held it could not tick at all
    # until the call returned.
    from flexhelix import _core

    base = str(ROOT / "cases" / "open-coil-rotation-sbt.toml")
    sweep = _core.Sweep(base, [("filament.pitch", [1e-6 + 1e-8 * i for i in range(60)])], False, None)
    stamps: List[float] = []
    stop = threading.Event()

    def tick() -> None:
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.01)
    t0 = time.perf_counter()
    rows = sweep.run(list(range(60)))
    t1 = time.perf_counter()
    stop.set()
    t.join()
    assert all(r[3] == "" for r in rows)
    inside = [s for s in stamps if t0 + 0.002 < s < t1 - 0.002]
    assert t1 - t0 > 0.05, f"the call took {t1 - t0:.3f} s: too short to tell"
    assert len(inside) > 10, f"{len(inside)} ticks during a {t1 - t0:.3f} s call"
