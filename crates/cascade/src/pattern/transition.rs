//! Transitions between two patterns: the shortest throw sequences from the state one
//! pattern leaves after a period as written (the state it starts in, but for the hands
//! of an odd period) to the state the other starts in, and back.
//!
//! One period of FROM, the way in, one period of TO and the way back, written one
//! after the other, form a valid siteswap. A state is the number of balls landing on
//! each coming beat; k throws take state A to state B when each throws the balls landing
//! then (a multiplex where several do) and after the k-th the balls land as B says.
//! The search deepens k from 0 (no throw when A is B; an empty string) and stops at the
//! first k with a solution; k never exceeds the width of A (by then every ball of A has
//! landed and can be thrown where B wants it). No beat catches more balls than the two
//! patterns' states and multiplexes ever hold, so patterns without a multiplex are
//! joined without one.
//!
//! Between two vanilla asynchronous patterns (solo or passing, no `x`) the hands do not
//! matter and a state is one count per beat (per juggler). Any other pair (synchronous,
//! mixed, `x`, hand specifiers; the same jugglers in both) is joined hand by hand: a
//! state counts the balls landing in each hand of each juggler on each coming beat,
//! FROM's taken after one period as written (the hands it leaves the next beat to) and
//! TO's before its first throw. Each beat of such a way is written with its hands
//! explicit: `(a,b)!` when both hands of a juggler throw, `R4` or `L4` when one does,
//! `0` when none, in `< | >` for passing; it ends with `R` (`<R|R>`) when TO begins
//! with asynchronous throws, so that TO's hands are those it has alone. A pattern
//! ending in `*` is written in parentheses when another follows it: `((4,2x)*^1)`
//! ([`Transition::in_a_row`]).
//!
//! ```
//! use cascade::pattern::transition::transition;
//! let t = transition("3", "51", false).unwrap();
//! assert_eq!((t.into.as_slice(), t.back.as_slice()), (&["4".to_string()][..], &["2".to_string()][..]));
//! // 3, 4, 51, 2 in a row: 34512 is a valid 3-ball pattern
//! ```

use super::siteswap::{push_count, push_separated, PatternError, ValidSiteswap};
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
    /// The two patterns have different numbers of jugglers.
    #[error("FROM has {from} jugglers and TO {to}: a transition keeps the jugglers")]
    Jugglers {
        /// Jugglers of FROM.
        from: u32,
        /// Jugglers of TO.
        to: u32,
    },
    /// A search that tried more ways than the limit without finding the shortest.
    #[error("the transition search tried {steps} partial ways without ending (patterns this different, with this many balls and hands, are beyond it)")]
    TooLong {
        /// The limit it reached.
        steps: u64,
    },
    /// A search larger than the limit.
    #[error("the transition search would hold {cells} landing slots (beats × hands); at most {max} are searched (lower the largest throw or the jugglers)")]
    TooLarge {
        /// Beats × hands × jugglers of the states.
        cells: usize,
        /// The limit.
        max: usize,
    },
}

/// Most landing slots (beats × hands) in a search.
pub const MAX_CELLS: usize = 4096;

/// Most beats a search tries (each a partial way), over all its lengths: about ten
/// seconds at most.
pub const MAX_STEPS: u64 = 50_000_000;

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
    /// The state the way in starts from: FROM's after one period as written (the state it
    /// starts in, but for the hands of an odd period when the hands matter).
    pub from_state: String,
    /// FROM, the first way in, TO and the first way back in a row: one valid pattern
    /// (a pattern ending in `*` in parentheses, `((4,2x)*^1)`).
    pub in_a_row: String,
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

/// Whether the hands do not matter: vanilla asynchronous with no `x`, and in passing
/// every juggler's right hand on the even beats (a pass then lands in the hand that
/// catches on its beat).
fn hands_free(v: &ValidSiteswap) -> bool {
    let ss = v.siteswap();
    ss.is_hands_free()
        && (v.jugglers() == 1 || ss.events().iter().all(|e| e.hand as u64 == e.beat % 2))
}

