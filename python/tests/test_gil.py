"""The long calls release the GIL: another Python thread makes progress meanwhile."""

from __future__ import annotations

import threading
import time
from typing import Callable

import numpy as np

import cascade_juggling as cj


def ticks_in_the_middle(work: Callable[[], object]) -> int:
    """Runs `work` in a thread and counts this thread's Python steps in the middle 80 % of
    it. Holding the GIL, the native call would leave this thread at most a switch
    interval (5 ms) at its ends; released, it ticks all through the middle."""
    span = {}

    def run() -> None:
        span["start"] = time.perf_counter()
        work()
        span["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=run)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0)  # a real Python step, not only a wait
    t.join()
    start, end = span["start"], span["end"]
    assert end - start > 0.05, "the call is too short to tell"
    return sum(1 for x in ticks if start + 0.1 * (end - start) < x < end - 0.1 * (end - start))


def test_another_thread_runs_during_a_long_flights_call():
    n = 100_000
    speed, angle = np.full(n, 6.0), np.linspace(10, 80, n)
    assert ticks_in_the_middle(lambda: cj.flights(speed, angle, quadratic_drag=0.01, method="integrator")) > 100


def test_another_thread_runs_during_a_long_command():
    run = lambda: cj.montecarlo(pattern="531", beat=0.25, dwell_ratio=0.4, sigma_time=0.003, trials=400, throws=400, seed=3)  # noqa: E731
    assert ticks_in_the_middle(run) > 100
