//! The pattern generator: every siteswap with a number of balls, a largest throw and a
//! period, found by a search over the state graph (not a filter over all sequences), as
//! Juggling Lab's generator lists them.
//!
//! A state says how many balls land in each coming slot (an offset in steps and a
//! throwing slot: the hand of the beat asynchronously, each hand of each juggler
//! synchronously). At each step every slot throws the balls that land there (at most
//! `multiplex` at once), each to a later slot no more than `max_throw` beats ahead; a
//! pattern of period p is a closed walk of p steps. Each pattern is listed once up to
//! rotation, as its rotation that is greatest throw by throw ("531", not "315"), found
//! with the Fredricksen-Kessler-Maiorana prefix test while the walk is built, so no
//! sequence is ever generated twice; repetitions such as 333333 are listed at period 6.
//! With `rotations`, every rotation is listed: the closed walks from every state.
//! `prime` keeps the walks that visit no state twice (then the period may be left open:
//! no prime pattern is longer than the number of states). `ground` keeps the patterns
//! that pass through the ground state (the balls in the earliest slots), `excited` the
//! others.
//!
//! Counts agree with brute force and with the closed forms: with exactly b balls and
//! throws up to b·p, (b+1)^p − b^p sequences of length p (rotations counted separately;
//! Buhler, Eisenbud, Graham & Wright 1994).
//!
//! ```
//! use cascade::pattern::generate::{generate, GenerateSpec};
//! // the 3-ball patterns of period 3 with throws up to 5, each as its greatest rotation
//! let mut found = generate(&GenerateSpec::new(3, 5).period(3, 3), false, None).unwrap();
//! found.patterns.sort();
//! assert_eq!(found.patterns, ["333", "423", "441", "504", "522", "531"]);
//! ```

use super::siteswap::{push_count, push_separated};
use regex_lite::Regex;
use serde::Serialize;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// Most states a search may have.
pub const MAX_STATES: u128 = 2_000_000;

/// Most patterns [`generate`] keeps in memory (stream with [`generate_each`] for more).
pub const MAX_LISTED: u64 = 1_000_000;

/// Largest `max_throw` (one character per throw, `z` = 35).
pub const MAX_THROW: u32 = 35;

/// Longest period searched, in steps (a beat, or a pair): the depth of the search.
pub const MAX_PERIOD: u64 = 4096;

/// Most jugglers.
pub const MAX_JUGGLERS: u32 = 8;

/// Most balls one hand may throw at once.
pub const MAX_MULTIPLEX: u32 = 7;

/// Which patterns a search keeps, against the ground state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
pub enum Ground {
    /// All.
    #[default]
    Any,
    /// Those that pass through the ground state.
    Ground,
    /// Those that do not.
    Excited,
}

/// What to generate. Built with [`GenerateSpec::new`] and its setters; checked by
/// [`generate`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenerateSpec {
    /// Balls (in all, over every juggler).
    pub balls: u32,
    /// Largest throw value in beats.
    pub max_throw: u32,
    /// Shortest period in beats (None: 1).
    pub period_min: Option<u64>,
    /// Longest period in beats (None: open, prime patterns only).
    pub period_max: Option<u64>,
    /// Ground or excited only.
    pub ground: Ground,
    /// Only prime patterns (no state visited twice).
    pub prime: bool,
    /// Synchronous patterns (both hands of a juggler throw together; even values).
    pub sync: bool,
    /// Most balls one hand throws at once (1: no multiplex).
    pub multiplex: u32,
    /// Jugglers (passing when more than 1).
    pub jugglers: u32,
    /// Regular expressions the pattern text must match (all of them).
    pub include: Vec<String>,
    /// Regular expressions it must not match (any of them).
    pub exclude: Vec<String>,
    /// Every rotation, not one per pattern.
    pub rotations: bool,
    /// Stop after this many patterns.
    pub limit: Option<u64>,
    /// Let a hand catch balls from different throws at once (Juggling Lab's `-mf`). Off,
    /// as in Juggling Lab: apart from holds (a 2 back into the same hand), the balls a
    /// hand catches together come from one multiplexed throw (a cluster such as [33]).
    pub simultaneous_catches: bool,
    /// Allow clusters: one multiplexed throw sending two balls with the same value to the
    /// same hand ([33]). On, as in Juggling Lab (`-mc` turns it off).
    pub clusters: bool,
    /// Only patterns with a multiplexed throw that holds no ball (no 2 back into the same
    /// hand inside its brackets): Juggling Lab's "true multiplexing" (`-mt`).
    pub true_multiplex: bool,
    /// Passing: only patterns in which every juggler's throws reach juggler 1 through
    /// the others (Juggling Lab's `-cp`).
    pub connected: bool,
    /// Passing: list every relabelling of the jugglers (Juggling Lab's `-jp`). Off, as in
    /// Juggling Lab: a pattern is kept only when each juggler's throws outrank the next
    /// juggler's by Juggling Lab's score (so <3p|3p><3|4p><3|3>-type relabellings are
    /// listed once; ties keep both).
    pub juggler_permutations: bool,
}

