//! The Lagrangian engine against hand-derived equations of motion and the flight models:
//! derived accelerations equal the closed forms, trajectories equal the physics core's,
//! energy is conserved without dissipation and falls at Rayleigh's rate with it, and the
//! n balls of a cascade are one reference solution in shifted time; a chain of twenty
//! pendulum links (20 coordinates) keeps its energy.

use cascade::flight::{FlightModel, Ideal, Launch, LinearDrag, QuadraticDrag};
use cascade::integrate::{Direction, Settings};
use cascade::lagrange::{
    accelerations, derive, energy, simulate, ExprSystem, LagrangeError, Pendulum, PointBall,
    PolarBall, RunSettings, System, MAX_COORDINATES, MAX_TRAJECTORY_VALUES,
};
use cascade::param::Param;
use num_dual::DualNum;
use proptest::prelude::*;

const G: f64 = 9.80665;

fn ball(c: f64, k: f64) -> PointBall {
    PointBall::planar(0.12, G, c, k)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Planar ball: ẍ = 0, ÿ = -g (eqs. 41-44); with D = ½c·abs(q̇)², the linear drag
    /// equations (29-30) with λ = c/m; with D = (k/3)·abs(q̇)³, the quadratic drag
    /// equations (24-25) with b = k/m. To 1e-12 (a few ulps of the Hessian and the solve).
    #[test]
    fn planar_ball_accelerations(x in -5.0f64..5.0, y in -5.0f64..5.0, vx in -20.0f64..20.0, vy in -20.0f64..20.0,
                                 c in 0.0f64..0.5, k in 0.0f64..0.05) {
        let m = 0.12;
        let a = accelerations(&ball(0.0, 0.0), 0.0, &[x, y], &[vx, vy]).unwrap();
        prop_assert!(close(a[0], 0.0, 1e-12) && close(a[1], -G, 1e-12));
        let a = accelerations(&ball(c, 0.0), 0.0, &[x, y], &[vx, vy]).unwrap();
        let lam = c / m;
        prop_assert!(close(a[0], -lam * vx, 1e-12) && close(a[1], -G - lam * vy, 1e-12));
        let a = accelerations(&ball(0.0, k), 0.0, &[x, y], &[vx, vy]).unwrap();
        let b = k / m;
        let sp = vx.hypot(vy);
        prop_assert!(close(a[0], -b * sp * vx, 1e-12) && close(a[1], -G - b * sp * vy, 1e-12));
    }

    /// Polar coordinates (mass matrix diag(m, m r²) depends on q):
    /// r̈ = r φ̇² - g sinφ, φ̈ = -(2 ṙ φ̇ + g cosφ)/r.
    #[test]
    fn polar_ball_accelerations(r in 0.1f64..5.0, phi in -3.0f64..3.0, rd in -5.0f64..5.0, pd in -5.0f64..5.0) {
        let s = PolarBall { mass_kg: 0.2, gravity_m_s2: G };
        let a = accelerations(&s, 0.0, &[r, phi], &[rd, pd]).unwrap();
        prop_assert!(close(a[0], r * pd * pd - G * phi.sin(), 1e-12));
        prop_assert!(close(a[1], -(2.0 * rd * pd + G * phi.cos()) / r, 1e-12));
    }

    /// Pendulum θ̈ = -(g/l) sinθ; 3D ball: ẍ = z̈ = 0, ÿ = -g, with drag along -v.
    #[test]
    fn pendulum_and_3d_ball(th in -3.0f64..3.0, w in -5.0f64..5.0, v in proptest::array::uniform3(-10.0f64..10.0)) {
        let p = Pendulum { mass_kg: 0.3, length_m: 0.7, gravity_m_s2: G };
        let a = accelerations(&p, 0.0, &[th], &[w]).unwrap();
        prop_assert!(close(a[0], -(G / 0.7) * th.sin(), 1e-12));
        let b = PointBall::spatial(0.12, G, 0.0, 0.0012);
        let a = accelerations(&b, 0.0, &[0.0, 1.0, 0.0], &v).unwrap();
        let sp = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let bb = 0.0012 / 0.12;
        prop_assert!(close(a[0], -bb * sp * v[0], 1e-12));
        prop_assert!(close(a[1], -G - bb * sp * v[1], 1e-12));
        prop_assert!(close(a[2], -bb * sp * v[2], 1e-12));
    }
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The command line's example, in the expression language, gives the same equations as
/// the built-in planar ball with linear dissipation.
#[test]
fn expression_system_equals_builtin() {
    let params = vec![
        ("m".to_string(), 0.12),
        ("g".to_string(), G),
        ("c".to_string(), 0.01),
    ];
    let s = ExprSystem::new(
        &names(&["x", "y"]),
        "0.5*m*(x_dot^2 + y_dot^2) - m*g*y",
        Some("0.5*c*(x_dot^2 + y_dot^2)"),
        &params,
    )
    .unwrap();
    let (q, qd) = ([0.3, 1.2], [3.86, -4.6]);
    let a = accelerations(&s, 0.0, &q, &qd).unwrap();
    let b = accelerations(&ball(0.01, 0.0), 0.0, &q, &qd).unwrap();
    assert!(close(a[0], b[0], 1e-14) && close(a[1], b[1], 1e-14));
    let d = derive(&s, 0.0, &q, &qd).unwrap();
    // mass matrix m·I, momenta m q̇
    assert!(close(d.mass_matrix[(0, 0)], 0.12, 1e-15) && d.mass_matrix[(0, 1)] == 0.0);
    assert!(close(d.momenta[1], -0.12 * 4.6, 1e-15));
}

fn run_until_landing<S: System>(s: &S, launch: &Launch) -> cascade::lagrange::Trajectory {
    let ev = |_t: f64, q: &[f64], _qd: &[f64]| q[1];
    simulate(
        s,
        &[0.0, 0.0],
        &[launch.vx_m_s(), launch.vy_m_s()],
        RunSettings {
            t_end: 10.0,
            sample_dt: 0.05,
            integrator: Settings::default().with_tolerance(1e-13, 1e-13).unwrap(),
        },
        Some((&ev, Direction::Falling)),
    )
    .unwrap()
}

/// Trajectories from the engine, stopped by the event y = 0, agree with the physics
/// core's closed forms and hodograph to 1e-9 (flight time and range).
#[test]
fn engine_trajectories_agree_with_the_flight_models() {
    let launch = Launch::from_degrees(6.0, 50.0).unwrap();
    let cases: Vec<(PointBall, Box<dyn FlightModel>)> = vec![
        (ball(0.0, 0.0), Box::new(Ideal::new(G).unwrap())),
        (ball(0.012, 0.0), Box::new(LinearDrag::new(G, 0.1).unwrap())),
        (
            ball(0.0, 0.0012),
            Box::new(QuadraticDrag::new(G, 0.01).unwrap()),
        ),
    ];
    for (sys, model) in cases {
        let tr = run_until_landing(&sys, &launch);
        assert!(tr.stopped_by_event);
        let f = model.flight(&launch).unwrap();
        assert!(
            close(tr.last.t, f.flight_time_s, 1e-9),
            "{}: {} vs {}",
            model.name(),
            tr.last.t,
            f.flight_time_s
        );
        assert!(close(tr.last.q[0], f.range_m, 1e-9), "{}", model.name());
        assert!(tr.last.q[1].abs() < 1e-9);
        // every sample lies on the model's trajectory
        for s in &tr.samples {
            let st = model.state(&launch, s.t).unwrap();
            assert!(
                close(s.q[0], st.x_m, 1e-9) && close(s.q[1], st.y_m, 1e-9),
                "t = {}",
                s.t
            );
        }
    }
}

/// Without dissipation the energy function h = q̇·∂L/∂q̇ - L is conserved (polar ball,
/// whose mass matrix depends on q), to the integrator's tolerance.
#[test]
fn energy_is_conserved_without_dissipation() {
    let s = PolarBall {
        mass_kg: 0.2,
        gravity_m_s2: G,
    };
    let (q0, qd0) = ([1.0, 0.3], [2.0, 1.5]);
    let h0 = energy(&s, 0.0, &q0, &qd0).unwrap();
    let tr = simulate(
        &s,
        &q0,
        &qd0,
        RunSettings {
            t_end: 0.5,
            sample_dt: 0.01,
            integrator: Settings::default(),
        },
        None,
    )
    .unwrap();
    for smp in &tr.samples {
        let h = energy(&s, smp.t, &smp.q, &smp.qd).unwrap();
        assert!(
            (h - h0).abs() < 1e-10 * h0.abs(),
            "t = {}: {h} vs {h0}",
            smp.t
        );
    }
}

/// With dissipation, Rayleigh's theorem: dh/dt = -q̇·∂D/∂q̇ (= -2D for linear drag,
/// -3D for quadratic). Central differences of h along the trajectory (step 1e-4 s,
/// error ~1e-8 relative) against the derived rate.
#[test]
fn energy_falls_at_rayleighs_rate() {
    for sys in [ball(0.05, 0.0), ball(0.0, 0.004)] {
        let q0 = [0.0, 0.0];
        let qd0 = [4.0, 5.0];
        let settings = RunSettings {
            t_end: 0.8,
            sample_dt: 1e-4,
            integrator: Settings::default().with_tolerance(1e-14, 1e-14).unwrap(),
        };
        let tr = simulate(&sys, &q0, &qd0, settings, None).unwrap();
        for i in (1000..7000).step_by(1500) {
            let (a, m, b) = (&tr.samples[i - 1], &tr.samples[i], &tr.samples[i + 1]);
            let dh = (energy(&sys, b.t, &b.q, &b.qd).unwrap()
                - energy(&sys, a.t, &a.q, &a.qd).unwrap())
                / (b.t - a.t);
            let d = derive(&sys, m.t, &m.q, &m.qd).unwrap();
            let rate = -d
                .dd_dqdot
                .iter()
                .zip(&m.qd)
                .map(|(f, v)| f * v)
                .sum::<f64>();
            assert!(
                (dh - rate).abs() < 1e-6 * rate.abs(),
                "t = {}: {dh} vs {rate}",
                m.t
            );
            // and the homogeneity: linear D is degree 2, quadratic degree 3
            let deg = if sys.linear_c_kg_s > 0.0 { 2.0 } else { 3.0 };
            assert!((rate + deg * d.dissipation).abs() < 1e-12 * rate.abs());
        }
    }
}

/// n balls (eqs. 45-51): three decoupled balls in one 6-coordinate Lagrangian, started
/// at the states the reference flight has 0, 1 and 2 beats after release, stay on the
/// reference flight in shifted time: ball i at t is the reference at τ = t + i·beat.
#[test]
fn n_balls_are_one_reference_trajectory_in_shifted_time() {
    let beat = 0.2;
    let launch = Launch::from_degrees(5.0, 70.0).unwrap();
    let model = LinearDrag::new(G, 0.1).unwrap();
    let coords = names(&["x0", "y0", "x1", "y1", "x2", "y2"]);
    let mut l = String::new();
    for i in 0..3 {
        l.push_str(&format!("+ 0.5*m*(x{i}_dot^2 + y{i}_dot^2) - m*g*y{i} "));
    }
    let d = "0.5*c*(x0_dot^2 + y0_dot^2 + x1_dot^2 + y1_dot^2 + x2_dot^2 + y2_dot^2)";
    let params = vec![
        ("m".to_string(), 0.12),
        ("g".to_string(), G),
        ("c".to_string(), 0.012),
    ];
    let s = ExprSystem::new(&coords, &l, Some(d), &params).unwrap();
    let (mut q0, mut qd0) = (vec![], vec![]);
    for i in 0..3 {
        let st = model.state(&launch, i as f64 * beat).unwrap();
        q0.extend([st.x_m, st.y_m]);
        qd0.extend([st.vx_m_s, st.vy_m_s]);
    }
    let tr = simulate(
        &s,
        &q0,
        &qd0,
        RunSettings {
            t_end: 0.4,
            sample_dt: 0.05,
            integrator: Settings::default().with_tolerance(1e-13, 1e-13).unwrap(),
        },
        None,
    )
    .unwrap();
    for smp in &tr.samples {
        for i in 0..3 {
            let st = model.state(&launch, smp.t + i as f64 * beat).unwrap();
            assert!(close(smp.q[2 * i], st.x_m, 1e-9) && close(smp.q[2 * i + 1], st.y_m, 1e-9));
        }
    }
}

/// A Lagrangian with no kinetic energy in y has a singular mass matrix: an error, not NaN.
#[test]
fn singular_mass_matrix_is_an_error() {
    let s = ExprSystem::new(&names(&["x", "y"]), "0.5*x_dot^2 - y", None, &[]).unwrap();
    let e = accelerations(&s, 0.0, &[0.0, 0.0], &[1.0, 1.0]).unwrap_err();
    assert!(matches!(e, LagrangeError::SingularMassMatrix { .. }), "{e}");
    assert!(e.to_string().contains("singular"));
}

/// Division by zero during evaluation is reported with its column.
#[test]
fn evaluation_errors_are_reported() {
    let s = ExprSystem::new(&names(&["x"]), "0.5*x_dot^2 - 1/x", None, &[]).unwrap();
    let e = accelerations(&s, 0.0, &[0.0], &[1.0]).unwrap_err();
    assert!(
        e.to_string().contains("division by zero at column 16"),
        "{e}"
    );
}

/// A planar chain of n equal pendulum links hanging from a fixed pivot, each angle q_k
/// from the downward vertical, point masses m at the link ends: with the velocity of
/// mass k, v_k = Σ_{j≤k} l q̇_j (cos q_j, sin q_j), and its height -Σ_{j≤k} l cos q_j,
///
/// L = ½ m Σ_k abs(v_k)² + m g l Σ_k (n - k) cos q_k (k from 0).
///
/// Its mass matrix m l² (n - max(i, j)) cos(q_i - q_j) is full and depends on q.
struct Chain {
    links: usize,
    mass_kg: f64,
    length_m: f64,
    gravity_m_s2: f64,
}

impl Chain {
    /// The energy T + V in closed form, in plain floating point (not through the
    /// engine's derivatives): the independent check.
    fn energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let (m, l, g, n) = (self.mass_kg, self.length_m, self.gravity_m_s2, self.links);
        let (mut vx, mut vy, mut e) = (0.0, 0.0, 0.0);
        for k in 0..n {
            vx += l * q[k].cos() * qd[k];
            vy += l * q[k].sin() * qd[k];
            e += 0.5 * m * (vx * vx + vy * vy) - m * g * l * (n - k) as f64 * q[k].cos();
        }
        e
    }

    /// The energy of the chain hanging at rest (all q = 0): the floor of `energy`.
    fn rest_energy(&self) -> f64 {
        let n = self.links as f64;
        -self.mass_kg * self.gravity_m_s2 * self.length_m * n * (n + 1.0) / 2.0
    }
}

