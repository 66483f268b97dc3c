#!/usr/bin/env python3
"""40-digit reference flights for 40 juggling-like throws under quadratic drag, caught
at release height: the precision check of every quadratic-drag method over a stated
domain (issue 12, "Precision over the whole input domain").

Inputs are the doubles nearest to the printed decimals, taken exactly (what the test
flies). Domain: u0 in [2, 12] m/s, elevation in [10, 89.999] degrees (the last rows at 85-89.999,
where the range is millimetres to centimetres and an absolute error floor shows), b in
[0.001, 0.1] 1/m (log-uniform), g = 9.80665 m/s^2; inputs are exact decimals drawn from a
fixed seed. Row 41 is the issue's own example (6 m/s at 89.999 degrees, b = 5 1/m).

Method: the hodograph quadrature of make_reference_3d.py (mp.quad at 48 digits) in the
launch plane, catch height 0, with the catch angle by its safeguarded root finder.  Check method: the own automatic-differentiation Taylor
integrator of make_reference_3d.py (order 58 at 45 digits), a different algorithm and
code; rel_diff_check is the largest relative difference of t_flight, t_apex, h_apex,
range (against max(range, h_apex): see below), landing speed and landing angle between
them.  The range of a near-vertical throw is compared relatively to itself too (column
rel_diff_range), since that is what the precision fix is about.

Usage: python3 make_juggling_40.py [-jN]   (writes juggling-40.csv beside itself; about
5 minutes on 2 cores).
"""
import csv
import multiprocessing as mproc
import os
import random
import sys
import time

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference_3d as ref  # noqa: E402  (the 40-digit methods, reused)

G = "9.80665"
OUT_DIGITS = 20


def cases():
    rnd = random.Random(20261218)
    out = []
    for i in range(40):
        u0 = "%.3f" % rnd.uniform(2.0, 12.0)
        if i < 32:
            el = "%.3f" % rnd.uniform(10.0, 85.0)
        else:
            # the steep end, up to the 89.999 degrees
            el = ["85.5", "87.25", "88.8", "89.5", "89.9", "89.99", "89.995", "89.999"][i - 32]
        b = mp.nstr(mp.mpf(10) ** mp.mpf(rnd.uniform(-3.0, -1.0)), 4)
        out.append((G, u0, el, b))
    out.append((G, "6", "89.999", "5"))
    return out


class Hodograph(ref.Hodograph):
    """make_reference_3d's hodograph with the catch angle found by its safeguarded
    bracketing root finder (anderson, illinois, bisection, then Newton): at 89.99 degrees
    the plain anderson step of the original leaves the bracket."""

    def solve(self, hc):
        assert self.th > 0 and hc == 0
        self.t_apex = mp.quad(self.dt, [0, self.th])
        x_top = mp.quad(self.dx, [0, self.th])
        self.H = mp.quad(self.dy, [0, self.th])

        def Y(p):
            return self.H + mp.quad(self.dy, [p, 0]) - hc

        lo = -mp.pi / 4
        while Y(lo) > 0:
            lo = (lo - mp.pi / 2) / 2
        pl = ref._bracket_root(Y, lo, mp.mpf(0), lambda p: -self.dy(p))
        t = self.t_apex + mp.quad(self.dt, [pl, 0])
        R = x_top + mp.quad(self.dx, [pl, 0])
        ul = self.u(pl)
        return dict(t_flight=t, t_apex=self.t_apex, h_apex=self.H, range=R,
                    u_land=ul, vy_land=ul * mp.tan(pl))


def planar(res_land, vx_land, vy_land):
    sp = mp.sqrt(vx_land ** 2 + vy_land ** 2)
    ang = mp.degrees(mp.atan2(-vy_land, vx_land))
    return sp, ang


