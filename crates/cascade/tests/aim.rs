//! Aiming ([`Space::aim`], [`Space::aim_at_speed`]) beyond the reference file
//! (`space_reference.rs` checks `aim-3d.csv`): the variational Jacobian against finite
//! differences, Newton's aims against more 40-digit references (strong drag, wind, a
//! target straight above the release in the air's frame, the release point itself, a
//! downward throw, the Moon), the launches at a given speed against the ideal closed form
//! and the reference aims, and the errors that say why a target is out of reach.
#![allow(clippy::excessive_precision)] // reference values are quoted to all their digits

use cascade::flight::{
    Air, Ball, BallDrag, DragCoefficient, FlightError, FlightModel, Ideal, Launch, Launch3,
    LinearDrag, Model, QuadraticDrag, Space, Vec3,
};
use cascade::integrate::Settings;
use cascade::param::Param;

const G: f64 = 9.80665;

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

fn norm(v: Vec3) -> f64 {
    v[0].hypot(v[1]).hypot(v[2])
}

/// The largest error of a launch velocity's components relative to its speed u0, and
/// which component it is.
fn v0_error(got: Vec3, want: Vec3, u0: f64) -> (f64, usize) {
    (0..3)
        .map(|i| (rel(got[i], want[i], u0), i))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

fn quadratic(g: f64, b: f64) -> Model {
    Model::Quadratic(QuadraticDrag::new(g, b).unwrap())
}

fn reynolds_ball() -> Model {
    Model::Ball(
        BallDrag::new(
            G,
            Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013),
            Air::AT_20C,
        )
        .unwrap(),
    )
}

/// The exact sensitivities ∂(x, y, vx, vy)(τ)/∂(vx0, vy0) of the variational equations
/// against central differences of the model's own `state`, extrapolated (Richardson,
/// h = 1e-3 u0 and h/2): their truncation error is O(h⁴) ~ 1e-12 and their rounding
/// 1e-13 m / h ~ 1e-11, so 1e-8 of each column's size is far above both and far below
/// any wrong term (a missing D' u uᵀ/|u| term is a 1e-2 effect here). The state itself
/// matches the model's to 1e-10 (both integrated at 1e-12).
#[test]
fn jacobian_matches_finite_differences() {
    let models = [
        quadratic(G, 0.0078),
        quadratic(G, 0.5),
        reynolds_ball(),
        Model::Ball(BallDrag::new(G, Ball::STAGE_BALL, Air::AT_20C).unwrap()),
    ];
    // (vx0, vy0, τ): juggling throws past their apex, a downward one, a vertical one
    // on its way up (through its apex, where u = 0, b|u|u is C¹ only and the differences
    // lose their h⁴ order)
    let launches = [
        (1.0, 4.0, 0.8),
        (3.0, -2.0, 0.3),
        (0.0, 6.0, 0.4),
        (8.0, 1.0, 0.6),
    ];
    let settings = Settings::default();
    let mut worst = 0.0f64;
    for m in models {
        let law = m.drag_law().unwrap();
        for &(vx, vy, tau) in &launches {
            let launch = Launch::from_velocity(vx, vy).unwrap();
            let s = law.sensitivity(G, &launch, tau, settings).unwrap();
            let st = m.state(&launch, tau).unwrap();
            let got = [st.x_m, st.y_m, st.vx_m_s, st.vy_m_s];
            let mine = [s.state.x_m, s.state.y_m, s.state.vx_m_s, s.state.vy_m_s];
            for i in 0..4 {
                assert!(
                    rel(mine[i], got[i], 1.0 + got[i].abs()) < 1e-10,
                    "{m:?} state {i}"
                );
            }
            let h = 1e-3 * launch.speed_m_s();
            let at = |dvx: f64, dvy: f64| {
                // the horizontal derivative at vx = 0 by symmetry: x odd, y even in vx
                let (sx, l) = if vx + dvx < 0.0 {
                    (-1.0, Launch::from_velocity(-(vx + dvx), vy + dvy).unwrap())
                } else {
                    (1.0, Launch::from_velocity(vx + dvx, vy + dvy).unwrap())
                };
                let st = m.state(&l, tau).unwrap();
                [sx * st.x_m, st.y_m, sx * st.vx_m_s, st.vy_m_s]
            };
            for j in 0..2 {
                let d = |h: f64| {
                    let (e0, e1) = if j == 0 { (h, 0.0) } else { (0.0, h) };
                    let (p, q) = (at(e0, e1), at(-e0, -e1));
                    [0, 1, 2, 3].map(|i| (p[i] - q[i]) / (2.0 * h))
                };
                let (d1, d2) = (d(h), d(0.5 * h));
                let fd = [0, 1, 2, 3].map(|i| (4.0 * d2[i] - d1[i]) / 3.0);
                let col = fd.iter().map(|v| v * v).sum::<f64>().sqrt();
                for (i, &fd) in fd.iter().enumerate() {
                    let e = rel(s.jacobian[i][j], fd, col);
                    assert!(
                        e < 1e-8,
                        "{} ({vx}, {vy}) τ {tau}: ∂{i}/∂{j} = {} vs {} ({e:e})",
                        m.name(),
                        s.jacobian[i][j],
                        fd
                    );
                    worst = worst.max(e);
                }
            }
        }
    }
    eprintln!("Jacobian vs finite differences: worst relative difference {worst:e}");
}

