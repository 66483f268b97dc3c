//! Parameters and their valid ranges, written once.
//!
//! Every number a caller gives the library is checked against its [`Param`]'s range (or a
//! range computed from other parameters, such as a dwell shorter than the period), and a
//! value outside it becomes a [`ParamError`] that names the parameter, the value and the
//! range. Every module's error type carries this one type, so a shell (the CLI, Python,
//! the browser) can say which of *its* inputs was wrong by matching on
//! [`ParamError::parameter`]: the CLI keeps one table from [`Param`] to its flag names and
//! writes no range of its own.
//!
//! ```
//! use cascade::param::{Param, ParamError};
//! let e: ParamError = Param::LaunchSpeed.check(-1.0).unwrap_err();
//! assert_eq!(e.parameter, Param::LaunchSpeed);
//! assert_eq!(e.to_string(), "launch speed must be in [0.000001, 100000] m/s, got -1");
//! // A shell names its own flag instead of the parameter:
//! assert_eq!(e.message_for("--speed"), "--speed must be in [0.000001, 100000] m/s, got -1");
//! assert_eq!(Param::LaunchSpeed.check(6.0), Ok(6.0));
//! ```

use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// A valid range of a parameter: an interval of the real line (or of the whole numbers),
/// with open or closed ends, and a short note on why where the bound is not obvious.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Range {
    /// The lower bound (`-inf` for none).
    pub min: f64,
    /// Whether the lower bound itself is allowed.
    pub min_inclusive: bool,
    /// The upper bound (`inf` for none; the value must still be finite).
    pub max: f64,
    /// Whether the upper bound itself is allowed.
    pub max_inclusive: bool,
    /// Whole numbers only.
    pub whole: bool,
    /// Why the range is what it is, where that is not obvious ("finite variance").
    pub note: Option<&'static str>,
}

impl Range {
    /// (min, inf): greater than `min`, and finite.
    pub const fn above(min: f64) -> Self {
        Self::new(min, false, f64::INFINITY, false)
    }

    /// [min, inf): at least `min`, and finite.
    pub const fn at_least(min: f64) -> Self {
        Self::new(min, true, f64::INFINITY, false)
    }

    /// An interval with the given ends.
    pub const fn new(min: f64, min_inclusive: bool, max: f64, max_inclusive: bool) -> Self {
        Self {
            min,
            min_inclusive,
            max,
            max_inclusive,
            whole: false,
            note: None,
        }
    }

    /// The same range for whole numbers.
    pub const fn whole(mut self) -> Self {
        self.whole = true;
        self
    }

    /// The same range with a note on why.
    pub const fn because(mut self, note: &'static str) -> Self {
        self.note = Some(note);
        self
    }

    /// Whether `v` lies in the range (finite, within the bounds, whole if required).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.min_inclusive {
                v >= self.min
            } else {
                v > self.min
            })
            && (if self.max_inclusive {
                v <= self.max
            } else {
                v < self.max
            })
            && (!self.whole || v.fract() == 0.0)
    }

    /// The range in words with `unit` after its numbers ("> 0 m/s and finite",
    /// "in (0, 90] degrees", "a whole number >= 1").
    pub fn describe(&self, unit: &str) -> String {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        let note = self.note.map(|n| format!(" ({n})")).unwrap_or_default();
        if self.max.is_infinite() && self.min.is_finite() {
            let op = if self.min_inclusive { ">=" } else { ">" };
            if self.whole {
                format!("a whole number {op} {}{unit}{note}", self.min)
            } else {
                format!("{op} {}{unit}{note} and finite", self.min)
            }
        } else if self.min.is_infinite() && self.max.is_finite() {
            let op = if self.max_inclusive { "<=" } else { "<" };
            format!("{op} {}{unit}{note} and finite", self.max)
        } else if self.min.is_infinite() {
            format!("finite{unit}{note}")
        } else {
            format!(
                "in {}{}, {}{}{unit}{note}",
                if self.min_inclusive { '[' } else { '(' },
                self.min,
                self.max,
                if self.max_inclusive { ']' } else { ')' },
            )
        }
    }
}

