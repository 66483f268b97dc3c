#!/usr/bin/env python3
"""High-precision reference flights under quadratic drag, without wind, for the hodograph
quadrature's precision over its input domain (tests/hodograph_catch.rs).

Planar flights in the vertical plane of the launch: dv/dt = (0, -g) - b |v| v, launched
from the origin with velocity (vx, vy) (vx > 0, vy of any sign), caught at the FIRST time
t > 0 at which y = h (catch height relative to the release, any sign) while the ball
descends (vy < 0).

Inputs are IEEE doubles written with repr() (shortest round trip), so that the Rust test
and this script see exactly the same numbers: g, b, vx, vy, h. The nominal speed u0 and
elevation (degrees) that made vx, vy are written beside them for reading only.

Outputs (20 significant digits): t_flight_s, t_apex_s and h_apex_m (empty when vy <= 0),
distance_m (horizontal), v_land_x_m_per_s (= u >= 0), v_land_y_m_per_s (< 0).

Method: the hodograph quadrature in s = asinh(tan phi), phi the velocity's inclination
(the same equations as the Rust code, independently written in mpmath):
  1/u^2 = w(s) = 1/vx^2 + (b/g) [F(s_theta) - F(s)], F(s) = sinh s cosh s + s,
  g t = int u cosh s ds, g x = int u^2 cosh s ds, g y = int u^2 sinh s cosh s ds,
integrated with mp.quad (Gauss-Legendre; tanh-sinh gave the same 20 digits on a sample)
on pieces split geometrically toward an end near the real zero s* of w (just beyond
s_theta under strong drag, and so near the apex too for a flat launch: distances 1, 3,
9, ... times s* - end) and to unit length elsewhere, at 32 + (the digits lost to the cancellation in F(s_theta) - F(s),
log10(1 + k vx^2 F)) + 10 digits, rounded up to a multiple of 10; the catch s_L by a bracket
of doubling steps, bisection to 1% of its distance from the top, and safeguarded Newton on g y(s_L) = g h, each evaluation from the last by the integral
in between.
Check method (column check_method): for one catch height of every launch (in turn) with
b u0^2/g <= CHECK_MAX_Q2 (1e3) and 2 u0/g <= CHECK_MAX_T (20 s), the own Taylor-series integrator of make_reference_3d.py
(automatic differentiation, order 41 at 30 digits, events by polynomial root), a
different method and code; rel_diff_check = the largest relative difference over the six
quantities (each against its own magnitude). Other rows (left out to keep the run short,
or too slow for it): 'none'.

Usage: python3 make_reference_hodograph.py [-jN] [--finished] [OUT.csv]   (default:
hodograph-grid.csv beside this script, 2 worker processes). Finished launches go to
OUT.csv.partial.jsonl as they come, so an interrupted run resumes; --finished writes
OUT.csv from that cache alone (a part of the grid, the header says which) and stops.
A launch takes from seconds (weak drag) to minutes (strong drag) on a shared core.
"""
import csv
import json
import math
import multiprocessing as mproc
import os
import sys
import time

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_reference_3d as ref3d  # noqa: E402  (TaylorODE: the check method)

DIGITS = 32
QUAD = "gauss-legendre"
OUT_DIGITS = 20
CHECK_MAX_Q2 = 1e3
CHECK_MAX_T = 20.0

G = 9.80665
B_GRID = [1e-6, 1e-3, 0.0078, 0.1, 1.0, 5.0, 50.0, 1e3, 1e4]
U_GRID = [0.1, 1.0, 6.0, 30.0, 300.0, 1e4]
UP_DEG = ["1e-6", "1e-3", "0.01", "0.1", "5", "30", "60", "80", "89", "89.9", "89.999"]
DOWN_DEG = ["0", "-1e-6", "-5", "-30", "-60", "-89.9", "-89.999"]
# beyond the grid: near vertical, the ends of the parameter ranges (u0 up to 1e5 m/s,
# b u0^2/g up to 1e14; u0 = 1e-6 m/s), other gravities: (g, b, u0, elevation)
EXTRA = [
    (G, 0.1, 6.0, "89.9999999"),
    (G, 0.1, 6.0, "89.9999999999"),
    (G, 5.0, 6.0, "89.9999999"),
    (G, 0.0078, 6.0, "-89.9999999"),
    (G, 1e4, 1e5, "45"),
    (G, 1e4, 1e5, "89.999"),
    (G, 1e4, 1e5, "-30"),
    (G, 1e4, 1e-6, "45"),
    (G, 1e-6, 1e5, "45"),
    (G, 0.0078, 1e-6, "60"),
    (1e-6, 0.0078, 6.0, "60"),
    (1e4, 0.0078, 6.0, "60"),
    (1.62, 0.0078, 3.0, "65"),
]