impl System for Chain {
    fn dof(&self) -> usize {
        self.links
    }
    fn lagrangian<D: DualNum<Primitive = f64>>(
        &self,
        _t: D,
        q: &[D],
        qd: &[D],
    ) -> Result<D, LagrangeError> {
        let (m, l, g, n) = (self.mass_kg, self.length_m, self.gravity_m_s2, self.links);
        let (mut vx, mut vy) = (D::from(0.0), D::from(0.0));
        let (mut t, mut v) = (D::from(0.0), D::from(0.0));
        for k in 0..n {
            vx += q[k].cos() * qd[k].clone();
            vy += q[k].sin() * qd[k].clone();
            t += vx.clone() * vx.clone() + vy.clone() * vy.clone();
            v += q[k].cos() * (n - k) as f64;
        }
        Ok(t * (0.5 * m * l * l) + v * (m * g * l))
    }
}

/// Twenty coordinates: a chain of twenty 1 m links released at rest from a bent shape
/// (q_k = 0.3 (1 - k/20)) swings for 10 s at the default
/// tolerance. Its energy is conserved (no D, no Q, L without t): every sample's closed-form
/// energy stays within 1e-9 of the energy of the motion (E(0) - E_rest, 2.4 J) of the
/// start. DOP853 at 1e-12 per step keeps it near 1e-14 over this run, so 1e-9 is a
/// margin, not a fit.
#[test]
fn chain_of_twenty_links_conserves_energy() {
    let chain = Chain {
        links: 20,
        mass_kg: 0.05,
        length_m: 1.0,
        gravity_m_s2: G,
    };
    let q0: Vec<f64> = (0..20).map(|k| 0.3 * (1.0 - k as f64 / 20.0)).collect();
    let qd0 = vec![0.0; 20];
    let e0 = chain.energy(&q0, &qd0);
    let motion = e0 - chain.rest_energy();
    assert!(motion > 1.0, "{motion}");
    let tr = simulate(
        &chain,
        &q0,
        &qd0,
        RunSettings {
            t_end: 10.0,
            sample_dt: 0.25,
            integrator: Settings::default(),
        },
        None,
    )
    .unwrap();
    assert_eq!(tr.last.t, 10.0);
    // t = 0, 0.25, …, 9.75 and the final state at 10
    assert_eq!(tr.samples.len(), 41);
    let mut worst: f64 = 0.0;
    for s in tr.samples.iter().chain([&tr.last]) {
        assert_eq!((s.q.len(), s.qd.len()), (20, 20));
        worst = worst.max((chain.energy(&s.q, &s.qd) - e0).abs() / motion);
    }
    eprintln!("20-link chain, 10 s: energy drift {worst:e} of the energy of the motion");
    assert!(worst < 1e-9, "relative energy drift {worst:e}");
    // The engine's own energy function (by automatic differentiation) agrees with the
    // closed form at the end, to rounding (1e-12 of the 100 J total).
    let h = energy(&chain, tr.last.t, &tr.last.q, &tr.last.qd).unwrap();
    assert!((h - chain.energy(&tr.last.q, &tr.last.qd)).abs() < 1e-12 * e0.abs());
    // Not a trivial run: the top link swings through the vertical.
    assert!(tr.samples.iter().any(|s| s.q[0] < -0.1));
}