macro_rules! params {
    ($($(#[$doc:meta])* $v:ident => $name:literal, $unit:literal, $range:expr;)*) => {
        /// A parameter the library checks: its name, its unit (as the caller gives it) and
        /// its valid range are here and nowhere else.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
        #[serde(rename_all = "snake_case")]
        #[non_exhaustive]
        pub enum Param {
            $($(#[$doc])* $v,)*
        }

        impl Param {
            /// Every parameter, for tables that must cover them all.
            pub const ALL: &'static [Param] = &[$(Param::$v,)*];

            /// The parameter's name in words ("launch speed").
            pub const fn name(self) -> &'static str {
                match self { $(Param::$v => $name,)* }
            }

            /// The unit its values are given and reported in ("m/s"; "" for a pure number).
            pub const fn unit(self) -> &'static str {
                match self { $(Param::$v => $unit,)* }
            }

            /// Its valid range where it does not depend on other parameters.
            pub const fn range(self) -> Range {
                match self { $(Param::$v => $range,)* }
            }
        }
    };
}

params! {
    /// Gravitational acceleration g. From a 10 m asteroid (about 5e-6 m/s²) to 36 times
    /// the Sun's surface gravity (274 m/s²): low gravity stays allowed for throws in space,
    /// and every flight quantity (u0/g, u0²/g) stays finite.
    Gravity => "gravity", "m/s²", Range::new(1e-6, true, 1e4, true);
    /// Launch speed u0. A micrometre per second (slower than any throw) to 100 km/s (far
    /// beyond any throw, beyond the Sun's escape speed at Earth's orbit, still far from
    /// relativistic): u0²/g stays finite for every gravity.
    LaunchSpeed => "launch speed", "m/s", Range::new(1e-6, true, 1e5, true);
    /// Launch angle θ above the horizontal. The lower bound (a micro-degree) keeps
    /// u0 sin θ a normal number, so the flight time is > 0 for every speed.
    LaunchAngle => "launch angle", "degrees", Range::new(1e-6, true, 90.0, true);
    /// Launch elevation θ above the horizontal for a throw in space: negative is thrown
    /// downward; straight down (-90°) is excluded, straight up (90°) allowed.
    Elevation => "launch elevation", "degrees", Range::new(-90.0, false, 90.0, true);
    /// Launch azimuth φ in the horizontal plane, from +x toward +z.
    Azimuth => "launch azimuth", "degrees", Range::new(-360.0, true, 360.0, true);
    /// Catch height relative to the release point (any sign). A thousand kilometres:
    /// far beyond any throw, and every flight to it stays finite.
    CatchHeight => "catch height", "m", Range::new(-1e6, true, 1e6, true);
    /// A coordinate of a point in space (release, catch, target), m.
    Position => "position coordinate", "m", Range::new(-1e6, true, 1e6, true);
    /// A component of a constant wind. A kilometre per second: ten times the strongest
    /// gust ever measured, and the air-relative speed stays within the launch speed's range.
    Wind => "wind component", "m/s", Range::new(-1e3, true, 1e3, true);
    /// Horizontal launch velocity u0 cos θ.
    HorizontalVelocity => "horizontal launch velocity", "m/s", Range::at_least(0.0);
    /// Vertical launch velocity u0 sin θ.
    VerticalVelocity => "vertical launch velocity", "m/s", Range::above(0.0);
    /// Shifted time τ since release.
    ShiftedTime => "shifted time τ", "s", Range::at_least(0.0);
    /// Linear drag rate λ. Up to 1e6 1/s: Stokes drag 6πμr/m of a micrometre dust grain
    /// in air is about 1e5 1/s.
    LinearDrag => "linear drag rate λ", "1/s", Range::new(0.0, true, 1e6, true);
    /// Quadratic drag rate b = ρ C_d A/(2m). Up to 1e4 1/m: a micrometre grain in Venus's
    /// air (65 kg/m³) has about 1e4; a juggling ball in air 0.01.
    QuadraticDrag => "quadratic drag rate b", "1/m", Range::new(0.0, true, 1e4, true);
    /// A ball's constant drag coefficient C_d. Up to 100: bluff shapes have about 2, and
    /// the large C_d of slow, creeping flow belongs to the Reynolds-dependent law.
    DragCoefficient => "drag coefficient C_d", "", Range::new(0.0, true, 100.0, true);
    /// A ball's mass: a microgram to a tonne.
    BallMass => "ball mass", "kg", Range::new(1e-9, true, 1e3, true);
    /// A ball's radius: a micrometre to 10 m.
    BallRadius => "ball radius", "m", Range::new(1e-6, true, 10.0, true);
    /// Air density ρ: from a near-vacuum (1e-9 kg/m³, the thermosphere at 300 km) to
    /// water (1000 kg/m³); Venus's surface air is 65.
    AirDensity => "air density ρ", "kg/m³", Range::new(1e-9, true, 1e3, true);
    /// Air dynamic viscosity μ: from rarefied gases (1e-7 Pa·s) to 1e3 Pa·s (honey is
    /// about 10).
    AirViscosity => "air viscosity μ", "Pa·s", Range::new(1e-7, true, 1e3, true);
    /// Number of balls n.
    Balls => "number of balls", "", Range::at_least(1.0).whole();
    /// Rhythm period T = n·beat.
    Period => "period", "s", Range::above(0.0);
    /// Beat Δt = T/n.
    Beat => "beat", "s", Range::above(0.0);
    /// Dwell D: the time a ball rests in a hand (its upper bound depends on the rhythm).
    Dwell => "dwell", "s", Range::at_least(0.0);
    /// Dwell ratio r = D/(D + V).
    DwellRatio => "dwell ratio", "", Range::new(0.0, true, 1.0, false);
    /// A target flight time.
    FlightTime => "flight time", "s", Range::above(0.0);
    /// The horizontal distance from the throw to the catch.
    CatchDistance => "catch distance", "m", Range::at_least(0.0);
    /// Distance between the hands' throw points.
    HandSeparation => "hand separation", "m", Range::new(0.0, true, 10.0, true);
    /// How far outside its throw point a hand catches.
    CatchOffset => "catch offset", "m", Range::new(0.0, true, 10.0, true);
    /// Distance between two passing jugglers (the diameter of the circle several stand
    /// on, facing its centre).
    PassingDistance => "passing distance", "m", Range::new(0.0, false, 50.0, true);
    /// A passing juggler's position (x or z), set by hand.
    JugglerPosition => "juggler position", "m", Range::new(-1e3, true, 1e3, true);
    /// The direction a passing juggler faces, from +x toward +z.
    JugglerFacing => "juggler facing", "degrees", Range::new(-360.0, true, 360.0, true);
    /// Height of the floor bounced throws meet, relative to the throw points.
    FloorHeight => "floor height", "m", Range::new(-1e3, true, 0.0, false);
    /// Coefficient of restitution of a bounce: the vertical speed kept.
    Restitution => "coefficient of restitution", "", Range::new(0.0, false, 1.0, true);
    /// Motor noise: σ of the release time.
    SigmaTime => "σ of the release time", "s", Range::at_least(0.0);
    /// Motor noise: σ of the launch speed.
    SigmaSpeed => "σ of the launch speed", "m/s", Range::at_least(0.0);
    /// Motor noise: σ of the launch angle.
    SigmaAngle => "σ of the launch angle", "degrees", Range::new(0.0, true, 360.0, true);
    /// Correlation ρ of speed and angle errors.
    SpeedAngleCorrelation => "speed-angle correlation", "", Range::new(-1.0, false, 1.0, false);
    /// Degrees of freedom ν of Student-t errors.
    StudentTNu => "Student-t degrees of freedom ν", "", Range::above(2.0).because("finite variance");
    /// Corrected fraction c of the last catch timing error.
    TimingCorrection => "timing correction", "", Range::new(0.0, true, 2.0, false);
    /// Radius around the planned catch point that a hand can reach.
    ReachRadius => "reach radius", "m", Range::above(0.0);
    /// Least fraction of its nominal vacant time and dwell a hand needs.
    MinPhaseFraction => "minimal phase fraction", "", Range::new(0.0, true, 1.0, false);
    /// Monte Carlo trials K.
    Trials => "number of trials", "", Range::at_least(1.0).whole();
    /// Throws per Monte Carlo trial N.
    Throws => "throws per trial", "", Range::new(1.0, true, 1e6, true).whole().because("a count is kept per throw");
    /// Worker threads.
    Threads => "number of threads", "", Range::new(1.0, true, 4096.0, true).whole();
    /// Relative tolerance of a numerical method.
    RelativeTolerance => "relative tolerance", "", Range::new(1e-15, true, 1e-2, true);
    /// Absolute tolerance of a numerical method (0 would leave a component that stays
    /// 0 without an error scale).
    AbsoluteTolerance => "absolute tolerance", "", Range::new(1e-15, true, 1e-2, true);
    /// Largest step of an integrator.
    MaxStep => "largest step", "s", Range::new(0.0, false, f64::INFINITY, true);
    /// Most steps (accepted and rejected) an integration may take.
    MaxSteps => "most integrator steps", "", Range::at_least(1.0).whole();
    /// First trial step of an integrator.
    FirstStep => "first step", "s", Range::above(0.0);
    /// Target relative error of each integral of the hodograph quadrature.
    HodographTolerance => "hodograph tolerance", "", Range::new(1e-16, true, 1e-6, true);
    /// Number of generalized coordinates of a Lagrangian system.
    Coordinates => "number of coordinates", "", Range::new(1.0, true, 256.0, true).whole();
    /// Integration end time.
    EndTime => "end time", "s", Range::above(0.0);
    /// Sample spacing of a trajectory or schedule.
    SampleStep => "sample step", "s", Range::above(0.0);
    /// Number of rhythm cycles to sample.
    Cycles => "cycles", "", Range::new(0.0, false, 1e6, true);
    /// Number of hand periods in a robot's throw table: whole, and bounded so that a
    /// table's rows (streamed) end in minutes.
    TableCycles => "hand periods of a throw table", "", Range::new(1.0, true, 1e6, true).whole();
    /// Number of hand periods to simulate.
    Periods => "periods", "", Range::new(0.0, false, 1e5, true);
    /// Depth of the scoop a hand carries a ball through.
    ScoopDepth => "scoop depth", "m", Range::new(0.0, true, 10.0, true);
    /// Length of a simulated time window.
    Duration => "duration", "s", Range::above(0.0);
    /// How far a hand's throw and catch points sit in front of (+z) or behind (-z) the
    /// plane of the paper's planar pattern (z = 0): within the hands' reach, as the
    /// separation and catch offset are.
    DepthOffset => "depth offset", "m", Range::new(-10.0, true, 10.0, true);
    /// Motor noise: σ of the launch azimuth (the horizontal direction of the throw).
    SigmaAzimuth => "σ of the launch azimuth", "degrees", Range::new(0.0, true, 360.0, true);
}

/// The beat of a juggled pattern (`pattern::juggle::Timing`), narrower than
/// [`Param::Beat`]'s: with at most 35 beats per throw and [`Param::Gravity`]'s range,
/// every launch, apex and path of the pattern is finite (a launch faster than
/// [`Param::LaunchSpeed`] allows is refused by the design, naming the flags).
pub const PATTERN_BEAT: Range = Range::new(1e-3, true, 10.0, true).because("a juggled pattern");
/// The shortest flight of a juggled pattern's throw, s: it bounds the dwell, and the
/// launch speed by the hands' distance over it.
pub const PATTERN_MIN_FLIGHT_S: f64 = 1e-3;

impl Param {
    /// `v` if it lies in this parameter's range, else the error naming it.
    pub fn check(self, v: f64) -> Result<f64, ParamError> {
        self.check_in(v, self.range())
    }

    /// `v` if it lies in `range` (a range computed from other parameters), else the error.
    pub fn check_in(self, v: f64, range: Range) -> Result<f64, ParamError> {
        if range.contains(v) {
            Ok(v)
        } else {
            Err(ParamError {
                parameter: self,
                value: v,
                range,
            })
        }
    }
}

impl Param {
    /// A whole-number count (balls, trials) given as a signed integer: `v` as `u32` if
    /// it lies in this parameter's range and fits, else the error naming it.
    pub fn check_count(self, v: i64) -> Result<u32, ParamError> {
        match u32::try_from(v) {
            Ok(n) if self.range().contains(v as f64) => Ok(n),
            _ => Err(ParamError {
                parameter: self,
                value: v as f64,
                range: self.range(),
            }),
        }
    }
}

impl Param {
    /// A whole-number count (trials, throws, threads) given as a wide signed integer
    /// (so that -1 or 2^64 reach the range check): `v` as `u64` if it lies in this
    /// parameter's range, else the error naming it.
    pub fn check_whole(self, v: i128) -> Result<u64, ParamError> {
        match u64::try_from(v) {
            Ok(n) if self.range().contains(n as f64) => Ok(n),
            _ => Err(ParamError {
                parameter: self,
                value: v as f64,
                range: self.range(),
            }),
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A value outside its parameter's valid range.
#[derive(Clone, Copy, Debug, PartialEq, Error, Serialize)]
#[error("{}", self.message_for(self.parameter.name()))]
pub struct ParamError {
    /// Which parameter.
    pub parameter: Param,
    /// The value given, in the parameter's unit.
    pub value: f64,
    /// The range it had to lie in.
    pub range: Range,
}

impl ParamError {
    /// The message with `name` (a flag, a column, a keyword argument) standing for the
    /// parameter: "`name` must be `range`, got `value`".
    pub fn message_for(&self, name: &str) -> String {
        format!(
            "{name} must be {}, got {}",
            self.range.describe(self.parameter.unit()),
            short_number(self.value)
        )
    }
}

/// A count that may be huge or infinite, in words ("12", "about 3.2e14", "more than
/// 1e308"): how the limits' errors say what was asked for.
pub(crate) fn count_text(x: f64) -> String {
    if !x.is_finite() {
        "more than 1e308".into()
    } else if x < 1e15 {
        format!("{}", x.floor())
    } else {
        format!("about {x:.1e}")
    }
}

/// `v` as the shortest round-trip decimal, in exponent form when plain digits would be
/// long (1e308 is "1e308", not 309 digits).
pub fn short_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `v` rounded to `digits` significant digits (1 to 17), written as [`short_number`]
/// writes it: for a computed quantity in a message, where all 17 digits are noise.
pub fn rounded_number(v: f64, digits: usize) -> String {
    let d = digits.clamp(1, 17);
    let r = format!("{v:.*e}", d - 1).parse::<f64>().unwrap_or(v);
    short_number(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 7 significant digits of the values of an aim's messages; specials untouched.
    #[test]
    fn rounded_numbers() {
        assert_eq!(rounded_number(1_333_337.010_827_189_8, 7), "1333337");
        assert_eq!(rounded_number(11_086.286_083_450_03, 7), "11086.29");
        assert_eq!(rounded_number(8.770_856_848_890_986e6, 7), "8770857");
        assert_eq!(rounded_number(1.234_567_89e-9, 3), "1.23e-9");
        assert_eq!(rounded_number(f64::INFINITY, 7), "inf");
        assert_eq!(rounded_number(f64::NAN, 7), "NaN");
        assert_eq!(rounded_number(0.0, 7), "0");
    }

    /// The words of every kind of range, as the command line has always printed them.
    #[test]
    fn ranges_in_words() {
        let cases = [
            (Param::Gravity.range(), "m/s²", "in [0.000001, 10000] m/s²"),
            (Param::QuadraticDrag.range(), "1/m", "in [0, 10000] 1/m"),
            (Param::DragCoefficient.range(), "", "in [0, 100]"),
            (
                Param::LaunchAngle.range(),
                "degrees",
                "in [0.000001, 90] degrees",
            ),
            (Param::FlightTime.range(), "s", "> 0 s and finite"),
            (Param::Balls.range(), "", "a whole number >= 1"),
            (Param::Threads.range(), "", "in [1, 4096]"),
            (Param::SpeedAngleCorrelation.range(), "", "in (-1, 1)"),
            (
                Param::StudentTNu.range(),
                "",
                "> 2 (finite variance) and finite",
            ),
            (
                Range::new(0.0, true, 0.6, false).because("shorter than the period"),
                "s",
                "in [0, 0.6) s (shorter than the period)",
            ),
        ];
        for (r, unit, words) in cases {
            assert_eq!(r.describe(unit), words);
        }
    }

    /// Membership: open and closed ends, non-finite values, whole numbers.
    #[test]
    fn contains_respects_ends_and_finiteness() {
        let a = Param::LaunchAngle.range();
        assert!(!a.contains(0.0) && a.contains(90.0) && !a.contains(90.000001));
        assert!(!a.contains(1e-7) && a.contains(1e-6));
        assert!(!Param::LaunchSpeed.range().contains(f64::INFINITY));
        assert!(!Param::LaunchSpeed.range().contains(f64::NAN));
        assert!(!Param::Balls.range().contains(2.5) && Param::Balls.range().contains(3.0));
        assert_eq!(
            Param::Dwell.check(-0.1).unwrap_err().to_string(),
            "dwell must be >= 0 s and finite, got -0.1"
        );
    }

    /// Every parameter has a name, and its range admits some value (no empty ranges).
    #[test]
    fn every_parameter_is_named_and_satisfiable() {
        for p in Param::ALL {
            assert!(!p.name().is_empty());
            let r = p.range();
            let probe = if r.min.is_finite() { r.min + 1e-3 } else { 0.0 };
            assert!(
                r.contains(probe) || r.contains(r.min) || r.contains(r.max),
                "{p:?}"
            );
        }
    }
}
