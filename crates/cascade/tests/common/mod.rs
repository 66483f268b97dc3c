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

/// A flight model of the caller's own: the built-in ideal model behind a wrapper that
/// is not `Model` and knows its ball's radius (m). Library code reaches it only through
/// the `FlightModel` trait, so it must give the same bits as the model it wraps.
#[derive(Clone)]
pub struct OwnModel(pub cascade::flight::Ideal, pub f64);

impl cascade::flight::FlightModel for OwnModel {
    fn name(&self) -> &'static str {
        "own"
    }
    fn gravity_m_s2(&self) -> f64 {
        self.0.gravity_m_s2()
    }
    fn state(
        &self,
        launch: &cascade::flight::Launch,
        tau_s: f64,
    ) -> Result<cascade::flight::State, cascade::flight::FlightError> {
        self.0.state(launch, tau_s)
    }
    fn flight(
        &self,
        launch: &cascade::flight::Launch,
    ) -> Result<cascade::flight::Flight, cascade::flight::FlightError> {
        self.0.flight(launch)
    }
    fn vertical_speed_for_flight_time(&self, flight_time_s: f64) -> Option<f64> {
        self.0.vertical_speed_for_flight_time(flight_time_s)
    }
    fn horizontal_speed_for_range(&self, flight_time_s: f64, range_m: f64) -> Option<f64> {
        self.0.horizontal_speed_for_range(flight_time_s, range_m)
    }
    fn ball_radius_m(&self) -> Option<f64> {
        Some(self.1)
    }
}

/// A row of a reference CSV by column name.
pub type Row = std::collections::HashMap<String, String>;

/// The rows of `tests/data/<file>`, a CSV with `#` comment lines and a header, by name.
pub fn data_rows(file: &str) -> Vec<Row> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file);
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let headers = rdr.headers().unwrap().clone();
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            headers
                .iter()
                .zip(r.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// Column `k` of a row as a number (panics naming the column).
pub fn num(r: &Row, k: &str) -> f64 {
    r[k].parse()
        .unwrap_or_else(|_| panic!("column {k}: {:?} is not a number", r[k]))
}

/// Column `k` of a row, empty as `None`.
pub fn opt(r: &Row, k: &str) -> Option<f64> {
    (!r[k].is_empty()).then(|| num(r, k))
}
