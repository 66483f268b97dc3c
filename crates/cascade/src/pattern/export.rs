//! Patterns out to the animators jugglers use, and back: Juggling Lab's JML
//! ([`jml`]) and Passist's JIF ([`jif`]), and [`import`] of either.
//!
//! Both list one hand period of throws with the ball each carries and the permutation
//! of the balls after the period (so the animator repeats it): the balls are followed
//! through their catches in the steady state ([`Labels`]).
//!
//! # JML (Juggling Lab, version 3)
//! One `<prop type="ball">`, `<setup>` with a path per ball, exactly one `delay`
//! symmetry (the hand period, in seconds, and the path permutation `pperm`), and where
//! the second half of the period mirrors the first (the other hand half a period later:
//! the cascade, 531, `*`) a `switchdelay` with `jperm="(1,1*)"` and only the first
//! half's events, as Juggling Lab writes such patterns; a
//! `<position>` per juggler, and per hand an `<event>` at each release holding its
//! `<throw path=.. type="toss">` (a bounce: `type="bounce"` with its floor and style) and
//! at each catch its `<catch path=..>`, at this project's release and catch points and
//! times. Juggling Lab's axes: x and y horizontal, z up, centimetres; an event is in its
//! juggler's frame (x to the juggler's right, y forward, z up from the hands' height, 1 m
//! above the floor), the juggler's `<position>` in the world's. An event whose time falls
//! outside the period [0, P) is written at its image in it, and its path is the one
//! that the symmetry maps onto the ball (`pperm`). The loader's rules hold by
//! construction and are checked on import: one delay symmetry, every prop used, every
//! path thrown and caught, throws and catches alternating on each path, and one hand's
//! events at least 1 ms apart (a dwell or vacant time under 1 ms is refused).
//! Juggling Lab redraws drag-free arcs between the events, which the file's `<info>` says.
//!
//! # JIF (Passist)
//! `meta.name`, `jugglers` (name, position, lookAt: whole metres, as the published
//! schema types them; the exact places in `cascade.jugglerPositionsM`), `limbs` (per
//! juggler: right hand, left hand, so limb 2j + h is the siteswap's hand), `props`,
//! `throws` (time and duration in beats: the release and the siteswap value; from and to
//! as limbs; label; prop; and Passist's `dwell` in beats), `repetition` (the hand period
//! in beats, the identity limb permutation, the prop permutation) and
//! `timeStretchFactor` = 1/(2.8 b) (Passist plays 2.8 · factor beats per second).

use super::juggle::{Juggle, ThrowPlan};
use super::siteswap::PlacedThrow;
use crate::flight::{FlightModel, Vec3};
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, VecDeque};
use std::fmt::Write as _;
use thiserror::Error;

/// The least time between two events of one hand in Juggling Lab, s.
pub const JML_MIN_EVENT_GAP_S: f64 = 0.001;

/// Passist's default playing speed, beats per second at a time stretch factor of 1.
pub const PASSIST_BEATS_PER_S: f64 = 2.8;

/// Why a pattern cannot be written out.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ExportError {
    /// Two events of one hand less than 1 ms apart.
    #[error("hand {hand} has two events {gap_s} s apart (at {at_s} s in the period), and Juggling Lab needs at least 0.001 s between one hand's events: give a dwell (--dwell or --dwell-ratio) that leaves at least 1 ms both to hold and to be empty")]
    TooClose {
        /// The hand (2·juggler + 0 right, 1 left).
        hand: u8,
        /// The gap, s.
        gap_s: f64,
        /// Where, s.
        at_s: f64,
    },
    /// The pattern has nothing to export.
    #[error("the pattern has no throws to write out")]
    Empty,
}

/// Why a file cannot be read back.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ImportError {
    /// Not well-formed XML.
    #[error("not a JML file: {0}")]
    Xml(String),
    /// Not valid JSON, or not a JIF object.
    #[error("not a JIF file: {0}")]
    Json(String),
    /// Neither format.
    #[error("neither JML (XML starting with '<') nor JIF (a JSON object starting with '{{')")]
    Unknown,
    /// A rule of the format broken.
    #[error("{0}")]
    Rule(String),
}

/// The balls of a pattern followed through its catches in the steady state: the ball of
/// each throw of the hand period (0-based), and the permutation `perm` such that the
/// ball at a throw one period later is `perm[ball]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Labels {
    /// Per plan index ([`Juggle::plans`]); 0s get `u32::MAX`.
    pub ball: Vec<u32>,
    /// The permutation after one hand period.
    pub perm: Vec<u32>,
}

impl Labels {
    /// The ball at plan `i`'s throw `m` periods later (m < 0: earlier).
    pub fn at(&self, i: usize, m: i64) -> u32 {
        let mut b = self.ball[i];
        if m >= 0 {
            for _ in 0..m {
                b = self.perm[b as usize];
            }
        } else {
            let mut inv = vec![0u32; self.perm.len()];
            for (k, &v) in self.perm.iter().enumerate() {
                inv[v as usize] = k as u32;
            }
            for _ in 0..(-m) {
                b = inv[b as usize];
            }
        }
        b
    }
}

