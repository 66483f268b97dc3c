"""Flights and aims against the 40-digit reference files of the Rust library
(crates/cascade/tests/data, made with mpmath by two independent methods).

Tolerances are the Rust suite's for the same rows (reference.rs, space_reference.rs):
closed forms 1e-13 relative (a few ulps over ~20 operations), quadratic drag 1e-10 in
the plane; in space 1e-12 (a root for the catch height plus the rotation and the wind's
shift), the integrator 1e-9 (1e-12 per step accumulated); aims re-flown within 1e-9 m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import cascade_juggling as cj
from conftest import num, rows


def model_kwargs(r, integrator=False):
    g = num(r, "g_m_per_s2")
    kw = {"gravity": g}
    if r["model"] == "linear":
        kw["linear_drag"] = num(r, "lambda_per_s")
    elif r["model"] == "quadratic":
        kw["quadratic_drag"] = num(r, "b_per_m")
        if integrator:
            kw["method"] = "integrator"
    return kw


def rel(got, want):
    return abs(got - want) / max(abs(want), 1e-300)


PLANAR = rows("flights.csv")


@pytest.mark.parametrize("integrator", [False, True])
def test_planar_flights_match_the_reference(integrator):
    worst = 0.0
    for r in PLANAR:
        if integrator and r["model"] != "quadratic":
            continue
        tol = 1e-10 if r["model"] == "quadratic" else 1e-13
        f = cj.flights(num(r, "u0_m_per_s"), num(r, "theta_deg"), **model_kwargs(r, integrator))
        for col, ref in [
            ("flight_time_s", "t_flight_s"),
            ("apex_time_s", "t_apex_s"),
            ("apex_height_m", "h_apex_m"),
            ("range_m", "range_m"),
            ("landing_speed_m_s", "v_land_m_per_s"),
            ("landing_angle_deg", "land_angle_deg"),
        ]:
            e = rel(float(f[col]), num(r, ref))
            worst = max(worst, e)
            assert e < tol, f"case {r['case_id']} {r['model']} {col}: {e:.2e} > {tol:.0e}"
    assert worst > 0  # the comparison ran (exact agreement everywhere would be suspicious)


def test_planar_flights_in_one_array_call_equal_the_scalar_throws():
    # one call over all rows of one model and gravity: the same numbers as throw() row by row
    quad = [r for r in PLANAR if r["model"] == "quadratic" and num(r, "g_m_per_s2") == 9.80665]
    for r in quad:
        kw = model_kwargs(r)
        one = cj.throw(speed=num(r, "u0_m_per_s"), angle=num(r, "theta_deg"), **kw)
        arr = cj.flights([num(r, "u0_m_per_s")] * 3, num(r, "theta_deg"), **kw)
        assert np.all(arr["flight_time_s"] == one["flight_time_s"])
        assert np.all(arr["range_m"] == one["range_m"])


SPACE = rows("flights-3d.csv")


def test_flights_in_space_match_the_reference():
    worst = 0.0
    for r in SPACE:
        kw = model_kwargs(r)
        wind = [num(r, f"wind_{c}_m_per_s") or 0.0 for c in "xyz"]
        if r["model"] != "ideal":
            kw["wind"] = wind
        tol = 1e-9 if r["model"] == "quadratic" and wind[1] != 0 else 1e-12
        f = cj.flights(
            num(r, "u0_m_per_s"),
            num(r, "elevation_deg"),
            azimuth=num(r, "azimuth_deg"),
            catch_height=num(r, "catch_height_m"),
            **kw,
        )
        x0 = [num(r, f"{c}0_m") for c in "xyz"]
        land = [num(r, f"land_{c}_m") - x0[i] for i, c in enumerate("xyz")]
        vland = [num(r, f"v_land_{c}_m_per_s") for c in "xyz"]
        scale_p = math.hypot(*land)
        scale_v = math.hypot(*vland)
        errs = {"t_flight": rel(float(f["flight_time_s"]), num(r, "t_flight_s"))}
        if num(r, "t_apex_s") is not None:
            errs["t_apex"] = rel(float(f["apex_time_s"]), num(r, "t_apex_s"))
            errs["h_apex"] = rel(float(f["apex_height_m"]), num(r, "h_apex_m"))
        else:
            assert math.isnan(float(f["apex_time_s"]))
        for i, c in enumerate("xyz"):
            errs[f"land_{c}"] = abs(float(f[f"landing_{c}_m"]) - land[i]) / scale_p
            errs[f"v_{c}"] = abs(float(f[f"landing_v{c}_m_s"]) - vland[i]) / scale_v
        for k, e in errs.items():
            worst = max(worst, e)
            assert e < tol, f"case {r['case_id']} {r['model']} {k}: {e:.2e} > {tol:.0e}"
    assert worst > 0


AIMS = rows("aim-3d.csv")


def test_aims_in_space_match_the_reference():
    for r in AIMS:
        kw = model_kwargs(r)
        if r["model"] != "ideal":
            kw["wind"] = [num(r, f"wind_{c}_m_per_s") or 0.0 for c in "xyz"]
        a = cj.aim(
            [num(r, f"to_{c}_m") for c in "xyz"],
            from_=[num(r, f"from_{c}_m") for c in "xyz"],
            flight_time=num(r, "flight_time_s"),
            **kw,
        )
        u0 = num(r, "u0_m_per_s")
        for c in "xyz":
            e = abs(float(a[f"launch_v{c}_m_s"]) - num(r, f"v0_{c}_m_per_s")) / u0
            assert e < 1e-12, f"case {r['case_id']} {r['model']} v0_{c}: {e:.2e}"
        assert float(a["miss_m"]) < 1e-9
        assert rel(float(a["speed_m_s"]), u0) < 1e-12


def test_all_aims_in_one_call_equal_the_aims_one_by_one():
    # the ideal rows, batched: each row as its own call gives the same numbers
    ideal = [r for r in AIMS if r["model"] == "ideal" and num(r, "g_m_per_s2") == 9.80665]
    to = np.array([[num(r, f"to_{c}_m") for c in "xyz"] for r in ideal])
    fr = np.array([[num(r, f"from_{c}_m") for c in "xyz"] for r in ideal])
    t = np.array([num(r, "flight_time_s") for r in ideal])
    assert len(ideal) > 1
    batch = cj.aim(to, from_=fr, flight_time=t, gravity=9.80665)
    for k, r in enumerate(ideal):
        one = cj.aim(to[k], from_=fr[k], flight_time=t[k], gravity=num(r, "g_m_per_s2"))
        assert batch["speed_m_s"][k] == one["speed_m_s"]