impl GenerateSpec {
    /// Every pattern with `balls` balls and throws up to `max_throw`: async, one
    /// juggler, no multiplex, period still to set (or `prime`).
    pub fn new(balls: u32, max_throw: u32) -> Self {
        Self {
            balls,
            max_throw,
            period_min: None,
            period_max: None,
            ground: Ground::Any,
            prime: false,
            sync: false,
            multiplex: 1,
            jugglers: 1,
            include: Vec::new(),
            exclude: Vec::new(),
            rotations: false,
            limit: None,
            simultaneous_catches: false,
            clusters: true,
            true_multiplex: false,
            connected: false,
            juggler_permutations: false,
        }
    }

    /// Periods from `min` to `max` beats.
    pub fn period(mut self, min: u64, max: u64) -> Self {
        self.period_min = Some(min);
        self.period_max = Some(max);
        self
    }

    /// Only prime patterns.
    pub fn prime(mut self, prime: bool) -> Self {
        self.prime = prime;
        self
    }

    /// Ground or excited only.
    pub fn ground(mut self, ground: Ground) -> Self {
        self.ground = ground;
        self
    }

    /// Synchronous patterns.
    pub fn sync(mut self, sync: bool) -> Self {
        self.sync = sync;
        self
    }

    /// At most `k` balls thrown at once by one hand.
    pub fn multiplex(mut self, k: u32) -> Self {
        self.multiplex = k;
        self
    }

    /// Jugglers.
    pub fn jugglers(mut self, j: u32) -> Self {
        self.jugglers = j;
        self
    }

    /// Every rotation.
    pub fn rotations(mut self, r: bool) -> Self {
        self.rotations = r;
        self
    }

    /// Stop after `n` patterns.
    pub fn limit(mut self, n: u64) -> Self {
        self.limit = Some(n);
        self
    }

    /// Let a hand catch balls from different throws at once.
    pub fn simultaneous_catches(mut self, on: bool) -> Self {
        self.simultaneous_catches = on;
        self
    }

    /// Allow clustered throws ([33]).
    pub fn clusters(mut self, on: bool) -> Self {
        self.clusters = on;
        self
    }

    /// Only patterns with a multiplex that holds no ball.
    pub fn true_multiplex(mut self, on: bool) -> Self {
        self.true_multiplex = on;
        self
    }

    /// Only connected passing patterns.
    pub fn connected(mut self, on: bool) -> Self {
        self.connected = on;
        self
    }

    /// Every relabelling of the jugglers.
    pub fn juggler_permutations(mut self, on: bool) -> Self {
        self.juggler_permutations = on;
        self
    }

    /// Keep patterns matching `re`.
    pub fn include(mut self, re: &str) -> Self {
        self.include.push(re.to_string());
        self
    }

    /// Drop patterns matching `re`.
    pub fn exclude(mut self, re: &str) -> Self {
        self.exclude.push(re.to_string());
        self
    }
}

