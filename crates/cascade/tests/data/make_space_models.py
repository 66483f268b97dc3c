#!/usr/bin/env python3
"""40-digit reference values for tests/space_models.rs (planar flights to a catch height,
with an updraft): printed, and pasted into the test with this script named beside them.

Every value comes from a method that shares nothing with the crate's:
  linear drag  closed form r(t), v(t) at 100 digits (make_reference_3d.linear_flight, or,
               where the updraft beats the terminal speed, the same closed form with the
               root by mp.findroot)
  ideal        the closed form at 100 digits
  quadratic    vertical flights: mp.odefun on (x, v)' = (v, g - b v^2) downward (and
               (y, v)' = (v, -g - b v|v|) upward), events by mp.findroot;
               with an updraft: make_reference_3d.TaylorODE (AD Taylor series, 45 digits)
Angles are the exact binary values of the f64 the test passes (mp.mpf(float)).

Usage: python3 make_space_models.py   (about a minute)
"""
import os
import sys

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference_3d as ref  # noqa: E402

mp.mp.dps = 40


def show(name, v):
    print("%-34s %s" % (name, mp.nstr(v, 20, min_fixed=-mp.inf, max_fixed=mp.inf)))


def planar_of(r):
    """Planar (distance, landing vx, landing vy) of a make_reference_3d flight from the
    origin at azimuth 0 without horizontal wind."""
    return r["land"][0], r["vland"][0], r["vland"][1]


def linear(g, lam, u0, el, hc, wy="0"):
    c = dict(g=g, u0=u0, el=el, az="0", hc=hc, P0=("0", "0", "0"), lam=lam,
             wind=("0", wy, "0"))
    return ref.linear_flight(c)


