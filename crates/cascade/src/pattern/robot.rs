//! Throw tables for robots: for every throw of a pattern over a number of hand periods,
//! where and when to release, with what velocity, where and when the ball arrives, how
//! the catch moves with each launch error (the Jacobian), and how large each error may be
//! before the catch leaves the hand's reach or its free window (the margins).
//!
//! The catch is where the ball comes down to the catching hand's catch height; a
//! perturbed throw is caught there too, so its catch moves in x and z and in time, never
//! in y. The Jacobian is [`Space::catch_sensitivity`] (variational equations, or closed
//! form for separable drag), and the release time enters as the Monte Carlo's timing
//! error does (`noise`): the same launch from the same point, earlier or later, so the
//! catch time moves by as much and the catch point not at all.
//!
//! # The rules a throw must keep (those of the Monte Carlo, with a minimal phase of 0)
//! - **reach**: the catch within `reach_m` of the planned catch point (horizontally: the
//!   catch height is the hand's);
//! - **window**: the catch after the catching hand's latest release before the planned
//!   catch (`window_open_s`: the hand must be empty) and no later than the catching hand's
//!   rethrow of this ball (`window_close_s`);
//! - and for a release-time error, also: the release no earlier than this ball's arrival
//!   in the throwing hand, and no later than the throwing hand's next catch.
//!
//! # The margins
//! Each is the largest error of one kind, of either sign (or, for the direction, toward
//! any side), that keeps every rule, every other quantity as planned:
//! - `timing_margin_s`: a release-time error. The catch point does not move, so it is
//!   the least of the four time slacks, exactly (first order is exact here);
//! - `speed_margin_m_s`: a change of launch speed along the planned direction;
//! - `direction_margin_deg`: a turn of the launch velocity by an angle, toward any side.
//!
//! First order: a rule that the Jacobian moves at rate k per unit error with slack s is
//! broken at s/k; toward the worst side for the direction (the largest singular value of
//! the catch position's Jacobian across the launch velocity, the norm of the catch time's).
//! Exact: the model re-flown, for each sign (the direction: 36 sides every 10°, then the
//! worst refined by golden section), the first broken rule found by marching out from a
//! sixteenth of the first-order margin by factors of 1.25, then bisecting to 1e-10. The
//! two agree for small reach and windows; how far they part is the curvature of the
//! flight in the error.

use super::juggle::{Juggle, JuggleError};
use crate::flight::{FlightModel, Launch3, Vec3};
use crate::param::Param;
use serde::{Serialize, Serializer};
use std::collections::{HashMap, VecDeque};

/// The reach by default, m: the Monte Carlo's reach radius.
pub const DEFAULT_REACH_M: f64 = crate::noise::DEFAULT_REACH_RADIUS_M;

/// Sides scanned for the exact direction margin.
const SIDES: usize = 36;

/// Golden-section steps that refine the worst side.
const GOLDEN_STEPS: usize = 24;

/// The rule that limits a margin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// The catch leaves the reach.
    Reach,
    /// The catch comes before the catching hand is empty.
    WindowOpen,
    /// The catch comes after the catching hand's rethrow of the ball.
    WindowClose,
    /// The release comes before the ball has arrived in the throwing hand.
    Holding,
    /// The release comes after the throwing hand's next catch.
    NextCatch,
    /// Nothing within the largest error tried (the launch speed's whole range, or 180°).
    None,
}

impl Limit {
    /// Its name in the table.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Reach => "reach",
            Limit::WindowOpen => "window_open",
            Limit::WindowClose => "window_close",
            Limit::Holding => "holding",
            Limit::NextCatch => "next_catch",
            Limit::None => "none",
        }
    }
}