/// [`Labels`] of a juggle: its throws simulated period after period (each ball from its
/// first throw), read once every ball has been caught.
pub fn labels<M: FlightModel>(j: &Juggle<M>) -> Labels {
    let ss = j.siteswap();
    let placed = ss.placed_throws();
    let plans = j.plans();
    let hp = ss.hand_period();
    // (the balls counted as found, should a pattern ever disagree with its average)
    let n = (j.balls() as usize).max(1);
    let max_v = placed.iter().map(|p| p.value as u64).max().unwrap_or(0);
    let warm = max_v / hp.max(1) + 2;
    let mut landing: HashMap<(u64, u8), VecDeque<u32>> = HashMap::new();
    let mut next_id = 0u32;
    let mut relabel: HashMap<u32, u32> = HashMap::new();
    let mut prev: Option<Vec<u32>> = None;
    let mut ball = vec![u32::MAX; plans.len()];
    let mut perm = vec![u32::MAX; n];
    let mut mapped = 0usize;
    let order: Vec<usize> = (0..placed.len()).filter(|&i| placed[i].value > 0).collect();
    for period in 0.. {
        let mut now = vec![u32::MAX; plans.len()];
        for &i in &order {
            let (p, plan) = (&placed[i], &plans[i]);
            let beat = period * hp + p.beat;
            let id = match landing
                .get_mut(&(beat, plan.hand))
                .and_then(|q| q.pop_front())
            {
                Some(b) => b,
                None => {
                    next_id += 1;
                    next_id - 1
                }
            };
            landing
                .entry((beat + p.value as u64, plan.catch_hand))
                .or_default()
                .push_back(id);
            if period >= warm {
                let k = relabel.len() as u32;
                now[i] = (*relabel.entry(id).or_insert(k)).min(n as u32 - 1);
            }
        }
        landing.retain(|_, q| !q.is_empty());
        if period == warm {
            ball.clone_from(&now);
        }
        if let Some(before) = &prev {
            for &i in &order {
                let (a, b) = (before[i] as usize, now[i]);
                if a < n && perm[a] == u32::MAX {
                    perm[a] = b;
                    mapped += 1;
                }
            }
        }
        if period >= warm {
            prev = Some(now);
        }
        if (mapped == n && period > warm) || period > warm + n as u64 + max_v + 2 {
            break;
        }
    }
    Labels { ball, perm }
}

/// The throws of the hand period that fly (no 0s), with their release times (s, in
/// [0, P) where the release is at its beat or after).
fn flying<M: FlightModel>(j: &Juggle<M>) -> Vec<(usize, &PlacedThrow, &ThrowPlan, f64)> {
    let timing = j.timing();
    j.siteswap()
        .placed_throws()
        .iter()
        .zip(j.plans())
        .enumerate()
        .filter(|(_, (p, _))| p.value > 0)
        .map(|(i, (p, plan))| {
            let r = p.beat as f64 * timing.beat_s() - timing.release_lead_s(p.value);
            (i, p, plan, r)
        })
        .collect()
}

/// A number for a file: at most 6 decimals, no trailing zeros, no "-0".
fn num(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s
    }
}

