//! Transitions between two patterns: the shortest throw sequences from the state one
//! pattern starts in (as written) to the state the other starts in, and back.
//!
//! One period of FROM, the way in, one period of TO and the way back, written one
//! after the other, form a valid siteswap. A state is the number of balls landing on
//! each coming beat; k throws take state A to state B when each throws the balls landing
//! then (a multiplex where several do) and after the k-th the balls land as B says.
//! The search deepens k from 0 (no throw when A is B; an empty string) and stops at the
//! first k with a solution; k never exceeds the width of A (by then every ball of A has
//! landed and can be thrown where B wants it). Found for vanilla asynchronous solo
//! patterns, multiplexes included; the states of the others depend on the hands. No
//! beat catches more balls than the two patterns' states and multiplexes ever hold, so
//! patterns without a multiplex are joined without one.
//!
//! ```
//! use cascade::pattern::transition::transition;
//! let t = transition("3", "51", false).unwrap();
//! assert_eq!((t.into.as_slice(), t.back.as_slice()), (&["4".to_string()][..], &["2".to_string()][..]));
//! // 3, 4, 51, 2 in a row: 34512 is a valid 3-ball pattern
//! ```

use super::siteswap::{push_count, PatternError, ValidSiteswap};
use serde::Serialize;
use thiserror::Error;

/// Most transitions listed in each direction with `all`.
pub const MAX_LISTED: usize = 10_000;

/// Why no transition is looked for.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum TransitionError {
    /// A pattern that cannot be read or juggled.
    #[error("{which}: {source}")]
    Pattern {
        /// "FROM" or "TO".
        which: &'static str,
        /// Why.
        source: PatternError,
    },
    /// The two patterns have different numbers of balls.
    #[error("FROM has {from} balls and TO {to}: a transition keeps the number of balls")]
    Balls {
        /// Balls of FROM.
        from: u32,
        /// Balls of TO.
        to: u32,
    },
    /// A pattern whose states depend on its hands or jugglers.
    #[error("{which} = '{pattern}' is not a vanilla asynchronous solo pattern: transitions are found between those (no pairs, hand specifiers, crossing x or passes)")]
    NotVanilla {
        /// "FROM" or "TO".
        which: &'static str,
        /// The text.
        pattern: String,
    },
}

/// The transitions between two patterns (the `cascade transition --json` document).
/// Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Transition {
    /// Balls of both.
    pub balls: u32,
    /// The shortest throw sequences from TO's state back to FROM's (an empty string
    /// when none is needed); one, or every one with `all` (at most [`MAX_LISTED`]).
    pub back: Vec<String>,
    /// Throws in each way back.
    pub back_beats: u64,
    /// FROM as given.
    pub from: String,
    /// The state FROM starts in.
    pub from_state: String,
    /// The shortest throw sequences from FROM's state to TO's.
    pub into: Vec<String>,
    /// Throws in each way in.
    pub into_beats: u64,
    /// Whether `all` found more than [`MAX_LISTED`] in a direction (the lists stop
    /// there).
    pub truncated: bool,
    /// TO as given.
    pub to: String,
    /// The state TO starts in.
    pub to_state: String,
}

/// A state as counts per offset, without trailing zeros.
fn trim(mut s: Vec<u32>) -> Vec<u32> {
    while s.last() == Some(&0) {
        s.pop();
    }
    s
}

fn state_text(s: &[u32]) -> String {
    let mut t = String::new();
    for &c in s {
        push_count(&mut t, c);
    }
    if t.is_empty() {
        t.push('0');
    }
    t
}

/// The depth-first search of the transitions of exactly `k` throws from `a` to `b`.
struct Search<'a> {
    b: &'a [u32],
    /// Most balls one beat may catch (1 unless a pattern is multiplex).
    capacity: u32,
    k: usize,
    all: bool,
    found: Vec<String>,
    truncated: bool,
}