/// One throw of the hand period, with everything the table says about it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotThrow {
    /// Its index in [`Juggle::plans`].
    pub plan: usize,
    /// Beat within the hand period.
    pub beat: u64,
    /// Throw value, beats, and as written.
    pub value: u32,
    /// The throw as written.
    pub label: String,
    /// Throwing and catching hands (2·juggler + 0 right, 1 left).
    pub hand: u8,
    /// Catching hand.
    pub catch_hand: u8,
    /// Release time within the hand period, s (negative for an early 1 at beat 0).
    pub release_time_s: f64,
    /// Release point, m.
    pub release_m: Vec3,
    /// Launch velocity, m/s.
    pub launch_velocity_m_s: Vec3,
    /// Flight time, s.
    pub flight_time_s: f64,
    /// Apex above the release, m (None for a throw that starts level or downward).
    pub apex_height_m: Option<f64>,
    /// Catch point, m (re-flown from the launch).
    pub catch_m: Vec3,
    /// Velocity at the catch, m/s.
    pub catch_velocity_m_s: Vec3,
    /// ∂(catch x, catch z)/∂(v0x, v0y, v0z), s.
    pub catch_per_velocity_s: [[f64; 3]; 2],
    /// ∂(catch time)/∂(v0x, v0y, v0z), s²/m.
    pub catch_time_per_velocity_s2_m: Vec3,
    /// ∂(catch x, catch z)/∂(release x, y, z).
    pub catch_per_release: [[f64; 3]; 2],
    /// ∂(catch time)/∂(release x, y, z), s/m.
    pub catch_time_per_release_s_m: Vec3,
    /// The catching hand's free window, relative to the period's start, s.
    pub window_open_s: f64,
    /// Its end: the rethrow of this ball.
    pub window_close_s: f64,
    /// The ball's arrival in the throwing hand, s (relative to the period's start).
    pub arrival_s: f64,
    /// The throwing hand's next catch after the release, s.
    pub next_catch_s: f64,
    /// The margins, first order and exact.
    pub margins: Margins,
}

/// The largest errors of each kind a throw survives (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Margins {
    /// Release-time error, s (exact).
    pub timing_s: f64,
    /// What limits it.
    pub timing_limit: Limit,
    /// Launch-speed error, m/s (exact).
    pub speed_m_s: f64,
    /// What limits it.
    pub speed_limit: Limit,
    /// Launch-direction error, degrees (exact).
    pub direction_deg: f64,
    /// What limits it.
    pub direction_limit: Limit,
    /// The same, to first order from the Jacobian.
    pub timing_first_order_s: f64,
    /// Speed, first order, m/s.
    pub speed_first_order_m_s: f64,
    /// Direction, first order, degrees.
    pub direction_first_order_deg: f64,
}

/// A pattern's throw table ([`Juggle::robot_table`]): the throws of one hand period, and
/// the rows of `cycles` periods streamed from them ([`RobotTable::rows`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotTable {
    /// The pattern as written.
    pub pattern: String,
    /// The model's name.
    pub model: &'static str,
    /// Beat, s.
    pub beat_s: f64,
    /// Dwell, s.
    pub dwell_s: f64,
    /// Hand period, s.
    pub period_s: f64,
    /// Balls.
    pub balls: u32,
    /// The reach, m.
    pub reach_m: f64,
    /// Hand periods in the table.
    pub cycles: u64,
    /// The throws of one hand period, in release order.
    pub throws: Vec<RobotThrow>,
}

/// A value in a row: a count, a number (None: empty in CSV, null in JSON), or a word.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A count.
    Count(u64),
    /// A number, or none.
    Number(Option<f64>),
    /// A word.
    Text(&'static str),
    /// A label.
    Label(String),
}

impl Serialize for Cell {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Cell::Count(n) => s.serialize_u64(*n),
            Cell::Number(Some(x)) if x.is_finite() => s.serialize_f64(*x),
            Cell::Number(_) => s.serialize_none(),
            Cell::Text(t) => s.serialize_str(t),
            Cell::Label(t) => s.serialize_str(t),
        }
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cell::Count(n) => write!(f, "{n}"),
            Cell::Number(Some(x)) if x.is_finite() => write!(f, "{x:?}"),
            Cell::Number(_) => Ok(()),
            Cell::Text(t) => write!(f, "{t}"),
            Cell::Label(t) => write!(f, "{t}"),
        }
    }
}