/// The number of coordinates is bounded only by MAX_COORDINATES (256): 257 is an error
/// naming the parameter, its value and the range, before anything is integrated.
#[test]
fn too_many_coordinates_is_an_error() {
    let chain = Chain {
        links: MAX_COORDINATES + 1,
        mass_kg: 0.05,
        length_m: 1.0,
        gravity_m_s2: G,
    };
    let z = vec![0.0; MAX_COORDINATES + 1];
    let settings = RunSettings {
        t_end: 1.0,
        sample_dt: 0.1,
        integrator: Settings::default(),
    };
    let e = simulate(&chain, &z, &z, settings, None).unwrap_err();
    let LagrangeError::Param(p) = e else {
        panic!("{e:?}")
    };
    assert_eq!((p.parameter, p.value), (Param::Coordinates, 257.0));
    assert_eq!(
        e.to_string(),
        "number of coordinates must be in [1, 256], got 257"
    );
    // The constant and the parameter's range are the same bound.
    assert_eq!(Param::Coordinates.range().max, MAX_COORDINATES as f64);
}

/// Memory is bounded: a run whose trajectory would hold more than MAX_TRAJECTORY_VALUES
/// numbers (samples × (2n + 1)) is refused before it starts. One pendulum coordinate
/// keeps 3 numbers a sample, so t_end / dt = 6 666 665 gives 6 666 667 samples and
/// 20 000 001 numbers, one over the limit; an infinite count is refused the same way.
#[test]
fn a_trajectory_beyond_the_memory_bound_is_refused() {
    let p = Pendulum {
        mass_kg: 1.0,
        length_m: 1.0,
        gravity_m_s2: G,
    };
    for (t_end, dt) in [(6_666_665.0, 1.0), (1e300, 1e-300)] {
        let settings = RunSettings {
            t_end,
            sample_dt: dt,
            integrator: Settings::default(),
        };
        let e = simulate(&p, &[0.1], &[0.0], settings, None).unwrap_err();
        assert!(
            matches!(
                e,
                LagrangeError::TooManySamples {
                    values_per_sample: 3,
                    ..
                }
            ),
            "{e:?}"
        );
    }
    assert_eq!(MAX_TRAJECTORY_VALUES, 20_000_000);
}