def launch(u0, el_deg):
    """(vx, vy) as doubles from a speed and an exact decimal elevation."""
    with mp.workdps(60):
        e = mp.mpf(el_deg) / 180
        return float(u0 * mp.cospi(e)), float(u0 * mp.sinpi(e))


class Flight:
    """The quadrature in s for one launch (exact doubles in, mpf inside)."""

    def __init__(self, g, b, vx, vy):
        self.g, self.b = mp.mpf(g), mp.mpf(b)
        self.vx, self.vy = mp.mpf(vx), mp.mpf(vy)
        self.k = self.b / self.g
        self.a = 1 / self.vx ** 2
        tan = self.vy / self.vx
        sec = mp.sqrt(self.vx ** 2 + self.vy ** 2) / self.vx
        self.s_theta = mp.asinh(tan)
        self.f_theta = tan * sec + self.s_theta
        self.top = min(mp.mpf(0), self.s_theta)
        # the real zero s* > s_theta of w: F(s*) = C
        c = self.f_theta + self.a / self.k
        up = max(mp.asinh(2 * c) / 2, self.s_theta, 0) + 1
        self.s_star = ref3d._bracket_root(lambda x: self.F(x) - c, self.s_theta, up,
                                          lambda x: 2 * mp.cosh(x) ** 2)
        assert self.s_star > self.s_theta

    @staticmethod
    def F(s):
        return mp.sinh(s) * mp.cosh(s) + s

    def w(self, s):
        return self.a + self.k * (self.f_theta - self.F(s))

    def ft(self, s):
        return mp.cosh(s) / mp.sqrt(self.w(s))

    def fx(self, s):
        return mp.cosh(s) / self.w(s)

    def fy(self, s):
        return mp.sinh(s) * mp.cosh(s) / self.w(s)

    def pieces(self, lo, hi):
        """Split points of [lo, hi]: geometric toward hi when the real zero s* of w lies
        closer beyond hi than the interval is long (distances 1, 3, 9, ... times s* - hi:
        at the launch under strong drag, and at the apex of a flat launch under strong
        drag), unit length further away."""
        pts = [hi]
        d = self.s_star - hi
        step = d
        while hi - step > lo and step < 1:
            pts.append(hi - step)
            step *= 3
        x = pts[-1] - 1
        while x > lo:
            pts.append(x)
            x -= 1
        pts.append(lo)
        return pts[::-1]

    def integral(self, f, lo, hi):
        """int_lo^hi f (either order)."""
        if lo == hi:
            return mp.mpf(0)
        if lo > hi:
            return -self.integral(f, hi, lo)
        return mp.quad(f, self.pieces(lo, hi), method=QUAD)

    def apex(self):
        """g t, g x, g y from the launch to the apex (zero for a level or downward one)."""
        if self.s_theta > 0:
            return (self.integral(self.ft, 0, self.s_theta),
                    self.integral(self.fx, 0, self.s_theta),
                    self.integral(self.fy, 0, self.s_theta))
        return mp.mpf(0), mp.mpf(0), mp.mpf(0)

    def solve(self, h, apex=None):
        h = mp.mpf(h)
        t_up, x_up, y_up = apex or self.apex()
        if self.s_theta > 0:
            t_apex, h_apex = t_up / self.g, y_up / self.g
        else:
            t_apex = h_apex = None
        gh = self.g * h
        if y_up <= gh:
            return None  # unreachable
        top = self.top
        # Y(s) = g y(s) - g h, increasing in s below top: a bracket by doubling steps,
        # each piece integrated once, then bisection to 1e-2 and Newton, every
        # evaluation from the last one by the integral in between.
        y_hi, hi = y_up - gh, top
        step = mp.mpf("0.25")
        # the sum of the magnitudes added up into y: the scale of its rounding error
        scale = abs(y_up) + abs(gh)
        while True:
            lo = hi - step
            inc = self.integral(self.fy, lo, hi)
            scale += abs(inc)
            y_lo = y_hi + inc
            if y_lo <= 0:
                break
            hi, y_hi, step = lo, y_lo, 2 * step
        # (relative to the bracket's distance from the top, which may be tiny)
        while hi - lo > mp.mpf("1e-2") * (top - lo):
            mid = (lo + hi) / 2
            inc = self.integral(self.fy, mid, hi)
            scale += abs(inc)
            y_mid = y_hi + inc
            if y_mid > 0:
                hi, y_hi = mid, y_mid
            else:
                lo, y_lo = mid, y_mid
        # safeguarded Newton (bisection when a step leaves the bracket) from the lower end
        s, y = lo, y_lo
        tol = mp.mpf(10) ** (-mp.mp.dps + 5)
        for _ in range(200):
            s_new = s + y / self.fy(s)  # Newton: Y' = -fy
            if not lo < s_new < hi:
                s_new = (lo + hi) / 2
            inc = self.integral(self.fy, s_new, s)
            scale += abs(inc)
            y = y + inc
            done = abs(s_new - s) < tol * (1 + abs(s_new))
            s = s_new
            if y > 0:
                hi = s
            else:
                lo = s
            if done:
                break
        else:
            raise RuntimeError("Newton did not converge")
        assert abs(y) < tol * 1e6 * scale, (mp.nstr(y, 5), mp.nstr(scale, 5))
        s_l = s
        t = t_up + self.integral(self.ft, s_l, top)
        x = x_up + self.integral(self.fx, s_l, top)
        u = 1 / mp.sqrt(self.w(s_l))
        return dict(t_flight=t / self.g, t_apex=t_apex, h_apex=h_apex, distance=x / self.g,
                    vx_land=u, vy_land=u * mp.sinh(s_l))