/// Quadratic-drag aims computed by tests/data/make_reference_3d.py's `quadratic_aim`
/// (Newton with its own 64th-order Taylor integrator at 50 digits, residual < 1e-44;
/// run for these cases by the snippet below), g, b, wind, from, to, T, v0. Newton here
/// stops on the model's own re-flown miss (≤ 1e-13 of u0 T), and the integrator is good
/// to ~1e-13: v0 within 1e-12 of u0; re-flown within 1e-9 m.
///
/// ```text
/// import make_reference_3d as R
/// R.quadratic_aim({"g": g, "b": b, "T": T, "wind": w, "from": f, "to": t})
/// ```
///
/// Two cases are thrown straight up in the air's frame, where that script's Taylor
/// integrator is wrong (1e-4): its series of |u| = sqrt(u_y²) continues analytically
/// through the apex as +u_y, so the drag keeps its sign on the way down. Their v0 is from
/// the vertical closed form instead, solved by mpmath.findroot at 40 digits:
/// y(T) = ln(cos(atan q - sqrt(gb) T)/cos(atan q))/b before the apex,
/// ln(1 + q²)/(2b) - ln cosh(sqrt(gb)(T - t_apex))/b after, t_apex = atan(q)/sqrt(gb),
/// q = v sqrt(b/g).
#[test]
fn newton_aims_match_the_40_digit_reference() {
    type Case = (&'static str, f64, f64, Vec3, Vec3, Vec3, f64, Vec3);
    #[rustfmt::skip]
    let cases: [Case; 7] = [
        ("strong drag, wind", G, 0.5, [2.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.5, 0.5, 0.5], 1.0,
         [0.99377104416334992398, 5.747418849862946928, 2.018686867509950228]),
        ("b = 5", G, 5.0, [0.0; 3], [0.0; 3], [0.3, 0.2, 0.0], 0.5,
         [6.5369760938579761896, 17.678863332396225116, 0.0]),
        // (vertical in the air's frame: from the closed form, see below)
        ("straight above", G, 0.02, [0.0; 3], [0.0, 1.0, 0.0], [0.0, 2.5, 0.0], 0.8,
         [0.0, 5.907193407663268496126, 0.0]),
        ("thrown down", 9.8, 0.05, [0.0; 3], [0.0, 2.0, 0.0], [1.0, 0.0, 0.2], 0.25,
         [4.223694269637861289, -7.2009920620686096759, 0.8447388539275722578]),
        ("long lob, wind", G, 0.01, [1.0, 0.5, -1.0], [0.0; 3], [20.0, 5.0, 3.0], 4.0,
         [6.0400190278250204046, 23.449773490704204629, 1.205008324673446427]),
        ("Moon", 1.62, 0.003, [0.0; 3], [0.0, 1.0, 0.0], [0.5, 0.8, 0.1], 2.5,
         [0.20075954117264624377, 1.9482879705750915094, 0.040151908234529248754]),
        // Δ - wT = (0, -0.5, 0): straight down in the air's frame, then carried by the wind
        ("straight below in the air", G, 0.05, [1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0],
         1.0, [1.0, 4.996042820404925298122, 0.0]),
    ];
    let mut worst = (0.0f64, 0.0f64);
    for (name, g, b, wind, from, to, t, want) in cases {
        let s = Space::new(quadratic(g, b)).with_wind(wind).unwrap();
        let a = s.aim(from, to, t).unwrap_or_else(|e| panic!("{name}: {e}"));
        let u0 = norm(want);
        // Straight up in the air's frame, the flight passes u = 0 at its apex, where
        // b|u|u is C¹ only: the model's own flight is then off by up to ~6e-12 m
        // (against the closed form), which the aim, hitting by that flight, inherits.
        let vertical = want[0] - wind[0] == 0.0 && want[2] - wind[2] == 0.0;
        let tol = if vertical { 5e-12 } else { 1e-12 };
        let (e, i) = v0_error(a.launch_velocity_m_s, want, u0);
        assert!(e < tol, "{name}: v0[{i}] {e:e}");
        worst.0 = worst.0.max(e);
        let launch = Launch3::from_velocity(a.launch_velocity_m_s).unwrap();
        let miss = s.miss(&launch, from, to, t).unwrap();
        assert!(miss < 1e-9, "{name}: misses by {miss:e} m");
        assert_eq!(
            a.miss_m, miss,
            "{name}: the miss reported is the re-flown one"
        );
        assert!(
            a.iterations >= 1 && a.iterations <= 6,
            "{name}: {}",
            a.iterations
        );
        worst.1 = worst.1.max(miss);
    }
    eprintln!(
        "Newton vs 40 digits: worst v0 relative error {:e}, worst miss {:e} m",
        worst.0, worst.1
    );
}

/// Aims of a ball with Morrison's Reynolds-dependent C_d (beanbag, air at 20 °C) against
/// an independent 20-digit solution: Newton on v0 with a forward-difference Jacobian
/// (step 1e-9 relative) over mpmath.odefun flights at mp.dps = 20 of
/// a = -g ŷ - k (12μ/(ρr) + β(Re)|u|)(v - w), k = ρπr²/(2m), Re = ρ|u|2r/μ, β Morrison's
/// C_d without its 24/Re, u = v - w, until the miss was below 1e-17 m (5e-22 m reached). The ball's flights integrate at 1e-12 in SI units: v0 within
/// 1e-11 of u0, re-flown within 1e-9 m.
#[test]
fn reynolds_ball_aims_match_an_independent_solution() {
    #[rustfmt::skip]
    let cases: [(&str, Vec3, Vec3, Vec3, f64, Vec3); 2] = [
        ("juggling, wind", [1.0, 0.0, -0.5], [-0.2, 1.0, 0.0], [0.25, 0.9, 0.05], 0.8,
         [0.5600882101858579279, 3.8067636711946940692, 0.065600872618182664128]),
        // 25 m at 20 m/s: Re = 8.6e4 at the launch, on Morrison's subcritical plateau
        ("fast, long", [0.0; 3], [0.0, 1.5, 0.0], [25.0, 1.0, 4.0], 1.5,
         [18.266590654049978556, 7.2366077211897215074, 2.9226545046479965689]),
    ];
    let s0 = Space::new(reynolds_ball());
    for (name, wind, from, to, t, want) in cases {
        let s = s0.with_wind(wind).unwrap();
        let a = s.aim(from, to, t).unwrap_or_else(|e| panic!("{name}: {e}"));
        let u0 = norm(want);
        let (e, i) = v0_error(a.launch_velocity_m_s, want, u0);
        assert!(e < 1e-11, "{name}: v0[{i}] {e:e}");
        eprintln!(
            "Reynolds ball, {name}: v0 relative error {e:e}, miss {:e} m",
            a.miss_m
        );
        assert!(a.miss_m < 1e-9, "{name}: misses by {:e} m", a.miss_m);
    }
}

/// The ideal launches at a given speed against tan θ = (u² ± sqrt(u⁴ - g(g d² + 2Δy u²)))/(g d)
/// with T = d/(u cos θ), and straight up or down for a target above or below the
/// release, T = (±u ∓ sqrt(u² - 2gΔy))/g (f64 evaluations of the closed forms, each
/// root in its cancellation-free form: 1e-12 relative in tan θ and T); every launch is
/// of speed u0 (1e-15) and re-flown within 1e-12 m.
#[test]
fn ideal_launches_at_a_speed_match_the_closed_form() {
    let s = Space::new(Model::Ideal(Ideal::new(G).unwrap()));
    let cases: [(Vec3, Vec3, f64); 5] = [
        ([0.0, 1.0, 0.0], [0.4, 1.0, 0.1], 5.0),
        ([0.0, 1.0, 0.0], [3.0, 0.5, 0.0], 6.0),
        ([-0.2, 1.2, 0.3], [1.5, 2.0, -0.4], 7.0),
        ([0.0, 1.0, 0.0], [2.0, -3.0, 1.0], 4.0),
        ([1.0, 1.0, 1.0], [1.2, 1.0, 1.0], 1.5),
    ];
    for (from, to, u) in cases {
        let (dx, dy, dz) = (to[0] - from[0], to[1] - from[1], to[2] - from[2]);
        let d = dx.hypot(dz);
        let disc = u.powi(4) - G * (G * d * d + 2.0 * dy * u * u);
        let hi = (u * u + disc.sqrt()) / (G * d);
        // (u² - sqrt(disc))/(g d) without the cancellation
        let lo = (G * d * d + 2.0 * dy * u * u) / (d * (u * u + disc.sqrt()));
        let got = s.aim_at_speed(from, to, u).unwrap();
        assert_eq!(got.len(), 2, "{to:?}");
        let az = dz.atan2(dx).to_degrees().rem_euclid(360.0);
        for (a, tan) in got.iter().zip([lo, hi]) {
            let th = tan.atan();
            assert!(
                rel(a.elevation_deg.to_radians().tan(), tan, tan.abs()) < 1e-12,
                "{to:?}"
            );
            let t = d / (u * th.cos());
            assert!(
                rel(a.flight_time_s, t, t) < 1e-12,
                "{to:?} T {} vs {t}",
                a.flight_time_s
            );
            assert!(rel(norm(a.launch_velocity_m_s), u, u) < 1e-15);
            assert!((a.azimuth_deg - az).abs() < 1e-12);
            assert!(a.miss_m < 1e-12, "{to:?}: {:e}", a.miss_m);
        }
    }
    // straight above: up to it, and up past it and back
    let (u, h) = (5.0, 1.0);
    let root = (u * u - 2.0 * G * h).sqrt();
    let got = s.aim_at_speed([0.0; 3], [0.0, h, 0.0], u).unwrap();
    let want = [2.0 * h / (u + root), (u + root) / G];
    assert_eq!(got.len(), 2);
    for (a, t) in got.iter().zip(want) {
        assert_eq!(a.elevation_deg, 90.0);
        assert!(
            rel(a.flight_time_s, t, t) < 1e-14,
            "{} vs {t}",
            a.flight_time_s
        );
    }
    // straight below: down to it, or up and down past the release
    let root = (u * u + 2.0 * G * h).sqrt();
    let got = s.aim_at_speed([0.0, h, 0.0], [0.0; 3], u).unwrap();
    let want = [(-90.0, 2.0 * h / (u + root)), (90.0, (u + root) / G)];
    for (a, (el, t)) in got.iter().zip(want) {
        assert_eq!(a.elevation_deg, el);
        assert!(rel(a.flight_time_s, t, t) < 1e-14);
    }
    // the release point itself: only up and back, T = 2u/g
    let got = s.aim_at_speed([0.3, 1.0, 0.0], [0.3, 1.0, 0.0], u).unwrap();
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].elevation_deg, 90.0);
    assert!(rel(got[0].flight_time_s, 2.0 * u / G, 1.0) < 1e-15);
}