// ---- issue 11: bounded expressions, safe powers, non-finite values, the last sample ----

use cascade::lagrange::expr::{
    parse, parse_condition, ExprError, MAX_DEPTH, MAX_NESTING, MAX_SOURCE_CHARS,
};

/// Runs `f` on a thread with the default main-thread stack (8 MB), as the binary does.
fn on_main_sized_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap();
}

fn one_coord() -> Vec<String> {
    ExprSystem::names(&["x".to_string()], &[])
}

/// The deepest sources of each shape the limits allow, and one level more: the first
/// goes through every recursive pass (parse, Display and re-parse, tree evaluation in
/// f64 and second-order duals, sharing into a DAG, Hessian, clone, compare, Debug, drop)
/// on an 8 MB stack; the second is refused with the limit and the column where it was
/// crossed.
#[test]
fn nesting_is_bounded_at_the_limit() {
    let (d, k) = (MAX_DEPTH, MAX_NESTING);
    let depth = format!(
        "expression is deeper than the limit of {d} levels (each sign, operator, function \
         and further term of a sum or product is one)"
    );
    let nesting =
        format!("more than {k} parentheses, function calls and powers open inside one another");
    // (source at the limit, source one level deeper, the message, its column)
    let shapes: Vec<(String, String, String, usize)> = vec![
        (
            format!("{}x_dot{}", "(".repeat(k), ")".repeat(k)),
            format!("{}x_dot{}", "(".repeat(k + 1), ")".repeat(k + 1)),
            nesting.clone(),
            k + 1,
        ),
        (
            format!("{}x_dot{}", "sqrt(".repeat(k), ")".repeat(k)),
            format!("{}x_dot{}", "sqrt(".repeat(k + 1), ")".repeat(k + 1)),
            nesting.clone(),
            5 * k + 1,
        ),
        // a^b^c is right-nested: each exponent is open inside the one before
        (
            format!("{}x_dot", "1^".repeat(k)),
            format!("{}x_dot", "1^".repeat(k + 1)),
            nesting.clone(),
            2 * k + 2,
        ),
        // signs nest from the inside out: the outermost crosses the limit
        (
            format!("{}x_dot", "-".repeat(d - 1)),
            format!("{}x_dot", "-".repeat(d)),
            depth.clone(),
            1,
        ),
        // a flat sum of n terms is n - 1 levels over its terms
        (
            vec!["x_dot^2"; d - 1].join("+"),
            vec!["x_dot^2"; d].join("+"),
            depth.clone(),
            8 * (d - 1),
        ),
        (
            vec!["x_dot"; d].join("*"),
            vec!["x_dot"; d + 1].join("*"),
            depth.clone(),
            6 * d,
        ),
    ];
    on_main_sized_stack(move || {
        use num_dual::Dual2_64;
        let names = one_coord();
        for (ok, deeper, message, col) in &shapes {
            let e = parse(ok, &names).unwrap_or_else(|e| panic!("{e}"));
            let shown = e.to_string();
            // the printed form parses back (or is refused only for the limit: printing
            // parenthesises every operation)
            match parse(&shown, &names) {
                Ok(again) => assert_eq!(
                    again.eval::<f64>(&[0.1, 1.5, 0.0]),
                    e.eval(&[0.1, 1.5, 0.0])
                ),
                Err(ExprError::Parse { message, .. }) => {
                    assert!(
                        message.contains("limit") || message.contains("open inside"),
                        "{message}"
                    )
                }
                Err(other) => panic!("{other}"),
            }
            let v = e.eval::<f64>(&[0.1, 1.5, 0.0]);
            let dual = e.eval(&[
                Dual2_64::from(0.1),
                Dual2_64::new(1.5, 1.0, 0.0),
                Dual2_64::from(0.0),
            ]);
            if let (Ok(v), Ok(dv)) = (&v, &dual) {
                assert_eq!(v.to_bits(), dv.re.to_bits(), "{}", &ok[..20]);
            }
            let copy = e.clone();
            assert!(copy == e);
            assert!(format!("{e:?}").contains("Var(1, \"x_dot\")"));
            drop(copy);
            // the engine's DAG and its Hessian; a Lagrangian without kinetic energy in
            // x_dot may be singular, which is an answer too, never a crash
            let sys = ExprSystem::new(&["x".to_string()], ok, None, &[]).unwrap();
            let r = accelerations(&sys, 0.0, &[0.1], &[1.5]);
            assert!(
                matches!(
                    r,
                    Ok(_)
                        | Err(LagrangeError::SingularMassMatrix { .. })
                        | Err(LagrangeError::Eval(_))
                        | Err(LagrangeError::NotFinite { .. })
                ),
                "{r:?}"
            );
            let c = parse_condition(&format!("{ok} < {ok}"), &names).unwrap();
            assert!(c.lhs.to_string() == c.rhs.to_string());
            let err = parse(deeper, &names).unwrap_err();
            assert_eq!(
                err,
                ExprError::Parse {
                    message: message.clone(),
                    column: *col,
                },
                "{}",
                &deeper[..20]
            );
        }
    });
}