/// XML text with its five special characters escaped.
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// One JML event: a hand at a time, with its transitions.
struct Event {
    t: f64,
    hand: u8,
    at_m: Vec3,
    /// (kind, path 1-based, type and mod of a throw)
    items: Vec<(&'static str, u32, String)>,
}

/// The pattern as Juggling Lab's JML version 3 (module docs), titled `title`.
pub fn jml<M: FlightModel>(j: &Juggle<M>, title: &str) -> Result<String, ExportError> {
    let ss = j.siteswap();
    let timing = j.timing();
    let hands = j.hands();
    let period = ss.hand_period() as f64 * timing.beat_s();
    let throws = flying(j);
    if throws.is_empty() {
        return Err(ExportError::Empty);
    }
    let labels = labels(j);
    let jugglers = ss.jugglers().max(1);
    // an event at absolute time t of the throw of plan i in period 0: its image in
    // [0, P), and the path the symmetry maps onto that ball
    let image = |t: f64, i: usize| -> (f64, u32) {
        let k = (t / period).floor();
        let t0 = (t - k * period).clamp(0.0, period);
        let t0 = if t0 >= period { 0.0 } else { t0 };
        (t0, labels.at(i, -(k as i64)) + 1)
    };
    let mut events: Vec<Event> = Vec::new();
    let mut add = |t: f64, hand: u8, at_m: Vec3, item: (&'static str, u32, String)| match events
        .iter_mut()
        // a multiplex's throws (or catches) at one instant are one event; a catch and a
        // throw at one instant stay two, which the 1 ms rule then refuses
        .find(|e| {
            e.hand == hand
                && (e.t - t).abs() < 1e-9
                && e.items.first().is_some_and(|i| i.0 == item.0)
        }) {
        Some(e) => e.items.push(item),
        None => events.push(Event {
            t,
            hand,
            at_m,
            items: vec![item],
        }),
    };
    for &(i, _, plan, r) in &throws {
        let (t, path) = image(r, i);
        let kind = match &plan.bounce {
            None => String::from("type=\"toss\""),
            Some(b) => {
                // Juggling Lab's floor is a height above its ground, 100 cm below the hands
                let plane = 100.0 + 100.0 * b.floor_point_m[1];
                use super::bounce::Style;
                let forced = matches!(b.style, Style::Force | Style::HyperForce);
                let hyper = matches!(b.style, Style::HyperLift | Style::HyperForce);
                format!(
                    "type=\"bounce\" mod=\"bounceplane={}{}{}\"",
                    num(plane),
                    if forced { ";forced=true" } else { "" },
                    if hyper { ";hyper=true" } else { "" }
                )
            }
        };
        add(t, plan.hand, plan.from_m, ("throw", path, kind));
        let (tc, pc) = image(r + plan.flight_time_s, i);
        add(tc, plan.catch_hand, plan.to_m, ("catch", pc, String::new()));
    }
    // every hand of every juggler has an event (an empty one at its throw point)
    for h in 0..(2 * jugglers) as u8 {
        if !events.iter().any(|e| e.hand == h) {
            events.push(Event {
                t: 0.0,
                hand: h,
                at_m: hands.throw_point(h),
                items: Vec::new(),
            });
        }
    }
    // one hand's events at least 1 ms apart, across the period's end too
    for h in 0..(2 * jugglers) as u8 {
        let mut ts: Vec<f64> = events.iter().filter(|e| e.hand == h).map(|e| e.t).collect();
        ts.sort_by(f64::total_cmp);
        for (k, &t) in ts.iter().enumerate() {
            let next = ts.get(k + 1).copied().unwrap_or(ts[0] + period);
            if ts.len() > 1 && next - t < JML_MIN_EVENT_GAP_S {
                return Err(ExportError::TooClose {
                    hand: h,
                    gap_s: next - t,
                    at_s: t,
                });
            }
        }
    }
    events.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.hand.cmp(&b.hand)));
    let n = labels.perm.len();
    let frames: Vec<(Vec3, [f64; 2])> = (0..jugglers)
        .map(|k| hands.juggler_frame(k, jugglers))
        .collect();
    // where the second half of the period mirrors the first (a 3-ball cascade, 531:
    // the other hand, half a period later), only the first half is written, with a
    // switchdelay symmetry, as Juggling Lab writes such patterns
    let switch = if jugglers == 1 {
        switch_symmetry(&events, &frames, period, &labels.perm)
    } else {
        None
    };
    if let Some((_, half)) = &switch {
        events.retain(|e| e.t < half - 1e-9);
    }
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, "<?xml version=\"1.0\"?>");
    let _ = writeln!(w, "<!DOCTYPE jml SYSTEM \"file://jml.dtd\">");
    let _ = writeln!(w, "<jml version=\"3\">");
    let _ = writeln!(w, "<pattern>");
    let _ = writeln!(w, "<title>{}</title>", xml_escape(title));
    let _ = writeln!(
        w,
        "<info>Written by cascade: the releases and catches of {} flown with the {} model (beat {} s, dwell {} s), at their computed points and times. Juggling Lab redraws drag-free arcs between these events, so its flights are not this model's.</info>",
        xml_escape(ss.text()),
        j.model().name(),
        num(timing.beat_s()),
        num(timing.dwell_s())
    );
    let _ = writeln!(w, "<prop type=\"ball\"/>");
    let _ = writeln!(
        w,
        "<setup jugglers=\"{jugglers}\" paths=\"{n}\" props=\"{}\"/>",
        vec!["1"; n].join(",")
    );
    let _ = writeln!(
        w,
        "<symmetry type=\"delay\" pperm=\"{}\" delay=\"{}\"/>",
        cycles(&labels.perm),
        num(period)
    );
    if let Some((sigma, _)) = &switch {
        let _ = writeln!(
            w,
            "<symmetry type=\"switchdelay\" jperm=\"(1,1*)\" pperm=\"{}\"/>",
            cycles(sigma)
        );
    }
    for (k, (at, f)) in frames.iter().enumerate() {
        // the body 30 cm behind the hands (Juggling Lab puts the hands 30 cm forward)
        let (gx, gy) = (100.0 * at[0] - 30.0 * f[0], -(100.0 * at[2] - 30.0 * f[1]));
        let angle = (-f[0]).atan2(-f[1]).to_degrees();
        let _ = writeln!(
            w,
            "<position x=\"{}\" y=\"{}\" z=\"100\" t=\"0\" angle=\"{}\" juggler=\"{}\"/>",
            num(gx),
            num(gy),
            num(angle),
            k + 1
        );
    }
    for e in &events {
        let jg = (e.hand / 2) as usize;
        let (lx, ly) = local(e, &frames);
        let _ = writeln!(
            w,
            "<event x=\"{}\" y=\"{}\" z=\"{}\" t=\"{}\" hand=\"{}:{}\">",
            num(100.0 * lx),
            num(100.0 * ly),
            num(100.0 * e.at_m[1]),
            num(e.t),
            jg + 1,
            if e.hand % 2 == 0 { "right" } else { "left" }
        );
        for (kind, path, extra) in &e.items {
            if extra.is_empty() {
                let _ = writeln!(w, "<{kind} path=\"{path}\"/>");
            } else {
                let _ = writeln!(w, "<{kind} path=\"{path}\" {extra}/>");
            }
        }
        let _ = writeln!(w, "</event>");
    }
    let _ = writeln!(w, "</pattern>");
    let _ = writeln!(w, "</jml>");
    Ok(x)
}

/// An event's horizontal place in its juggler's frame: (to its right, forward), m.
fn local(e: &Event, frames: &[(Vec3, [f64; 2])]) -> (f64, f64) {
    let (at, f) = frames[(e.hand / 2) as usize];
    let d = [e.at_m[0] - at[0], e.at_m[2] - at[2]];
    (d[0] * -f[1] + d[1] * f[0], d[0] * f[0] + d[1] * f[1])
}

