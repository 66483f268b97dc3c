//! Patterns flown with physics: Shannon's theorem for uniform patterns, launches that
//! re-fly to their catch points, the collision check, the paper's cascade ("3" with no
//! dwell) equal to the rhythm schedule, any flight model through the trait, the report
//! and its trajectory CSV, and parameter errors.

mod common;
use cascade::flight::{
    Air, Ball, BallDrag, FlightModel, Ideal, Launch, LinearDrag, Model, QuadraticDrag,
};
use cascade::param::Param;
use cascade::pattern::juggle::{Dwell, Hands, Juggle, JuggleError, Timing};
use cascade::pattern::report::DEFAULT_BALL_RADIUS_M;
use cascade::pattern::siteswap::ValidSiteswap;
use cascade::rhythm::{Cascade, Rhythm};
use common::OwnModel;

const G: f64 = 9.80665;

fn quad() -> Model {
    Model::Quadratic(QuadraticDrag::new(G, 0.0078).unwrap())
}

/// Shannon: (F + D)·H = (V + D)·N for uniform patterns, any dwell ratio (both sides are
/// 2·N·b exactly; rounding only).
#[test]
fn shannon_holds_for_uniform_patterns() {
    for n in [1u32, 3, 5, 7, 9] {
        for r in [0.0, 0.3, 0.5, 0.65, 0.8] {
            let t = Timing::new(0.22, Dwell::Ratio(r)).unwrap();
            let (l, rr) = t.shannon(n);
            assert!(
                (l - rr).abs() < 1e-14 * rr.max(1.0),
                "n={n} r={r}: {l} vs {rr}"
            );
            assert!((t.dwell_s() - 2.0 * r * 0.22).abs() < 1e-16);
            assert!((t.dwell_s() + t.vacant_s() - 0.44).abs() < 1e-15);
        }
    }
    // Juggling Lab's default dwell of 1.3 beats is r = 0.65
    let t = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
    assert!((t.dwell_s() - 1.3 * 0.25).abs() < 1e-15);
}

/// Every throw's launch re-flies (with the same model) to its catch point in its flight
/// time, to 1e-9: ideal, linear and quadratic drag, vanilla, multiplex and sync.
#[test]
fn launches_refly_to_their_catch_points() {
    let models = [
        Model::Ideal(Ideal::new(G).unwrap()),
        Model::Linear(LinearDrag::new(G, 0.05).unwrap()),
        quad(),
    ];
    for model in models {
        for (p, r) in [
            ("3", 0.65),
            ("531", 0.3),
            ("[43]23", 0.3),
            ("(4,2x)*", 0.5),
            ("b97531", 0.2),
            ("744", 0.6),
        ] {
            let j = Juggle::new(
                ValidSiteswap::parse(p).unwrap(),
                Timing::new(0.25, Dwell::Ratio(r)).unwrap(),
                Hands::default(),
                model,
            )
            .unwrap();
            for plan in j.plans().iter().filter(|p| p.value > 0) {
                let l: Launch = *j.launch_of(plan).unwrap().planar();
                let f = model.flight(&l).unwrap();
                assert!(
                    (f.flight_time_s / plan.flight_time_s - 1.0).abs() < 1e-9,
                    "{p} {}",
                    plan.label
                );
                assert!(
                    (f.range_m - plan.distance_m.abs()).abs()
                        < 1e-9 * (1.0 + plan.distance_m.abs()),
                    "{p} {}",
                    plan.label
                );
                let expect = plan.value as f64 * 0.25 - j.timing().dwell_s();
                assert!((plan.flight_time_s - expect).abs() < 1e-15);
            }
        }
    }
}