/// The columns of a row, in order, with their units ("" for none): the names are the
/// CSV header and the JSON keys.
pub const COLUMNS: &[(&str, &str)] = &[
    ("throw", ""),
    ("ball", ""),
    ("hand", ""),
    ("release_time_s", "s"),
    ("release_x_m", "m"),
    ("release_y_m", "m"),
    ("release_z_m", "m"),
    ("launch_vx_m_s", "m/s"),
    ("launch_vy_m_s", "m/s"),
    ("launch_vz_m_s", "m/s"),
    ("flight_time_s", "s"),
    ("apex_height_m", "m"),
    ("catch_time_s", "s"),
    ("catch_x_m", "m"),
    ("catch_y_m", "m"),
    ("catch_z_m", "m"),
    ("catch_vx_m_s", "m/s"),
    ("catch_vy_m_s", "m/s"),
    ("catch_vz_m_s", "m/s"),
    ("catch_hand", ""),
    ("value", "beats"),
    ("label", ""),
    ("dcatch_x_dvx_s", "s"),
    ("dcatch_x_dvy_s", "s"),
    ("dcatch_x_dvz_s", "s"),
    ("dcatch_z_dvx_s", "s"),
    ("dcatch_z_dvy_s", "s"),
    ("dcatch_z_dvz_s", "s"),
    ("dcatch_t_dvx_s2_m", "s²/m"),
    ("dcatch_t_dvy_s2_m", "s²/m"),
    ("dcatch_t_dvz_s2_m", "s²/m"),
    ("dcatch_x_drelease_t_m_s", "m/s"),
    ("dcatch_z_drelease_t_m_s", "m/s"),
    ("dcatch_t_drelease_t", ""),
    ("dcatch_x_drelease_x", ""),
    ("dcatch_x_drelease_y", ""),
    ("dcatch_x_drelease_z", ""),
    ("dcatch_z_drelease_x", ""),
    ("dcatch_z_drelease_y", ""),
    ("dcatch_z_drelease_z", ""),
    ("dcatch_t_drelease_x_s_m", "s/m"),
    ("dcatch_t_drelease_y_s_m", "s/m"),
    ("dcatch_t_drelease_z_s_m", "s/m"),
    ("window_open_s", "s"),
    ("window_close_s", "s"),
    ("timing_margin_s", "s"),
    ("timing_limit", ""),
    ("speed_margin_m_s", "m/s"),
    ("speed_limit", ""),
    ("direction_margin_deg", "degrees"),
    ("direction_limit", ""),
    ("timing_margin_first_order_s", "s"),
    ("speed_margin_first_order_m_s", "m/s"),
    ("direction_margin_first_order_deg", "degrees"),
];

/// One row of the table: a throw of one hand period in one cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRow<'a> {
    /// Running index of the throw in the table.
    pub throw: u64,
    /// The ball, numbered in the order of its first throw in the table.
    pub ball: u32,
    /// The hand period it is in.
    pub cycle: u64,
    /// The throw of the period.
    pub of: &'a RobotThrow,
    /// The start of its period, s.
    pub period_start_s: f64,
}

impl RobotRow<'_> {
    /// The row's cells, in [`COLUMNS`] order.
    pub fn cells(&self) -> Vec<Cell> {
        let t = self.of;
        let s = self.period_start_s;
        let n = |x: f64| Cell::Number(Some(x));
        let m = &t.margins;
        let mut out = vec![
            Cell::Count(self.throw),
            Cell::Count(self.ball as u64),
            Cell::Count(t.hand as u64),
            n(s + t.release_time_s),
        ];
        out.extend(t.release_m.map(n));
        out.extend(t.launch_velocity_m_s.map(n));
        out.push(n(t.flight_time_s));
        out.push(Cell::Number(t.apex_height_m));
        out.push(n(s + t.release_time_s + t.flight_time_s));
        out.extend(t.catch_m.map(n));
        out.extend(t.catch_velocity_m_s.map(n));
        out.push(Cell::Count(t.catch_hand as u64));
        out.push(Cell::Count(t.value as u64));
        out.push(Cell::Label(t.label.clone()));
        out.extend(t.catch_per_velocity_s.iter().flatten().copied().map(n));
        out.extend(t.catch_time_per_velocity_s2_m.map(n));
        out.extend([n(0.0), n(0.0), n(1.0)]);
        out.extend(t.catch_per_release.iter().flatten().copied().map(n));
        out.extend(t.catch_time_per_release_s_m.map(n));
        out.extend([n(s + t.window_open_s), n(s + t.window_close_s)]);
        out.extend([
            n(m.timing_s),
            Cell::Text(m.timing_limit.name()),
            n(m.speed_m_s),
            Cell::Text(m.speed_limit.name()),
            n(m.direction_deg),
            Cell::Text(m.direction_limit.name()),
            n(m.timing_first_order_s),
            n(m.speed_first_order_m_s),
            n(m.direction_first_order_deg),
        ]);
        debug_assert_eq!(out.len(), COLUMNS.len());
        out
    }
}