/// The shortest transitions from FROM into TO and back (every shortest one with `all`).
///
/// ```
/// use cascade::pattern::transition::transition;
/// // the cascade into the synchronous box, hand by hand
/// let t = transition("3", "(4,2x)*", false).unwrap();
/// assert_eq!(t.into, ["L1x(3,1x)!"]);
/// assert_eq!(t.in_a_row, "3L1x(3,1x)!((4,2x)*^1)(1,1)!(3,2x)!R");
/// ```
pub fn transition(from: &str, to: &str, all: bool) -> Result<Transition, TransitionError> {
    let parse = |which: &'static str, text: &str| -> Result<ValidSiteswap, TransitionError> {
        ValidSiteswap::parse(text).map_err(|source| TransitionError::Pattern { which, source })
    };
    let (f, t) = (parse("FROM", from)?, parse("TO", to)?);
    if f.balls() != t.balls() {
        return Err(TransitionError::Balls {
            from: f.balls(),
            to: t.balls(),
        });
    }
    if f.jugglers() != t.jugglers() {
        return Err(TransitionError::Jugglers {
            from: f.jugglers(),
            to: t.jugglers(),
        });
    }
    let by_hand = !(hands_free(&f) && hands_free(&t));
    let from_end = HandState::of(&f, f.period(), by_hand);
    let from_start = HandState::of(&f, 0, by_hand);
    let to_start = HandState::of(&t, 0, by_hand);
    let to_end = HandState::of(&t, t.period(), by_hand);
    let states = [&from_end, &from_start, &to_start, &to_end];
    let cells = states.iter().map(|s| s.counts.len()).max().unwrap_or(0);
    // a search's states are up to twice the widest pattern's
    if cells.saturating_mul(2) > MAX_CELLS {
        return Err(TransitionError::TooLarge {
            cells: cells * 2,
            max: MAX_CELLS,
        });
    }
    // no multiplex between patterns without one: a hand catches at most as many balls
    // as the states (or the multiplexes) of the two patterns hold
    let capacity = states
        .iter()
        .flat_map(|s| s.counts.iter().copied())
        .chain(
            [&f, &t]
                .iter()
                .flat_map(|v| v.siteswap().events().iter().map(|e| e.throws.len() as u32)),
        )
        .max()
        .unwrap_or(1)
        .max(1);
    let writer = Writer {
        jugglers: f.jugglers() as usize,
        by_hand,
    };
    let (into_beats, into, t1) = shortest(&from_end, &to_start, capacity, all)?;
    let (back_beats, back, t2) = shortest(&to_end, &from_start, capacity, all)?;
    let texts = |ways: Vec<Way>, next: &ValidSiteswap| {
        ways.iter()
            .map(|w| writer.text(w, by_hand && !w.is_empty() && starts_async(next)))
            .collect::<Vec<_>>()
    };
    let (into, back) = (texts(into, &t), texts(back, &f));
    let mut in_a_row = String::new();
    for piece in [
        followable(from),
        into.first().cloned().unwrap_or_default(),
        followable(to),
        back.first().cloned().unwrap_or_default(),
    ] {
        push_separated(&mut in_a_row, &piece);
    }
    Ok(Transition {
        balls: f.balls(),
        back,
        back_beats,
        from: from.to_string(),
        from_state: writer.state(&from_end),
        in_a_row,
        into,
        into_beats,
        truncated: t1 || t2,
        to: to.to_string(),
        to_state: writer.state(&to_start),
    })
}

/// A state: `counts[o · slots + s]` balls land `o` beats on in slot `s` (2j + h, hand h
/// of juggler j, hand by hand; juggler j when the hands do not matter), without
/// trailing empty beats.
#[derive(Clone, Debug, PartialEq, Eq)]
struct HandState {
    slots: usize,
    jugglers: usize,
    counts: Vec<u32>,
}

impl HandState {
    /// The balls in the air at `beat` of a pattern's periodic schedule (thrown before
    /// it, landing at or after it).
    fn of(v: &ValidSiteswap, beat: u64, by_hand: bool) -> HandState {
        let per = if by_hand { 2 } else { 1 };
        let slots = per * v.jugglers() as usize;
        let cycle = v.hand_period();
        let mut counts = Vec::new();
        for p in v.placed_throws().iter().filter(|p| p.value > 0) {
            // the copies thrown at p.beat + n·cycle < beat landing at or after it
            let mut n = (beat / cycle) as i64 + 1;
            loop {
                let thrown = p.beat as i64 + n * cycle as i64;
                let lands = p.land_beat as i64 + n * cycle as i64;
                if lands < beat as i64 {
                    break;
                }
                if thrown < beat as i64 {
                    let o = (lands - beat as i64) as usize;
                    let hand = if by_hand { p.land_hand as usize } else { 0 };
                    let at = o * slots + per * p.land_juggler as usize + hand;
                    if counts.len() <= at {
                        counts.resize(at + 1, 0);
                    }
                    counts[at] += 1;
                }
                n -= 1;
            }
        }
        let mut st = HandState {
            slots,
            jugglers: v.jugglers() as usize,
            counts,
        };
        st.trim();
        st
    }

    fn trim(&mut self) {
        while self.counts.last() == Some(&0) {
            self.counts.pop();
        }
    }

    fn get(&self, o: usize, s: usize) -> u32 {
        self.counts.get(o * self.slots + s).copied().unwrap_or(0)
    }