/// The switchdelay symmetry of one juggler's events, if they have it: every event in
/// the second half of the period is the image of one in the first half (half a period
/// earlier, the other hand, mirrored across the juggler: x negated, y and z kept, the
/// same transitions), with one path permutation σ (1-based in the file) whose square is
/// the delay's. Returns σ and the half period.
fn switch_symmetry(
    events: &[Event],
    frames: &[(Vec3, [f64; 2])],
    period: f64,
    delay_perm: &[u32],
) -> Option<(Vec<u32>, f64)> {
    let half = 0.5 * period;
    let n = delay_perm.len();
    let mut sigma = vec![u32::MAX; n];
    let (first, second): (Vec<&Event>, Vec<&Event>) =
        events.iter().partition(|e| e.t < half - 1e-9);
    if first.len() != second.len() || first.is_empty() {
        return None;
    }
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    for e in &first {
        let (lx, ly) = local(e, frames);
        let image = second.iter().find(|o| {
            let (ox, oy) = local(o, frames);
            o.hand == e.hand ^ 1
                && close(o.t, e.t + half)
                && close(ox, -lx)
                && close(oy, ly)
                && close(o.at_m[1], e.at_m[1])
                && o.items.len() == e.items.len()
        })?;
        // one transition of each kind per event, so the paths pair up unambiguously
        for kind in ["throw", "catch"] {
            let a: Vec<_> = e.items.iter().filter(|i| i.0 == kind).collect();
            let b: Vec<_> = image.items.iter().filter(|i| i.0 == kind).collect();
            if a.len() != b.len() || a.len() > 1 {
                return None;
            }
            if let (Some(a), Some(b)) = (a.first(), b.first()) {
                if a.2 != b.2 {
                    return None;
                }
                let (p, q) = (a.1 as usize - 1, b.1 - 1);
                if sigma[p] != u32::MAX && sigma[p] != q {
                    return None;
                }
                sigma[p] = q;
            }
        }
    }
    // a ball that only the second half shows: σ(σ(r)) = pperm(r) gives σ(p) for p = σ(r)
    loop {
        let mut changed = false;
        for r in 0..n {
            let p = sigma[r];
            if (p as usize) < n && sigma[p as usize] == u32::MAX {
                sigma[p as usize] = delay_perm[r];
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let squares =
        is_permutation(&sigma, n) && (0..n).all(|p| sigma[sigma[p] as usize] == delay_perm[p]);
    squares.then_some((sigma, half))
}

/// A permutation of 0..n in cycle notation on 1..n: "(1,3,2)", fixed points as "(k)";
/// the identity "(1)".
fn cycles(perm: &[u32]) -> String {
    let mut seen = vec![false; perm.len()];
    let mut out = String::new();
    for s in 0..perm.len() {
        if seen[s] {
            continue;
        }
        let mut c = vec![];
        let mut k = s;
        while !seen[k] {
            seen[k] = true;
            c.push((k + 1).to_string());
            k = perm[k] as usize;
        }
        if c.len() > 1 {
            out += &format!("({})", c.join(","));
        }
    }
    if out.is_empty() {
        "(1)".into()
    } else {
        out
    }
}

/// A JIF document ([`jif`]): the keys of Passist's schema, in its names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Jif {
    /// The pattern's name and the program that wrote it.
    pub meta: JifMeta,
    /// Where each juggler stands and the point it faces, whole metres (y up).
    pub jugglers: Vec<JifJuggler>,
    /// The hands: 2j right, 2j + 1 left of juggler j.
    pub limbs: Vec<JifLimb>,
    /// The balls.
    pub props: Vec<JifProp>,
    /// One hand period of throws.
    pub throws: Vec<JifThrow>,
    /// The period and the permutations after it.
    pub repetition: JifRepetition,
    /// Passist plays 2.8 × this many beats per second.
    pub time_stretch_factor: f64,
    /// What the schema's whole metres round away, and the timing (ignored by Passist).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cascade: Option<JifCascade>,
}

/// `meta`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JifMeta {
    /// The pattern's name.
    pub name: String,
    /// The writer.
    #[serde(default)]
    pub generator: String,
}

/// `jugglers[]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct JifJuggler {
    /// Name: A, B, ...
    pub name: String,
    /// Position, whole metres [x, y, z].
    pub position: [i64; 3],
    /// The point it faces, whole metres.
    pub look_at: [i64; 3],
}

/// `limbs[]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JifLimb {
    /// The juggler's index.
    pub juggler: u32,
    /// "right hand" or "left hand".
    #[serde(rename = "type")]
    pub kind: String,
}

/// `props[]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JifProp {
    /// Colour.
    pub color: String,
    /// "ball".
    #[serde(rename = "type")]
    pub kind: String,
}

/// `throws[]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JifThrow {
    /// Release, beats from the period's start.
    pub time: f64,
    /// Beats from this throw to the ball's next one (the siteswap value).
    pub duration: f64,
    /// Throwing limb.
    pub from: u32,
    /// Catching limb.
    pub to: u32,
    /// As written.
    pub label: String,
    /// The ball.
    pub prop: u32,
    /// Beats the ball is held before this throw (Passist's key).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dwell: Option<f64>,
}

/// `repetition`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct JifRepetition {
    /// The hand period, beats.
    pub period: u64,
    /// The limb doing limb i's throws in the next period (the identity).
    pub limb_permutation: Vec<u32>,
    /// The prop doing prop i's throws in the next period.
    pub prop_permutation: Vec<u32>,
}

/// The vendor key `cascade`: exact values the schema's types cannot hold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct JifCascade {
    /// Each juggler's exact position, m.
    pub juggler_positions_m: Vec<Vec3>,
    /// The direction each faces [x, z].
    pub juggler_facing: Vec<[f64; 2]>,
    /// Beat, s.
    pub beat_s: f64,
    /// Dwell, s.
    pub dwell_s: f64,
    /// The model.
    pub model: String,
}

/// Passist's colours.
const COLORS: [&str; 8] = [
    "#c0392b", "#0c0d5d", "#f45d20", "#ed4694", "#6f5499", "#00dc3c", "#ffd700", "#f2f2f2",
];