impl Serialize for RobotRow<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let cells = self.cells();
        let mut map = s.serialize_map(Some(cells.len()))?;
        for ((name, _), c) in COLUMNS.iter().zip(&cells) {
            map.serialize_entry(name, c)?;
        }
        map.end()
    }
}

/// The rows of a table, in release order, each ball followed through its catches.
pub struct Rows<'a> {
    table: &'a RobotTable,
    cycle: u64,
    next: usize,
    throw: u64,
    next_ball: u32,
    /// Balls on their way to (absolute beat, hand), in the order they were thrown.
    landing: HashMap<(u64, u8), VecDeque<u32>>,
    hand_period: u64,
}

impl<'a> Iterator for Rows<'a> {
    type Item = RobotRow<'a>;

    fn next(&mut self) -> Option<RobotRow<'a>> {
        let t = self.table;
        if self.next == t.throws.len() {
            self.cycle += 1;
            self.next = 0;
        }
        if self.cycle >= t.cycles || t.throws.is_empty() {
            return None;
        }
        let th = &t.throws[self.next];
        self.next += 1;
        let beat = self.cycle * self.hand_period + th.beat;
        let ball = match self.landing.get_mut(&(beat, th.hand)) {
            Some(q) if !q.is_empty() => {
                let b = q.pop_front().unwrap_or_default();
                if q.is_empty() {
                    self.landing.remove(&(beat, th.hand));
                }
                b
            }
            _ => {
                self.next_ball += 1;
                self.next_ball - 1
            }
        };
        self.landing
            .entry((beat + th.value as u64, th.catch_hand))
            .or_default()
            .push_back(ball);
        let row = RobotRow {
            throw: self.throw,
            ball,
            cycle: self.cycle,
            of: th,
            period_start_s: self.cycle as f64 * t.period_s,
        };
        self.throw += 1;
        Some(row)
    }
}

impl RobotTable {
    /// The rows, streamed: `cycles` × the throws of a period, none held at once.
    pub fn rows(&self) -> Rows<'_> {
        let hand_period = (self.period_s / self.beat_s).round() as u64;
        Rows {
            table: self,
            cycle: 0,
            next: 0,
            throw: 0,
            next_ball: 0,
            landing: HashMap::new(),
            hand_period,
        }
    }

    /// Writes the table as CSV: the [`COLUMNS`] header, then one line per row.
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> std::io::Result<()> {
        let header: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        writeln!(w, "{}", header.join(","))?;
        for r in self.rows() {
            let cells: Vec<String> = r.cells().iter().map(|c| c.to_string()).collect();
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    }
}

impl Serialize for RobotTable {
    /// The table's settings, the column units, and the rows (streamed).
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        struct Units;
        impl Serialize for Units {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_map(COLUMNS.iter().copied())
            }
        }
        struct RowsOf<'a>(&'a RobotTable);
        impl Serialize for RowsOf<'_> {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.collect_seq(self.0.rows())
            }
        }
        let mut m = s.serialize_map(Some(10))?;
        m.serialize_entry("pattern", &self.pattern)?;
        m.serialize_entry("model", self.model)?;
        m.serialize_entry("beat_s", &self.beat_s)?;
        m.serialize_entry("dwell_s", &self.dwell_s)?;
        m.serialize_entry("period_s", &self.period_s)?;
        m.serialize_entry("balls", &self.balls)?;
        m.serialize_entry("reach_m", &self.reach_m)?;
        m.serialize_entry("cycles", &self.cycles)?;
        m.serialize_entry("units", &Units)?;
        m.serialize_entry("rows", &RowsOf(self))?;
        m.end()
    }
}