impl Search<'_> {
    /// Whether `s` (after `i` throws) can still become `b`: every ball landing after
    /// the remaining throws lands where `b` has room.
    fn possible(&self, s: &[u32], i: usize) -> bool {
        let left = self.k - i;
        s.iter()
            .enumerate()
            .skip(left)
            .all(|(o, &c)| c <= self.b.get(o - left).copied().unwrap_or(0))
    }

    /// Throws the `c` balls of this step (values non-increasing from `max`), then goes
    /// on to the next step. `text` holds the sequence so far.
    fn step(&mut self, s: &mut [u32], i: usize, text: &mut String) -> bool {
        if i == self.k {
            if trim(s.to_vec()) == self.b {
                if self.found.len() >= MAX_LISTED {
                    self.truncated = true;
                    return true;
                }
                self.found.push(text.clone());
                return !self.all;
            }
            return false;
        }
        if !self.possible(s, i) {
            return false;
        }
        let c = s.first().copied().unwrap_or(0);
        let mut next: Vec<u32> = s.iter().skip(1).copied().collect();
        // a throw at step i lands at most at the last offset of b after the k throws
        let max_v = (self.k - i + self.b.len()) as u32;
        let len = text.len();
        let stop = if c == 0 {
            text.push('0');
            self.step(&mut next, i + 1, text)
        } else {
            self.multiplex(c, max_v, &mut next, i, text, &mut Vec::new())
        };
        text.truncate(len);
        stop
    }

    /// Chooses `c` more values (non-increasing, at most `max_v`) for this step's throws.
    fn multiplex(
        &mut self,
        c: u32,
        max_v: u32,
        next: &mut Vec<u32>,
        i: usize,
        text: &mut String,
        chosen: &mut Vec<u32>,
    ) -> bool {
        if c == 0 {
            let len = text.len();
            if chosen.len() > 1 {
                text.push('[');
            }
            for &v in chosen.iter() {
                push_count(text, v);
            }
            if chosen.len() > 1 {
                text.push(']');
            }
            let stop = self.step(&mut next.clone(), i + 1, text);
            text.truncate(len);
            return stop;
        }
        // smaller throws first: the first transition found is the lowest
        for v in 1..=max_v {
            if chosen.last().is_some_and(|&last| v > last) {
                break;
            }
            let at = (v - 1) as usize;
            if next.len() <= at {
                next.resize(at + 1, 0);
            }
            if next[at] >= self.capacity {
                continue;
            }
            next[at] += 1;
            chosen.push(v);
            let stop = self.multiplex(c - 1, max_v, next, i, text, chosen);
            chosen.pop();
            next[at] -= 1;
            if stop {
                return true;
            }
        }
        false
    }
}

/// The shortest ways from state `a` to state `b` (both trimmed): their length and one
/// (or all).
fn shortest(a: &[u32], b: &[u32], capacity: u32, all: bool) -> (u64, Vec<String>, bool) {
    for k in 0..=a.len().max(1) {
        let mut s = Search {
            b,
            capacity,
            k,
            all,
            found: Vec::new(),
            truncated: false,
        };
        s.step(&mut a.to_vec(), 0, &mut String::new());
        if !s.found.is_empty() {
            return (k as u64, s.found, s.truncated);
        }
    }
    // unreachable for states with the same balls (k = width of a always works)
    (0, Vec::new(), false)
}

/// The shortest transitions from FROM into TO and back (every shortest one with `all`).
pub fn transition(from: &str, to: &str, all: bool) -> Result<Transition, TransitionError> {
    let parse = |which: &'static str, text: &str| -> Result<ValidSiteswap, TransitionError> {
        let v = ValidSiteswap::parse(text)
            .map_err(|source| TransitionError::Pattern { which, source })?;
        let ss = v.siteswap();
        if v.jugglers() != 1
            || !ss.is_vanilla()
            || ss.events().iter().any(|e| e.throws.iter().any(|t| t.cross))
        {
            return Err(TransitionError::NotVanilla {
                which,
                pattern: text.to_string(),
            });
        }
        Ok(v)
    };
    let (f, t) = (parse("FROM", from)?, parse("TO", to)?);
    if f.balls() != t.balls() {
        return Err(TransitionError::Balls {
            from: f.balls(),
            to: t.balls(),
        });
    }
    let (a, b) = (trim(f.start_counts()), trim(t.start_counts()));
    // no multiplex between patterns without one: a beat catches at most as many balls
    // as the states (or the multiplexes) of the two patterns hold
    let capacity = a
        .iter()
        .chain(&b)
        .copied()
        .chain(
            [&f, &t]
                .iter()
                .flat_map(|v| v.siteswap().events().iter().map(|e| e.throws.len() as u32)),
        )
        .max()
        .unwrap_or(1)
        .max(1);
    let (into_beats, into, t1) = shortest(&a, &b, capacity, all);
    let (back_beats, back, t2) = shortest(&b, &a, capacity, all);
    Ok(Transition {
        balls: f.balls(),
        back,
        back_beats,
        from: from.to_string(),
        from_state: state_text(&a),
        into,
        into_beats,
        truncated: t1 || t2,
        to: to.to_string(),
        to_state: state_text(&b),
    })
}