/// The pattern as Passist's JIF (module docs), named `name`.
pub fn jif<M: FlightModel>(j: &Juggle<M>, name: &str) -> Result<Jif, ExportError> {
    let ss = j.siteswap();
    let timing = j.timing();
    let b = timing.beat_s();
    let hp = ss.hand_period();
    let throws = flying(j);
    if throws.is_empty() {
        return Err(ExportError::Empty);
    }
    let labels = labels(j);
    let jugglers = ss.jugglers().max(1);
    let frames: Vec<(Vec3, [f64; 2])> = (0..jugglers)
        .map(|k| j.hands().juggler_frame(k, jugglers))
        .collect();
    let name_of = |k: u32| -> String {
        let mut k = k as usize;
        let mut s = String::new();
        loop {
            s.insert(0, (b'A' + (k % 26) as u8) as char);
            if k < 26 {
                break;
            }
            k = k / 26 - 1;
        }
        s
    };
    let period = hp as f64 * b;
    let mut out: Vec<JifThrow> = throws
        .iter()
        .map(|&(i, p, plan, r)| {
            // a release before the period (an early 1 at beat 0) is the next period's
            let (r, m) = if r < 0.0 { (r + period, 1) } else { (r, 0) };
            JifThrow {
                time: r / b,
                duration: p.value as f64,
                from: plan.hand as u32,
                to: plan.catch_hand as u32,
                label: plan.label.clone(),
                prop: labels.at(i, m),
                dwell: Some(timing.dwell_s() / b),
            }
        })
        .collect();
    out.sort_by(|a, b| a.time.total_cmp(&b.time).then(a.from.cmp(&b.from)));
    Ok(Jif {
        meta: JifMeta {
            name: name.to_string(),
            generator: "cascade".into(),
        },
        jugglers: frames
            .iter()
            .enumerate()
            .map(|(k, (at, f))| JifJuggler {
                name: name_of(k as u32),
                position: at.map(|c| c.round() as i64),
                look_at: [
                    (at[0] + 100.0 * f[0]).round() as i64,
                    0,
                    (at[2] + 100.0 * f[1]).round() as i64,
                ],
            })
            .collect(),
        limbs: (0..2 * jugglers)
            .map(|l| JifLimb {
                juggler: l / 2,
                kind: if l % 2 == 0 {
                    "right hand"
                } else {
                    "left hand"
                }
                .into(),
            })
            .collect(),
        props: (0..labels.perm.len())
            .map(|k| JifProp {
                color: COLORS[k % COLORS.len()].into(),
                kind: "ball".into(),
            })
            .collect(),
        throws: out,
        repetition: JifRepetition {
            period: hp,
            limb_permutation: (0..2 * jugglers).collect(),
            prop_permutation: labels.perm.clone(),
        },
        time_stretch_factor: 1.0 / (PASSIST_BEATS_PER_S * b),
        cascade: Some(JifCascade {
            juggler_positions_m: frames.iter().map(|f| f.0).collect(),
            juggler_facing: frames.iter().map(|f| f.1).collect(),
            beat_s: b,
            dwell_s: timing.dwell_s(),
            model: j.model().name().into(),
        }),
    })
}

/// A pattern read back from JML or JIF: one period of throws.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Imported {
    /// "jml" or "jif".
    pub format: &'static str,
    /// Title (JML) or meta.name (JIF).
    pub title: String,
    /// Jugglers.
    pub jugglers: u32,
    /// Balls (paths or props).
    pub balls: u32,
    /// The period, s (JIF: from its beats and time stretch factor).
    pub period_s: f64,
    /// The ball permutation after a period (0-based).
    pub perm: Vec<u32>,
    /// The throws of a period, in time order.
    pub throws: Vec<ImportedThrow>,
}

/// One throw read back.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportedThrow {
    /// Release time in the period, s.
    pub time_s: f64,
    /// Throwing hand (2·juggler + 0 right, 1 left).
    pub hand: u8,
    /// Catching hand.
    pub catch_hand: u8,
    /// Flight time, s (JML: to its catch event; JIF: duration - dwell beats).
    pub flight_time_s: f64,
    /// The ball, 0-based.
    pub ball: u32,
    /// The throw's label (JIF) or type (JML).
    pub label: String,
    /// Release point in the world frame (JML), m.
    pub release_m: Option<Vec3>,
    /// Catch point in the world frame (JML), m.
    pub catch_m: Option<Vec3>,
}

/// Reads a JML or JIF pattern (by its first character), applying the format's rules.
pub fn import(text: &str) -> Result<Imported, ImportError> {
    match text.trim_start().chars().next() {
        Some('<') => import_jml(text),
        Some('{') => import_jif(text),
        _ => Err(ImportError::Unknown),
    }
}

fn rule(s: impl Into<String>) -> ImportError {
    ImportError::Rule(s.into())
}

/// A permutation of 1..n in cycle notation (or an explicit mapping "2,3,1"), 0-based.
fn parse_perm(s: &str, n: usize) -> Result<Vec<u32>, ImportError> {
    let bad = |why: &str| rule(format!("pperm \"{s}\": {why}"));
    let mut perm: Vec<u32> = (0..n as u32).collect();
    let t = s.trim();
    if !t.starts_with('(') {
        let v: Vec<u32> = t
            .split(',')
            .map(|x| x.trim().parse::<u32>().map_err(|_| bad("number format")))
            .collect::<Result<_, _>>()?;
        if v.len() != n {
            return Err(bad(&format!("must have {n} elements in mapping")));
        }
        for (k, &x) in v.iter().enumerate() {
            if x < 1 || x as usize > n {
                return Err(bad("out of range"));
            }
            perm[k] = x - 1;
        }
    } else {
        let mut seen = vec![false; n];
        for group in t.split(')') {
            let g = group.trim();
            if g.is_empty() {
                continue;
            }
            let g = g
                .strip_prefix('(')
                .ok_or_else(|| bad("parenthesis not grouped"))?;
            let c: Vec<usize> = g
                .split(',')
                .map(|x| x.trim().parse::<usize>().map_err(|_| bad("number format")))
                .collect::<Result<_, _>>()?;
            for &x in &c {
                if x < 1 || x > n {
                    return Err(bad("out of range"));
                }
                if seen[x - 1] {
                    return Err(bad("not one-to-one"));
                }
                seen[x - 1] = true;
            }
            for k in 0..c.len() {
                perm[c[k] - 1] = (c[(k + 1) % c.len()] - 1) as u32;
            }
        }
    }
    if !is_permutation(&perm, n) {
        return Err(bad("not one-to-one"));
    }
    Ok(perm)
}

