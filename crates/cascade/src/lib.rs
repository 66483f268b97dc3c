//! # cascade: the physics of juggling and rhythmic throwing
//!
//! The library behind the `cascade` command. It implements, and corrects, the model of
//! "A Lagrangian framework for rhythmic throwing: stability and synchronization in
//! n-ball cascade dynamics" (see `ARCHITECTURE.md` and the errata in the docs).
//!
//! Floors, from the ground up (each uses only what stands below it):
//! - [`units`]: physical constants, with their unit in the name;
//! - [`integrate`]: an adaptive Dormand-Prince 8(5,3) integrator with dense output and
//!   event location; it knows nothing of juggling;
//! - [`flight`]: one ballistic flight: ideal, linear drag (closed form), quadratic drag
//!   (hodograph quadrature, or the integrator) and a physical ball (Reynolds number,
//!   drag coefficient);
//! - [`noise`]: motor noise, Monte Carlo survival of a pattern against the paper's
//!   first-order bounds.
//!
//! SI units everywhere: metres, seconds, kilograms, radians. The library never prints
//! and never panics on user input; every fallible constructor returns a typed error that
//! names the offending value and the valid range.
//!
//! ```
//! use cascade::flight::{FlightModel, Ideal, Launch};
//! let model = Ideal::new(9.8).unwrap();
//! let launch = Launch::from_degrees(6.0, 50.0).unwrap();
//! let f = model.flight(&launch).unwrap();
//! // Paper eq. (6): T_f = 2 u0 sin(theta) / g = 0.938 s for Table 1.
//! assert!((f.flight_time_s - 0.938_013_603_819_156_8).abs() < 1e-15);
//! ```
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod design;
pub mod flight;
pub mod integrate;
pub mod lagrange;
pub mod noise;
pub mod param;
pub mod pattern;
pub mod rhythm;
pub mod roots;
pub mod stability;
pub mod units;