/// With air, the launches at a speed are the roots of U(T) = u0: at the speed of a
/// 40-digit reference aim (aim-3d.csv: quadratic drag b = 0.5, the strongest; b = 0.1
/// under wind; linear drag under wind), one of them is that aim, its flight time within
/// 1e-11 and v0 within 1e-11 (U(T) is known to ~1e-13, and dU/dT is of order U/T
/// there); the other is re-flown within 1e-9 m at the same speed.
#[test]
fn launches_at_a_speed_with_air_contain_the_reference_aims() {
    type Case = (Model, Vec3, Vec3, Vec3, f64, Vec3);
    #[rustfmt::skip]
    let cases: [Case; 3] = [
        (quadratic(G, 0.5), [0.0; 3], [0.35, 1.0, 0.0], [-0.35, 0.85, 0.0], 1.2,
         [-1.3930398600356133145, 9.1166568258834641341, 0.0]),
        (quadratic(9.8, 0.1), [-2.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.75, 0.7, 0.1], 1.6,
         [1.6482322512218976264, 9.125503086131524569, -0.38540465236274593407]),
        (Model::Linear(LinearDrag::new(9.8, 0.5).unwrap()), [-2.0, 0.0, 1.0], [0.0, 1.0, 0.0],
         [0.75, 0.7, 0.1], 1.6,
         [1.5865332863092860027, 8.6019554108269425935, -0.36197466568707063394]),
    ];
    for (m, wind, from, to, t, want) in cases {
        let s = Space::new(m).with_wind(wind).unwrap();
        let u0 = norm(want);
        let got = s.aim_at_speed(from, to, u0).unwrap();
        assert_eq!(got.len(), 2, "{}", m.name());
        assert!(got[0].elevation_deg < got[1].elevation_deg);
        let (i, hit) = got
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1.flight_time_s - t)
                    .abs()
                    .total_cmp(&(b.1.flight_time_s - t).abs())
            })
            .unwrap();
        assert!(
            rel(hit.flight_time_s, t, t) < 1e-11,
            "{}: T {}",
            m.name(),
            hit.flight_time_s
        );
        let (e, k) = v0_error(hit.launch_velocity_m_s, want, u0);
        assert!(e < 1e-11, "{} v0[{k}]: {e:e}", m.name());
        let other = &got[1 - i];
        assert!(rel(norm(other.launch_velocity_m_s), u0, u0) < 1e-11);
        let launch = Launch3::from_velocity(other.launch_velocity_m_s).unwrap();
        let miss = s.miss(&launch, from, to, other.flight_time_s).unwrap();
        assert!(
            miss < 1e-9 && other.miss_m == miss,
            "{}: {miss:e}",
            m.name()
        );
    }
}

