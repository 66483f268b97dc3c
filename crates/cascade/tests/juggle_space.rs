//! Patterns and the Monte Carlo in space (issue 12, items 3 and 4): the hand layout, every
//! throw aimed in 3D against the closed forms of the ideal and the linear-drag flight,
//! the planar plans of the paper's layout kept (against the planar design they came
//! from), the closest approach of two balls in 3D against the exact minimum of their
//! uniform relative motion, the scoop between a catch and a throw point at different
//! heights, and the Monte Carlo's azimuth noise, 3D reach rule, 3D collisions, shard
//! parameters and determinism.

use cascade::design::launch_for_time_and_distance;
use cascade::flight::{Ideal, Launch, LinearDrag, Model, QuadraticDrag, Space, Vec3};
use cascade::noise::{
    self, normal_cdf, Cause, Criteria, Level, MonteCarlo, Noise, NoiseError, Shard,
};
use cascade::param::Param;
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::ValidSiteswap;

const G: f64 = 9.80665;

fn ideal() -> Model {
    Model::Ideal(Ideal::new(G).unwrap())
}

fn hands(depth: [f64; 2], catch_height: f64) -> Hands {
    Hands::builder()
        .depth_offset_m(depth)
        .catch_height_m(catch_height)
        .build()
        .unwrap()
}

fn juggle(pattern: &str, beat: f64, ratio: f64, hands: Hands, model: Model) -> Juggle {
    Juggle::new(
        ValidSiteswap::parse(pattern).unwrap(),
        Timing::new(beat, Dwell::Ratio(ratio)).unwrap(),
        hands,
        model,
    )
    .unwrap()
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: Vec3) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

/// The layout: hand i throws from (∓w/2, 0, z_i) and catches at (∓(w/2 + c), h, z_i);
/// the defaults are the paper's plane (w = 0.3, c = 0.1, h = 0, z = 0), one juggler.
/// Every value out of its range names its parameter.
#[test]
fn hands_are_points_in_space() {
    let d = Hands::default();
    assert!(d.is_planar());
    let pts: Vec<(Vec3, Vec3)> = d.hands().iter().map(|h| (h.throw_m, h.catch_m)).collect();
    assert_eq!(
        pts,
        [
            ([-0.15, 0.0, 0.0], [-0.25, 0.0, 0.0]),
            ([0.15, 0.0, 0.0], [0.25, 0.0, 0.0])
        ]
    );
    let h = Hands::builder()
        .separation_m(0.4)
        .catch_offset_m(0.15)
        .catch_height_m(-0.1)
        .depth_offset_m([-0.05, 0.02])
        .build()
        .unwrap();
    assert!(!h.is_planar());
    assert_eq!(h.throw_point(0), [-0.2, 0.0, -0.05]);
    assert_eq!(h.catch_point(0), [-0.2 - 0.15, -0.1, -0.05]);
    assert_eq!(h.throw_point(1), [0.2, 0.0, 0.02]);
    assert_eq!(h.catch_point(1), [0.2 + 0.15, -0.1, 0.02]);
    assert!(h.hands().iter().all(|h| h.juggler == 0));
    assert_eq!(
        (h.catch_height_m(), h.depth_offset_m()),
        (-0.1, [-0.05, 0.02])
    );
    // the JSON keys, in alphabetical order, old ones included
    let v = serde_json::to_value(&h).unwrap();
    let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(
        keys,
        [
            "catch_height_m",
            "catch_offset_m",
            "depth_offset_m",
            "floor_height_m",
            "hands",
            "jugglers_at",
            "passing_distance_m",
            "restitution",
            "scoop_depth_m",
            "separation_m"
        ]
    );
    assert_eq!(
        serde_json::to_string(&v).unwrap(),
        serde_json::to_string(&h).unwrap()
    );
    let param = |b: cascade::pattern::juggle::HandsBuilder| b.build().unwrap_err();
    let e = param(Hands::builder().depth_offset_m([0.0, 10.5]));
    assert_eq!(e.parameter, Param::DepthOffset);
    assert_eq!(
        e.to_string(),
        "depth offset must be in [-10, 10] m, got 10.5"
    );
    let e = param(Hands::builder().catch_height_m(f64::NAN));
    assert_eq!(e.parameter, Param::CatchHeight);
    let e = param(Hands::builder().depth_offset_m([f64::INFINITY, 0.0]));
    assert_eq!(e.parameter, Param::DepthOffset);
}