def main():
    print("# A. weak linear drag, reference case 3 in its launch plane")
    with mp.workdps(100):
        r = linear("9.80665", "0.000001", "4", "60", "-0.3")
        d = mp.hypot(r["land"][0], r["land"][2])
        vh = mp.hypot(r["vland"][0], r["vland"][2])
    show("A t_flight", r["t_flight"])
    show("A t_apex", r["t_apex"])
    show("A h_apex", r["h_apex"])
    show("A distance", d)
    show("A landing_vx", vh)
    show("A landing_vy", r["vland"][1])

    print("# B. linear drag at 90 - 1e-12 degrees (the f64 value), u0 = 5, lambda = 0.3")
    el = mp.mpf(90.0 - 1e-12)
    with mp.workdps(100):
        r = linear("9.81", "0.3", "5", el, "0")
        show("B t_flight", r["t_flight"])
        show("B range", r["land"][0])
        r = linear("9.81", "0.3", "5", el, "-0.2", wy="0.5")
        show("B2 (h -0.2, updraft 0.5) t", r["t_flight"])
        show("B2 distance", r["land"][0])
        show("B2 landing_vx", r["vland"][0])

    print("# C. ideal at 89.999 degrees (the f64 value), u0 = 6, g = 9.81: range 2 vx vy / g")
    with mp.workdps(100):
        th = mp.mpf(89.999) / 180
        vx, vy = 6 * mp.cospi(th), 6 * mp.sinpi(th)
        show("C range", 2 * vx * vy / mp.mpf("9.81"))
        show("C distance to h = -0.4", vx * (vy + mp.sqrt(vy ** 2 + 2 * mp.mpf("9.81") * mp.mpf("0.4"))) / mp.mpf("9.81"))

    print("# D. quadratic drag, vertical flights (g = 9.81)")
    g = mp.mpf("9.81")

    def down(v0, b, drop):
        v0, b, drop = mp.mpf(v0), mp.mpf(b), mp.mpf(drop)
        sol = mp.odefun(lambda t, z: [z[1], g - b * z[1] ** 2], 0, [mp.mpf(0), v0])
        # bracket: from rest the fall takes (vt/g) acosh(e^{bD}), below
        # 2 (D/vt + min(vt/g, sqrt(2D/g))), and a faster start only shortens it
        vt = mp.sqrt(g / b)
        t_hi = 2 * (drop / vt + min(vt / g, mp.sqrt(2 * drop / g)))
        t = mp.findroot(lambda s: sol(s)[0] - drop, (mp.mpf(0), t_hi), solver="anderson")
        t = mp.findroot(lambda s: sol(s)[0] - drop, t, solver="newton",
                        df=lambda s: sol(s)[1])
        return t, sol(t)[1]

    def up(v0, b):
        v0, b = mp.mpf(v0), mp.mpf(b)
        sol = mp.odefun(lambda t, z: [z[1], -g - b * z[1] * abs(z[1])], 0, [mp.mpf(0), v0])
        ta = mp.findroot(lambda s: sol(s)[1], v0 / g / 2, solver="newton",
                         df=lambda s: -g - b * sol(s)[1] ** 2)
        return ta, sol(ta)[0]

    ta, H = up("10", "0.05")
    show("D up 10 b 0.05 t_apex", ta)
    show("D up 10 b 0.05 H", H)
    for hc in ("-100", "1.2"):
        t, v = down("0", "0.05", H - mp.mpf(hc))
        show("D up 10 to %s t" % hc, ta + t)
        show("D up 10 to %s v" % hc, v)
    for v0, b, drop in (("3", "0.02", "1.5"), ("40", "0.02", "2"), ("40", "0.02", "200"),
                        ("0.5", "0.000001", "0.8")):
        t, v = down(v0, b, drop)
        show("D down %s b %s drop %s t" % (v0, b, drop), t)
        show("D down %s b %s drop %s v" % (v0, b, drop), v)

    print("# E. linear drag with an updraft (g = 9.81)")
    with mp.workdps(100):
        for lam, u0, el, hc, wy in (("0.5", "4", "50", "-0.4", "2"), ("0.5", "4", "50", "0.3", "-3")):
            r = linear("9.81", lam, u0, el, hc, wy)
            tag = "E lam %s el %s h %s w %s" % (lam, el, hc, wy)
            show(tag + " t", r["t_flight"])
            show(tag + " t_apex", r["t_apex"])
            show(tag + " h_apex", r["h_apex"])
            show(tag + " distance", r["land"][0])
            show(tag + " landing_vy (air)", r["vland"][1] - mp.mpf(wy))
        # the updraft beats the terminal speed (lambda = 1: g/lambda = 9.81 < w = 12): a
        # throw down at 30 m/s, -60 degrees through the AIR (air-relative launch),
        # decelerates to its lowest point
        lam, w, h = mp.mpf(1), mp.mpf(12), mp.mpf("-0.5")
        th = mp.mpf(-60) / 180
        vx0, vy0 = 30 * mp.cospi(th), 30 * mp.sinpi(th)
        V0, ge = vy0 + w, g - lam * w

        def Y(t):
            s = lam * t
            return V0 * (1 - mp.exp(-s)) / lam - ge / lam ** 2 * (mp.exp(-s) - 1 + s)

        kappa = g + lam * vy0
        t_min = mp.log(kappa / ge) / lam
        show("E2 lowest point", Y(t_min))
        t = mp.findroot(lambda t: Y(t) - h, (mp.mpf(0), t_min), solver="anderson")
        show("E2 t to -0.5", t)
        show("E2 distance", vx0 * (1 - mp.exp(-lam * t)) / lam)

    print("# F. quadratic drag with an updraft, AD Taylor integrator (45 digits, g = 9.81)")
    for u0, el, b, wy, hc in (("5", "45", "0.05", "12", "-0.5"), ("6", "-20", "0.02", "-2", "-1.5"),
                              ("5", "70", "0.05", "3", "-100")):
        ode = ref.TaylorODE("quadratic", "9.81", ("0", wy, "0"), b=b, dps=45)
        with mp.workdps(45):
            # air-relative launch: the ground launch velocity minus the wind
            V = ref.launch_velocity(u0, el, "0")
            r = ode.flight([mp.mpf(0)] * 3, V, mp.mpf(hc))
            tag = "F u0 %s el %s b %s w %s h %s" % (u0, el, b, wy, hc)
            show(tag + " t", r["t_flight"])
            if r["t_apex"] is not None:
                show(tag + " t_apex", r["t_apex"])
                show(tag + " h_apex", r["h_apex"])
            show(tag + " distance", r["land"][0])
            show(tag + " landing_vx", r["vland"][0])
            show(tag + " landing_vy (ground)", r["vland"][1])


if __name__ == "__main__":
    main()