/// As the drag vanishes (b = 1e-9), the launches at a speed with quadratic drag tend to
/// the ideal closed form (elevations to 1e-6 degrees: the drag's effect is ~b u² T/g
/// ~ 1e-8 relative), straight up and down included; each re-flown within 1e-9 m.
#[test]
fn launches_at_a_speed_tend_to_the_ideal_ones_without_drag() {
    let ideal = Space::new(Model::Ideal(Ideal::new(G).unwrap()));
    let weak = Space::new(quadratic(G, 1e-9));
    let cases: [(Vec3, Vec3, f64); 4] = [
        ([0.0, 1.0, 0.0], [0.4, 1.0, 0.1], 5.0),
        ([0.0, 1.0, 0.0], [3.0, 0.5, -1.0], 6.0),
        ([0.0, 1.0, 0.0], [0.0, 2.0, 0.0], 5.0),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 0.0], 5.0),
    ];
    for (from, to, u) in cases {
        let (a, b) = (
            ideal.aim_at_speed(from, to, u).unwrap(),
            weak.aim_at_speed(from, to, u).unwrap(),
        );
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!((x.elevation_deg - y.elevation_deg).abs() < 1e-6, "{to:?}");
            assert!(rel(x.flight_time_s, y.flight_time_s, x.flight_time_s) < 1e-7);
            assert!(y.miss_m < 1e-9);
        }
    }
}