/// The latest of the times `t_k + k·period` (k any integer) at or before `x`, from each
/// of `times` (None without any).
fn latest_at_or_before(times: &[f64], period: f64, x: f64, tol: f64) -> Option<f64> {
    times
        .iter()
        .map(|&t| t + ((x + tol - t) / period).floor() * period)
        .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.max(t))))
}

/// The earliest of the times `t_k + k·period` after `x`.
fn earliest_after(times: &[f64], period: f64, x: f64, tol: f64) -> Option<f64> {
    times
        .iter()
        .map(|&t| t + ((x + tol - t) / period).floor() * period + period)
        .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.min(t))))
}

/// The smallest error e > 0 where `broken(e)` names a rule (or None up to `max`):
/// marching out from `first`/16 by factors of 1.25, then bisecting to 1e-10 relative.
fn edge(broken: &dyn Fn(f64) -> Option<Limit>, first: f64, max: f64) -> (f64, Limit) {
    let mut lo = 0.0;
    let mut e = if first.is_finite() && first > 0.0 {
        (first / 16.0).min(max)
    } else {
        max * 1e-6
    };
    let limit = loop {
        if let Some(l) = broken(e) {
            break l;
        }
        if e >= max {
            return (max, Limit::None);
        }
        lo = e;
        e = (e * 1.25).min(max);
    };
    let (mut hi, mut limit) = (e, limit);
    while hi - lo > 1e-10 * hi {
        let mid = 0.5 * (lo + hi);
        match broken(mid) {
            Some(l) => (hi, limit) = (mid, l),
            None => lo = mid,
        }
    }
    (0.5 * (lo + hi), limit)
}

fn norm(v: Vec3) -> f64 {
    v[0].hypot(v[1]).hypot(v[2])
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: Vec3) -> Vec3 {
    let n = norm(v);
    v.map(|c| c / n)
}

