#!/usr/bin/env python3
"""40-digit reference aims for tests/juggle_space.rs: the launch velocity of a throw of
a juggled pattern under quadratic drag, from its hand's throw point to the catching
hand's catch point in its flight time (hands in space: depths and a catch height).

Method: make_reference_3d.py's quadratic_aim (Newton on v0 with its own 64th-order
Taylor integrator at 50 digits), re-flown with mpmath.odefun (a different integrator)
as the check; printed to 20 significant digits.

Usage: python3 make_juggle_space.py   (about a minute)
"""
import os
import sys

import mpmath as mp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_reference_3d as ref  # noqa: E402

# "3" at beat 0.25 s, dwell ratio 0.65: T = 3·0.25 - 2·0.65·0.25 = 0.425 s; default hands
# (throw points ∓0.15 m, catches 0.1 m further out) at depths ∓0.05 m, catches 0.1 m
# below the throws; hand 0's throw and hand 1's.
CASES = [
    dict(name="hand 0", g="9.80665", b="0.0078", T="0.425", wind=("0", "0", "0"),
         **{"from": ("-0.15", "0", "-0.05"), "to": ("0.25", "-0.1", "0.05")}),
    dict(name="hand 1", g="9.80665", b="0.0078", T="0.425", wind=("0", "0", "0"),
         **{"from": ("0.15", "0", "0.05"), "to": ("-0.25", "-0.1", "-0.05")}),
]

for c in CASES:
    v, res = ref.quadratic_aim(c)
    with mp.workdps(40):
        g, b, T = ref.M(c["g"]), ref.M(c["b"]), ref.M(c["T"])
        P0, P1 = ref.vec(*c["from"]), ref.vec(*c["to"])
        X = ref.odefun_to_time("quadratic", g, [mp.mpf(0)] * 3, b, P0, [mp.mpf(x) for x in v], T)
        check = max(abs(X[i] - P1[i]) for i in range(3))
    print(c["name"], [mp.nstr(x, 20) for x in v], "residual", mp.nstr(res, 3),
          "odefun miss", mp.nstr(check, 3))
