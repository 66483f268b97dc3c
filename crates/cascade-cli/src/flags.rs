//! The one table from library parameters to the command line's flags.
//!
//! The library checks every value against its [`Param`]'s range and says what was wrong
//! in a [`ParamError`]; here it is only renamed: "--speed must be in [0.000001, 100000] m/s,
//! got -1". No range is written in the CLI.

use crate::{ErrorKind, UserError};
use cascade::flight::FlightError;
use cascade::noise::MergeError;
use cascade::param::{Param, ParamError};
use cascade::pattern::generate::GenerateError;
use cascade::pattern::siteswap::{InvalidSiteswap, ParseError, PatternError};
use cascade::pattern::transition::TransitionError;
use std::error::Error;

/// The flag that sets each parameter, where one does.
pub const FLAGS: &[(Param, &str)] = &[
    (Param::Gravity, "--gravity"),
    (Param::LaunchSpeed, "--speed"),
    (Param::LaunchAngle, "--angle"),
    (Param::LinearDrag, "--linear-drag"),
    (Param::QuadraticDrag, "--quadratic-drag"),
    (Param::DragCoefficient, "--drag-coefficient"),
    (Param::Balls, "--balls"),
    (Param::Period, "--period"),
    (Param::Beat, "--beat"),
    (Param::Dwell, "--dwell"),
    (Param::DwellRatio, "--dwell-ratio"),
    (Param::FlightTime, "--flight-time"),
    (Param::CatchDistance, "--catch-distance"),
    (Param::HandSeparation, "--hand-separation"),
    (Param::PassingDistance, "--passing-distance"),
    (Param::JugglerPosition, "--juggler-at"),
    (Param::JugglerFacing, "--juggler-at's facing"),
    (Param::FloorHeight, "--floor-height"),
    (Param::Restitution, "--restitution"),
    (Param::CatchOffset, "--catch-offset"),
    (Param::BallRadius, "--ball-radius"),
    (Param::SigmaTime, "--sigma-time"),
    (Param::SigmaSpeed, "--sigma-speed"),
    (Param::SigmaAngle, "--sigma-angle"),
    (Param::SpeedAngleCorrelation, "--speed-angle-correlation"),
    (Param::StudentTNu, "--nu"),
    (Param::TimingCorrection, "--timing-correction"),
    (Param::ReachRadius, "--reach-radius"),
    (Param::MinPhaseFraction, "--min-phase-fraction"),
    (Param::Trials, "--trials"),
    (Param::Throws, "--throws"),
    (Param::Threads, "--threads"),
    (Param::RelativeTolerance, "--rtol"),
    (Param::AbsoluteTolerance, "--atol"),
    (Param::MaxStep, "--max-step"),
    (Param::EndTime, "--t-end"),
    (Param::SampleStep, "--step"),
    (Param::Cycles, "--cycles"),
    (Param::Periods, "--periods"),
    (Param::Azimuth, "--azimuth"),
    (Param::CatchHeight, "--catch-height"),
    (Param::Position, "--from"),
    (Param::Wind, "--wind"),
    (Param::DepthOffset, "--depth-offset"),
    (Param::SigmaAzimuth, "--sigma-azimuth"),
];

/// The flag of `p`: from `overrides` (a command whose flag for it differs), else the
/// table; None where no flag sets it (the library's own words are used then).
pub fn flag_of(p: Param, overrides: &[(Param, &'static str)]) -> Option<&'static str> {
    overrides
        .iter()
        .chain(FLAGS)
        .find(|(q, _)| *q == p)
        .map(|(_, f)| *f)
}

/// The message for a library error. Where the error *is* a parameter out of range (the
/// error itself, or wrappers that add no words of their own around one), the flag's name
/// stands for the parameter; otherwise the library's message as it is.
pub fn user_error(e: &(dyn Error + 'static), overrides: &[(Param, &'static str)]) -> UserError {
    let text = e.to_string();
    let kind = kind_of(e);
    let mut cur = e;
    loop {
        if let Some(p) = cur.downcast_ref::<ParamError>() {
            if let Some(flag) = flag_of(p.parameter, overrides) {
                return UserError::new(p.message_for(flag));
            }
            break;
        }
        // the flags that set an unreachable catch or aim: the catch height (and for a
        // throw that never rises its elevation too); the points and the time or speed
        let flags = match cur.downcast_ref::<FlightError>() {
            Some(FlightError::CatchUnreachable { apex_height_m, .. }) => match apex_height_m {
                Some(_) => Some("--catch-height"),
                None => Some("--angle and --catch-height"),
            },
            Some(FlightError::AimUnreachable { flight_time_s, .. }) => match flight_time_s {
                Some(_) => Some("--from, --to and --flight-time"),
                None => Some("--from, --to and --speed"),
            },
            _ => None,
        };
        if let Some(flags) = flags {
            return UserError::of(ErrorKind::Unreachable, format!("{flags}: {text}"));
        }
        match cur.source() {
            Some(s) if s.to_string() == text => cur = s,
            _ => break,
        }
    }
    UserError::of(kind, text)
}

/// The kind of a library error: that of the first error in its chain of sources that
/// has one (a parameter, a siteswap, an unreachable flight, a merge, a file), else
/// [`ErrorKind::Other`].
fn kind_of(e: &(dyn Error + 'static)) -> ErrorKind {
    let mut cur = Some(e);
    while let Some(c) = cur {
        if c.is::<ParamError>() {
            return ErrorKind::Parameter;
        }
        if c.is::<ParseError>()
            || c.is::<InvalidSiteswap>()
            || c.is::<PatternError>()
            || c.is::<TransitionError>()
        {
            return ErrorKind::Siteswap;
        }
        // every generator error is about its settings
        if c.is::<GenerateError>() {
            return ErrorKind::Parameter;
        }
        if let Some(
            FlightError::CatchUnreachable { .. }
            | FlightError::AimUnreachable { .. }
            | FlightError::NoCatch { .. },
        ) = c.downcast_ref::<FlightError>()
        {
            return ErrorKind::Unreachable;
        }
        if c.is::<MergeError>() {
            return ErrorKind::Merge;
        }
        if c.is::<std::io::Error>() {
            return ErrorKind::Io;
        }
        cur = c.source();
    }
    ErrorKind::Other
}

/// A parameter error as the user sees it, with per-command flag names.
pub fn named(e: impl Error + 'static, overrides: &[(Param, &'static str)]) -> UserError {
    user_error(&e, overrides)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every flag is named once, and every parameter at most once (one table).
    #[test]
    fn table_has_no_duplicates() {
        for (i, (p, f)) in FLAGS.iter().enumerate() {
            for (q, g) in &FLAGS[i + 1..] {
                assert!(p != q && f != g, "{p:?} {f}");
            }
        }
    }

    /// A wrapped parameter error is reported under its flag.
    #[test]
    fn wrapped_parameter_error_names_the_flag() {
        let e = cascade::flight::Launch::from_degrees(-1.0, 50.0).unwrap_err();
        assert_eq!(
            UserError::from(e).message,
            "--speed must be in [0.000001, 100000] m/s, got -1"
        );
    }
}
