//! Shared test helpers: the high-precision reference flights.
#![allow(dead_code)]

use std::path::PathBuf;

/// One row of `tests/data/flights.csv` (40-digit mpmath, two methods agreeing to
/// 1e-35; printed to 20 significant digits).
#[derive(Clone, Debug)]
pub struct RefRow {
    pub case_id: u32,
    pub model: String,
    pub g: f64,
    pub u0: f64,
    pub theta_deg: f64,
    pub lambda: Option<f64>,
    pub b: Option<f64>,
    pub t_flight: f64,
    pub t_apex: f64,
    pub h_apex: f64,
    pub range: f64,
    pub v_land: f64,
    pub land_angle_deg: f64,
    pub target_t_flight: Option<f64>,
    pub target_range: Option<f64>,
    pub u0_star_time: Option<f64>,
    pub u0_star_pair: Option<f64>,
    pub theta_star_pair_deg: Option<f64>,
}

pub fn reference_path() -> PathBuf {
    // kept in the repository with the script that made it (tests/data/README.md)
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/flights.csv")
}

pub fn reference_rows() -> Vec<RefRow> {
    let path = reference_path();
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let headers = rdr.headers().unwrap().clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let idx: Vec<usize> = [
        "case_id",
        "model",
        "g_m_per_s2",
        "u0_m_per_s",
        "theta_deg",
        "lambda_per_s",
        "b_per_m",
        "t_flight_s",
        "t_apex_s",
        "h_apex_m",
        "range_m",
        "v_land_m_per_s",
        "land_angle_deg",
        "target_t_flight_s",
        "target_range_m",
        "u0_star_time_m_per_s",
        "u0_star_pair_m_per_s",
        "theta_star_pair_deg",
    ]
    .iter()
    .map(|n| col(n))
    .collect();
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.unwrap();
        let f = |i: usize| rec[idx[i]].parse::<f64>().unwrap();
        let o = |i: usize| {
            let s = &rec[idx[i]];
            if s.is_empty() {
                None
            } else {
                Some(s.parse::<f64>().unwrap())
            }
        };
        rows.push(RefRow {
            case_id: rec[idx[0]].parse().unwrap(),
            model: rec[idx[1]].to_string(),
            g: f(2),
            u0: f(3),
            theta_deg: f(4),
            lambda: o(5),
            b: o(6),
            t_flight: f(7),
            t_apex: f(8),
            h_apex: f(9),
            range: f(10),
            v_land: f(11),
            land_angle_deg: f(12),
            target_t_flight: o(13),
            target_range: o(14),
            u0_star_time: o(15),
            u0_star_pair: o(16),
            theta_star_pair_deg: o(17),
        });
    }
    assert!(
        rows.len() >= 30,
        "expected at least 30 reference rows, got {}",
        rows.len()
    );
    rows
}

pub fn rel_err(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-300)
}
