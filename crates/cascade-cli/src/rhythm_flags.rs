//! The rhythm flags: `--balls`, `--period` or `--beat`, `--dwell`.

use crate::UserError;
use cascade::param::Param;
use cascade::rhythm::Rhythm;
use clap::Args;

/// The rhythm: n balls, one throw every beat, period = n · beat.
#[derive(Args, Debug, Clone)]
pub struct RhythmFlags {
    /// Number of balls n (≥ 1).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub balls: i64,

    /// Rhythm period T, s (> 0): one cycle, in which every ball is thrown once.
    #[arg(
        long,
        value_name = "S",
        allow_negative_numbers = true,
        required_unless_present = "beat",
        conflicts_with = "beat"
    )]
    pub period: Option<f64>,

    /// Beat Δt = T/n, s (> 0): the time between two successive throws. Instead of --period.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub beat: Option<f64>,

    /// Dwell D, s (0 ≤ D < period): the time a ball rests in a hand; the flight must last
    /// period - dwell.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub dwell: f64,
}

impl RhythmFlags {
    /// The rhythm (the library checks it; its errors name the flags).
    pub fn rhythm(&self) -> Result<Rhythm, UserError> {
        let n = Param::Balls.check_count(self.balls)?;
        Ok(match (self.period, self.beat) {
            (Some(p), _) => Rhythm::from_period(n, p, self.dwell)?,
            (None, Some(b)) => Rhythm::from_beat(n, b, self.dwell)?,
            (None, None) => return Err(UserError::new("give --period or --beat")),
        })
    }
}