/// Why a search cannot run.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum GenerateError {
    /// A value out of its range.
    #[error("{name} = {value} is out of range: {range}")]
    OutOfRange {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: u64,
        /// What is allowed.
        range: String,
    },
    /// The period range is empty.
    #[error("the period range {min}-{max} is empty (the first must not exceed the second)")]
    EmptyPeriodRange {
        /// Shortest.
        min: u64,
        /// Longest.
        max: u64,
    },
    /// No period and not prime: the list would be infinite.
    #[error("a period is needed (or prime patterns only, whose period the largest throw bounds)")]
    NeedPeriod,
    /// Prime patterns with the period left open could be longer than the search goes.
    #[error("prime patterns here can be as long as the {states} states; at most {max} are searched: give a period")]
    OpenPeriodTooLong {
        /// States (the longest possible prime period).
        states: u64,
        /// The longest period searched.
        max: u64,
    },
    /// A synchronous period must be even.
    #[error(
        "synchronous patterns have even periods (a pair takes 2 beats): {min}-{max} holds none"
    )]
    OddSyncPeriod {
        /// Shortest.
        min: u64,
        /// Longest.
        max: u64,
    },
    /// The state does not fit the search's 128-bit word.
    #[error("the search is too large: {cells} landing slots of {bits} bits each exceed 128 (lower the largest throw, the jugglers or the multiplex)")]
    TooWide {
        /// Slots (offsets × hands).
        cells: u32,
        /// Bits per slot.
        bits: u32,
    },
    /// Too many states.
    #[error(
        "the search has {states} states, more than {max} (lower the largest throw or the balls)"
    )]
    TooManyStates {
        /// States.
        states: u128,
        /// The limit.
        max: u128,
    },
    /// A regular expression that does not compile.
    #[error("cannot read the regular expression '{pattern}': {message}")]
    BadRegex {
        /// The expression.
        pattern: String,
        /// Why.
        message: String,
    },
    /// A filter that only applies with another setting.
    #[error("{option} applies only with {needs}")]
    Needs {
        /// The filter.
        option: &'static str,
        /// What it needs.
        needs: &'static str,
    },
    /// More patterns than [`generate`] keeps.
    #[error("more than {0} patterns: set a limit, count them, or stream them (cascade generate prints them as it finds them)")]
    TooMany(u64),
}

/// What a search found. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Generated {
    /// Patterns found (all of them, or up to the limit).
    pub count: u64,
    /// The patterns, as siteswap text, in the order found (None when only counted).
    pub patterns: Vec<String>,
}

/// The rhythm of a search: slots per step, beats per step, cell layout.
struct Rhythm {
    balls: u32,
    /// Throwing slots per step: jugglers (async) or 2 · jugglers (sync; slot 2j the
    /// left hand of juggler j, 2j + 1 the right).
    slots: u32,
    /// Steps a ball may fly (the largest throw in steps).
    width: u32,
    /// Beats per step (1 async, 2 sync).
    beat: u32,
    /// Bits per cell, and its mask.
    bits: u32,
    mask: u128,
    capacity: u32,
    jugglers: u32,
    sync: bool,
}

type State = u128;

/// One throw of a walk.
#[derive(Clone, Copy, Debug)]
struct Thrown {
    /// The step it is thrown at.
    step: usize,
    /// The throwing slot.
    from: u32,
    /// Steps in the air.
    steps: u32,
    /// The landing slot.
    to: u32,
}

impl Rhythm {
    fn cells(&self) -> u32 {
        self.width * self.slots
    }

    fn get(&self, s: State, cell: u32) -> u32 {
        ((s >> (cell * self.bits)) & self.mask) as u32
    }

    fn add(&self, s: State, cell: u32) -> State {
        s + (1u128 << (cell * self.bits))
    }

    /// The state after one step, before the throws: offset 0 dropped.
    fn shift(&self, s: State) -> State {
        let by = self.slots * self.bits;
        if by >= 128 {
            0
        } else {
            s >> by
        }
    }

    /// Whether `from` can become `to` in `k` steps: every ball of `from` landing after
    /// them lands where `to` has at least as many (a necessary condition).
    fn can_reach(&self, from: State, to: State, k: u64) -> bool {
        if k >= self.width as u64 {
            return true;
        }
        let off = k as u32 * self.slots;
        (off..self.cells()).all(|c| self.get(from, c) <= self.get(to, c - off))
    }

    /// Whether a state is ground: no cell holds two, every cell before the last offset
    /// holding a ball holds one.
    fn is_ground(&self, s: State) -> bool {
        let cells = self.cells();
        if (0..cells).any(|c| self.get(s, c) > 1) {
            return false;
        }
        match (0..cells).rev().find(|&c| self.get(s, c) > 0) {
            None => true,
            Some(last) => {
                let last_offset = last / self.slots;
                (0..last_offset * self.slots).all(|c| self.get(s, c) == 1)
            }
        }
    }

