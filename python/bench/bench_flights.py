"""Throughput of cascade_juggling.flights against scipy's solve_ivp, and the per-call
cost of throw().

    python python/bench/bench_flights.py [N]      # N throws (default 1 000 000)

The launches are those of the Rust benchmarks (crates/cascade/benches: 2-8 m/s,
40°-85°, b = 0.0078 1/m, quadratic drag, caught at release height), so the flights/s
compare with `cargo bench -p cascade --bench hodograph_batch` on the same machine.
scipy integrates the same ODE (DOP853, rtol 1e-10, atol 1e-12, an event at y = 0) on a
sample; both are checked against each other.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
import timeit

import numpy as np

import cascade_juggling as cj

G, B = 9.80665, 0.0078


def launches(n: int):
    # the Rust benches' sequence: speed 2-8 m/s, angle 40-85°, not repeating together
    i = np.arange(n)
    speed = 2.0 + 6.0 * ((i * 7919) % 1000) / 1000.0
    angle = 40.0 + 45.0 * ((i * 104_729) % 997) / 997.0
    return speed, angle


def scipy_flight(u0: float, th: float):
    from scipy.integrate import solve_ivp

    vx, vy = u0 * math.cos(math.radians(th)), u0 * math.sin(math.radians(th))

    def rhs(t, s):
        v = math.hypot(s[2], s[3])
        return [s[2], s[3], -B * v * s[2], -G - B * v * s[3]]

    def land(t, s):
        return s[1]

    land.terminal, land.direction = True, -1
    r = solve_ivp(rhs, (0, 10), [0, 0, vx, vy], method="DOP853", rtol=1e-10, atol=1e-12, events=land)
    return r.t_events[0][0], r.y_events[0][0][0]


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    speed, angle = launches(n)
    cj.flights(speed[:1000], angle[:1000], quadratic_drag=B)  # warm the pool
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        f = cj.flights(speed, angle, quadratic_drag=B)
        times.append(time.perf_counter() - t0)
    best, med = min(times), statistics.median(times)
    print(f"cj.flights, {n} quadratic-drag throws in one call: {n / best / 1e6:.2f} M flights/s fastest, {n / med / 1e6:.2f} M/s median ({med * 1e3:.0f} ms)")

    k = 300
    t0 = time.perf_counter()
    ref = [scipy_flight(speed[j], angle[j]) for j in range(k)]
    sp = time.perf_counter() - t0
    err = max(abs(ref[j][0] - f["flight_time_s"][j]) / ref[j][0] for j in range(k))
    print(f"scipy solve_ivp DOP853 (rtol 1e-10), {k} throws: {k / sp:,.0f} flights/s; largest relative difference in flight time {err:.1e}")
    print(f"ratio: cj.flights is {(n / med) / (k / sp):,.0f}x scipy's solve_ivp (median against scipy)")

    cj.throw(speed=6, angle=50, quadratic_drag=B)
    for label, kw in [("ideal", {}), ("quadratic drag", {"quadratic_drag": B})]:
        m = 200_000
        per = min(timeit.repeat(lambda: cj.throw(speed=6, angle=50, **kw), number=m, repeat=5)) / m
        print(f"cj.throw, {label}: {per * 1e6:.2f} µs a call")


if __name__ == "__main__":
    main()
