"""flights(), aim() and positions(): broadcasting, dtypes and strides, errors per element,
bounded sizes, against closed forms and the scalar calls."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cascade_juggling as cj

G = cj.STANDARD_GRAVITY_M_S2


def test_ideal_flights_are_the_closed_form():
    # eq. 6 of the paper: T = 2 u0 sin θ / g, R = u0² sin 2θ / g, H = (u0 sin θ)² / 2g;
    # 1e-14 relative: a few roundings
    u = np.linspace(0.5, 20, 40)
    th = np.linspace(1, 89, 40)
    f = cj.flights(u, th)
    s, c = np.sin(np.radians(th)), np.cos(np.radians(th))
    assert np.allclose(f["flight_time_s"], 2 * u * s / G, rtol=1e-14, atol=0)
    assert np.allclose(f["range_m"], 2 * u * u * s * c / G, rtol=1e-13, atol=0)
    assert np.allclose(f["apex_height_m"], (u * s) ** 2 / (2 * G), rtol=1e-13, atol=0)


def test_inputs_broadcast_together():
    u = np.array([4.0, 5.0, 6.0])[:, None]
    th = np.array([30.0, 45.0, 60.0, 75.0])[None, :]
    f = cj.flights(u, th, quadratic_drag=0.02, catch_height=-0.5)
    assert f["range_m"].shape == (3, 4)
    assert f["speed_m_s"].shape == (3, 4)
    for i in range(3):
        for j in range(4):
            one = cj.throw(speed=u[i, 0], angle=th[0, j], quadratic_drag=0.02, catch_height=-0.5)
            assert f["range_m"][i, j] == one["range_m"]
            assert f["landing_y_m"][i, j] == one["landing_position_m"][1]


def test_scalars_give_zero_dimensional_arrays():
    f = cj.flights(6, 50)
    assert f["flight_time_s"].shape == ()
    assert float(f["flight_time_s"]) == cj.throw(speed=6, angle=50)["flight_time_s"]


@pytest.mark.parametrize(
    "convert",
    [
        lambda a: a.astype(np.float32).astype(np.float64),  # values exact in float32
        lambda a: a.astype(np.int32),
        lambda a: list(a),
        lambda a: np.asfortranarray(np.stack([a, a]))[0],
        lambda a: np.repeat(a, 3)[::3],  # a strided view
        lambda a: a[::-1][::-1],
    ],
)
def test_any_dtype_and_strides(convert):
    base = np.array([3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    want = cj.flights(base, 45.0, linear_drag=0.1)["range_m"]
    got = cj.flights(convert(base), 45.0, linear_drag=0.1)["range_m"]
    assert np.array_equal(got, want)


def test_azimuth_rotates_the_catch_point():
    # a throw at azimuth φ lands at (R cos φ, 0, R sin φ): rotation only, 1e-15 of R
    phi = np.linspace(-360, 360, 49)
    f = cj.flights(6, 60, azimuth=phi, quadratic_drag=0.01)
    r = f["range_m"]
    assert np.allclose(f["landing_x_m"], r * np.cos(np.radians(phi)), atol=1e-15 * r.max())
    assert np.allclose(f["landing_z_m"], r * np.sin(np.radians(phi)), atol=1e-15 * r.max())
    assert np.ptp(r) < 1e-15 * r.max()


def test_frame_is_a_dataframe_with_the_table_columns():
    pd = pytest.importorskip("pandas")
    df = cj.flights([5, 6], [40, 50], frame=True)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["speed_m_s", "angle_deg", "azimuth_deg", "catch_height_m", *cj.FLIGHT_COLUMNS]
    assert len(df) == 2


def test_unreachable_element_raises_or_gives_nan():
    # a catch 2 m up is above the apex of u0 = 5 m/s at 30° ((5 sin 30°)²/2g = 0.32 m)
    h = np.array([0.0, 2.0, 0.1])
    with pytest.raises(cj.UnreachableError, match=r"element 1: catch_height"):
        cj.flights(5, 30, catch_height=h)
    f = cj.flights(5, 30, catch_height=h, on_error="nan")
    assert math.isnan(f["flight_time_s"][1])
    assert not np.isnan(f["flight_time_s"][[0, 2]]).any()


def test_bad_element_names_the_parameter_and_index():
    with pytest.raises(cj.ParameterError, match=r"element 2: speed must be in \[0.000001, 100000\] m/s, got -1"):
        cj.flights([1.0, 2.0, -1.0], 45)
    with pytest.raises(cj.ParameterError, match=r"angle"):
        cj.flights(3, [10, 95])


def test_bad_arrays_are_refused_with_a_message():
    with pytest.raises(cj.ParameterError, match="do not broadcast"):
        cj.flights([1, 2, 3], [10, 20])
    with pytest.raises(cj.ParameterError, match="speed must be real numbers"):
        cj.flights(["a", "b"], 45)
    with pytest.raises(cj.ParameterError, match="speed must be real numbers"):
        cj.flights(np.array([1 + 2j]), 45)
    with pytest.raises(cj.ParameterError, match="on_error"):
        cj.flights(1, 45, on_error="ignore")


def test_a_huge_broadcast_is_refused_before_anything_is_allocated():
    # 1e5 × 1e5 = 1e10 throws would need 1.2 TB of output
    u = np.ones((100_000, 1))
    th = np.full((1, 100_000), 45.0)
    with pytest.raises(cj.ParameterError, match="at most 100000000"):
        cj.flights(u, th)


def test_ideal_aims_are_the_closed_form():
    # v0 = (Δ - g t²/2 ŷ... ) / t for the ideal model: Δ = v0 t + (0, -g t²/2, 0); 1e-13
    rng = np.random.default_rng(3)
    to = rng.uniform(-3, 3, size=(20, 3))
    fr = rng.uniform(-1, 1, size=(20, 3))
    t = rng.uniform(0.3, 1.5, size=20)
    a = cj.aim(to, from_=fr, flight_time=t)
    v = (to - fr) / t[:, None]
    v[:, 1] += 0.5 * G * t
    for k, c in enumerate("xyz"):
        assert np.allclose(a[f"launch_v{c}_m_s"], v[:, k], rtol=1e-13, atol=1e-13)
    assert np.all(a["solutions"] == 1)


def test_aims_at_a_speed_give_the_low_and_the_high_arc():
    # ideal, level target at range R: sin 2θ = g R / u²
    u, r = 7.0, 3.0
    lo = cj.aim([r, 0, 0], speed=u)
    hi = cj.aim([r, 0, 0], speed=u, arc="high")
    th = 0.5 * math.degrees(math.asin(G * r / u**2))
    assert abs(float(lo["elevation_deg"]) - th) < 1e-9
    assert abs(float(hi["elevation_deg"]) - (90 - th)) < 1e-9
    assert int(lo["solutions"]) == 2


def test_aim_errors():
    with pytest.raises(cj.ParameterError, match="exactly one of flight_time and speed"):
        cj.aim([1, 0, 0])
    with pytest.raises(cj.ParameterError, match=r"to must have x, y, z on its last axis"):
        cj.aim([1, 0], flight_time=1)
    with pytest.raises(cj.UnreachableError):
        cj.aim([100, 0, 0], speed=3.0)


def test_positions_are_the_pattern_samples():
    # 3 balls of 531 at beat 0.25 s: an odd period of 3 beats comes back to the same hands
    # after 6 beats; two such periods sampled every 0.01 s
    p = cj.positions("531", beat=0.25, dwell_ratio=0.4, periods=2, sample_step=0.01)
    n = math.floor(2 * 6 * 0.25 / 0.01 + 1e-9) + 1
    assert p.xyz_m.shape == (n, 3, 3)
    assert p.in_flight.shape == (n, 3)
    assert np.allclose(np.diff(p.t_s), 0.01)
    assert np.isfinite(p.xyz_m).all()
    # the fraction of time a ball flies: each ball is thrown every 3 beats and dwells
    # ratio × the hand's cycle of 2 beats (D / (D + V) = 0.4), so 1 - 0.8/3 ≈ 0.733
    # (to the sampling's 1/n, and the end of the window)
    frac = p.in_flight.mean()
    assert abs(frac - (1 - 0.8 / 3)) < 0.01
    # a ball in flight under gravity alone: y'' = -g, by second differences (1e-6 m/s²)
    k = int(np.argmax(p.in_flight.all(axis=1)[1:-1] & p.in_flight[:-2].all(axis=1) & p.in_flight[2:].all(axis=1)))
    acc = (p.xyz_m[k + 2, :, 1] - 2 * p.xyz_m[k + 1, :, 1] + p.xyz_m[k, :, 1]) / 0.01**2
    assert np.allclose(acc, -G, atol=1e-6)


def test_one_number_for_a_list_flag():
    # --depth-offset Z puts hand 0 at z = -Z and hand 1 at +Z: a number is one value
    p = cj.positions("3", beat=0.25, dwell_ratio=0.4, depth_offset=0.05)
    assert np.isclose(p.xyz_m[:, :, 2].min(), -0.05) and np.isclose(p.xyz_m[:, :, 2].max(), 0.05)
    assert cj.pattern("3", beat=0.25, dwell_ratio=0.4, depth_offset=0.05) == cj.pattern("3", beat=0.25, dwell_ratio=0.4, depth_offset=[0.05])