    /// Every state with the balls in the cells (at most `capacity` each).
    fn states(&self) -> Vec<State> {
        let mut out = Vec::new();
        fn rec(r: &Rhythm, cell: u32, left: u32, s: State, out: &mut Vec<State>) {
            if left == 0 {
                out.push(s);
                return;
            }
            if cell == r.cells() {
                return;
            }
            let mut s2 = s;
            for k in 0..=left.min(r.capacity) {
                if k > 0 {
                    s2 = r.add(s2, cell);
                }
                rec(r, cell + 1, left - k, s2, out);
            }
        }
        rec(self, 0, self.balls, 0, &mut out);
        out
    }

    /// How many states there are (counted, not listed).
    fn state_count(&self) -> u128 {
        // ways[n]: states of the cells so far holding n balls
        let b = self.balls as usize;
        let mut ways = vec![0u128; b + 1];
        ways[0] = 1;
        for _ in 0..self.cells() {
            let mut next = vec![0u128; b + 1];
            for (n, &w) in ways.iter().enumerate() {
                for k in 0..=(self.capacity as usize).min(b - n) {
                    next[n + k] = next[n + k].saturating_add(w);
                }
            }
            ways = next;
        }
        ways[b]
    }

    /// Every step from `s`: (the move's key, the next state). A key is, slot by slot,
    /// the throws' targets (steps − 1) · slots + landing slot + 1 in decreasing order,
    /// then 0; keys compare moves throw by throw (an empty hand, a 0, is the least).
    fn moves(&self, s: State, out: &mut Vec<(Vec<u16>, State)>) {
        out.clear();
        let base = self.shift(s);
        let counts: Vec<u32> = (0..self.slots).map(|c| self.get(s, c)).collect();
        let targets: Vec<u32> = (0..self.cells()).rev().collect();
        let mut key = Vec::new();
        self.fill(0, &counts, &targets, 0, base, &mut key, out);
    }

    /// Chooses the targets of slot `slot`'s remaining balls (`from` on in `targets`,
    /// non-increasing), then the next slot's.
    #[allow(clippy::too_many_arguments)]
    fn fill(
        &self,
        slot: u32,
        counts: &[u32],
        targets: &[u32],
        from: usize,
        s: State,
        key: &mut Vec<u16>,
        out: &mut Vec<(Vec<u16>, State)>,
    ) {
        if slot == self.slots {
            out.push((key.clone(), s));
            return;
        }
        let taken = key.iter().rev().take_while(|&&k| k != 0).count() as u32;
        if taken == counts[slot as usize] {
            key.push(0);
            self.fill(slot + 1, counts, targets, 0, s, key, out);
            key.pop();
            return;
        }
        for (i, &t) in targets.iter().enumerate().skip(from) {
            if self.get(s, t) >= self.capacity {
                continue;
            }
            key.push(t as u16 + 1);
            self.fill(slot, counts, targets, i, self.add(s, t), key, out);
            key.pop();
        }
    }

    /// The throws of a walk, step by step and slot by slot.
    fn throws(&self, keys: &[Vec<u16>]) -> Vec<Thrown> {
        let mut out = Vec::new();
        for (step, key) in keys.iter().enumerate() {
            let mut from = 0u32;
            for &k in key {
                if k == 0 {
                    from += 1;
                    continue;
                }
                let k = k as u32 - 1;
                out.push(Thrown {
                    step,
                    from,
                    steps: k / self.slots + 1,
                    to: k % self.slots,
                });
            }
        }
        out
    }