    /// Beats until the last ball lands, plus one.
    fn width(&self) -> usize {
        self.counts.len().div_ceil(self.slots)
    }
}

/// One throw of a way: from slot to slot, `value` beats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Hop {
    value: u32,
    to: usize,
}

/// A way: per beat, per slot, the throws made.
type Way = Vec<Vec<Vec<Hop>>>;

/// The depth-first search of the ways of exactly `k` beats.
struct Search<'a> {
    target: &'a HandState,
    slots: usize,
    jugglers: usize,
    capacity: u32,
    k: usize,
    all: bool,
    /// The way so far.
    beats: Way,
    found: Vec<Way>,
    truncated: bool,
    /// Beats tried so far, over every length (bounded by [`MAX_STEPS`]).
    steps: u64,
}

impl Search<'_> {
    /// Whether `s` (`counts` by offset and slot, after `i` beats) can still become the
    /// target: every ball landing after the remaining beats lands where it has room.
    fn possible(&self, s: &[u32], i: usize) -> bool {
        let left = (self.k - i) * self.slots;
        s.iter()
            .enumerate()
            .skip(left)
            .all(|(c, &n)| n <= self.target.counts.get(c - left).copied().unwrap_or(0))
    }

    fn beat(&mut self, s: &[u32], i: usize) -> bool {
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return true;
        }
        if i == self.k {
            let mut st = HandState {
                slots: self.slots,
                jugglers: self.jugglers,
                counts: s.to_vec(),
            };
            st.trim();
            if st == *self.target {
                if self.found.len() >= MAX_LISTED {
                    self.truncated = true;
                    return true;
                }
                self.found.push(self.beats.clone());
                return !self.all;
            }
            return false;
        }
        if !self.possible(s, i) {
            return false;
        }
        let next: Vec<u32> = s.iter().skip(self.slots).copied().collect();
        self.beats.push(vec![Vec::new(); self.slots]);
        let stop = self.slot(s, next, i, 0);
        self.beats.pop();
        stop
    }

    /// Throws the balls landing in slot `slot` now, then the next slot's.
    fn slot(&mut self, s: &[u32], next: Vec<u32>, i: usize, slot: usize) -> bool {
        if slot == self.slots {
            return self.beat(&next, i + 1);
        }
        let c = s.get(slot).copied().unwrap_or(0);
        self.throws(s, next, i, slot, c)
    }

    /// Chooses `c` more throws from `slot` (in non-increasing order).
    fn throws(&mut self, s: &[u32], mut next: Vec<u32>, i: usize, slot: usize, c: u32) -> bool {
        if c == 0 {
            return self.slot(s, next, i, slot + 1);
        }
        // a throw lands no later than the target's last beat after the k beats
        let max_v = (self.k - i + self.target.width()) as u32;
        let last = self.beats[i][slot].last().copied();
        // smaller throws first, and for each value the own hand it reaches without an
        // x first (then the other hand, then the other jugglers): the first way found is
        // the lowest and plainest
        let per = self.slots / self.jugglers;
        let (fj, fh) = (slot / per, slot % per);
        for value in 1..=max_v {
            let natural = (fh ^ (value % 2) as usize) % per;
            let own = [per * fj + natural, per * fj + (natural ^ 1)];
            let own = &own[..per];
            let others = (0..self.slots).filter(|&t| t / per != fj);
            for to in own.iter().copied().chain(others) {
                let hop = Hop { value, to };
                if last.is_some_and(|l| hop > l) {
                    continue;
                }
                let at = (value as usize - 1) * self.slots + to;
                if next.len() <= at {
                    next.resize(at + 1, 0);
                }
                if next[at] >= self.capacity {
                    continue;
                }
                next[at] += 1;
                self.beats[i][slot].push(hop);
                let stop = self.throws(s, next.clone(), i, slot, c - 1);
                self.beats[i][slot].pop();
                next[at] -= 1;
                if stop {
                    return true;
                }
            }
        }
        false
    }
}

/// The shortest ways from `a` to `b`: their length and their throws.
fn shortest(
    a: &HandState,
    b: &HandState,
    capacity: u32,
    all: bool,
) -> Result<(u64, Vec<Way>, bool), TransitionError> {
    let mut steps = 0;
    // k = the width of a always works: every ball of a has landed and can be thrown
    // where b wants it
    for k in 0..=a.width().max(1) {
        let mut s = Search {
            target: b,
            slots: a.slots,
            jugglers: a.jugglers,
            capacity,
            k,
            all,
            beats: Vec::new(),
            found: Vec::new(),
            truncated: false,
            steps,
        };
        s.beat(&a.counts, 0);
        if s.steps > MAX_STEPS {
            return Err(TransitionError::TooLong { steps: MAX_STEPS });
        }
        if !s.found.is_empty() {
            return Ok((k as u64, s.found, s.truncated));
        }
        steps = s.steps;
    }
    Ok((0, Vec::new(), false))
}