/// The length limit: a flat sum filling MAX_SOURCE_CHARS is refused for its depth (not
/// overflowed), one character more for its length, at the column after the limit.
#[test]
fn length_is_bounded() {
    let names = one_coord();
    let at_limit = format!("{}x", "x+".repeat((MAX_SOURCE_CHARS - 1) / 2));
    assert_eq!(at_limit.len(), MAX_SOURCE_CHARS - 1);
    let e = parse(&at_limit, &names).unwrap_err();
    assert!(
        e.to_string().contains("deeper than the limit of 1000"),
        "{e}"
    );
    let spaced = format!("x_dot{}", " ".repeat(MAX_SOURCE_CHARS - 5));
    assert!(parse(&spaced, &names).is_ok());
    let e = parse(&format!("{spaced} "), &names).unwrap_err();
    assert_eq!(
        e,
        ExprError::Parse {
            message: "expression of 65537 characters is longer than the limit of 65536".into(),
            column: 65537,
        }
    );
}

/// L = x_dot^n/(n(n-1)) + F x has M = x_dot^(n-2) and ∂L/∂x = F, so ẍ = F/x_dot^(n-2):
/// for n beyond i32's n(n-1) (46342) and beyond powi's range, even and odd, at a
/// negative velocity too (the wrong sign was the bug), to 1e-12 relative (plus n ulps at
/// n = 10^6: x^n amplifies the rounding of either way of computing it n-fold). Closed
/// form evaluated in plain f64 by powi on a value near 1 (n - 2 < 2^31).
#[test]
fn large_integer_powers_are_exact() {
    let f = 1e-4;
    for n in [3i64, 1000, 1024, 1025, 2001, 46341, 46342, 1_000_001] {
        let l = format!("x_dot^{n}/({n}*{}) + {f}*x", n - 1);
        let sys = ExprSystem::new(&["x".to_string()], &l, None, &[]).unwrap();
        for v in [1.0001, -1.0001, 0.9999, 1.0] {
            let a = accelerations(&sys, 0.0, &[0.3], &[v]).unwrap()[0];
            let want = f / v.powi((n - 2) as i32);
            let tol = 1e-12 + n as f64 * f64::EPSILON;
            assert!(
                close(a, want, tol) && a.signum() == want.signum(),
                "n = {n}, v = {v}: {a} vs {want}"
            );
        }
    }
    // an exponent whose power overflows is an error naming it, not a wrong answer
    let sys = ExprSystem::new(&["x".to_string()], "x_dot^46342 + x_dot^2", None, &[]).unwrap();
    let e = accelerations(&sys, 0.0, &[0.0], &[2.0]).unwrap_err();
    assert!(
        e.to_string()
            .contains("the power is not finite (inf) at column 6"),
        "{e}"
    );
}