/// Without air the ball is at from + v T - g T²/2 ŷ at T, so the aim that reaches `to` is
/// v = ((to - from)_x/T, (to - from)_y/T + g T/2, (to - from)_z/T): every plan of "531"
/// with hands at different depths and catches 0.12 m below has that launch (to 1e-14
/// relative: a few roundings), its points and its flight time, and a 1 that must fall
/// 0.12 m in 0.1 s is thrown downward, with no apex (JSON null).
#[test]
fn ideal_aims_are_the_closed_form() {
    let hands = hands([-0.05, 0.03], -0.12);
    let j = juggle("531", 0.25, 0.3, hands.clone(), ideal());
    let d = j.timing().dwell_s();
    for p in j.plans().iter().filter(|p| p.value > 0) {
        let t = p.value as f64 * 0.25 - d;
        assert_eq!(p.from_m, hands.throw_point(p.hand));
        assert_eq!(p.to_m, hands.catch_point(p.catch_hand));
        assert!((p.flight_time_s - t).abs() < 1e-15);
        let dl = sub(p.to_m, p.from_m);
        let want = [dl[0] / t, dl[1] / t + 0.5 * G * t, dl[2] / t];
        let v = p.launch_velocity_m_s;
        for k in 0..3 {
            assert!(
                (v[k] - want[k]).abs() < 1e-14 * norm(want),
                "{} {k}: {v:?} vs {want:?}",
                p.label
            );
        }
        let speed = norm(want);
        assert!((p.speed_m_s / speed - 1.0).abs() < 1e-14);
        assert!((p.ideal_speed_m_s / speed - 1.0).abs() < 1e-14);
        let elevation = want[1].atan2(want[0].hypot(want[2])).to_degrees();
        assert!((p.angle_deg - elevation).abs() < 1e-12);
        let azimuth = want[2].atan2(want[0]).to_degrees().rem_euclid(360.0);
        assert!((p.azimuth_deg - azimuth).abs() < 1e-12, "{}", p.label);
        assert!(p.residual < 1e-14, "{}", p.residual);
        // the distance: horizontal, negative toward -x
        assert!((p.distance_m.abs() - dl[0].hypot(dl[2])).abs() < 1e-16);
        assert_eq!(p.distance_m < 0.0, dl[0] < 0.0);
        match p.apex_height_m {
            // apex height v_y²/(2g), at time v_y/g
            Some(h) => {
                assert!(want[1] > 0.0);
                assert!((h - want[1] * want[1] / (2.0 * G)).abs() < 1e-14);
                let ta = want[1] / G;
                let a = p.apex_m.unwrap();
                assert!((a[0] - (p.from_m[0] + want[0] * ta)).abs() < 1e-14);
                assert!((a[2] - (p.from_m[2] + want[2] * ta)).abs() < 1e-14);
            }
            None => assert!(want[1] <= 0.0 && p.apex_m.is_none()),
        }
    }
    // a 1 at dwell ratio 0.3 flies 0.25 - 0.15 = 0.1 s: v_y = -0.12/0.1 + g·0.05 < 0
    let one = j.plans().iter().find(|p| p.value == 1).unwrap();
    assert!(one.launch_velocity_m_s[1] < 0.0 && one.angle_deg < 0.0);
    assert_eq!(one.apex_height_m, None);
    let v = serde_json::to_value(one).unwrap();
    assert!(v["apex_height_m"].is_null() && v["apex_m"].is_null());
}

/// A catch above the release is made on the way down: without air the aimed ball is at
/// the catch point at T with v_y(T) = h/T - gT/2, falling only for h < gT²/2 (2.758 m
/// for the 0.75 s of a 3 at b = 0.25 s without dwell): 2.7 m is planned, 2.8 m refused
/// with the reason.
#[test]
fn catches_above_are_made_falling() {
    let t: f64 = 0.75;
    assert!(2.7 < 0.5 * G * t * t && 0.5 * G * t * t < 2.8);
    let plan = |h: f64| {
        Juggle::new(
            ValidSiteswap::parse("3").unwrap(),
            Timing::new(0.25, Dwell::Seconds(0.0)).unwrap(),
            hands([0.0, 0.0], h),
            ideal(),
        )
    };
    let j = plan(2.7).unwrap();
    assert_eq!(j.plans()[0].to_m[1], 2.7);
    let e = plan(2.8).unwrap_err();
    assert!(
        e.to_string()
            .contains("is still rising there, and a hand catches a falling ball"),
        "{e}"
    );
}

/// Linear drag: x(T) = v0 (1 - e^{-λT})/λ horizontally and
/// y(T) = (v0y + g/λ)(1 - e^{-λT})/λ - gT/λ (paper eqs. 31-34, per component): every
/// aimed launch of "(4,2x)*" with depth offsets and catches 0.08 m above the throws
/// lands on its catch point at T, to 1e-12 m (the closed form's rounding).
#[test]
fn linear_drag_aims_reach_their_catch_points() {
    let lam = 0.3;
    let model = Model::Linear(LinearDrag::new(G, lam).unwrap());
    let j = juggle("(4,2x)*", 0.25, 0.5, hands([0.04, -0.06], 0.08), model);
    for p in j.plans().iter().filter(|p| p.value > 0) {
        let t = p.flight_time_s;
        let v = p.launch_velocity_m_s;
        let e = -(-lam * t).exp_m1() / lam;
        let reached = [v[0] * e, (v[1] + G / lam) * e - G * t / lam, v[2] * e];
        let want = sub(p.to_m, p.from_m);
        assert!(
            norm(sub(reached, want)) < 1e-12,
            "{}: {reached:?} vs {want:?}",
            p.label
        );
        assert!(p.residual < 1e-12);
        // drag asks for more speed than the ideal aim
        assert!(p.speed_m_s > p.ideal_speed_m_s && p.speed_correction_percent > 0.0);
    }
}

/// Quadratic drag (b = 0.0078 1/m) in space: the two throws of "3" at b = 0.25 s, dwell
/// ratio 0.65 (T = 0.425 s), hands at depths ∓0.05 m catching 0.1 m below the throws, are
/// aimed at the 40-digit launches of tests/data/make_juggle_space.py (Newton with a
/// 64th-order Taylor integrator, re-flown with mpmath.odefun to 6e-42 m), to 1e-9
/// relative: a miss of 1e-9 m over 0.425 s is 2.4e-9 m/s.
#[test]
#[allow(clippy::excessive_precision)] // the 20 digits mpmath printed, kept verbatim
fn quadratic_aims_match_the_40_digit_reference() {
    let model = Model::Quadratic(QuadraticDrag::new(G, 0.0078).unwrap());
    let j = juggle("3", 0.25, 0.65, hands([-0.05, 0.05], -0.1), model);
    let want = [
        [
            0.943_380_115_222_705_023_94,
            1.849_898_222_994_933_842_1,
            0.235_845_028_805_676_255_98,
        ],
        [
            -0.943_380_115_222_705_023_94,
            1.849_898_222_994_933_842_1,
            -0.235_845_028_805_676_255_98,
        ],
    ];
    for (p, w) in j.plans().iter().zip(want) {
        let v = p.launch_velocity_m_s;
        assert!(
            norm(sub(v, w)) < 1e-9 * norm(w),
            "{}: {v:?} vs {w:?}",
            p.hand
        );
        assert!(p.residual < 1e-9);
        assert!(p.speed_m_s > p.ideal_speed_m_s);
    }
}