    /// The text of one move from its key.
    fn text(&self, key: &[u16], out: &mut String) {
        let mut parts: Vec<String> = Vec::with_capacity(self.slots as usize);
        let mut slot = 0u32;
        let mut throws: Vec<String> = Vec::new();
        for &k in key {
            if k == 0 {
                let t = match throws.len() {
                    0 => "0".to_string(),
                    1 => throws[0].clone(),
                    // a '/' after a pass, so that the next value is not read as its
                    // juggler: [3p/2]
                    _ if self.jugglers > 1 => format!("[{}]", throws.join("/")),
                    _ => {
                        let mut m = String::from("[");
                        for t in &throws {
                            push_separated(&mut m, t);
                        }
                        m.push(']');
                        m
                    }
                };
                parts.push(t);
                throws.clear();
                slot += 1;
                continue;
            }
            let k = k as u32 - 1;
            let (steps, to) = (k / self.slots + 1, k % self.slots);
            let value = steps * self.beat;
            let mut t = String::new();
            push_count(&mut t, value);
            let (from_j, to_j, cross) = if self.sync {
                (slot / 2, to / 2, slot % 2 != to % 2)
            } else {
                (slot, to, false)
            };
            if cross {
                t.push('x');
            }
            if from_j != to_j {
                if self.jugglers == 2 {
                    t.push('p');
                } else {
                    t.push_str(&format!("p{}", to_j + 1));
                }
            }
            throws.push(t);
        }
        let per_juggler: Vec<String> = if self.sync {
            parts
                .chunks(2)
                .map(|p| format!("({},{})", p[0], p.get(1).map(String::as_str).unwrap_or("0")))
                .collect()
        } else {
            parts
        };
        if self.jugglers > 1 {
            out.push('<');
            out.push_str(&per_juggler.join("|"));
            out.push('>');
        } else {
            for part in &per_juggler {
                push_separated(out, part);
            }
        }
    }
}

/// The search of one spec, after its checks.
struct Search<'a> {
    r: Rhythm,
    /// Period range in steps.
    min: u64,
    max: u64,
    spec: &'a GenerateSpec,
    include: Vec<Regex>,
    exclude: Vec<Regex>,
}

/// Checks a spec and builds its search.
fn search(spec: &GenerateSpec) -> Result<Search<'_>, GenerateError> {
    let range = |name: &'static str, value: u64, lo: u64, hi: u64| {
        if value < lo || value > hi {
            Err(GenerateError::OutOfRange {
                name,
                value,
                range: format!("{lo} to {hi}"),
            })
        } else {
            Ok(())
        }
    };
    range("max-throw", spec.max_throw as u64, 1, MAX_THROW as u64)?;
    range("jugglers", spec.jugglers as u64, 1, MAX_JUGGLERS as u64)?;
    range("multiplex", spec.multiplex as u64, 1, MAX_MULTIPLEX as u64)?;
    range("balls", spec.balls as u64, 0, 1000)?;
    for (on, option) in [
        (spec.simultaneous_catches, "simultaneous-catches"),
        (!spec.clusters, "no-clusters"),
        (spec.true_multiplex, "true-multiplex"),
    ] {
        if on && spec.multiplex < 2 {
            return Err(GenerateError::Needs {
                option,
                needs: "multiplex 2 or more",
            });
        }
    }
    for (on, option) in [
        (spec.connected, "connected"),
        (spec.juggler_permutations, "juggler-permutations"),
    ] {
        if on && spec.jugglers < 2 {
            return Err(GenerateError::Needs {
                option,
                needs: "jugglers 2 or more",
            });
        }
    }
    if spec.sync && spec.max_throw < 2 {
        return Err(GenerateError::OutOfRange {
            name: "max-throw",
            value: spec.max_throw as u64,
            range: format!("2 to {MAX_THROW} (synchronous throws are even)"),
        });
    }
    let beat = if spec.sync { 2 } else { 1 };
    let slots = spec.jugglers * if spec.sync { 2 } else { 1 };
    let width = spec.max_throw / beat;
    let bits = 32 - spec.multiplex.leading_zeros();
    let r = Rhythm {
        balls: spec.balls,
        slots,
        width,
        beat,
        bits,
        mask: (1u128 << bits) - 1,
        capacity: spec.multiplex,
        jugglers: spec.jugglers,
        sync: spec.sync,
    };
    if r.cells() * bits > 127 {
        return Err(GenerateError::TooWide {
            cells: r.cells(),
            bits,
        });
    }
    let states = r.state_count();
    if states > MAX_STATES {
        return Err(GenerateError::TooManyStates {
            states,
            max: MAX_STATES,
        });
    }
    let (min, max) = match (spec.period_min, spec.period_max) {
        (None, None) if spec.prime => (1, u64::MAX),
        (None, None) => return Err(GenerateError::NeedPeriod),
        (min, max) => {
            let (min, max) = (min.or(max).unwrap_or(1), max.or(min).unwrap_or(1));
            range("period", min, 1, MAX_PERIOD)?;
            range("period", max, 1, MAX_PERIOD)?;
            if min > max {
                return Err(GenerateError::EmptyPeriodRange { min, max });
            }
            (min, max)
        }
    };
    // periods in steps: a synchronous step is 2 beats
    let (smin, smax) = if spec.sync {
        let (a, b) = (min.div_ceil(2), if max == u64::MAX { max } else { max / 2 });
        if a > b {
            return Err(GenerateError::OddSyncPeriod { min, max });
        }
        (a, b)
    } else {
        (min, max)
    };
    // a prime walk visits each state at most once; an open period must fit the depth
    let smax = if spec.prime {
        let longest = u64::try_from(states).unwrap_or(u64::MAX);
        if smax == u64::MAX && longest > MAX_PERIOD {
            return Err(GenerateError::OpenPeriodTooLong {
                states: longest,
                max: MAX_PERIOD,
            });
        }
        smax.min(longest)
    } else {
        smax
    };
    let compile = |list: &[String]| -> Result<Vec<Regex>, GenerateError> {
        list.iter()
            .map(|p| {
                Regex::new(&siteswap_regex(p)).map_err(|e| GenerateError::BadRegex {
                    pattern: p.clone(),
                    message: e.to_string(),
                })
            })
            .collect()
    };
    Ok(Search {
        r,
        min: smin,
        max: smax,
        spec,
        include: compile(&spec.include)?,
        exclude: compile(&spec.exclude)?,
    })
}