def digits_needed(g, b, vx, vy):
    """Working digits: DIGITS, the digits lost to F(s_theta) - F(s) (k F / a) and 10 more."""
    tan = vy / vx
    sec = math.hypot(vx, vy) / vx
    f = abs(tan * sec) + abs(math.asinh(tan)) + 1
    loss = math.log10(1 + b / g * vx * vx * f)
    # rounded up to a multiple of 10, so that mp.quad's cached nodes serve many launches
    return 10 * math.ceil((DIGITS + loss + 10) / 10)


def check(g, b, vx, vy, h):
    """The Taylor integrator's flight (30 digits), as the same dict."""
    ode = ref3d.TaylorODE("quadratic", g, None, b=b, dps=30)  # floats: exact in mpf
    with mp.workdps(30):
        r = ode.flight([mp.mpf(0)] * 3, [mp.mpf(vx), mp.mpf(vy), mp.mpf(0)], mp.mpf(h))
        return dict(t_flight=r["t_flight"], t_apex=r["t_apex"], h_apex=r["h_apex"],
                    distance=r["land"][0], vx_land=r["vland"][0], vy_land=r["vland"][1])


KEYS = ["t_flight", "t_apex", "h_apex", "distance", "vx_land", "vy_land"]


def rel_diff(a, b):
    worst = mp.mpf(0)
    for k in KEYS:
        if a[k] is None:
            assert b[k] is None
            continue
        worst = max(worst, abs(a[k] - b[k]) / abs(b[k]))
    return worst


def cases():
    """(g, b, u0, el, vx, vy, h) for every grid point, catch heights from the flight."""
    out = []
    for b in B_GRID:
        for u0 in U_GRID:
            for el in UP_DEG + DOWN_DEG:
                out.append((G, b, u0, el))
    return out + EXTRA


def fmt(v):
    if v is None:
        return ""
    return mp.nstr(mp.mpf(v), OUT_DIGITS, min_fixed=-mp.inf, max_fixed=mp.inf)


def run_case(case):
    """The rows of one launch: catch heights 0, +H/2, -H/2, -5H for an upward launch
    (H its apex height), -l and -10 l for a level or downward one (l = min(u0^2/2g, 1/b)/2)."""
    try:
        return run_case_checked(case)
    except Exception as e:
        # a launch whose own checks fail is left out of the grid (and said so), not
        # written half-checked
        return case, None, repr(e)


def run_case_checked(case):
    g, b, u0, el = case
    t0 = time.time()
    vx, vy = launch(u0, el)
    rows = []
    if vy > 0:
        with mp.workdps(digits_needed(g, b, vx, vy)):
            fl = Flight(g, b, vx, vy)
            apex = fl.apex()
            H = float(apex[2] / fl.g)
        heights = [0.0, 0.5 * H, -0.5 * H, -5.0 * H]
    else:
        ell = 0.5 * min(u0 * u0 / (2 * g), 1 / b)
        heights = [-ell, -10.0 * ell]
    # the check method on one catch height per launch (in turn), to keep the run short
    checked = cases().index(case) % len(heights)
    for i, h in enumerate(heights):
        with mp.workdps(digits_needed(g, b, vx, vy)):
            r = Flight(g, b, vx, vy).solve(h, apex if vy > 0 else None)
        q2 = b * u0 * u0 / g
        do_check = q2 <= CHECK_MAX_Q2 and 2 * u0 / g <= CHECK_MAX_T and i == checked
        if do_check:
            c = check(g, b, vx, vy, h)
            d = rel_diff(r, c)
            cm = "Taylor AD (make_reference_3d.TaylorODE, 30 digits)"
        else:
            d = None
            cm = "none"
        rows.append([repr(g), repr(b), repr(vx), repr(vy), repr(h), repr(u0), el] +
                    [fmt(r[k]) for k in KEYS] + [cm, mp.nstr(d, 3) if d is not None else ""])
    return case, rows, time.time() - t0