/// Writes ways and states as siteswap text.
struct Writer {
    jugglers: usize,
    by_hand: bool,
}

impl Writer {
    /// One throw from `from` ("4", "3x", "4p", "3p2"), a space before a value written
    /// x or p where it would read as the modifier of the throw before (`push_separated`).
    fn throw(&self, out: &mut String, from: usize, h: Hop) {
        let per = if self.by_hand { 2 } else { 1 };
        let (fj, fh) = (from / per, from % per);
        let (tj, th) = (h.to / per, h.to % per);
        let mut v = String::new();
        push_count(&mut v, h.value);
        push_separated(out, &v);
        if self.by_hand && (fh != th) != (h.value % 2 == 1) {
            out.push('x');
        }
        if fj != tj {
            out.push('p');
            if self.jugglers > 2 {
                out.push_str(&(tj + 1).to_string());
            }
        }
    }

    /// One hand's (or juggler's) throws at a beat: `0`, a throw, or a multiplex.
    fn hand(&self, out: &mut String, from: usize, hops: &[Hop]) {
        match hops {
            [] => out.push('0'),
            [h] => self.throw(out, from, *h),
            _ => {
                out.push('[');
                for (n, &h) in hops.iter().enumerate() {
                    // after a pass the next value would read as its juggler
                    if n > 0 && self.jugglers > 1 {
                        out.push('/');
                    }
                    self.throw(out, from, h);
                }
                out.push(']');
            }
        }
    }

    /// A way's text; `then_right` ends it with `R` (`<R|R>`), for a pattern that begins
    /// with asynchronous throws.
    fn text(&self, way: &Way, then_right: bool) -> String {
        let mut out = String::new();
        for beat in way {
            let mut items = Vec::with_capacity(self.jugglers);
            for j in 0..self.jugglers {
                let mut t = String::new();
                if !self.by_hand {
                    self.hand(&mut t, j, &beat[j]);
                } else {
                    let (r, l) = (&beat[2 * j], &beat[2 * j + 1]);
                    match (l.is_empty(), r.is_empty()) {
                        (false, false) => {
                            t.push('(');
                            self.hand(&mut t, 2 * j + 1, l);
                            t.push(',');
                            self.hand(&mut t, 2 * j, r);
                            t.push_str(")!");
                        }
                        (true, false) => {
                            t.push('R');
                            self.hand(&mut t, 2 * j, r);
                        }
                        (false, true) => {
                            t.push('L');
                            self.hand(&mut t, 2 * j + 1, l);
                        }
                        (true, true) => t.push('0'),
                    }
                }
                items.push(t);
            }
            self.push(&mut out, items);
        }
        if then_right {
            self.push(&mut out, vec!["R".to_string(); self.jugglers]);
        }
        out
    }

    /// Appends one beat's items: `<a|b>` in passing, else the one item (a space first
    /// where its leading x or p would read as a modifier).
    fn push(&self, out: &mut String, items: Vec<String>) {
        if self.jugglers > 1 {
            out.push('<');
            out.push_str(&items.join("|"));
            out.push('>');
        } else {
            push_separated(out, &items[0]);
        }
    }

    /// A state's text as the siteswap analysis writes states: the counts per beat
    /// ("1101"); hand by hand `(left,right)`, each the counts per beat ("(100,101)" for
    /// `(4,2x)*`); per juggler in `<…|…>` in passing.
    fn state(&self, s: &HandState) -> String {
        let width = s.width().max(1);
        let per_juggler = |j: usize| -> String {
            let counts = |slot: usize| {
                let mut t = String::new();
                for o in 0..width {
                    push_count(&mut t, s.get(o, slot));
                }
                t
            };
            if self.by_hand {
                format!("({},{})", counts(2 * j + 1), counts(2 * j))
            } else {
                counts(j)
            }
        };
        if self.jugglers > 1 {
            let all: Vec<String> = (0..self.jugglers).map(per_juggler).collect();
            format!("<{}>", all.join("|"))
        } else {
            per_juggler(0)
        }
    }
}

/// A pattern as another may follow it: in parentheses when it ends in `*`.
fn followable(text: &str) -> String {
    let t = text.trim();
    if t.ends_with('*') {
        format!("({t}^1)")
    } else {
        t.to_string()
    }
}

/// Whether a pattern's first throw is asynchronous (its hand set by the beat).
fn starts_async(v: &ValidSiteswap) -> bool {
    v.siteswap()
        .events()
        .iter()
        .filter(|e| e.beat == 0)
        .any(|e| !e.synchronous)
}