def row(i):
    gs, u0s, els, bs = CASES[i]
    # the inputs as the f64 the test parses from the printed decimals, taken exactly: at
    # 89.999 degrees the decimal and its double differ by 4.8e-12 relative in cos(el)
    g, u0, el, b = (float(x) for x in CASES[i])
    t0 = time.time()
    with mp.workdps(48):
        gm, bm, um = mp.mpf(g), mp.mpf(b), mp.mpf(u0)
        th = mp.radians(mp.mpf(el))
        h = Hodograph(gm, um, th, bm).solve(mp.mpf(0))
        A = dict(t=h["t_flight"], ta=h["t_apex"], ha=h["h_apex"], r=h["range"])
        A["v"], A["ang"] = planar(None, h["u_land"], h["vy_land"])
    ode = ref.TaylorODE("quadratic", g, ("0", "0", "0"), b=b, dps=45)
    with mp.workdps(45):
        V0 = ref.launch_velocity(u0, el, "0")
        P0 = [mp.mpf(0)] * 3
        T = ode.flight(P0, V0, mp.mpf(0))
        B = dict(t=T["t_flight"], ta=T["t_apex"], ha=T["h_apex"], r=T["land"][0])
        B["v"], B["ang"] = planar(None, T["vland"][0], T["vland"][1])
    with mp.workdps(60):
        scale = max(abs(A["r"]), abs(A["ha"]))
        d = [ref.rel(A[k], B[k]) for k in ("t", "ta", "ha", "v", "ang")]
        d.append(abs(A["r"] - B["r"]) / scale)
        dr = ref.rel(A["r"], B["r"])
    fmt = ref.fmt
    return (i, [i + 1, gs, bs, u0s, els, fmt(A["t"]), fmt(A["ta"]), fmt(A["ha"]), fmt(A["r"]),
                fmt(A["v"]), fmt(A["ang"]), mp.nstr(max(d), 3), mp.nstr(dr, 3)],
            max(d), dr, time.time() - t0)


CASES = cases()
COLS = ["case_id", "g_m_per_s2", "b_per_m", "u0_m_per_s", "elevation_deg", "t_flight_s",
        "t_apex_s", "h_apex_m", "range_m", "v_land_m_per_s", "land_angle_deg",
        "rel_diff_check", "rel_diff_range"]


def main():
    nproc = 2
    for a in sys.argv[1:]:
        if a.startswith("-j"):
            nproc = int(a[2:])
    t_start = time.time()
    results = []
    with mproc.get_context("fork").Pool(nproc) as pool:
        for r in pool.imap_unordered(row, range(len(CASES))):
            results.append(r)
            print("case %2d diff=%s range diff=%s %.1fs" % (r[0] + 1, mp.nstr(r[2], 3),
                  mp.nstr(r[3], 3), r[4]), flush=True)
    results.sort(key=lambda r: r[0])
    worst = max(r[2] for r in results)
    worst_r = max(r[3] for r in results)
    if not worst < mp.mpf(10) ** -25 or not worst_r < mp.mpf(10) ** -25:
        raise SystemExit("not writing: the two methods disagree (%s, %s)" % (worst, worst_r))
    path = os.path.join(HERE, "juggling-40.csv")
    with open(path, "w", newline="") as fh:
        for line in [
            "40-digit reference flights of 40 juggling-like throws (and the issue's steep example, row 41)",
            "under quadratic drag a = (0,-g) - b |v| v, caught at release height.",
            "Made by make_juggling_40.py (mpmath %s): hodograph quadrature (mp.quad, 48 digits) checked against"
            " an AD Taylor-series integrator (order 58, 45 digits); %d significant digits printed." % (mp.__version__, OUT_DIGITS),
            "Units SI; elevation and landing angle (below the horizontal) in degrees; range = horizontal distance at the catch.",
            "Inputs: the f64 nearest to each printed decimal, taken exactly (at 89.999 deg the decimal itself would move cos(el) by 4.8e-12).",
            "rel_diff_check = max relative difference of t_flight, t_apex, h_apex, v_land, land_angle and"
            " (range against max(range, h_apex)); rel_diff_range = the range's own relative difference.",
            "Domain rows 1-40: u0 in [2, 12] m/s, elevation in [10, 89.999] deg, b in [0.001, 0.1] 1/m, g = 9.80665.",
            "Worst rel_diff_check %s, worst rel_diff_range %s; run time %.0f s." % (
                mp.nstr(worst, 3), mp.nstr(worst_r, 3), time.time() - t_start),
        ]:
            fh.write("# " + line + "\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(COLS)
        w.writerows(r[1] for r in results)
    print("wrote", path)


if __name__ == "__main__":
    main()