/// Two unit vectors across the unit vector `d`, and `d`: a right-handed frame.
fn across(d: Vec3) -> (Vec3, Vec3) {
    // the axis least aligned with d
    let a = if d[1].abs() < 0.9 {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let e1 = unit(cross(d, a));
    let e2 = cross(d, e1);
    (e1, e2)
}

impl<M: FlightModel> Juggle<M> {
    /// The throw table of `cycles` hand periods ([`Param::TableCycles`]) with margins for
    /// a catch within `reach_m` ([`Param::ReachRadius`]) of the planned point (module
    /// docs). Bounced throws are [`JuggleError::Unsupported`]; a throw caught level (no
    /// downward speed at the catch) has no first-order catch and is refused by the model's
    /// error.
    pub fn robot_table(&self, reach_m: f64, cycles: f64) -> Result<RobotTable, JuggleError> {
        let reach = Param::ReachRadius.check(reach_m)?;
        let cycles = Param::TableCycles.check(cycles)? as u64;
        let ss = self.siteswap();
        if self.plans().iter().any(|p| p.bounce.is_some()) {
            return Err(JuggleError::Unsupported {
                pattern: ss.text().to_string(),
                what: "bounced throws in a robot table",
            });
        }
        let timing = self.timing();
        let b = timing.beat_s();
        let hp = ss.hand_period();
        let period = hp as f64 * b;
        let tol = 1e-9 * period;
        let placed = ss.placed_throws();
        let space = self.space();
        // a ball is held until its slot throws
        let leads = self.slot_leads();
        let mut releases: HashMap<u8, Vec<f64>> = HashMap::new();
        let mut catches: HashMap<u8, Vec<f64>> = HashMap::new();
        for (p, plan) in placed.iter().zip(self.plans()).filter(|(p, _)| p.value > 0) {
            let r = p.beat as f64 * b - timing.release_lead_s(p.value);
            releases.entry(plan.hand).or_default().push(r);
            catches
                .entry(plan.catch_hand)
                .or_default()
                .push(r + plan.flight_time_s);
        }
        let mut throws = Vec::new();
        for (i, (p, plan)) in placed.iter().zip(self.plans()).enumerate() {
            if p.value == 0 {
                continue;
            }
            let design = |source: crate::flight::FlightError| JuggleError::Design {
                value: p.value,
                hand: plan.hand,
                source: source.into(),
            };
            let Some(launch) = self.launch_of(plan) else {
                continue;
            };
            let r = p.beat as f64 * b - timing.release_lead_s(p.value);
            let h = plan.to_m[1] - plan.from_m[1];
            let cs = space.catch_sensitivity(&launch, h).map_err(design)?;
            let f = cs.flight;
            let c = r + f.flight_time_s;
            let catch_m: Vec3 = std::array::from_fn(|k| plan.from_m[k] + f.landing_position_m[k]);
            let land = p.land_beat;
            let close = land as f64 * b
                - leads
                    .get(&(land % hp, plan.catch_hand))
                    .copied()
                    .unwrap_or(0.0);
            let none = [f64::NAN];
            let open = latest_at_or_before(
                releases.get(&plan.catch_hand).map_or(&none[..], |v| v),
                period,
                c,
                tol,
            )
            .unwrap_or(f64::NEG_INFINITY);
            let arrival = latest_at_or_before(
                catches.get(&plan.hand).map_or(&none[..], |v| v),
                period,
                r,
                tol,
            )
            .unwrap_or(f64::NEG_INFINITY);
            let next_catch = earliest_after(
                catches.get(&plan.hand).map_or(&none[..], |v| v),
                period,
                r,
                tol,
            )
            .unwrap_or(f64::INFINITY);
            // the timing margin: the least of the four slacks, exactly
            let (timing_s, timing_limit) = [
                (c - open, Limit::WindowOpen),
                (close - c, Limit::WindowClose),
                (r - arrival, Limit::Holding),
                (next_catch - r, Limit::NextCatch),
            ]
            .into_iter()
            .map(|(s, l)| (s.max(0.0), l))
            .fold(
                (f64::INFINITY, Limit::None),
                |a, x| if x.0 < a.0 { x } else { a },
            );
            let slack = (c - open).min(close - c).max(0.0);
            // a re-flown launch: which rule it breaks, if any
            let planned_catch = plan.to_m;
            let broken = |v: Vec3| -> Option<Limit> {
                let Ok(l) = Launch3::from_velocity(v) else {
                    return Some(Limit::Reach);
                };
                let Ok(fl) = space.flight(&l, h) else {
                    return Some(Limit::Reach);
                };
                let at: Vec3 = std::array::from_fn(|k| plan.from_m[k] + fl.landing_position_m[k]);
                let miss = (at[0] - planned_catch[0]).hypot(at[2] - planned_catch[2]);
                let ct = r + fl.flight_time_s;
                if miss.is_nan() || miss > reach {
                    Some(Limit::Reach)
                } else if ct < open {
                    Some(Limit::WindowOpen)
                } else if ct > close {
                    Some(Limit::WindowClose)
                } else {
                    None
                }
            };
            let v0 = plan.launch_velocity_m_s;
            let u0 = norm(v0);
            let d = unit(v0);
            let jv = cs.position_per_velocity_s;
            let jt = cs.time_per_velocity_s2_m;
            let dot = |a: Vec3, b: Vec3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            // speed: first order, then exact on each side
            let (kx, kz, kt) = (dot(jv[0], d), dot(jv[1], d), dot(jt, d));
            let speed_first = (reach / kx.hypot(kz)).min(slack / kt.abs());
            let max_speed = Param::LaunchSpeed.range().max;
            let along = |s: f64| -> Vec3 { v0.map(|c| c * (u0 + s) / u0) };
            let up = edge(&|s| broken(along(s)), speed_first, max_speed - u0);
            let down = edge(&|s| broken(along(-s)), speed_first, u0);
            let (speed_m_s, speed_limit) = if up.0 <= down.0 { up } else { down };
            // direction: the Jacobian across the launch velocity (per radian, times u0)
            let (e1, e2) = across(d);
            let a = [
                [dot(jv[0], e1), dot(jv[0], e2)],
                [dot(jv[1], e1), dot(jv[1], e2)],
            ];
            let at = [dot(jt, e1), dot(jt, e2)];
            let sigma = largest_singular_value(a);
            let dir_first = (reach / (u0 * sigma)).min(slack / (u0 * at[0].hypot(at[1])));
            let turned = |phi: f64, alpha: f64| -> Vec3 {
                let (sp, cp) = phi.sin_cos();
                let (sa, ca) = alpha.sin_cos();
                std::array::from_fn(|k| u0 * (d[k] * ca + (e1[k] * cp + e2[k] * sp) * sa))
            };
            let pi = std::f64::consts::PI;
            let side = |phi: f64| edge(&|alpha| broken(turned(phi, alpha)), dir_first, pi);
            let step = 2.0 * pi / SIDES as f64;
            let (mut best_phi, mut best) = (0.0, side(0.0));
            for k in 1..SIDES {
                let phi = k as f64 * step;
                let e = side(phi);
                if e.0 < best.0 {
                    (best_phi, best) = (phi, e);
                }
            }
            // golden section on [φ - step, φ + step]
            let (mut lo, mut hi) = (best_phi - step, best_phi + step);
            let gr = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..GOLDEN_STEPS {
                let (x1, x2) = (hi - gr * (hi - lo), lo + gr * (hi - lo));
                let (e1s, e2s) = (side(x1), side(x2));
                for e in [e1s, e2s] {
                    if e.0 < best.0 {
                        best = e;
                    }
                }
                if e1s.0 < e2s.0 {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let margins = Margins {
                timing_s,
                timing_limit,
                speed_m_s,
                speed_limit,
                direction_deg: best.0.to_degrees(),
                direction_limit: best.1,
                timing_first_order_s: timing_s,
                speed_first_order_m_s: speed_first,
                direction_first_order_deg: dir_first.to_degrees(),
            };
            throws.push(RobotThrow {
                plan: i,
                beat: p.beat,
                value: p.value,
                label: plan.label.clone(),
                hand: plan.hand,
                catch_hand: plan.catch_hand,
                release_time_s: r,
                release_m: plan.from_m,
                launch_velocity_m_s: v0,
                flight_time_s: f.flight_time_s,
                apex_height_m: f.apex_height_m,
                catch_m,
                catch_velocity_m_s: f.landing_velocity_m_s,
                catch_per_velocity_s: jv,
                catch_time_per_velocity_s2_m: jt,
                catch_per_release: cs.position_per_release,
                catch_time_per_release_s_m: cs.time_per_release_s_m,
                window_open_s: open,
                window_close_s: close,
                arrival_s: arrival,
                next_catch_s: next_catch,
                margins,
            });
        }
        throws.sort_by(|x, y| {
            x.release_time_s
                .total_cmp(&y.release_time_s)
                .then(x.hand.cmp(&y.hand))
        });
        Ok(RobotTable {
            pattern: ss.text().to_string(),
            model: space.model().name(),
            beat_s: b,
            dwell_s: timing.dwell_s(),
            period_s: period,
            balls: self.balls(),
            reach_m: reach,
            cycles,
            throws,
        })
    }
}

/// The largest singular value of a 2×2 matrix.
fn largest_singular_value(a: [[f64; 2]; 2]) -> f64 {
    // σ² = the largest eigenvalue of AᵀA = (t + √(t² - 4d²))/2, t = ‖A‖_F², d = det A
    let t = a[0][0].powi(2) + a[0][1].powi(2) + a[1][0].powi(2) + a[1][1].powi(2);
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    (0.5 * (t + (t * t - 4.0 * det * det).max(0.0).sqrt())).sqrt()
}