fn reason(e: FlightError) -> cascade::flight::AimFailure {
    match e {
        FlightError::AimUnreachable { reason, .. } => reason,
        e => panic!("not an unreachable aim: {e}"),
    }
}

/// Bad input is a ParamError naming the parameter: a non-finite or out-of-range
/// coordinate (Position), flight time (FlightTime) or speed (LaunchSpeed).
#[test]
fn bad_input_names_the_parameter() {
    let spaces = [
        Space::new(Model::Ideal(Ideal::new(G).unwrap())),
        Space::new(quadratic(G, 0.01)),
    ];
    let param = |e: FlightError| match e {
        FlightError::Param(p) => p.parameter,
        e => panic!("not a ParamError: {e}"),
    };
    let ok = [0.0, 1.0, 0.0];
    for s in spaces {
        for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY, 2e6] {
            let p = [0.3, bad, 0.0];
            assert_eq!(param(s.aim(p, ok, 1.0).unwrap_err()), Param::Position);
            assert_eq!(param(s.aim(ok, p, 1.0).unwrap_err()), Param::Position);
            assert_eq!(
                param(s.aim_at_speed(p, ok, 5.0).unwrap_err()),
                Param::Position
            );
            assert_eq!(
                param(s.aim_at_speed(ok, p, 5.0).unwrap_err()),
                Param::Position
            );
        }
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = s.aim(ok, [1.0, 1.0, 0.0], t).unwrap_err();
            assert_eq!(param(e), Param::FlightTime, "{t}");
        }
        for u in [0.0, -1.0, f64::NAN, f64::INFINITY, 2e5] {
            let e = s.aim_at_speed(ok, [1.0, 1.0, 0.0], u).unwrap_err();
            assert_eq!(param(e), Param::LaunchSpeed, "{u}");
        }
    }
}