/// Non-finite values: a literal that overflows is a parse error at its column; a value
/// that overflows at the state names the operation, its column and the state; a
/// derivative that does not exist (sqrt's at 0) names the quantity; none of them is
/// called a singular mass matrix.
#[test]
fn non_finite_values_are_named() {
    let names = one_coord();
    let e = parse("x_dot^2 + 1e999", &names).unwrap_err();
    assert_eq!(
        e,
        ExprError::Parse {
            message:
                "number '1e999' is not finite in f64 (magnitudes up to 1.7976931348623157e308)"
                    .into(),
            column: 11,
        }
    );
    let long = format!("1{}", "0".repeat(400));
    let e = parse(&long, &names).unwrap_err().to_string();
    assert!(
        e.contains("'100000000000000000000000…'") && e.len() < 120,
        "{e}"
    );
    let sys = ExprSystem::new(&["x".to_string()], "x_dot^2 + exp(1000*x)", None, &[]).unwrap();
    assert!(accelerations(&sys, 0.0, &[0.0], &[1.0]).is_ok());
    let e = accelerations(&sys, 0.0, &[1.0], &[2.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "evaluation failed: in the Lagrangian: exp is not finite (inf) at column 11, at t = 0 s (x = 1, x_dot = 2)"
    );
    // L = x_dot^2 + sqrt(x_dot^2): finite value at rest, no derivative there
    let sys = ExprSystem::new(&["x".to_string()], "x_dot^2 + sqrt(x_dot^2)", None, &[]).unwrap();
    let e = accelerations(&sys, 0.0, &[0.0], &[0.0]).unwrap_err();
    let LagrangeError::NotFinite { quantity, t, .. } = &e else {
        panic!("{e:?}")
    };
    assert!(quantity.starts_with("∂") && *t == 0.0, "{e}");
    // a non-finite state is named as such
    let e = accelerations(&sys, 0.0, &[f64::NAN], &[1.0]).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("the state's x is not finite (NaN)"),
        "{e}"
    );
}