COLS = ["g_m_per_s2", "b_per_m", "vx_m_per_s", "vy_m_per_s", "catch_height_m", "u0_m_per_s",
        "elevation_deg", "t_flight_s", "t_apex_s", "h_apex_m", "distance_m",
        "v_land_x_m_per_s", "v_land_y_m_per_s", "check_method", "rel_diff_check"]


def main():
    t_start = time.time()
    nproc = 2
    out = os.path.join(HERE, "hodograph-grid.csv")
    only = None
    finished = False
    for a in sys.argv[1:]:
        if a == "--finished":
            # write the launches the cache holds and stop (a grid in part)
            finished = True
        elif a.startswith("-j"):
            nproc = int(a[2:])
        elif a.startswith("--only="):
            only = a[len("--only="):]
        else:
            out = a
    todo = cases()
    if only:
        n = int(only)
        todo = todo[::max(1, len(todo) // n)][:n]
    # every finished launch is appended to a cache beside the output, so that an
    # interrupted run resumes where it stopped
    cache_path = out + ".partial.jsonl"
    results = []
    done = {}
    if os.path.exists(cache_path):
        with open(cache_path) as fh:
            for line in fh:
                c, rows = json.loads(line)
                done[tuple(c)] = rows
    planned = len(todo)
    failed = []
    results = [(c, done[tuple(c)]) for c in todo if tuple(c) in done]
    todo_left = [] if finished else [c for c in todo if tuple(c) not in done]
    with mproc.get_context("fork").Pool(nproc) as pool, open(cache_path, "a") as cache:
        for case, rows, dt in pool.imap_unordered(run_case, todo_left):
            if rows is None:
                failed.append(case)
                print(f"left out b={case[1]:g} u0={case[2]:g} el={case[3]}: {dt}", flush=True)
                continue
            results.append((case, rows))
            cache.write(json.dumps([list(case), rows]) + "\n")
            cache.flush()
            print(f"b={case[1]:g} u0={case[2]:g} el={case[3]} {dt:.1f}s "
                  f"[{time.time() - t_start:.0f}s]", flush=True)
    order = {tuple(c): i for i, c in enumerate(todo)}
    results.sort(key=lambda r: order[tuple(r[0])])
    rows = [row for _, rs in results for row in rs]
    diffs = [mp.mpf(r[-1]) for r in rows if r[-1]]
    worst = max(diffs) if diffs else mp.mpf(0)
    if worst > mp.mpf("1e-25"):
        raise SystemExit("agreement failure: %s" % mp.nstr(worst, 3))
    with open(out, "w", newline="") as fh:
        for line in [
            "Reference planar flights under quadratic drag without wind, to a catch height.",
            "Made by make_reference_hodograph.py (mpmath %s; see its docstring)." % mp.__version__,
            "Units: SI (m, s, m/s, m/s^2, 1/m); elevation in degrees (nominal; vx, vy exact).",
            "Inputs g, b, vx, vy, catch_height_m are IEEE doubles (repr); y up, gravity (0, -g).",
            "Catch = first t > 0 with y = catch_height_m while descending; apex empty if vy <= 0.",
            "%d rows, %d checked by a second method; worst rel_diff_check %s; %s." % (
                len(rows), len(diffs), mp.nstr(worst, 3),
                "written by --finished from the cache of an interrupted run" if finished
                else "run %.0f s" % (time.time() - t_start)),
            "Launches: %d of the %d planned (b values: %s)." % (
                len(results), planned,
                " ".join(sorted({repr(c[1]) for c, _ in results}, key=float))),
        ]:
            fh.write("# " + line + "\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(COLS)
        w.writerows(rows)
    if not finished:
        os.remove(cache_path)
    print("wrote", out, len(rows), "rows in %.0f s" % (time.time() - t_start))


if __name__ == "__main__":
    main()