/// Targets out of reach say why, with the numbers: the speed a flight time needs
/// (ideal: |Δ/T + (0, gT/2, 0)|, exactly; quadratic drag: at least (e^{bd} - 1)/(bT),
/// since along the horizontal the drag decelerates by at least b u²), and the least
/// speed that reaches a target (ideal: sqrt(g(R + Δy)) at T = sqrt(2R/g)).
#[test]
fn unreachable_targets_say_why() {
    use cascade::flight::AimFailure;
    let ideal = Space::new(Model::Ideal(Ideal::new(G).unwrap()));
    // 1 km in a millisecond: 1e6 m/s
    let e = ideal.aim([0.0; 3], [1000.0, 0.0, 0.0], 1e-3).unwrap_err();
    let msg = e.to_string();
    let AimFailure::NeedsSpeed {
        speed_m_s,
        at_least: false,
    } = reason(e)
    else {
        panic!("{msg}")
    };
    let want = 1e6f64.hypot(0.5 * G * 1e-3);
    assert!(rel(speed_m_s, want, want) < 1e-15, "{msg}");
    assert!(
        msg.starts_with("cannot aim from (0, 0, 0) m to (1000, 0, 0) m in 0.001 s: it needs a launch speed of 1000000 m/s")
            && msg.ends_with("m/s, and a launch speed must be in [0.000001, 100000] m/s"),
        "{msg}"
    );
    // the release point in 10 ns: gT/2 = 4.9e-8 m/s, below any launch
    let e = ideal.aim([0.0; 3], [0.0; 3], 1e-8).unwrap_err();
    let AimFailure::NeedsSpeed { speed_m_s, .. } = reason(e) else {
        panic!()
    };
    assert!(rel(speed_m_s, 0.5 * G * 1e-8, 1.0) < 1e-20);
    // 100 m against b = 0.5 in a second: at least (e^50 - 1)/0.5 m/s
    let quad = Space::new(quadratic(G, 0.5));
    let e = quad.aim([0.0; 3], [100.0, 0.0, 0.0], 1.0).unwrap_err();
    let msg = e.to_string();
    let AimFailure::NeedsSpeed {
        speed_m_s,
        at_least: true,
    } = reason(e)
    else {
        panic!("{msg}")
    };
    let want = 50f64.exp_m1() / 0.5;
    assert!(rel(speed_m_s, want, want) < 1e-15);
    assert!(
        msg.contains("it needs a launch speed of at least 1.0369"),
        "{msg}"
    );
    // 1 m away in 10 s against b = 0.5: even thrown straight up at the largest speed,
    // 1e5 m/s, the ball is down after (v/g)(atan q + asinh q)/q = 5.55 s
    // (q = v sqrt(b/g)); Newton's steps ask for more
    let e = quad.aim([0.0; 3], [1.0, 0.0, 0.0], 10.0).unwrap_err();
    let msg = e.to_string();
    let AimFailure::NotConverged {
        asked_speed_m_s: Some(asked),
        ..
    } = reason(e)
    else {
        panic!("{msg}")
    };
    let q = 1e5 * (0.5f64 / G).sqrt();
    assert!(1e5 / G * (q.atan() + q.asinh()) / q < 5.6);
    assert!(asked > 1e5, "{msg}");
    assert!(
        msg.contains("its steps ask for launch speeds up to"),
        "{msg}"
    );
    // too slow: 10 m level at 5 m/s needs sqrt(g·10) at T = sqrt(20/g)
    let e = ideal
        .aim_at_speed([0.0, 1.0, 0.0], [10.0, 1.0, 0.0], 5.0)
        .unwrap_err();
    let msg = e.to_string();
    let AimFailure::TooSlow {
        least_speed_m_s,
        flight_time_s,
    } = reason(e)
    else {
        panic!("{msg}")
    };
    assert!(rel(least_speed_m_s, (G * 10.0f64).sqrt(), 1.0) < 1e-15);
    assert!(rel(flight_time_s, (20.0 / G).sqrt(), 1.0) < 1e-15);
    assert!(
        msg.starts_with("cannot aim from (0, 1, 0) m to (10, 1, 0) m at 5 m/s: the least launch speed that reaches it is 9.90285"),
        "{msg}"
    );
    // and 2 m below: R + Δy = d²/(R - Δy) = 100/(sqrt(104) + 2)
    let e = ideal
        .aim_at_speed([0.0, 1.0, 0.0], [10.0, -1.0, 0.0], 5.0)
        .unwrap_err();
    let AimFailure::TooSlow {
        least_speed_m_s, ..
    } = reason(e)
    else {
        panic!()
    };
    let want = (G * 100.0 / (104f64.sqrt() + 2.0)).sqrt();
    assert!(rel(least_speed_m_s, want, want) < 1e-15);
    // with drag the least speed is higher, and a little more than it reaches the target
    for s in [
        quad,
        Space::new(reynolds_ball())
            .with_wind([1.0, 0.0, 2.0])
            .unwrap(),
    ] {
        let e = s
            .aim_at_speed([0.0, 1.0, 0.0], [10.0, 1.0, 0.0], 5.0)
            .unwrap_err();
        let AimFailure::TooSlow {
            least_speed_m_s,
            flight_time_s,
        } = reason(e)
        else {
            panic!()
        };
        assert!(least_speed_m_s > (G * 10.0f64).sqrt());
        let a = s
            .aim([0.0, 1.0, 0.0], [10.0, 1.0, 0.0], flight_time_s)
            .unwrap();
        assert!(rel(a.speed_m_s, least_speed_m_s, least_speed_m_s) < 1e-12);
        let got = s
            .aim_at_speed(
                [0.0, 1.0, 0.0],
                [10.0, 1.0, 0.0],
                least_speed_m_s * (1.0 + 1e-6),
            )
            .unwrap();
        assert_eq!(got.len(), 2);
        assert!(got.iter().all(|a| a.miss_m < 1e-9));
    }
}

