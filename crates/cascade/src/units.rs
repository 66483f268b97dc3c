//! Physical constants. Each name carries its unit; each doc gives its source.
//!
//! ```
//! use cascade::units::{AIR_DENSITY_20C_KG_M3, STANDARD_GRAVITY_M_S2};
//! // A 1 m drop without air takes sqrt(2h/g) = 0.4516 s under standard gravity.
//! let t = (2.0 * 1.0 / STANDARD_GRAVITY_M_S2).sqrt();
//! assert!((t - 0.451_600_755).abs() < 1e-9);
//! assert!(AIR_DENSITY_20C_KG_M3 > 1.0);
//! ```

/// Standard gravity, m/s². Source: CGPM 1901 (3rd CGPM), exact by definition.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// The gravity the paper's Table 1 uses, m/s².
pub const PAPER_GRAVITY_M_S2: f64 = 9.8;

/// Density of dry air at 20 °C and 101.325 kPa, kg/m³ (ISO 2533 / CRC Handbook).
pub const AIR_DENSITY_20C_KG_M3: f64 = 1.204;

/// Dynamic viscosity of dry air at 20 °C, Pa·s (CRC Handbook, 1.81e-5 Pa·s).
pub const AIR_VISCOSITY_20C_PA_S: f64 = 1.81e-5;

/// Degrees to radians.
pub fn deg_to_rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians to degrees.
pub fn rad_to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}
