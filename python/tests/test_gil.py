"""The long calls release the GIL: another Python thread makes progress meanwhile."""

from __future__ import annotations

import threading
import time

import numpy as np

import cascade_juggling as cj


def test_another_thread_runs_during_a_long_flights_call():
    n = 100_000
    speed = np.full(n, 6.0)
    angle = np.linspace(10, 80, n)
    span = {}

    def work():
        span["start"] = time.perf_counter()
        cj.flights(speed, angle, quadratic_drag=0.01, method="integrator")
        span["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0)  # a real Python step, not only a wait
    t.join()
    start, end = span["start"], span["end"]
    inner = [x for x in ticks if start + 0.1 * (end - start) < x < end - 0.1 * (end - start)]
    # holding the GIL, the native call would leave this thread at most a switch interval
    # (5 ms) at its ends; released, it ticks all through the middle 80 %
    assert end - start > 0.05, "the call is too short to tell"
    assert len(inner) > 100, (len(inner), end - start)


def test_another_thread_runs_during_a_long_command():
    span = {}

    def work():
        span["start"] = time.perf_counter()
        cj.montecarlo(pattern="531", beat=0.25, dwell_ratio=0.4, sigma_time=0.003, trials=400, throws=400, seed=3)
        span["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0)
    t.join()
    start, end = span["start"], span["end"]
    inner = [x for x in ticks if start + 0.1 * (end - start) < x < end - 0.1 * (end - start)]
    assert end - start > 0.05, "the call is too short to tell"
    assert len(inner) > 100, (len(inner), end - start)
