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


def test_the_gil_is_released_during_a_solve() -> None:
    # A Python thread ticks every millisecond while the main thread runs slender-body solves. With
    # the GIL held inside a solve it could tick at most about once per call; released, it ticks
    # all along.
    case = flexhelix.load_case(ROOT / "cases" / "open-coil-rotation-sbt.toml")
    case["hydrodynamics"]["segments"] = 400
    ticks: List[int] = [0]
    stop = threading.Event()

    def count() -> None:
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    flexhelix.solve(case)  # warm up
    t = threading.Thread(target=count)
    t.start()
    before, calls = ticks[0], 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 0.5:
        flexhelix.solve(case)
        calls += 1
    during = ticks[0] - before
    stop.set()
    t.join()
    assert during > 3 * calls, f"the ticking thread advanced {during} times during {calls} solves"