/// A filter term as Juggling Lab reads it: `[ ] ( ) |` stand for themselves (so that
/// siteswap text such as `[33]` or `<3p|3p>` can be written as it is) and their
/// regular-expression meaning is written with a backslash (`\(`, `\|`); every other
/// character is the regular expression's own.
pub fn siteswap_regex(term: &str) -> String {
    let mut out = String::with_capacity(term.len() + 8);
    let mut chars = term.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some(n) if "[]()|".contains(n) => out.push(n),
                Some(n) => {
                    out.push('\\');
                    out.push(n);
                }
                None => out.push('\\'),
            },
            '[' | ']' | '(' | ')' | '|' => {
                out.push('\\');
                out.push(c);
            }
            _ => out.push(c),
        }
    }
    out
}

/// The walk under construction.
struct Walk {
    keys: Vec<Vec<u16>>,
    states: Vec<State>,
    /// Per depth, the Lyndon prefix length of the keys so far (FKM).
    lyndon: Vec<usize>,
}

impl Search<'_> {
    fn keep(&self, text: &str) -> bool {
        self.include.iter().all(|re| re.is_match(text))
            && !self.exclude.iter().any(|re| re.is_match(text))
    }

    /// Juggling Lab's filters on a closed walk (`keys`, one per step): simultaneous
    /// catches, clusters, true multiplexing, connected and juggler-permuted passing.
    fn filters_pass(&self, keys: &[Vec<u16>]) -> bool {
        let (r, spec) = (&self.r, self.spec);
        let multiplex_filters = spec.multiplex > 1
            && (!spec.simultaneous_catches || !spec.clusters || spec.true_multiplex);
        let passing_filters = r.jugglers > 1 && (spec.connected || !spec.juggler_permutations);
        if !multiplex_filters && !passing_filters {
            return true;
        }
        let throws = r.throws(keys);
        let p = keys.len();
        let hold = |t: &Thrown| t.steps * r.beat == 2 && t.to == t.from;
        if spec.multiplex > 1 && !spec.simultaneous_catches {
            // per landing (step of the period, slot): the one throw its non-holds come from
            let mut source: Vec<Option<(usize, u32, u32)>> = vec![None; p * r.slots as usize];
            for t in throws.iter().filter(|t| !hold(t)) {
                let at = ((t.step + t.steps as usize) % p) * r.slots as usize + t.to as usize;
                let me = (t.step, t.from, t.steps);
                match source[at] {
                    None => source[at] = Some(me),
                    Some(other) if other == me => {}
                    Some(_) => return false,
                }
            }
        }
        // the throws of one hand at one step are consecutive in `throws`
        let groups = throws.chunk_by(|a, b| a.step == b.step && a.from == b.from);
        if spec.multiplex > 1 && !spec.clusters {
            for g in groups.clone() {
                for (i, a) in g.iter().enumerate() {
                    if g[..i].iter().any(|b| b.steps == a.steps && b.to == a.to) {
                        return false;
                    }
                }
            }
        }
        if spec.true_multiplex && !groups.clone().any(|g| g.len() > 1 && !g.iter().any(hold)) {
            return false;
        }
        if r.jugglers > 1 {
            let person = |slot: u32| if r.sync { slot / 2 } else { slot };
            if spec.connected {
                let mut linked = vec![false; r.jugglers as usize];
                linked[0] = true;
                let mut changed = true;
                while changed {
                    changed = false;
                    for t in &throws {
                        let (a, b) = (person(t.from) as usize, person(t.to) as usize);
                        if !linked[a] && linked[b] {
                            linked[a] = true;
                            changed = true;
                        }
                    }
                }
                if linked.contains(&false) {
                    return false;
                }
            }
            if !spec.juggler_permutations {
                // Juggling Lab's score of a juggler's step: per throw 4·v·(2M)², plus
                // 2·(2M) when it leaves the hand and 1 more when it leaves the juggler;
                // each juggler's scores, greatest first, must not be below the next's
                let m2 = 2 * spec.multiplex as u64;
                let mut scores = vec![vec![0u64; p]; r.jugglers as usize];
                for t in &throws {
                    let j = person(t.from);
                    let mut score = 4 * (t.steps * r.beat) as u64 * m2 * m2;
                    if t.to != t.from {
                        score += m2 + m2;
                        if person(t.to) != j {
                            score += 1;
                        }
                    }
                    scores[j as usize][t.step] += score;
                }
                for s in &mut scores {
                    s.sort_unstable_by(|a, b| b.cmp(a));
                }
                if scores.windows(2).any(|w| w[1] > w[0]) {
                    return false;
                }
            }
        }
        true
    }

    /// Every closed walk from `start`, depth first; `emit` returns Break to stop.
    fn walks(
        &self,
        start: State,
        emit: &mut dyn FnMut(&str) -> ControlFlow<()>,
        found: &mut u64,
    ) -> ControlFlow<()> {
        let mut walk = Walk {
            keys: Vec::new(),
            states: vec![start],
            lyndon: vec![0],
        };
        let mut buffers: Vec<Vec<(Vec<u16>, State)>> = Vec::new();
        self.step(start, &mut walk, &mut buffers, emit, found)
    }

    fn step(
        &self,
        start: State,
        walk: &mut Walk,
        buffers: &mut Vec<Vec<(Vec<u16>, State)>>,
        emit: &mut dyn FnMut(&str) -> ControlFlow<()>,
        found: &mut u64,
    ) -> ControlFlow<()> {
        let depth = walk.keys.len();
        let here = walk.states[depth];
        if depth > 0 && here == start {
            let p = walk.lyndon[depth];
            if depth as u64 >= self.min && (self.spec.rotations || depth % p == 0) {
                let ground_ok = match self.spec.ground {
                    Ground::Any => true,
                    g => {
                        walk.states[..depth].iter().any(|&s| self.r.is_ground(s))
                            == (g == Ground::Ground)
                    }
                };
                if ground_ok && self.filters_pass(&walk.keys) {
                    let mut text = String::new();
                    for k in &walk.keys {
                        self.r.text(k, &mut text);
                    }
                    if self.keep(&text) {
                        *found += 1;
                        emit(&text)?;
                        if self.spec.limit.is_some_and(|l| *found >= l) {
                            return ControlFlow::Break(());
                        }
                    }
                }
            }
            if self.spec.prime {
                return ControlFlow::Continue(());
            }
        }
        if depth as u64 >= self.max {
            return ControlFlow::Continue(());
        }
        // the walk must be able to close at some length in the range
        let (lo, hi) = (
            self.min.max(depth as u64 + 1) - depth as u64,
            self.max - depth as u64,
        );
        if !(lo..=hi.min(lo + self.r.width as u64)).any(|k| self.r.can_reach(here, start, k)) {
            return ControlFlow::Continue(());
        }
        if buffers.len() <= depth {
            buffers.push(Vec::new());
        }
        let mut moves = std::mem::take(&mut buffers[depth]);
        self.r.moves(here, &mut moves);
        for (key, next) in &moves {
            // FKM: greatest rotation first; a key greater than the one a period back
            // starts a new Lyndon prefix, a smaller one ends the search
            let p = if self.spec.rotations || depth == 0 {
                1
            } else {
                let p = walk.lyndon[depth];
                match key.cmp(&walk.keys[depth - p]) {
                    std::cmp::Ordering::Equal => p,
                    std::cmp::Ordering::Less => depth + 1,
                    std::cmp::Ordering::Greater => continue,
                }
            };
            if self.spec.prime && *next != start && walk.states.contains(next) {
                continue;
            }
            walk.keys.push(key.clone());
            walk.states.push(*next);
            walk.lyndon.push(p);
            let flow = self.step(start, walk, buffers, emit, found);
            walk.keys.pop();
            walk.states.pop();
            walk.lyndon.pop();
            if flow.is_break() {
                buffers[depth] = moves;
                return flow;
            }
        }
        buffers[depth] = moves;
        ControlFlow::Continue(())
    }
}