/// Newton's aims for juggling throws under quadratic drag (beanbag, still air and a 3
/// m/s cross-wind with a 0.5 m/s updraft; the bench's set): two Newton steps, each
/// re-flown within 1e-9 m, and the reported miss is the re-flown one; at b = 1e-9 they
/// equal the ideal aims to 1e-8 relative (the drag's effect, b u² T/g).
#[test]
fn juggling_aims_converge_in_two_steps() {
    let n = 300;
    let ideal = Space::new(Model::Ideal(Ideal::new(G).unwrap()));
    let weak = Space::new(quadratic(G, 1e-9));
    let mut worst = 0.0f64;
    for wind in [[0.0; 3], [0.0, 0.5, 3.0]] {
        let s = Space::new(quadratic(G, 0.0078)).with_wind(wind).unwrap();
        for i in 0..n {
            let f = i as f64 / n as f64;
            let g = ((i * 7919) % n) as f64 / n as f64;
            let from = [-0.2 - 0.2 * g, 1.0 + 0.1 * f, 0.05 * (g - 0.5)];
            let to = [0.2 + 0.2 * f, 0.9 + 0.2 * g, -0.05 * (f - 0.5)];
            let t = 0.3 + 1.2 * f;
            let a = s.aim(from, to, t).unwrap();
            assert!(a.iterations <= 2, "{from:?} {to:?} {t}: {}", a.iterations);
            let launch = Launch3::from_velocity(a.launch_velocity_m_s).unwrap();
            assert_eq!(a.miss_m, s.miss(&launch, from, to, t).unwrap());
            assert!(a.miss_m < 1e-9);
            worst = worst.max(a.miss_m);
            if wind == [0.0; 3] {
                let (x, y) = (
                    ideal.aim(from, to, t).unwrap(),
                    weak.aim(from, to, t).unwrap(),
                );
                for k in 0..3 {
                    let e = rel(
                        x.launch_velocity_m_s[k],
                        y.launch_velocity_m_s[k],
                        x.speed_m_s,
                    );
                    assert!(e < 1e-8, "{e:e}");
                }
            }
        }
    }
    eprintln!("juggling aims: worst re-flown miss {worst:e} m");
}