/// Two balls of one multiplex thrown with the same launch collide at once; a standard
/// 3-ball cascade keeps every pair of balls more than a beanbag's diameter apart.
#[test]
fn collision_check() {
    let t = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
    let j = Juggle::new(
        ValidSiteswap::parse("[33]").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap();
    let c = j.simulate(2.0, 0.01).unwrap().closest_approach().unwrap();
    assert!(c.distance_m < 1e-12, "{c:?}");
    let t = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap();
    let c = j.simulate(3.0, 0.01).unwrap().closest_approach().unwrap();
    assert!(c.distance_m > 0.065, "{c:?}");
}

/// Every ball is somewhere at every sample, and the number of balls is the siteswap's.
#[test]
fn simulation_keeps_every_ball() {
    for (p, n) in [
        ("3", 3usize),
        ("531", 3),
        ("(4,4)", 4),
        ("[43]23", 4),
        ("51", 3),
    ] {
        let t = Timing::new(0.25, Dwell::Ratio(0.3)).unwrap();
        let j = Juggle::new(
            ValidSiteswap::parse(p).unwrap(),
            t,
            Hands::default(),
            quad(),
        )
        .unwrap();
        let s = j.simulate(2.0, 0.05).unwrap().samples();
        for k in 0..=40 {
            let at: Vec<_> = s
                .iter()
                .filter(|x| (x.t_s - k as f64 * 0.05).abs() < 1e-9)
                .collect();
            assert_eq!(at.len(), n, "{p} at sample {k}");
        }
    }
}

/// The paper's cascade: siteswap "3" with no dwell, and hands that throw and catch at the
/// same two points R apart, is exactly `Cascade` (the rhythm schedule) shifted by -R/2.
#[test]
fn pattern_3_without_dwell_equals_the_schedule() {
    let beat = 0.3;
    let model = quad();
    let hands = Hands::builder()
        .separation_m(0.4)
        .catch_offset_m(0.0)
        .build()
        .unwrap();
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        Timing::new(beat, Dwell::Seconds(0.0)).unwrap(),
        hands,
        model,
    )
    .unwrap();
    let plan = &j.plans()[0];
    assert!((plan.flight_time_s - 3.0 * beat).abs() < 1e-15);
    let launch = *j.launch_of(plan).unwrap().planar();
    let cascade = Cascade::new(Rhythm::from_beat(3, beat, 0.0).unwrap(), model, launch).unwrap();
    assert!((cascade.flight().range_m - 0.4).abs() < 1e-9);
    let sim = j.simulate(2.0, 0.05).unwrap().samples();
    // the schedule starts empty at t = 0; from one flight time on it is in steady state.
    // Sample between beats: at a beat the landing and the new throw are one ball here
    // (no dwell) but two entries in the schedule.
    for k in 10..19 {
        let t = k as f64 * 0.1 + 0.05;
        let mut a: Vec<(f64, f64)> = sim
            .iter()
            .filter(|s| (s.t_s - t).abs() < 1e-9)
            .map(|s| (s.x_m, s.y_m))
            .collect();
        let mut b: Vec<(f64, f64)> = cascade
            .balls_in_flight(t)
            .unwrap()
            .iter()
            .map(|s| (s.x_m - 0.2, s.y_m))
            .collect();
        a.sort_by(|p, q| p.partial_cmp(q).unwrap());
        b.sort_by(|p, q| p.partial_cmp(q).unwrap());
        assert_eq!(a.len(), b.len(), "t = {t}");
        for (p, q) in a.iter().zip(&b) {
            // Hermite table vs direct integration: 1e-9 m
            assert!(
                (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9,
                "t = {t}: {p:?} vs {q:?}"
            );
        }
    }
}

/// Every bad value is a parameter error naming its parameter (and the range computed
/// from the beat for a dwell in seconds: [0, 2b)), and a dwell as long as a throw's whole
/// span is rejected by the plan: a 1 lasts 1·b = 0.25 s, the dwell is 2·0.65·0.25 =
/// 0.325 s, so F = -0.075 s.
#[test]
fn bad_parameters_are_errors() {
    let param = |e: cascade::param::ParamError| e.parameter;
    assert_eq!(
        param(Timing::new(0.0, Dwell::Ratio(0.5)).unwrap_err()),
        Param::Beat
    );
    assert_eq!(
        param(Timing::new(0.25, Dwell::Ratio(1.0)).unwrap_err()),
        Param::DwellRatio
    );
    let e = Timing::new(0.25, Dwell::Seconds(0.5)).unwrap_err();
    assert_eq!((e.parameter, e.range.max), (Param::Dwell, 0.5));
    assert_eq!(
        e.to_string(),
        "dwell must be in [0, 0.5) s (2 beats), got 0.5"
    );
    assert_eq!(
        param(Hands::builder().separation_m(f64::NAN).build().unwrap_err()),
        Param::HandSeparation
    );
    assert_eq!(
        param(Hands::builder().catch_offset_m(-0.1).build().unwrap_err()),
        Param::CatchOffset
    );
    assert_eq!(
        param(Hands::builder().scoop_depth_m(-1.0).build().unwrap_err()),
        Param::ScoopDepth
    );
    let t = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
    let e = Juggle::new(
        ValidSiteswap::parse("531").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap_err();
    // the 1 of 531 flies 0.25 - 2·0.65·0.25 < 0 s: the dwell ratio, as given, must keep
    // it in the air at least 1 ms, r ≤ (0.25 - 0.001)/(2·0.25) = 0.498
    match e {
        JuggleError::Param(p) => {
            assert_eq!((p.parameter, p.value), (Param::DwellRatio, 0.65));
            assert!((p.range.max - 0.498).abs() < 1e-15, "{}", p.range.max);
        }
        e => panic!("{e}"),
    }
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap();
    let e = j.simulate(0.0, 0.01).unwrap_err();
    assert!(matches!(e, JuggleError::Param(p) if p.parameter == Param::Duration));
    let e = j.report().sample_step_s(-1.0).run().unwrap_err();
    assert!(matches!(e, JuggleError::Param(p) if p.parameter == Param::SampleStep));
    let e = j.report().periods(0.0).run().unwrap_err();
    assert!(matches!(e, JuggleError::Param(p) if p.parameter == Param::Periods));
    let e = j.report().ball_radius_m(0.0).run().unwrap_err();
    assert!(matches!(e, JuggleError::Param(p) if p.parameter == Param::BallRadius));
    // 5000 periods of one hand period (2 beats of 0.25 s) = 2500 s at 1e-4 s: 2.5e7
    // times × 3 balls, more than 1e7 ball positions
    let e = j
        .report()
        .periods(5000.0)
        .sample_step_s(1e-4)
        .run()
        .unwrap_err();
    assert!(matches!(e, JuggleError::TooManySamples { .. }), "{e}");
    // 1e5 periods of 2 flights each, 3 balls: 6e5 flights × balls for the collision
    // check, more than 5e4; --periods may go up to 5e4 / (2·3)
    let e = j.report().periods(1e5).run().unwrap_err();
    match e {
        JuggleError::Param(p) => {
            assert_eq!((p.parameter, p.value), (Param::Periods, 1e5));
            assert!((p.range.max - 5e4 / 6.0).abs() < 1e-9, "{}", p.range.max);
        }
        e => panic!("{e}"),
    }
}

/// `Juggle<M>` with a model of one's own plans exactly what `Juggle<Model>` plans with
/// the built-in model it wraps (the same trait calls, so the same bits), and the report
/// checks collisions with that model's ball radius unless told otherwise.
#[test]
fn any_flight_model_flies_a_pattern() {
    let ideal = Ideal::new(G).unwrap();
    let timing = Timing::new(0.25, Dwell::Ratio(0.3)).unwrap();
    let ss = ValidSiteswap::parse("531").unwrap();
    let own = Juggle::new(ss.clone(), timing, Hands::default(), OwnModel(ideal, 0.05)).unwrap();
    let built_in: Juggle = Juggle::new(ss, timing, Hands::default(), Model::Ideal(ideal)).unwrap();
    assert_eq!(own.plans(), built_in.plans());
    let r = own.report().run().unwrap();
    assert_eq!((r.model, r.collision.ball_radius_m), ("own", 0.05));
    let r = own.report().ball_radius_m(0.01).run().unwrap();
    assert_eq!(r.collision.ball_radius_m, 0.01);
    // a model without a ball: the default radius
    assert_eq!(
        built_in.report().run().unwrap().collision.ball_radius_m,
        DEFAULT_BALL_RADIUS_M
    );
}

/// The report of "3" with a stage ball at b = 0.25 s, r = 0.65 (D = 0.325 s): Shannon
/// applies and both sides are 2·N·b = 1.5 s; the uniform throw flies 3b - D = 0.425 s;
/// the collision check uses the stage ball's 48.5 mm radius. Two balls of one multiplex
/// thrown alike coincide, so "[33]" touches whatever the radius.
#[test]
fn report_of_a_cascade() {
    let stage = Model::Ball(BallDrag::new(G, Ball::STAGE_BALL, Air::AT_20C).unwrap());
    let t = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        t,
        Hands::default(),
        stage,
    )
    .unwrap();
    let r = j.report().run().unwrap();
    assert!(r.shannon.uniform && r.shannon.holds);
    assert!((r.shannon.lhs_f_plus_d_times_h - 1.5).abs() < 1e-15);
    assert!((r.shannon.rhs_v_plus_d_times_n - 1.5).abs() < 1e-15);
    assert!((r.timing.flight_time_uniform_s - 0.425).abs() < 1e-15);
    assert_eq!(r.collision.ball_radius_m, 0.0485);
    assert_eq!(r.analysis, ValidSiteswap::parse("3").unwrap().analysis());
    let j = Juggle::new(
        ValidSiteswap::parse("[33]").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap();
    let r = j.report().ball_radius_m(1e-6).run().unwrap();
    assert!(r.collision.touching, "{:?}", r.collision);
    assert!(!r.shannon.uniform && r.shannon.holds);
}

/// The trajectory CSV: its header, every ball at every sample time (2 hand periods of
/// "3" = 4 beats = 1 s, every 0.05 s: 21 times × 3 balls), numbers that read back to the
/// simulation's own bits (shortest round-trip form), and at t = 0 a ball just thrown
/// from hand 0's throw point (-w/2 = -0.15 m, y = 0, z = 0 in the paper's plane).
#[test]
fn trajectory_csv() {
    let t = Timing::new(0.25, Dwell::Ratio(0.5)).unwrap();
    let j = Juggle::new(
        ValidSiteswap::parse("3").unwrap(),
        t,
        Hands::default(),
        quad(),
    )
    .unwrap();
    let r = j.report().periods(2.0).sample_step_s(0.05).run().unwrap();
    let mut out = Vec::new();
    r.write_trajectory_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,ball,x_m,y_m,z_m,state"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let samples = r.simulation().samples();
    assert_eq!(rows.len(), 21 * 3);
    assert_eq!(samples.len(), rows.len());
    for (row, s) in rows.iter().zip(&samples) {
        let num = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(
            (num(0), num(2), num(3), num(4)),
            (s.t_s, s.x_m, s.y_m, s.z_m),
            "{row:?}"
        );
        assert_eq!(row[1].parse::<u32>().unwrap(), s.ball);
        assert_eq!(row[5], if s.in_flight { "in_flight" } else { "in_hand" });
    }
    assert!(
        rows.iter().any(|r| r[0] == "0.0"
            && r[2] == "-0.15"
            && r[3] == "0.0"
            && r[4] == "0.0"
            && r[5] == "in_flight"),
        "{text}"
    );
}

/// Early 1s (issue 16, Juggling Lab's convention): with b = 0.3 s and r = 0.6 (D = 0.36 s)
/// the 1 of "51" would fly b - D < 0 and is refused; thrown early it leaves D - b/2 =
/// 0.21 s before its beat and flies b/2 = 0.15 s, caught where it always was (at the next
/// beat's throw minus the dwell); the simulation's ball is in flight from the early
/// release to that catch. The 5 keeps its beat. Off by default.
#[test]
fn early_ones_fly_half_a_beat() {
    let ss = || ValidSiteswap::parse("51").unwrap();
    let t = Timing::new(0.3, Dwell::Ratio(0.6)).unwrap();
    assert!(Juggle::new(
        ss(),
        t,
        Hands::default(),
        Model::Ideal(Ideal::new(G).unwrap())
    )
    .is_err());
    let t = t.with_early_ones(true);
    assert!((t.flight_time_s(1) - 0.15).abs() < 1e-15);
    assert!((t.release_lead_s(1) - 0.21).abs() < 1e-15);
    assert_eq!(t.release_lead_s(5), 0.0);
    assert!((t.flight_time_s(5) - (1.5 - 0.36)).abs() < 1e-15);
    let j = Juggle::new(
        ss(),
        t,
        Hands::default(),
        Model::Ideal(Ideal::new(G).unwrap()),
    )
    .unwrap();
    let one = j.plans().iter().find(|p| p.value == 1).unwrap();
    assert!((one.flight_time_s - 0.15).abs() < 1e-15);
    // the 1 of beat 1 leaves at 0.3 - 0.21 = 0.09 s: in flight just after, held just before
    let r = j.report().periods(2.0).sample_step_s(0.01).run().unwrap();
    let mut csv = Vec::new();
    r.write_trajectory_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let flying_at = |t: f64| {
        rows.iter()
            .filter(|r| (r[0].parse::<f64>().unwrap() - t).abs() < 1e-9 && r[5] == "in_flight")
            .count()
    };
    // the early 1 leaves at 0.09 s: one more ball aloft at 0.10 s than at 0.08 s (the 5s
    // thrown at beats 0 and -2 fly through both instants)
    assert_eq!(flying_at(0.1), flying_at(0.08) + 1, "{}", &text[..400]);
}
