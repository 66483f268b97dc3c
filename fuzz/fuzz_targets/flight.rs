#![no_main]
//! The flight models on arbitrary f64 (issue 11, item 3): every model (ideal, linear,
//! quadratic by the hodograph and by the integrator, a ball of constant C_d and one with
//! Morrison's C_d(Re)) and the inverse problems (speed for a flight time, launch for a
//! time and a catch distance) either refuse the input with a typed error or give finite,
//! physically sane results, and a designed launch re-flies to its target.
//! In space, the flight to a catch height at any elevation, azimuth and wind is refused or
//! consistent with the model's state and with the aim back to its catch point. The properties
//! are the proptest ones (`crates/cascade/tests/common/flight_props.rs`).
use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/flight_props.rs"]
mod flight_props;
use flight_props::{check_case, check_space_case, log_in, Case, SpaceCase};

/// A number: as given (any f64), or a fraction mapped log-uniformly into [lo, hi] so that
/// most inputs reach the numerics inside the ranges.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Num {
    Raw(f64),
    In(f64),
}

impl Num {
    fn get(self, lo: f64, hi: f64) -> f64 {
        match self {
            Num::Raw(v) => v,
            Num::In(f) => log_in(f, lo, hi),
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    kind: u8,
    gravity: Num,
    drag: Num,
    ball: [Num; 4],
    speed: Num,
    angle_deg: Num,
    flight_time: Num,
    distance: Num,
    design: bool,
    /// In space (issue 12): elevation, azimuth, catch height, wind.
    space: Option<(f64, f64, f64, [f64; 3])>,
}

fuzz_target!(|i: Input| {
    let drag_hi = [1.0, 1e6, 1e4, 1e4, 100.0, 1.0][(i.kind % 6) as usize];
    let c = Case {
        kind: i.kind,
        gravity: i.gravity.get(1e-6, 1e4),
        drag: i.drag.get(1e-9, drag_hi),
        ball: [
            i.ball[0].get(1e-9, 1e3),
            i.ball[1].get(1e-6, 10.0),
            i.ball[2].get(1e-9, 1e3),
            i.ball[3].get(1e-7, 1e3),
        ],
        speed: i.speed.get(1e-6, 1e5),
        angle_deg: i.angle_deg.get(1e-6, 90.0),
        flight_time: i.flight_time.get(1e-6, 1e6),
        distance: i.distance.get(1e-6, 1e6),
    };
    if let Err(e) = check_case(&c, i.design) {
        panic!("{e}");
    }
    if let Some((elevation_deg, azimuth_deg, catch_height_m, wind_m_s)) = i.space {
        let s = SpaceCase {
            case: c,
            elevation_deg,
            azimuth_deg,
            catch_height_m,
            wind_m_s,
        };
        if let Err(e) = check_space_case(&s) {
            panic!("{e}");
        }
    }
});