/// The final state is the last sample, at t_end whether or not it is a multiple of the
/// step, and exactly once: free motion x = v t checks every sample's value.
#[test]
fn the_last_sample_is_at_the_end() {
    let sys = ExprSystem::new(&["x".to_string()], "0.5*x_dot^2", None, &[]).unwrap();
    // (t_end, step, expected sample count: the grid before t_end, then t_end)
    for (t_end, dt, count) in [
        (0.05, 0.01, 6),
        (0.05, 0.02, 4),
        (0.3, 0.1, 4),
        (1.0, 0.3, 5),
        (0.07, 0.01, 8),
    ] {
        let settings = RunSettings {
            t_end,
            sample_dt: dt,
            integrator: Settings::default(),
        };
        let tr = simulate(&sys, &[0.0], &[2.0], settings, None).unwrap();
        assert_eq!(tr.samples.len(), count, "{t_end} / {dt}");
        assert_eq!(tr.samples.last(), Some(&tr.last));
        assert_eq!(tr.last.t, t_end);
        for (i, s) in tr.samples.iter().enumerate() {
            let want_t = if i + 1 == count { t_end } else { i as f64 * dt };
            assert!(
                (s.t - want_t).abs() < 1e-15,
                "{t_end}/{dt}: sample {i} at {}",
                s.t
            );
            assert!(close(s.q[0], 2.0 * s.t, 1e-12));
        }
    }
}