/// In the paper's plane (the default hands) every plan is the planar design it always
/// was: speed and elevation equal `launch_for_time_and_distance` over the x distance (to
/// 2e-15: the launch velocity is turned into its azimuth and back), the azimuth is 0 or
/// 180°, the distance the signed x distance, and the velocity has no z component: ideal,
/// linear and quadratic drag, the old planar results unchanged.
#[test]
fn planar_plans_are_the_planar_design() {
    for (model, tol) in [
        (ideal(), 2e-15),
        (Model::Linear(LinearDrag::new(G, 0.05).unwrap()), 2e-15),
        (
            Model::Quadratic(QuadraticDrag::new(G, 0.0078).unwrap()),
            2e-15,
        ),
    ] {
        let j = juggle("b97531", 0.25, 0.2, Hands::default(), model);
        for p in j.plans().iter().filter(|p| p.value > 0) {
            let dx = p.to_m[0] - p.from_m[0];
            assert_eq!(p.distance_m, dx);
            let d = launch_for_time_and_distance(&model, p.flight_time_s, dx.abs()).unwrap();
            let di =
                launch_for_time_and_distance(&Ideal::new(G).unwrap(), p.flight_time_s, dx.abs())
                    .unwrap();
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(rel(p.speed_m_s, d.launch.speed_m_s()) <= tol, "{}", p.label);
            assert!(rel(p.angle_deg, d.launch.angle_deg()) <= tol, "{}", p.label);
            assert!(rel(p.ideal_speed_m_s, di.launch.speed_m_s()) <= 2e-15);
            assert!(rel(p.ideal_angle_deg, di.launch.angle_deg()) <= 2e-15);
            assert!(rel(p.apex_height_m.unwrap(), d.flight.apex_height_m) <= tol);
            assert!(p.residual <= 1e-9);
            assert_eq!(p.azimuth_deg, if dx < 0.0 { 180.0 } else { 0.0 });
            assert_eq!(p.launch_velocity_m_s[2], 0.0);
        }
    }
}