/// Whether `p` maps 0..n one-to-one onto 0..n.
fn is_permutation(p: &[u32], n: usize) -> bool {
    let mut hit = vec![false; n];
    p.len() == n
        && p.iter()
            .all(|&v| (v as usize) < n && !std::mem::replace(&mut hit[v as usize], true))
}

fn attr_f64(node: roxmltree::Node, name: &str, default: Option<f64>) -> Result<f64, ImportError> {
    match node.attribute(name) {
        Some(v) => v
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                rule(format!(
                    "line {}: <{}> {name}=\"{v}\" is not a number",
                    node.document().text_pos_at(node.range().start).row,
                    node.tag_name().name()
                ))
            }),
        None => default.ok_or_else(|| {
            rule(format!(
                "line {}: <{}> needs {name}",
                node.document().text_pos_at(node.range().start).row,
                node.tag_name().name()
            ))
        }),
    }
}

/// A JML pattern (module docs for the rules it checks).
fn import_jml(text: &str) -> Result<Imported, ImportError> {
    let doc = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| ImportError::Xml(e.to_string()))?;
    let root = doc.root_element();
    if root.tag_name().name() != "jml" {
        return Err(rule("the root element is not <jml>"));
    }
    let version = root.attribute("version").unwrap_or("3");
    let newer = version
        .split('.')
        .map(|p| p.parse::<u32>().unwrap_or(u32::MAX))
        .cmp([3u32]);
    if newer == std::cmp::Ordering::Greater {
        return Err(rule(format!("JML version {version} is newer than 3")));
    }
    let pattern = root
        .children()
        .find(|n| n.has_tag_name("pattern"))
        .ok_or_else(|| rule("no <pattern>"))?;
    let el = |name: &'static str| pattern.children().filter(move |n| n.has_tag_name(name));
    let title = el("title")
        .next()
        .and_then(|n| n.text())
        .unwrap_or("")
        .trim()
        .to_string();
    let props = el("prop").count().max(1);
    let setup = el("setup").next().ok_or_else(|| rule("no <setup>"))?;
    let jugglers = attr_f64(setup, "jugglers", Some(1.0))?;
    let paths = attr_f64(setup, "paths", None)?;
    if jugglers < 1.0 || jugglers.fract() != 0.0 || paths < 1.0 || paths.fract() != 0.0 {
        return Err(rule(
            "Error in <setup> tag: jugglers and paths are whole numbers ≥ 1",
        ));
    }
    let (jugglers, paths) = (jugglers as u32, paths as usize);
    if let Some(list) = setup.attribute("props") {
        let v: Vec<&str> = list.split(',').collect();
        if v.len() != paths {
            return Err(rule("Wrong number of prop assignments in <setup> tag"));
        }
        let mut used = vec![false; props];
        for t in v {
            let k: usize = t
                .trim()
                .parse()
                .map_err(|_| rule("Number format error prop assignment in <setup> tag"))?;
            if k < 1 || k > props {
                return Err(rule("Prop number out of range in <setup> tag"));
            }
            used[k - 1] = true;
        }
        if let Some(k) = used.iter().position(|u| !u) {
            return Err(rule(format!("Prop {} is not used by any path", k + 1)));
        }
    } else if props > 1 {
        return Err(rule("Prop 2 is not used by any path"));
    }
    let delays: Vec<_> = el("symmetry")
        .filter(|n| {
            n.attribute("type")
                .is_some_and(|t| t.eq_ignore_ascii_case("delay"))
        })
        .collect();
    if delays.len() != 1 {
        return Err(rule(format!(
            "exactly one delay symmetry is needed, the pattern has {}",
            delays.len()
        )));
    }
    let others: Vec<_> = el("symmetry")
        .filter(|n| {
            !n.attribute("type")
                .is_some_and(|t| t.eq_ignore_ascii_case("delay"))
        })
        .collect();
    let period = attr_f64(delays[0], "delay", None)?;
    if period < JML_MIN_EVENT_GAP_S {
        return Err(rule("the delay (loop time) must be at least 0.001 s"));
    }
    let perm = parse_perm(delays[0].attribute("pperm").unwrap_or(""), paths)?;
    // at most one switchdelay, each juggler to itself with its hands swapped, whose
    // path permutation squared is the delay's
    let switch = match &others[..] {
        [] => None,
        [sd] if sd
            .attribute("type")
            .is_some_and(|t| t.eq_ignore_ascii_case("switchdelay")) =>
        {
            let jperm = sd.attribute("jperm").unwrap_or("");
            let want: String = (1..=jugglers).map(|k| format!("({k},{k}*)")).collect();
            if jperm.replace(' ', "") != want {
                return Err(rule(format!(
                    "a switchdelay with jperm \"{jperm}\" is not read back (only {want})"
                )));
            }
            let sigma = parse_perm(sd.attribute("pperm").unwrap_or(""), paths)?;
            if (0..paths).any(|p| sigma[sigma[p] as usize] != perm[p]) {
                return Err(rule(
                    "Switchdelay symmetry not compatible with delay symmetry",
                ));
            }
            Some(sigma)
        }
        _ => {
            return Err(rule(
                "only a delay and at most one switchdelay symmetry are read back",
            ))
        }
    };
    // the jugglers' frames from their positions (the first of each)
    let mut frames: Vec<Option<(f64, f64, f64)>> = vec![None; jugglers as usize];
    for p in el("position") {
        let k = attr_f64(p, "juggler", Some(1.0))? as usize;
        if k < 1 || k > jugglers as usize {
            return Err(rule("Juggler number is out of range"));
        }
        if frames[k - 1].is_none() {
            frames[k - 1] = Some((
                attr_f64(p, "x", None)?,
                attr_f64(p, "y", None)?,
                attr_f64(p, "angle", Some(0.0))?,
            ));
        }
    }
    // (t, hand, kind, path, world point)
    struct Tr {
        t: f64,
        hand: u8,
        throw: bool,
        path: usize,
        at: Vec3,
        kind: String,
    }
    let mut trs: Vec<Tr> = Vec::new();
    let mut hand_times: HashMap<u8, Vec<f64>> = HashMap::new();
    // the events as written: (t, juggler, hand, local x, y, z, transitions)
    type Raw = (f64, u32, u32, f64, f64, f64, Vec<(bool, usize, String)>);
    let mut raw: Vec<Raw> = Vec::new();
    for e in el("event") {
        let t = attr_f64(e, "t", None)?;
        let hand = e
            .attribute("hand")
            .ok_or_else(|| rule("Must specify hand in event"))?;
        let (jn, side) = match hand.split_once(':') {
            Some((a, b)) => (
                a.trim()
                    .parse::<u32>()
                    .map_err(|_| rule(format!("Unrecognized hand name '{hand}'")))?,
                b,
            ),
            None => (1, hand),
        };
        let h = match side.trim().to_ascii_lowercase().as_str() {
            "right" => 0,
            "left" => 1,
            _ => return Err(rule(format!("Unrecognized hand name '{hand}'"))),
        };
        if jn < 1 || jn > jugglers {
            return Err(rule("Juggler number is out of range"));
        }
        let mut items = Vec::new();
        for tr in e.children().filter(|n| n.is_element()) {
            let name = tr.tag_name().name();
            if name == "holding" {
                continue;
            }
            if name != "throw" && name != "catch" {
                return Err(rule(format!("<{name}> is not a transition JML reads")));
            }
            let p = attr_f64(tr, "path", None)
                .map_err(|_| rule("Must specify path attribute in <event> tag"))?;
            if p < 1.0 || p > paths as f64 || p.fract() != 0.0 {
                return Err(rule("Path number is out of range"));
            }
            let kind = tr.attribute("type").unwrap_or("toss").to_string();
            items.push((name == "throw", p as usize - 1, kind));
        }
        raw.push((
            t,
            jn,
            h,
            attr_f64(e, "x", None)?,
            attr_f64(e, "y", Some(0.0))?,
            attr_f64(e, "z", Some(0.0))?,
            items,
        ));
    }
    // a switchdelay makes every event's image half a period later in the other hand,
    // mirrored across its juggler, its paths mapped by σ
    if let Some(sigma) = &switch {
        let images: Vec<Raw> = raw
            .iter()
            .map(|(t, jn, h, x, y, z, items)| {
                let items = items
                    .iter()
                    .map(|(th, p, k)| (*th, sigma[*p] as usize, k.clone()))
                    .collect();
                (t + 0.5 * period, *jn, 1 - h, -x, *y, *z, items)
            })
            .collect();
        raw.extend(images);
    }
    let mut inverse = vec![0u32; paths];
    for (k, &v) in perm.iter().enumerate() {
        inverse[v as usize] = k as u32;
    }
    let mut powers_of: HashMap<i64, Vec<u32>> = HashMap::new();
    for (t, jn, h, lx, ly, lz, items) in raw {
        let hand_ix = (2 * (jn - 1) + h) as u8;
        // local to world: the body at the juggler's position, the hands 30 cm forward
        let (ox, oy, a) = frames[(jn - 1) as usize].unwrap_or((0.0, 0.0, 0.0));
        let (s, c) = a.to_radians().sin_cos();
        let (gx, gy) = (ox + lx * c - (ly + 30.0) * s, oy + lx * s + (ly + 30.0) * c);
        let at = [gx / 100.0, lz / 100.0, -gy / 100.0];
        // an event k periods on is the image of one in [0, P) whose paths are pperm^-k
        let k = (t / period).floor();
        if k.abs() > 1e6 {
            return Err(rule(format!(
                "an event at t = {t} s, beyond a million periods"
            )));
        }
        let t0 = (t - k * period).clamp(0.0, period);
        let t0 = if t0 >= period { 0.0 } else { t0 };
        let ki = k as i64;
        let power = powers_of
            .entry(ki)
            .or_insert_with(|| {
                if ki >= 0 {
                    perm_power(&inverse, ki as u64)
                } else {
                    perm_power(&perm, ki.unsigned_abs())
                }
            })
            .clone();
        let back = |p: usize| power[p] as usize;
        hand_times.entry(hand_ix).or_default().push(t0);
        for (throw, p, kind) in items {
            trs.push(Tr {
                t: t0,
                hand: hand_ix,
                throw,
                path: back(p),
                at,
                kind,
            });
        }
    }
    for (h, ts) in &mut hand_times {
        ts.sort_by(f64::total_cmp);
        for k in 0..ts.len() {
            let next = ts.get(k + 1).copied().unwrap_or(ts[0] + period);
            if ts.len() > 1 && next - ts[k] < JML_MIN_EVENT_GAP_S - 1e-9 {
                return Err(rule(format!(
                    "Events for {} hand of juggler {} are too close in time",
                    if h % 2 == 0 { "right" } else { "left" },
                    h / 2 + 1
                )));
            }
        }
    }
    for h in 0..(2 * jugglers) as u8 {
        if !hand_times.contains_key(&h) {
            return Err(rule(format!(
                "No events for {} hand of juggler {}",
                if h % 2 == 0 { "right" } else { "left" },
                h / 2 + 1
            )));
        }
    }
    // unroll each path over the periods its orbit needs: an image k periods later of a
    // transition on path q is on path perm^k(q)
    let order = {
        let mut o = 1usize;
        for s in 0..paths {
            let (mut k, mut len) = (perm[s] as usize, 1usize);
            while k != s {
                k = perm[k] as usize;
                len += 1;
            }
            o = o / gcd(o, len) * len;
            if o > 1_000_000 {
                return Err(rule("the path permutation's order is beyond 1000000"));
            }
        }
        o
    };
    let mut timeline: Vec<Vec<(f64, usize)>> = vec![Vec::new(); paths];
    let mut powers: Vec<u32> = (0..paths as u32).collect(); // perm^k
    for k in 0..order {
        for (idx, tr) in trs.iter().enumerate() {
            timeline[powers[tr.path] as usize].push((tr.t + k as f64 * period, idx));
        }
        powers = powers.iter().map(|&q| perm[q as usize]).collect();
    }
    let mut throws = Vec::new();
    for (p, line) in timeline.iter_mut().enumerate() {
        if line.is_empty() {
            return Err(rule(format!("No events for path {}", p + 1)));
        }
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = line.len();
        for k in 0..n {
            let (t, i) = line[k];
            let (t2, i2) = line[(k + 1) % n];
            let (a, b) = (&trs[i], &trs[i2]);
            if a.throw == b.throw {
                return Err(rule(format!(
                    "Successive {} on path {}",
                    if a.throw { "throws" } else { "catches" },
                    p + 1
                )));
            }
            if !a.throw && a.hand != b.hand {
                return Err(rule(format!("Hand changed during carry on path {}", p + 1)));
            }
            // the throws of the period itself (the first image of each transition)
            if a.throw && t < period {
                let t2 = if k + 1 == n {
                    t2 + order as f64 * period
                } else {
                    t2
                };
                throws.push(ImportedThrow {
                    time_s: t,
                    hand: a.hand,
                    catch_hand: b.hand,
                    flight_time_s: t2 - t,
                    ball: p as u32,
                    label: a.kind.clone(),
                    release_m: Some(a.at),
                    catch_m: Some(b.at),
                });
            }
        }
    }
    throws.sort_by(|a, b| a.time_s.total_cmp(&b.time_s).then(a.hand.cmp(&b.hand)));
    Ok(Imported {
        format: "jml",
        title,
        jugglers,
        balls: paths as u32,
        period_s: period,
        perm,
        throws,
    })
}