/// Every pattern of `spec`, streamed: `emit` gets each pattern's text as it is found
/// and may stop the search (Break). Returns how many were found.
pub fn generate_each(
    spec: &GenerateSpec,
    mut emit: impl FnMut(&str) -> ControlFlow<()>,
) -> Result<u64, GenerateError> {
    let s = search(spec)?;
    let mut found = 0u64;
    if spec.limit == Some(0) {
        return Ok(0);
    }
    for start in s.r.states() {
        if s.walks(start, &mut emit, &mut found).is_break() {
            break;
        }
    }
    Ok(found)
}

/// Every pattern of `spec` in one list (at most [`MAX_LISTED`], else
/// [`GenerateError::TooMany`]), or only their number with `count_only`; `progress`, when
/// given, counts the patterns as they are found (for a progress display).
pub fn generate(
    spec: &GenerateSpec,
    count_only: bool,
    progress: Option<&AtomicU64>,
) -> Result<Generated, GenerateError> {
    let mut patterns = Vec::new();
    let mut over = false;
    let count = generate_each(spec, |p| {
        if let Some(c) = progress {
            c.fetch_add(1, Ordering::Relaxed);
        }
        if !count_only {
            if patterns.len() as u64 >= MAX_LISTED {
                over = true;
                return ControlFlow::Break(());
            }
            patterns.push(p.to_string());
        }
        ControlFlow::Continue(())
    })?;
    if over {
        return Err(GenerateError::TooMany(MAX_LISTED));
    }
    Ok(Generated { count, patterns })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value written x (33) or p (25) after another throw is set apart, in a sequence
    /// and inside a multiplex, so that the text reads back as the throws it lists.
    #[test]
    fn values_written_x_or_p_are_set_apart() {
        let r = Rhythm {
            balls: 2,
            slots: 1,
            width: 35,
            beat: 1,
            bits: 2,
            mask: 3,
            capacity: 2,
            jugglers: 1,
            sync: false,
        };
        // a key lists (steps − 1) · slots + slot + 1 per throw, then 0
        let throw = |v: u16| vec![v, 0];
        let mut text = String::new();
        for key in [
            throw(3),
            throw(33),
            throw(35),
            throw(25),
            vec![0],
            vec![33, 33, 0],
        ] {
            r.text(&key, &mut text);
        }
        assert_eq!(text, "3 xz p0[x x]");
        // as the parser reads it: 3, 33, 35, 25, 0 and a multiplex of two 33s
        let s = crate::pattern::siteswap::Siteswap::parse(&text).unwrap();
        let values: Vec<Vec<u32>> = s
            .events()
            .iter()
            .take(6)
            .map(|e| e.throws.iter().map(|t| t.value).collect())
            .collect();
        assert_eq!(
            values,
            [vec![3], vec![33], vec![35], vec![25], vec![0], vec![33, 33]]
        );
    }
}
