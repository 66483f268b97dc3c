//! Juggling patterns beyond the paper's cascade: siteswap notation, timing with dwell,
//! two hands in space, the launch of every throw, simulation and collisions.
//!
//! The paper's n-ball cascade is the constant siteswap "n". The layers: [`siteswap`]
//! (notation; validity as a type, [`siteswap::ValidSiteswap`]), [`juggle`] (a valid
//! pattern with timing, hands and any flight model: launches and simulation), [`report`]
//! (one call from a planned pattern to the whole report, trajectory CSV included).
//!
//! ```
//! use cascade::flight::{Ideal, Model};
//! use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
//! use cascade::pattern::siteswap::{InvalidSiteswap, PatternError, ValidSiteswap};
//! // "54": 5 + 4 = 9 over 2 beats, no whole number of balls
//! let e = ValidSiteswap::parse("54").unwrap_err();
//! assert!(matches!(
//!     e,
//!     PatternError::Invalid { source: InvalidSiteswap::FractionalAverage { sum: 9, period: 2 }, .. }
//! ));
//! let ss = ValidSiteswap::parse("531").unwrap();
//! let timing = Timing::new(0.25, Dwell::Ratio(0.3)).unwrap();
//! let model = Model::Ideal(Ideal::new(9.81).unwrap());
//! let report = Juggle::new(ss, timing, Hands::default(), model)?.report().run()?;
//! assert_eq!(report.analysis.balls, Some(3));
//! // 531 is not uniform: Shannon's theorem in its uniform form does not apply
//! assert!(!report.shannon.uniform);
//! # Ok::<(), cascade::pattern::juggle::JuggleError>(())
//! ```

pub mod bounce;
pub mod export;
pub mod generate;
pub mod juggle;
pub mod report;
pub mod robot;
pub mod scene;
pub mod siteswap;
pub mod transition;