/// The exact closest approach of "3" (ideal, beat b, flight time F, plans `v`, throw
/// points `from`) over [0, duration]: the ball thrown at beat k from hand k mod 2 is at
/// from + v τ - g τ²/2 ŷ, τ = t - k b; two balls feel the same g, so their separation is
/// linear in t and its smallest length on a common interval is at the clamped foot of
/// the perpendicular.
fn exact_closest(b: f64, f: f64, v: [Vec3; 2], from: [Vec3; 2], duration: f64) -> f64 {
    let pos = |k: i64, t: f64| {
        let h = k.rem_euclid(2) as usize;
        let tau = t - k as f64 * b;
        [
            from[h][0] + v[h][0] * tau,
            from[h][1] + v[h][1] * tau - 0.5 * G * tau * tau,
            from[h][2] + v[h][2] * tau,
        ]
    };
    let mut best = f64::INFINITY;
    let last = (duration / b).ceil() as i64;
    for k in -4..=last {
        for m in k + 1..=k + 3 {
            let lo = (m as f64 * b).max(0.0);
            let hi = (k as f64 * b + f).min(duration);
            if hi <= lo {
                continue;
            }
            let d0 = sub(pos(k, lo), pos(m, lo));
            let d1 = sub(pos(k, hi), pos(m, hi));
            let slope = sub(d1, d0);
            let s2: f64 = slope.iter().map(|x| x * x).sum();
            let dot: f64 = d0.iter().zip(&slope).map(|(a, b)| a * b).sum();
            let u = if s2 > 0.0 {
                (-dot / s2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = [
                d0[0] + u * slope[0],
                d0[1] + u * slope[1],
                d0[2] + u * slope[2],
            ];
            best = best.min(norm(p));
        }
    }
    best
}

/// The simulation's closest approach of "3" is the exact one (to 1e-10 m: the flight
/// table is exact for a parabola, and golden section finds the minimum of a quadratic
/// to far better), in the plane and with hands at depths ∓0.05 m (catching 0.05 m below
/// the throws), and it reports the midpoint's depth.
#[test]
fn closest_approach_is_exact_in_space() {
    let (b, r) = (0.25, 0.65);
    for (depth, h) in [([0.0, 0.0], 0.0), ([-0.05, 0.05], -0.05)] {
        let j = juggle("3", b, r, hands(depth, h), ideal());
        let f = j.plans()[0].flight_time_s;
        let v = [
            j.plans()[0].launch_velocity_m_s,
            j.plans()[1].launch_velocity_m_s,
        ];
        let from = [j.plans()[0].from_m, j.plans()[1].from_m];
        let c = j.simulate(3.0, 0.01).unwrap().closest_approach().unwrap();
        let exact = exact_closest(b, f, v, from, 3.0);
        assert!(
            (c.distance_m - exact).abs() < 1e-10,
            "{depth:?}: {} vs {exact}",
            c.distance_m
        );
        if depth == [0.0, 0.0] {
            assert_eq!(c.z_m, 0.0);
        } else {
            assert!(c.z_m.abs() <= 0.05);
        }
    }
}

/// The trajectory in space: at t = 0 a ball leaves hand 0's throw point (z = z0); in the
/// hand the ball goes from the catch point (y = h) to the throw point (y = 0) at its
/// hand's depth, and halfway through the hold (u = 1/2, smooth step 1/2) it is at the
/// midpoint of the two, one scoop depth lower: x = w/2 + c/2, y = h/2 - scoop, z = z1.
/// "3" at b = 0.25 s, D = 0.25 s: caught at 0.5 s, thrown at 0.75 s, so at 0.625 s.
#[test]
fn hold_and_flight_in_space() {
    let (h, z) = (-0.1, [-0.05, 0.07]);
    let j = juggle("3", 0.25, 0.5, hands(z, h), ideal());
    let s = j.simulate(1.0, 0.125).unwrap().samples();
    let at0: Vec<_> = s.iter().filter(|x| x.t_s == 0.0 && x.in_flight).collect();
    assert!(at0
        .iter()
        .any(|x| (x.x_m, x.y_m, x.z_m) == (-0.15, 0.0, z[0])));
    let mid: Vec<_> = s
        .iter()
        .filter(|x| x.t_s == 0.625 && !x.in_flight && x.x_m > 0.0)
        .collect();
    assert_eq!(mid.len(), 1, "{s:?}");
    let m = mid[0];
    assert!((m.x_m - (0.15 + 0.05)).abs() < 1e-15);
    assert!((m.y_m - (h / 2.0 - Hands::DEFAULT_SCOOP_DEPTH_M)).abs() < 1e-15);
    assert_eq!(m.z_m, z[1]);
    // and the hold starts on the catch point: the 3 thrown at 0 by hand 0 is in hand 1,
    // at its catch point, at 0.5 s
    let caught: Vec<_> = s
        .iter()
        .filter(|x| x.t_s == 0.5 && !x.in_flight && x.x_m > 0.0)
        .collect();
    assert_eq!(caught.len(), 1);
    let c = caught[0];
    assert_eq!([c.x_m, c.y_m, c.z_m], [0.25, h, z[1]]);
}

fn mc(j: &Juggle, noise: Noise, criteria: Criteria, throws: u64, seed: u64) -> MonteCarlo {
    MonteCarlo::builder()
        .noise(noise)
        .criteria(criteria)
        .throws(throws)
        .seed(seed)
        .build(j)
        .unwrap()
}

fn points() -> Criteria {
    // point balls: no collisions
    Criteria::default().with_ball_radius_m(1e-6).unwrap()
}

/// The fraction of `k` one-throw trials that drop, against probability `p`, within 4
/// binomial standard errors (a false alarm once in about 16 000 runs).
fn assert_rate(failed: u64, k: u64, p: f64) {
    let got = failed as f64 / k as f64;
    let se = (p * (1.0 - p) / k as f64).sqrt();
    assert!(
        (got - p).abs() < 4.0 * se,
        "simulated {got}, expected {p} ± {se}"
    );
}

/// Azimuth noise alone turns the throw about the vertical through its throw point: the
/// ball lands on the circle of radius R (the horizontal distance to the catch point)
/// around it, 2R sin(|δφ|/2) from the catch point, so with reach r it drops when
/// |δφ| > 2 asin(r/(2R)): P = 2Φ(-φ_c/σ_φ). Ideal flight, hands at depths ∓0.05 m,
/// catches 0.1 m below, 40 000 one-throw trials; the flight time does not change.
#[test]
fn azimuth_noise_drops_at_the_reach_circle() {
    let j = juggle("3", 0.25, 0.65, hands([-0.05, 0.05], -0.1), ideal());
    let p = &j.plans()[0];
    let r_h = (p.to_m[0] - p.from_m[0]).hypot(p.to_m[2] - p.from_m[2]);
    let (reach, sigma_deg) = (0.05, 5.0f64);
    let phi_c = 2.0 * (reach / (2.0 * r_h)).asin();
    let want = 2.0 * normal_cdf(-phi_c / sigma_deg.to_radians());
    let noise = Noise::default().with_sigma_azimuth_deg(sigma_deg).unwrap();
    let criteria = points().with_reach_radius_m(reach).unwrap();
    let k = 40_000;
    let t = mc(&j, noise, criteria, 1, 77).run_trials(0..k, None);
    assert_eq!(t.by_cause[Cause::Reach], t.failed());
    assert_rate(t.failed(), k, want);
    // every catch on time: the timing histogram is all zeros (1 ns quanta)
    assert_eq!(t.timing.sd(), Some(0.0));
}

/// The flight to a catch height in the reach rule: with speed noise alone (ideal, catch
/// 0.1 m below the throw, hands at depths ∓0.05 m) the ball flies along its planned
/// direction to R(u) = u cos θ (u sin θ + √(u² sin²θ + 2 g·0.1))/g and drops when
/// |R(u) - R₀| > r; R(u) rises with u, so P = Φ((u₋ - u₀)/σ) + 1 - Φ((u₊ - u₀)/σ) with
/// R(u±) = R₀ ± r found by bisection. 40 000 one-throw trials.
#[test]
fn speed_noise_drops_where_the_range_to_the_catch_height_leaves_reach() {
    let h = -0.1;
    let j = juggle("3", 0.25, 0.65, hands([-0.05, 0.05], h), ideal());
    let p = &j.plans()[0];
    let (u0, th) = (p.speed_m_s, p.angle_deg.to_radians());
    let range = |u: f64| {
        let vy = u * th.sin();
        u * th.cos() * (vy + (vy * vy - 2.0 * G * h).sqrt()) / G
    };
    let r0 = p.distance_m.abs();
    assert!((range(u0) - r0).abs() < 1e-12);
    let solve = |target: f64| {
        let (mut lo, mut hi) = (0.0, 2.0 * u0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if range(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let (reach, sigma) = (0.04, 0.05);
    let (um, up) = (solve(r0 - reach), solve(r0 + reach));
    let want = normal_cdf((um - u0) / sigma) + 1.0 - normal_cdf((up - u0) / sigma);
    let noise = Noise::default().with_sigma_speed_m_s(sigma).unwrap();
    let criteria = points().with_reach_radius_m(reach).unwrap();
    let k = 40_000;
    let t = mc(&j, noise, criteria, 1, 78).run_trials(0..k, None);
    assert_eq!(t.by_cause[Cause::Reach], t.failed());
    assert_rate(t.failed(), k, want);
}

/// Collisions in 3D: a ball radius between half the exact closest approach of "3" in the
/// plane (7.93 cm) and with hands at depths ∓0.1 m is a nominal collision in the plane
/// and none in space (the run builds and its noiseless trials never fail).
#[test]
fn depth_separates_the_nominal_paths() {
    let (b, r) = (0.25, 0.65);
    let closest = |depth: [f64; 2]| {
        let j = juggle("3", b, r, hands(depth, 0.0), ideal());
        let f = j.plans()[0].flight_time_s;
        let v = [
            j.plans()[0].launch_velocity_m_s,
            j.plans()[1].launch_velocity_m_s,
        ];
        let from = [j.plans()[0].from_m, j.plans()[1].from_m];
        (j, exact_closest(b, f, v, from, 10.0))
    };
    let (flat, d_flat) = closest([0.0, 0.0]);
    let (deep, d_deep) = closest([-0.1, 0.1]);
    assert!(d_deep > d_flat + 1e-3, "{d_flat} {d_deep}");
    let radius = 0.25 * (d_flat + d_deep);
    let criteria = Criteria::default().with_ball_radius_m(radius).unwrap();
    let e = MonteCarlo::builder()
        .criteria(criteria)
        .build(&flat)
        .unwrap_err();
    assert!(
        matches!(
            e,
            NoiseError::NominalFailure {
                cause: Cause::Collision,
                ..
            }
        ),
        "{e}"
    );
    let t = mc(&deep, Noise::default(), criteria, 300, 1).run_trials(0..10, None);
    assert_eq!(t.failed(), 0);
}

/// A 3D run: its parameters carry the catch height, the depths and the azimuth σ (and a
/// planar run's do not, so its document is as it was); its shards merge into the whole
/// run, it is the same on 1 and 2 threads, a planar shard is another run, and a sweep of
/// the azimuth σ is the runs at its values.
#[test]
fn runs_in_space_are_runs() {
    let j = juggle("3", 0.25, 0.65, hands([-0.05, 0.05], -0.05), ideal());
    let noise = Noise::default()
        .with_sigma_time_s(0.03)
        .unwrap()
        .with_sigma_speed_m_s(0.02)
        .unwrap()
        .with_sigma_azimuth_deg(2.0)
        .unwrap();
    let build = |threads| {
        MonteCarlo::builder()
            .noise(noise)
            .criteria(Criteria::default().with_ball_radius_m(0.02).unwrap())
            .trials(120)
            .throws(200)
            .seed(5)
            .threads(Some(threads))
            .build(&j)
            .unwrap()
    };
    let mc = build(2);
    let whole = mc.run(None).unwrap();
    assert_eq!(whole, build(1).run(None).unwrap());
    assert!(
        whole.failed_trials > 0 && whole.failed_trials < 120,
        "{}",
        whole.failed_trials
    );
    let p = &whole.parameters;
    assert_eq!(
        (p.catch_height_m, p.depth_offset_m, p.sigma_azimuth_deg),
        (-0.05, [-0.05, 0.05], 2.0)
    );
    let text = mc.run_shard(0, 2, None).unwrap().to_json();
    for key in [
        "\"catch_height_m\":-0.05",
        "\"depth_offset_m\":[-0.05,0.05]",
        "\"sigma_azimuth_deg\":2.0",
    ] {
        assert!(text.contains(key), "{key}");
    }
    let shards: Vec<Shard> = (0..3).map(|i| mc.run_shard(i, 3, None).unwrap()).collect();
    assert_eq!(noise::merge(&shards).unwrap(), whole);
    // the same noise in the plane is another run
    let flat = juggle("3", 0.25, 0.65, Hands::default(), ideal());
    let planar = MonteCarlo::builder()
        .noise(noise)
        .criteria(Criteria::default().with_ball_radius_m(0.02).unwrap())
        .trials(120)
        .throws(200)
        .seed(5)
        .build(&flat)
        .unwrap();
    let planar_text = planar.run_shard(2, 3, None).unwrap().to_json();
    assert!(!planar_text.contains("catch_height_m") && !planar_text.contains("depth_offset_m"));
    let mixed = [
        shards[0].clone(),
        shards[1].clone(),
        planar.run_shard(2, 3, None).unwrap(),
    ];
    assert!(matches!(
        noise::merge(&mixed),
        Err(noise::MergeError::DifferentRuns { .. })
    ));
    // a sweep of σ_φ: each point is the run at that value
    let values = [0.0, 4.0];
    let sweep = mc.sweep(Level::SigmaAzimuth, &values, None).unwrap();
    for (pt, &v) in sweep.sweep.points.iter().zip(&values) {
        let run = MonteCarlo::builder()
            .noise(noise.with_sigma_azimuth_deg(v).unwrap())
            .criteria(Criteria::default().with_ball_radius_m(0.02).unwrap())
            .trials(120)
            .throws(200)
            .seed(5)
            .build(&j)
            .unwrap()
            .run(None)
            .unwrap();
        assert_eq!(
            (pt.failed_trials, pt.mean_throws_to_failure),
            (run.failed_trials, run.mean_throws_to_failure)
        );
    }
    let v = serde_json::to_value(&sweep).unwrap();
    assert_eq!(v["parameters"]["sigma_azimuth_deg"], "swept");
    assert_eq!(serde_json::to_string(&sweep).unwrap(), v.to_string());
}

/// The azimuth σ is checked against its parameter's range: [0, 360] degrees.
#[test]
fn azimuth_sigma_is_checked() {
    for bad in [-1e-9, 360.5, f64::NAN] {
        let e = Noise::default().with_sigma_azimuth_deg(bad).unwrap_err();
        assert_eq!(
            (e.parameter, e.range),
            (Param::SigmaAzimuth, Param::SigmaAzimuth.range())
        );
    }
    let n = Noise::default().with_sigma_azimuth_deg(180.0).unwrap();
    assert_eq!(n.sigma_azimuth_rad(), std::f64::consts::PI);
    assert_eq!(
        Noise::default()
            .with_sigma_azimuth_deg(400.0)
            .unwrap_err()
            .to_string(),
        "σ of the launch azimuth must be in [0, 360] degrees, got 400"
    );
}

/// Space::aim is what plans the throws: the plan's launch re-flown with `Space::state`
/// is at the catch point at T (ideal, hands in space), to 1e-12 m.
#[test]
fn plans_refly_in_space() {
    let j = juggle("744", 0.25, 0.6, hands([0.06, -0.04], 0.05), ideal());
    let space = Space::new(*j.model());
    for p in j.plans().iter().filter(|p| p.value > 0) {
        let l = j.launch_of(p).unwrap();
        let s = space.state(&l, p.flight_time_s).unwrap();
        let at = [
            p.from_m[0] + s.position_m[0],
            p.from_m[1] + s.position_m[1],
            p.from_m[2] + s.position_m[2],
        ];
        assert!(norm(sub(at, p.to_m)) < 1e-12, "{}", p.label);
        let planar: Launch = *l.planar();
        assert_eq!(planar.speed_m_s(), p.speed_m_s);
    }
}

/// Passing (issue 16): two jugglers 2.5 m apart facing each other, juggler 0 at the
/// origin facing +z (its right hand at -x), juggler 1 at z = 2.5 facing -z (its right
/// hand at +x); "<3p|3p><3|3>" flies every throw, the passes across to the partner's
/// hand a self-throw of 3 would reach (right to left), with quadratic drag: each launch,
/// re-flown by the model from its throw point for its flight time, lands on its catch
/// point within 1e-9 m (the aim's own acceptance, re-checked here by flying it).
#[test]
fn passing_patterns_fly_between_jugglers() {
    let hands = Hands::default().for_jugglers(2).unwrap();
    let pts: Vec<(Vec3, Vec3, u32)> = hands
        .hands()
        .iter()
        .map(|h| (h.throw_m, h.catch_m, h.juggler))
        .collect();
    let close = |a: Vec3, b: Vec3| norm(sub(a, b)) < 1e-15;
    let want = [
        ([-0.15, 0.0, 0.0], [-0.25, 0.0, 0.0], 0),
        ([0.15, 0.0, 0.0], [0.25, 0.0, 0.0], 0),
        ([0.15, 0.0, 2.5], [0.25, 0.0, 2.5], 1),
        ([-0.15, 0.0, 2.5], [-0.25, 0.0, 2.5], 1),
    ];
    assert_eq!(pts.len(), 4);
    for (got, want) in pts.iter().zip(want) {
        assert!(
            close(got.0, want.0) && close(got.1, want.1) && got.2 == want.2,
            "{got:?} vs {want:?}"
        );
    }
    let model = Model::Quadratic(QuadraticDrag::new(G, 0.02).unwrap());
    let j = juggle("<3p|3p><3|3>", 0.3, 0.5, Hands::default(), model);
    assert_eq!(j.hands().hands().len(), 4);
    let space = Space::new(model);
    let plans: Vec<_> = j.plans().iter().filter(|p| p.value > 0).collect();
    assert_eq!(plans.len(), 4);
    for p in &plans {
        let launch = cascade::flight::Launch3::from_velocity(p.launch_velocity_m_s).unwrap();
        let s = space.state(&launch, p.flight_time_s).unwrap();
        let at = [
            p.from_m[0] + s.position_m[0],
            p.from_m[1] + s.position_m[1],
            p.from_m[2] + s.position_m[2],
        ];
        let miss = norm(sub(at, p.to_m));
        assert!(miss < 1e-9, "{}: misses its catch by {miss} m", p.label);
        assert_eq!(p.from_m, j.hands().throw_point(p.hand));
        assert_eq!(p.to_m, j.hands().catch_point(p.catch_hand));
    }
    // the passes: juggler 0's right (hand 0) to juggler 1's left (hand 3), juggler 1's
    // right (hand 2) to juggler 0's left (hand 1); the selfs cross each juggler's hands
    let pairs: Vec<(&str, u8, u8)> = plans
        .iter()
        .map(|p| (p.label.as_str(), p.hand, p.catch_hand))
        .collect();
    assert_eq!(
        pairs,
        [("3p", 0, 3), ("3p", 2, 1), ("3", 1, 0), ("3", 3, 2)]
    );
    // places chosen by hand: juggler 0 at x = 1 facing +x (its right hand, forward ×
    // up, toward +z), juggler 1 at x = 4 facing -x (its right toward -z); the passes
    // fly 3 m along x
    use cascade::pattern::juggle::JugglerPlace;
    let places = vec![
        JugglerPlace {
            x_m: 1.0,
            z_m: 0.0,
            facing_deg: 0.0,
        },
        JugglerPlace {
            x_m: 4.0,
            z_m: 0.0,
            facing_deg: 180.0,
        },
    ];
    let h = Hands::builder()
        .jugglers_at(places.clone())
        .build()
        .unwrap();
    let placed = h.for_jugglers(2).unwrap();
    let t: Vec<Vec3> = placed.hands().iter().map(|h| h.throw_m).collect();
    let want = [
        [1.0, 0.0, 0.15],
        [1.0, 0.0, -0.15],
        [4.0, 0.0, -0.15],
        [4.0, 0.0, 0.15],
    ];
    for (got, want) in t.iter().zip(want) {
        assert!(close(*got, want), "{got:?} vs {want:?}");
    }
    let j2 = juggle("<3p|3p><3|3>", 0.3, 0.5, h, model);
    let pass = &j2.plans()[0];
    assert!(
        (pass.distance_m.abs() - 3.0).abs() < 0.11,
        "{}",
        pass.distance_m
    );
    // one place for two jugglers is refused with both numbers
    let one = Hands::builder()
        .jugglers_at(places[..1].to_vec())
        .build()
        .unwrap();
    let e = Juggle::new(
        ValidSiteswap::parse("<3p|3p>").unwrap(),
        Timing::new(0.3, Dwell::Ratio(0.5)).unwrap(),
        one,
        ideal(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "the pattern has 2 jugglers but 1 places are given (one per juggler, in order)"
    );
    // every ball of both jugglers is simulated and checked for collisions together
    let r = j.report().run().unwrap();
    assert_eq!(r.analysis.balls, Some(6));
    assert!(r.collision.closest.is_some());
}

/// Bounces (issue 16): "3B" without drag against the closed form of a bounce: released
/// at vy from the throw point h = 1 m above the floor, it meets the floor after
/// t₁ = (vy + √(vy² + 2gh))/g, leaves it at e·√(vy² + 2gh) (e = √0.9) and is at the catch
/// height T − t₁ later, with the horizontal velocity the distance over T; and with
/// quadratic drag, the bounce re-flown lands in the catching hand within 1e-9 m. "5B"
/// (lift) is thrown up, "5BF" (force) and "3BHF" (hyperforce) down; a catch below the
/// floor is refused with the reason.
#[test]
fn bounced_throws_land_in_the_hand() {
    use cascade::pattern::bounce;
    let e = 0.9f64.sqrt();
    let j = juggle("3B", 0.3, 0.4, Hands::default(), ideal());
    let p = &j.plans()[0];
    let b = p.bounce.expect("3B bounces");
    let (t, h) = (p.flight_time_s, 1.0);
    let v = p.launch_velocity_m_s;
    let v1 = (v[1] * v[1] + 2.0 * G * h).sqrt();
    let t1 = (v[1] + v1) / G;
    let tau = t - t1;
    assert!(
        (b.floor_time_s - t1).abs() < 1e-12,
        "{} vs {t1}",
        b.floor_time_s
    );
    assert!((b.rebound_velocity_m_s[1] - e * v1).abs() < 1e-12);
    let y_end = -1.0 + e * v1 * tau - 0.5 * G * tau * tau;
    assert!((y_end - p.to_m[1]).abs() < 1e-12, "ends at y = {y_end}");
    assert!((v[0] - (p.to_m[0] - p.from_m[0]) / t).abs() < 1e-12);
    assert!(v[1] < 0.0, "a 3B at 0.3 s beats is thrown down: {v:?}");
    // with quadratic drag, re-flown: to the floor, rebound, to the catch
    let model = Model::Quadratic(QuadraticDrag::new(G, 0.02).unwrap());
    for (pattern, up) in [
        ("3B", false),
        ("3BHF", false),
        ("5B", true),
        ("5BF", false),
        ("5BL", true),
    ] {
        let j = juggle(pattern, 0.3, 0.4, Hands::default(), model);
        let space = Space::new(model);
        for p in j.plans().iter().filter(|p| p.value > 0) {
            let b = p.bounce.unwrap();
            let (at, ..) = bounce::fly(
                &space,
                p.from_m,
                p.launch_velocity_m_s,
                p.flight_time_s,
                -1.0,
                e,
            )
            .unwrap();
            let miss = norm(sub(at, p.to_m));
            assert!(miss < 1e-9, "{pattern}: misses its catch by {miss} m");
            assert_eq!(p.to_m, j.hands().catch_point(p.catch_hand));
            assert!(b.floor_time_s > 0.0 && b.floor_time_s < p.flight_time_s);
            assert_eq!(
                p.launch_velocity_m_s[1] > 0.0,
                up,
                "{pattern}: {:?}",
                p.launch_velocity_m_s
            );
        }
        // the simulation flies both arcs: every ball stays above the floor
        let r = j.report().periods(2.0).sample_step_s(0.005).run().unwrap();
        let mut lowest = f64::INFINITY;
        let mut csv = Vec::new();
        r.write_trajectory_csv(&mut csv).unwrap();
        for line in String::from_utf8(csv).unwrap().lines().skip(1) {
            let y: f64 = line.split(',').nth(3).unwrap().parse().unwrap();
            lowest = lowest.min(y);
        }
        assert!(
            lowest > -1.0 - 1e-6 && lowest < -0.9,
            "{pattern}: lowest {lowest} m"
        );
    }
    // a 3 at 0.3 s beats (0.66 s in the air) cannot be lifted: falling the 1 m from rest
    // alone takes √(2/g) = 0.45 s and rebounds to 0.9 m, short of the hand; the only
    // bounce is thrown down and caught rising (a hyperforce), so 3BL is refused with it
    // named, and a plain 3B takes it
    let err = Juggle::new(
        ValidSiteswap::parse("3BL").unwrap(),
        Timing::new(0.3, Dwell::Ratio(0.4)).unwrap(),
        Hands::default(),
        ideal(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("no lift bounce has that flight time")
            && err.contains("a hyperforce bounce (BHF), thrown down"),
        "{err}"
    );
    // catches below the floor cannot be reached by a bounce: the error says why
    let below = Hands::builder().catch_height_m(-1.5).build().unwrap();
    let err = Juggle::new(
        ValidSiteswap::parse("3B").unwrap(),
        Timing::new(0.3, Dwell::Ratio(0.4)).unwrap(),
        below,
        ideal(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("the floor must be below the throw and catch points"),
        "{err}"
    );
}

/// The bounce styles against Juggling Lab's own case (its `BouncePath`, checked by
/// solving its equation independently): one bounce off a floor 1 m below both hands,
/// 1.2 s in the air, g = 9.8 m/s², 90 % of the energy kept. The drag-free equation
/// gt = v0 + √(v0² + 2gh) ± e·√(v0² + 2gh) (the + for a catch while falling) has the
/// roots −4.446 (force: down, caught falling), 1.705 (hyperlift: up, caught falling) and
/// 3.729 m/s (lift: up, caught rising); there is no hyperforce. To 1e-3 m/s: the roots
/// are quoted to four digits.
#[test]
fn bounce_styles_follow_juggling_lab() {
    use cascade::pattern::bounce::{aim, Style};
    let space = Space::new(Model::Ideal(Ideal::new(9.8).unwrap()));
    let e = 0.9f64.sqrt();
    let at = |want: Option<Style>| aim(&space, [0.0; 3], [0.0; 3], 1.2, -1.0, e, want);
    for (want, vy, style) in [
        (None, 3.729, Style::Lift),
        (Some(Style::Lift), 3.729, Style::Lift),
        (Some(Style::HyperLift), 1.705, Style::HyperLift),
        (Some(Style::Force), -4.446, Style::Force),
    ] {
        let b = at(want).unwrap();
        assert!(
            (b.launch_velocity_m_s[1] - vy).abs() < 1e-3,
            "{want:?}: {:?}",
            b.launch_velocity_m_s
        );
        assert_eq!(b.style, style);
        // the catch is where and when it should be, by the closed form
        let (g, h) = (9.8, 1.0);
        let v0 = b.launch_velocity_m_s[1];
        let v1 = (v0 * v0 + 2.0 * g * h).sqrt();
        let t1 = (v0 + v1) / g;
        let tau = 1.2 - t1;
        assert!((-1.0 + e * v1 * tau - 0.5 * g * tau * tau).abs() < 1e-9);
        assert_eq!(
            e * v1 - g * tau > 0.0,
            style == Style::Lift,
            "{style:?} rising"
        );
    }
    // at 1.05 s two launches are lifts (1.5226 and 2.2072 m/s, both up and caught
    // rising, by the same scan of the closed form): the greater is taken, the one that
    // goes on to be the lift of longer flights, and the other is not listed twice
    let b = aim(&space, [0.0; 3], [0.0; 3], 1.05, -1.0, e, None).unwrap();
    assert!((b.launch_velocity_m_s[1] - 2.2072).abs() < 1e-3, "{b:?}");
    let err = aim(
        &space,
        [0.0; 3],
        [0.0; 3],
        1.05,
        -1.0,
        e,
        Some(Style::HyperForce),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(err.matches("a lift bounce").count(), 1, "{err}");
    let err = at(Some(Style::HyperForce)).unwrap_err().to_string();
    assert!(
        err.contains("no hyperforce bounce has that flight time") && err.contains("(BHL)"),
        "{err}"
    );
}

/// The Monte Carlo of a passing pattern (issue 16): without noise nothing drops; with
/// azimuth noise on every throw (5°, 5 cm reach) a 2.5 m pass misses the reach with
/// p = 2Φ(-φ/σ), φ = 2·asin(r / 2R) ≈ 1.15°, about 0.82 per pass, so nearly every trial
/// ends by reach within its first throws; the run is the same for the same seed.
#[test]
fn passing_patterns_run_in_the_monte_carlo() {
    let j = juggle("<3p|3p><3|3>", 0.3, 0.5, Hands::default(), ideal());
    let criteria = points().with_reach_radius_m(0.05).unwrap();
    let t = mc(&j, Noise::default(), criteria, 20, 5).run_trials(0..200, None);
    assert_eq!(t.failed(), 0);
    let noise = Noise::default().with_sigma_azimuth_deg(5.0).unwrap();
    let a = mc(&j, noise, criteria, 20, 5).run_trials(0..2000, None);
    let b = mc(&j, noise, criteria, 20, 5).run_trials(0..2000, None);
    assert_eq!(a.failed(), b.failed());
    assert_eq!(a.by_cause[Cause::Reach], a.failed());
    // P(a trial survives its first two passes) = 0.18² ≈ 3 %: at most a few % survive
    assert!(a.failed() > 1900, "{}", a.failed());
}