/// The release point itself and a target straight above it in the air's frame: thrown
/// straight up (in the air's frame) and caught on the way down, against the vertical
/// closed form (quadratic drag: T = (v/g)(atan q + asinh q)/q, q = v sqrt(b/g), solved
/// for v by mpmath at 40 digits: 4.4301344187859668831 m/s for b = 0.0078 in 0.9 s),
/// to 5e-12: the flight passes through u = 0 at its apex, where b|u|u is only C¹, and
/// there the model's own flight (which the aim hits by) is off and jumps with the launch
/// by up to ~6e-12 m, 1.5e-12 of the launch speed per 0.4 s/m of ∂y/∂v0.
#[test]
fn vertical_aims_are_thrown_straight_up() {
    let s = Space::new(quadratic(G, 0.0078));
    let p = [0.1, 1.0, 0.2];
    let a = s.aim(p, p, 0.9).unwrap();
    let v = 4.430_134_418_785_966_883_1;
    assert!(
        rel(a.launch_velocity_m_s[1], v, v) < 5e-12,
        "{:?}",
        a.launch_velocity_m_s
    );
    assert!(a.launch_velocity_m_s[0].abs() < 1e-15 && a.launch_velocity_m_s[2].abs() < 1e-15);
    assert_eq!(a.elevation_deg, 90.0);
    // Newton stops at those jumps (4.4e-12 m here)
    assert!(a.miss_m < 1e-11, "{a:?}");
}

/// The path length of a planar flight of `model` from `launch` over [0, t], by summing
/// 20000 chords of its own `state` (a lower estimate that converges as the chords shrink).
fn chord_length(model: &dyn FlightModel, launch: &Launch, t: f64) -> f64 {
    let n = 20_000;
    let at = |i: usize| {
        let s = model.state(launch, t * i as f64 / n as f64).unwrap();
        (s.x_m, s.y_m)
    };
    let mut prev = at(0);
    (1..=n)
        .map(|i| {
            let p = at(i);
            let d = (p.0 - prev.0).hypot(p.1 - prev.1);
            prev = p;
            d
        })
        .sum()
}

/// The aim's tolerance scale (`DragLaw::path_length_bound`) bounds every flight's path
/// length, measured independently by chords of the model's state, and with heavy drag is
/// within a small factor of it, where the drag-free u0 T + ½ g T² is orders of magnitude
/// too large (the CI case of stop 23: an aim accepted 0.013 m off a 65 m fall because its
/// tolerance was relative to the 4e6 m of ½ g T²).
#[test]
fn the_aims_scale_bounds_the_path_and_follows_drag() {
    let beanbag = Ball::BEANBAG.with_drag(DragCoefficient::Morrison2013);
    let cases: [(Model, f64, f64, f64, bool); 6] = [
        // juggling: b = 7.8e-3 1/m, a 5-ball throw
        (quadratic(G, 7.82e-3), 7.0, 80.0, 1.4, false),
        (reynolds_ball(), 7.0, 80.0, 1.4, false),
        // heavy drag: terminal speed √(g/b) = 0.3 m/s after a fast downward throw
        (quadratic(G, 100.0), 30.0, -60.0, 20.0, true),
        // a Morrison ball near Stokes flow: 0.1 mm of mass 1e-9 kg
        (
            Model::Ball(
                BallDrag::new(G, Ball::new(1e-9, 1e-4, beanbag.drag).unwrap(), Air::AT_20C)
                    .unwrap(),
            ),
            2.0,
            30.0,
            5.0,
            true,
        ),
        // up and back under strong drag
        (quadratic(G, 5.0), 20.0, 90.0, 4.0, true),
        // the Moon, no air to speak of
        (quadratic(1.625, 1e-9), 3.0, 45.0, 3.0, false),
    ];
    for (model, u0, elevation, t, heavy) in cases {
        let law = model.drag_law().unwrap();
        let launch = Launch::from_degrees(u0, elevation.abs()).unwrap();
        // a downward launch: mirror the elevation
        let launch = if elevation < 0.0 {
            Launch::from_velocity(launch.vx_m_s(), -launch.vy_m_s()).unwrap()
        } else {
            launch
        };
        let g = model.gravity_m_s2();
        let path = chord_length(&model, &launch, t);
        let bound = law.path_length_bound(g, u0, t);
        let free = u0 * t + 0.5 * g * t * t;
        // a bound, up to the chords' rounding (1e-12 relative)
        assert!(
            bound >= path * (1.0 - 1e-12),
            "{law:?}: {bound} < path {path}"
        );
        // and never looser than the drag-free one
        assert!(bound <= free * (1.0 + 1e-15), "{law:?}: {bound} > {free}");
        if heavy {
            // heavy drag: the bound follows the flight, not ½ g T²
            assert!(bound < 2.5 * path, "{law:?}: {bound} vs path {path}");
            assert!(
                free > 10.0 * path,
                "{law:?}: the drag-free scale {free} vs {path}"
            );
        }
    }
}