/// `perm` applied `k` times, by squaring.
fn perm_power(perm: &[u32], mut k: u64) -> Vec<u32> {
    let mut out: Vec<u32> = (0..perm.len() as u32).collect();
    let mut base = perm.to_vec();
    while k > 0 {
        if k & 1 == 1 {
            out = out.iter().map(|&x| base[x as usize]).collect();
        }
        base = base.iter().map(|&x| base[x as usize]).collect();
        k >>= 1;
    }
    out
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// A JIF pattern: Passist's keys, checked for the schema's types and for the throws
/// Passist keeps (times, durations and limbs ≥ 0, limbs and props in range).
fn import_jif(text: &str) -> Result<Imported, ImportError> {
    let jif: Jif = serde_json::from_str(text).map_err(|e| ImportError::Json(e.to_string()))?;
    let limbs = jif.limbs.len() as u32;
    let props = jif.props.len() as u32;
    let jugglers = jif.jugglers.len() as u32;
    if !(jif.time_stretch_factor.is_finite() && jif.time_stretch_factor > 0.0) {
        return Err(rule("timeStretchFactor must be a positive number"));
    }
    for l in &jif.limbs {
        if l.juggler >= jugglers {
            return Err(rule(format!("limb of juggler {} of {jugglers}", l.juggler)));
        }
    }
    let beat = 1.0 / (PASSIST_BEATS_PER_S * jif.time_stretch_factor);
    let rep = &jif.repetition;
    if props == 0 || !is_permutation(&rep.prop_permutation, props as usize) {
        return Err(rule(
            "repetition.propPermutation is not a permutation of the props",
        ));
    }
    let mut throws = Vec::new();
    for (k, t) in jif.throws.iter().enumerate() {
        if !(t.time >= 0.0 && t.duration >= 0.0)
            || t.from >= limbs
            || t.to >= limbs
            || t.prop >= props
        {
            return Err(rule(format!(
                "throws[{k}]: time and duration ≥ 0, from and to < {limbs} limbs, prop < {props} props"
            )));
        }
        throws.push(ImportedThrow {
            time_s: t.time * beat,
            hand: t.from as u8,
            catch_hand: t.to as u8,
            flight_time_s: (t.duration - t.dwell.unwrap_or(0.0)) * beat,
            ball: t.prop,
            label: t.label.clone(),
            release_m: None,
            catch_m: None,
        });
    }
    Ok(Imported {
        format: "jif",
        title: jif.meta.name.clone(),
        jugglers,
        balls: props,
        period_s: rep.period as f64 * beat,
        perm: rep.prop_permutation.clone(),
        throws,
    })
}
