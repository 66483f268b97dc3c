//! Siteswap notation: parsing and validation of juggling patterns, in the grammar of
//! Juggling Lab's siteswap notation (everything but its display-only wildcard `?`).
//!
//! Notation:
//! - asynchronous throws `0`-`9`, `a`-`z` (`a` = 10, …, `z` = 35) and any value in
//!   braces (`{49}`, at most [`MAX_THROW`]), one per beat, the hands alternating: `3`,
//!   `441`, `531`, `b97531`, `{49}1`. Upper-case letters are throw modifiers, never
//!   values (as in Juggling Lab);
//! - multiplex throws `[..]`, several balls from one hand at once: `[43]23`, `[3p/2]`; a
//!   `/` may end any throw to separate it from what follows;
//! - synchronous pairs `(a,b)`, the left hand's throw first: both hands throw at once and
//!   the pair takes two beats, or one when a `!` follows it; `x` after a value throws to
//!   the other hand than the value alone would (for a synchronous even value: crosses);
//!   asynchronous throws and pairs mix freely (`41x(4x,3)`, `(4,4)!3`);
//! - `R` or `L` before an asynchronous throw makes it (and the alternation from it) start
//!   from that hand (`L75`, `R3R3xL3L3x`); without one the first throw is the right
//!   hand's;
//! - a trailing `*` repeats the pattern (or subpattern) with the hands swapped:
//!   `(4,2x)*` = `(4,2x)(2x,4)`; `(531^2)` repeats a subpattern: `(3^10)(531^2)`;
//! - passing: `<a|b|…>`, one sequence of throws per juggler, all the same number of
//!   beats; `p` after a value (and after its `x`) passes it to the next juggler, `pN` to
//!   juggler N (`<3p|3p><3|3>`, `<(4x,4xp)|(4x,4xp)>`, `<3p2 3|3p1 3>`);
//! - throw modifiers after the throw: `B` bounces off the floor (`BB` twice), then `L`
//!   (lift), `F` (force), `HL` or `HF` (hyperlift, hyperforce); `F` alone is one force
//!   bounce; `H` holds, `T` throws what would be held (a `2`);
//! - white space separates throws and ends a number (`<3p 2|…>` is a pass and a 2).
//!
//! Hands are numbered as in Juggling Lab: 0 the right, 1 the left. Conventions where
//! tools differ, taken from Juggling Lab: the period counts beats, a synchronous pair two
//! (one with `!`), `*` doubles it; an asynchronous pattern of odd period with no pair
//! and no hand specifier after its first throw ("vanilla") alternates its hands over two
//! periods, and keeps the period as written ("531" has period 3).
//!
//! A pattern has at most [`MAX_PATTERN_CHARS`] characters and expands (repeats and `*`)
//! to at most [`MAX_BEATS`] juggler-beats, which keeps every analysis below a second.
//!
//! States count the balls landing on each coming beat, `0`-`9` then `a`-`z` (10-35) and
//! a bracketed decimal from 36 on (`{36}`): asynchronously one count per beat ("11100");
//! synchronously `(left,right)` at the even beats ("(11,10)"); a pattern that mixes or
//! specifies hands writes `(left,right)` at every beat; with several jugglers, one such
//! state per juggler in `<…|…>`.
//!
//! A throw of value v made at beat t by hand h lands at beat t + v in hand h when v is
//! even, in the other hand when v is odd, and in the other of those with `x`; a pass
//! lands with the juggler it names. A pattern is valid when, at every beat, juggler and
//! hand, as many balls land as are thrown (a 0 throws nothing). Then the number of balls
//! is the average throw value (the sum of all values / the period).
//!
//! Validity is a type: [`Siteswap::validate`] returns a [`ValidSiteswap`] (balls,
//! states, orbits; the only input pattern physics takes, see
//! [`Juggle`](super::juggle::Juggle)) or an [`InvalidSiteswap`] that says why not, in
//! fields a caller can match on (the beat and throws of a collision, the sum of a
//! fractional average, ...) and in words (its `Display`). A [`ParseError`] has a
//! [`ParseErrorKind`] and a position. [`Analysis`] is the whole notation-level report
//! (the `cascade siteswap --json` document), made from either result.
//!
//! ```
//! use cascade::pattern::siteswap::{
//!     InvalidSiteswap, ParseErrorKind, Siteswap, Throw, ThrowAt, ValidSiteswap,
//! };
//! let ss = ValidSiteswap::parse("531").unwrap();
//! assert_eq!((ss.balls(), ss.period()), (3, 3));
//! assert_eq!(ss.states(), ["11100", "11001", "10110"]);
//! assert!(ss.is_ground_state() && ss.is_prime());
//!
//! // 4, 3 and 2 thrown at beats 0, 1, 2 all land at beat 4 = beat 1 of the next period
//! let e = Siteswap::parse("432").unwrap().validate().unwrap_err();
//! let InvalidSiteswap::Collision { beat, throws, thrown, .. } = &e else { panic!("{e}") };
//! assert_eq!((*beat, throws.len(), *thrown), (1, 3, 1));
//! assert_eq!(throws[0], ThrowAt { throw: Throw::new(4), beat: 0 });
//! assert_eq!(
//!     e.to_string(),
//!     "collision: 4 at beat 0, 3 at beat 1 and 2 at beat 2 land together on beat 1, which throws only 1"
//! );
//!
//! // two jugglers passing every other throw: 6 balls
//! let ss = ValidSiteswap::parse("<3p|3p><3|3>").unwrap();
//! assert_eq!((ss.balls(), ss.jugglers(), ss.period()), (6, 2, 2));
//!
//! let e = Siteswap::parse("[43").unwrap_err();
//! assert_eq!((e.kind, e.position), (ParseErrorKind::UnclosedMultiplex, 4));
//! assert_eq!(e.to_string(), "unbalanced '[': missing ']' at position 4");
//! ```
//!
//! Sources: Buhler, Eisenbud, Graham & Wright, "Juggling drops and descents", Amer.
//! Math. Monthly 101 (1994); the Juggling Lab notation guide and its siteswap grammar
//! (jugglinglab.org, `SiteswapParser.jj`).

use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// What is wrong with a pattern's text; its `Display` is the message without the
/// position.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// Nothing but white space (or only hand specifiers: no throw).
    #[error("empty pattern")]
    Empty,
    /// The text ends where a throw was expected.
    #[error("unexpected end of pattern")]
    UnexpectedEnd,
    /// `[]`.
    #[error("empty multiplex '[]'")]
    EmptyMultiplex,
    /// `[` inside a multiplex.
    #[error("a multiplex cannot contain another '['")]
    NestedMultiplex,
    /// A `[` that is never closed.
    #[error("unbalanced '[': missing ']'")]
    UnclosedMultiplex,
    /// A `{` value that is never closed.
    #[error("unbalanced '{{': missing '}}'")]
    UnclosedBraces,
    /// Braces that hold no decimal value.
    #[error("'{{' must hold a throw value in decimal, as in {{49}}")]
    BraceValue,
    /// A throw value above [`MAX_THROW`].
    #[error("a throw value is at most {0}")]
    ThrowTooLarge(u32),
    /// States too big to write (the period times the largest throw).
    #[error("the pattern's states would hold more than {0} counts (its period times its largest throw, the limit)")]
    TooLargeStates(u64),
    /// A `]` with no `[` before it.
    #[error("unbalanced ']'")]
    UnopenedMultiplex,
    /// A `}` with no `{` before it.
    #[error("unbalanced '}}'")]
    UnopenedBraces,
    /// A `)` with no `(` before it.
    #[error("unbalanced ')'")]
    UnopenedPair,
    /// A character that is no part of the notation.
    #[error("unknown character '{0}' (throws are 0-9 and a-z)")]
    UnknownCharacter(char),
    /// A pair whose text ends before its `,`.
    #[error("unbalanced '(': missing ','")]
    PairMissingComma,
    /// A pair whose left hand is followed by something other than `,`.
    #[error("expected ',' between the two hands of a pair, found '{0}'")]
    PairExpectedComma(char),
    /// A pair whose text ends before its `)`.
    #[error("unbalanced '(': missing ')'")]
    UnclosedPair,
    /// A pair whose right hand is followed by something other than `)`.
    #[error("expected ')' to close the pair, found '{0}'")]
    PairExpectedClose(char),
    /// Something after the `*` of a pattern or subpattern.
    #[error("'*' must end the pattern or its '( )' subpattern")]
    StarNotLast,
    /// A `,` outside a pair.
    #[error("',' only separates the two hands inside '( , )'")]
    StrayComma,
    /// More than [`MAX_PATTERN_CHARS`] characters (the position is the first one over).
    #[error("the pattern is longer than {0} characters (the limit)")]
    TooLong(usize),
    /// A subpattern `(...)` that is never closed.
    #[error("unbalanced '(': missing ')' to close the subpattern")]
    UnclosedGroup,
    /// `()`.
    #[error("empty subpattern '()'")]
    EmptyGroup,
    /// A repeat `^` not followed by a count of at least 1.
    #[error("'^' must be followed by a repeat count of at least 1")]
    RepeatCount,
    /// A `^` outside a `( )` subpattern.
    #[error("'^n' only ends a '( ^n)' subpattern")]
    CaretOutsideGroup,
    /// Something other than `)` after a subpattern's repeat count.
    #[error("expected ')' after the repeat count, found '{0}'")]
    GroupExpectedClose(char),
    /// A `!` that does not follow a synchronous pair.
    #[error("'!' only follows a synchronous pair '( , )'")]
    BangWithoutPair,
    /// A `p` after a throw outside `< | >`.
    #[error("'p' (a pass) is only used inside '< | >' (for the throw value 25 after a throw, put a space before it: '3 p')")]
    PassOutsidePassing,
    /// An upper-case modifier letter with no throw before it.
    #[error("a throw modifier ('{0}') must follow a throw value")]
    ModifierWithoutThrow(char),
    /// A modifier that is not one of Juggling Lab's.
    #[error("unknown throw modifier at '{0}' (modifiers: B, BB…, then L, F, HL or HF; F; H; T)")]
    UnknownModifier(char),
    /// `R` or `L` inside a pair or a multiplex.
    #[error(
        "a hand specifier '{0}' comes before an asynchronous throw, not inside a pair or multiplex"
    )]
    HandSpecifierMisplaced(char),
    /// `0x` or `0p`.
    #[error("a 0 throws nothing: it cannot cross ('x') or be passed ('p')")]
    ZeroMarked,
    /// A `<` that is never closed.
    #[error("unbalanced '<': missing '>'")]
    UnclosedPassing,
    /// A `>` with no `<` before it.
    #[error("unbalanced '>'")]
    UnopenedPassing,
    /// A `|` outside `< >`.
    #[error("'|' only separates jugglers inside '< | >'")]
    StrayBar,
    /// A `<` inside `< >`.
    #[error("'< >' cannot be nested")]
    NestedPassing,
    /// A juggler in `< | >` with nothing written (no throw, no hand specifier).
    #[error("every juggler in '< | >' needs at least one throw or hand specifier")]
    EmptyJuggler,
    /// The jugglers of one `< | >` take different numbers of beats.
    #[error("every juggler in '< | >' must take the same number of beats ({first} for juggler 1, {this} here)")]
    InconsistentBeats {
        /// Beats of juggler 1.
        first: u64,
        /// Beats of this juggler.
        this: u64,
    },
    /// Parts of the pattern with different numbers of jugglers.
    #[error("the pattern changes its number of jugglers ({before} before, {this} here)")]
    InconsistentJugglers {
        /// Jugglers so far.
        before: u32,
        /// Jugglers of this part.
        this: u32,
    },
    /// A pass to a juggler that is not in the pattern.
    #[error("juggler {juggler} does not exist: the pattern has jugglers 1 to {jugglers}")]
    JugglerOutOfRange {
        /// The juggler named (0 when the number is unreadably large).
        juggler: u32,
        /// Jugglers in the pattern.
        jugglers: u32,
    },
    /// Juggling Lab's wildcard `?`.
    #[error("'?' (a wildcard for a transition) is not supported: `cascade transition` finds transitions")]
    Wildcard,
    /// Subpatterns nested deeper than [`MAX_NESTING`].
    #[error("subpatterns '( )' are nested more than {0} deep (the limit)")]
    TooDeep(usize),
    /// The repeats and `*` expand the pattern beyond [`MAX_BEATS`] juggler-beats.
    #[error("the pattern expands to more than {0} juggler-beats (the limit)")]
    TooManyBeats(u64),
}

/// Most characters a pattern may have (white space counted): the analysis of the
/// longest pattern takes well under a second.
pub const MAX_PATTERN_CHARS: usize = 20_000;

/// Deepest nesting of `( )` subpatterns.
pub const MAX_NESTING: usize = 64;

/// Largest throw value (written `{n}`).
pub const MAX_THROW: u32 = 10_000;

/// Most counts the states of a pattern may hold (states · largest throw · jugglers):
/// bounds the analysis's output.
pub const MAX_STATE_COUNTS: u64 = 20_000_000;

/// Most beats times jugglers a pattern may expand to (its repeats `^n` and `*` written
/// out, an odd vanilla period doubled), and most throws: bounds the memory and time of
/// an analysis.
pub const MAX_BEATS: u64 = 400_000;

/// " (at position N)" for a reason about one beat.
fn at_position(e: &InvalidSiteswap, position: usize) -> String {
    if e.about_a_beat() {
        format!(" (at position {position})")
    } else {
        String::new()
    }
}

/// The text quoted whole when it is short, else a window of about 40 characters around
/// the 1-based character `position` with the text's length, so that no message echoes
/// a huge pattern: `'...9999)9999...' (100000 characters)`.
pub fn quote_at(text: &str, position: usize) -> String {
    const SHORT: usize = 60;
    const HALF: usize = 20;
    let n = text.chars().count();
    if n <= SHORT {
        return format!("'{text}'");
    }
    let at = position.clamp(1, n) - 1;
    let start = at.saturating_sub(HALF);
    let end = (at + HALF).min(n);
    let piece: String = text.chars().skip(start).take(end - start).collect();
    format!(
        "'{}{piece}{}' ({n} characters)",
        if start > 0 { "..." } else { "" },
        if end < n { "..." } else { "" }
    )
}

/// Why a pattern cannot be read: what, and where.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq)]
#[error("{kind} at position {position}")]
pub struct ParseError {
    /// What is wrong.
    pub kind: ParseErrorKind,
    /// 1-based character position (white space counted; one past the end when the text
    /// ends too early).
    pub position: usize,
}

/// Where a pass goes, as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Pass {
    /// `p`: to the next juggler (the last passes to the first).
    Next,
    /// `pN`: to juggler N (1-based).
    To(u32),
}

/// How a bounced throw meets the floor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum BounceStyle {
    /// `L`: thrown up, caught while rising after the bounce (as a plain `B`).
    Lift,
    /// `F`: thrown down at the floor, caught falling.
    Force,
    /// `HL`: hyperlift: thrown up, caught falling after the bounce.
    HyperLift,
    /// `HF`: hyperforce: thrown down, caught rising.
    HyperForce,
}

/// A throw modifier (upper-case letters after the throw).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Modifier {
    /// `H`: held, not thrown.
    Hold,
    /// `T`: thrown, where it would be held (a `2`).
    Throw,
    /// `B`…: bounced off the floor `bounces` times (`F` alone: once, forced).
    Bounce {
        /// Bounces (the number of `B`s).
        bounces: u32,
        /// The style, when written (`L`, `F`, `HL`, `HF`).
        style: Option<BounceStyle>,
    },
}

impl fmt::Display for Modifier {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Hold => f.write_str("H"),
            Self::Throw => f.write_str("T"),
            Self::Bounce { bounces, style } => {
                for _ in 0..*bounces {
                    f.write_str("B")?;
                }
                f.write_str(match style {
                    None => "",
                    Some(BounceStyle::Lift) => "L",
                    Some(BounceStyle::Force) => "F",
                    Some(BounceStyle::HyperLift) => "HL",
                    Some(BounceStyle::HyperForce) => "HF",
                })
            }
        }
    }
}

/// One ball thrown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Throw {
    /// Beats until it is thrown again.
    pub value: u32,
    /// `x`: to the other hand than the value alone would send it to.
    pub cross: bool,
    /// `p` or `pN`: passed to another juggler.
    pub pass: Option<Pass>,
    /// A modifier: bounce, hold or throw.
    pub modifier: Option<Modifier>,
}

impl Throw {
    /// A plain throw of `value` beats.
    pub const fn new(value: u32) -> Self {
        Self {
            value,
            cross: false,
            pass: None,
            modifier: None,
        }
    }

    /// The same throw with an `x`.
    pub const fn crossed(self) -> Self {
        Self {
            cross: true,
            ..self
        }
    }

    /// Whether it bounces off the floor.
    pub fn is_bounce(&self) -> bool {
        matches!(self.modifier, Some(Modifier::Bounce { .. }))
    }
}

impl fmt::Display for Throw {
    /// As written: "5", "b", "4x", "4xp", "3p2", "3BL".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // values read from text are at most 35 (one character); a larger one made in
        // code is written as a state count is, "{36}"
        let mut s = String::new();
        push_count(&mut s, self.value);
        if self.cross {
            s.push('x');
        }
        match self.pass {
            None => {}
            Some(Pass::Next) => s.push('p'),
            Some(Pass::To(n)) => s.push_str(&format!("p{n}")),
        }
        if let Some(m) = self.modifier {
            s.push_str(&m.to_string());
        }
        f.write_str(&s)
    }
}

/// What one hand of one juggler throws at one beat (several throws for a multiplex, one
/// 0 for an empty hand), placed in the pattern's cycle.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Event {
    /// Beat, 0-based within [`Siteswap::hand_period`].
    pub beat: u64,
    /// Juggler, 0-based.
    pub juggler: u32,
    /// Hand: 0 right, 1 left.
    pub hand: u8,
    /// The throws as written.
    pub throws: Vec<Throw>,
    /// Made in a synchronous pair.
    pub synchronous: bool,
    /// 1-based character position of its text (the mirrored half of a `*` and the
    /// repeats of a `^n` repeat the positions they copy).
    pub position: usize,
}

/// A parsed pattern, with its repeats and `*` written out: every throw placed at its
/// beat, juggler and hand. It may still be impossible to juggle: [`Siteswap::validate`]
/// says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Siteswap {
    text: String,
    jugglers: u32,
    /// Beats as written (Juggling Lab's period).
    period: u64,
    /// Beats over which hands repeat too (2 · period for an odd vanilla period).
    cycle: u64,
    /// In time order; at one beat by juggler, the left hand first.
    events: Vec<Event>,
    /// No pair and no hand specifier after the first beat.
    vanilla: bool,
    /// Vanilla with no `x`: the beat decides every hand.
    hands_free: bool,
    /// Only pairs, none with `!`.
    synchronous: bool,
    /// Throwing beats (multiplexes, pairs) written in the first half, before a `*` or
    /// the doubling of an odd period.
    written_beats: u64,
}

/// A throw placed in time: beat, juggler, hand, value and where it lands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlacedThrow {
    /// Beat of the throw, 0-based within the (hand-closed) period.
    pub beat: u64,
    /// Throwing hand: 0 right, 1 left.
    pub hand: u8,
    /// The throw's value in beats.
    pub value: u32,
    /// Landing beat (not reduced).
    pub land_beat: u64,
    /// Catching hand.
    pub land_hand: u8,
    /// Index of its [`Event`] in [`Siteswap::events`].
    pub index: usize,
    /// Index inside a multiplex (0 for a single throw).
    pub sub: usize,
    /// Throwing juggler, 0-based.
    pub juggler: u32,
    /// Catching juggler, 0-based.
    pub land_juggler: u32,
}

/// A throw as written and the beat (within the period) it is made at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ThrowAt {
    /// The throw.
    pub throw: Throw,
    /// Its beat, 0-based within the period as written.
    pub beat: u64,
}

impl fmt::Display for ThrowAt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} at beat {}", self.throw, self.beat)
    }
}

/// Why a well-formed pattern cannot be juggled. The checks run in this order and the
/// first failure is reported: odd synchronous throws (in a pattern of pairs only), the
/// average, then the landings beat by beat (collisions first). `Display` gives the
/// reason in words.
///
/// Beats are 0-based within the period as written; `hand` is the catching hand (0
/// right, 1 left) where hands matter (in a vanilla pattern the beat decides the hand,
/// and it is `None`); `juggler` is 0-based, `None` for one juggler.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum InvalidSiteswap {
    /// A synchronous throw of odd value in a pattern of pairs only (it would land
    /// between two pairs).
    OddSynchronousThrow {
        /// Index of the pair in the pattern (0-based; the message counts from 1).
        pair: usize,
        /// 1 for the left throw of the pair, 0 for the right.
        hand: u8,
        /// The throw.
        throw: Throw,
    },
    /// The throws add up to a sum that the period does not divide, so no number of
    /// balls fits.
    FractionalAverage {
        /// Sum of all throw values.
        sum: u64,
        /// Period in beats.
        period: u64,
    },
    /// Two or more balls land together where fewer are thrown.
    Collision {
        /// The beat they land on.
        beat: u64,
        /// The catching hand (where hands matter).
        hand: Option<u8>,
        /// The catching juggler (passing patterns).
        juggler: Option<u32>,
        /// The throws that land there, in time order.
        throws: Vec<ThrowAt>,
        /// How many balls that beat throws.
        thrown: u32,
    },
    /// A beat throws more balls than land there (a multiplex with too few balls
    /// arriving).
    TooFewLandings {
        /// The beat.
        beat: u64,
        /// The hand (where hands matter).
        hand: Option<u8>,
        /// The juggler (passing patterns).
        juggler: Option<u32>,
        /// Balls thrown there.
        thrown: u32,
        /// Balls landing there.
        landing: u32,
    },
    /// A ball lands where fewer are thrown (with no second ball landing beside it).
    TooManyLandings {
        /// The beat.
        beat: u64,
        /// The hand (where hands matter).
        hand: Option<u8>,
        /// The juggler (passing patterns).
        juggler: Option<u32>,
        /// Balls thrown there.
        thrown: u32,
        /// Balls landing there.
        landing: u32,
    },
}

/// The name of a hand.
fn hand_name(h: u8) -> &'static str {
    if h == 0 {
        "right"
    } else {
        "left"
    }
}

/// "beat 3", "beat 3 in the left hand", "beat 3 in juggler 2's right hand".
struct Slot(u64, Option<u8>, Option<u32>);

impl fmt::Display for Slot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "beat {}", self.0)?;
        match (self.1, self.2) {
            (Some(h), Some(j)) => write!(f, " in juggler {}'s {} hand", j + 1, hand_name(h)),
            (Some(h), None) => write!(f, " in the {} hand", hand_name(h)),
            (None, Some(j)) => write!(f, " of juggler {}", j + 1),
            (None, None) => Ok(()),
        }
    }
}

impl InvalidSiteswap {
    /// Whether the reason is about one beat's throws (not the whole pattern's average).
    pub fn about_a_beat(&self) -> bool {
        !matches!(self, InvalidSiteswap::FractionalAverage { .. })
    }
}

impl fmt::Display for InvalidSiteswap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OddSynchronousThrow { pair, hand, throw } => write!(
                f,
                "odd throw {throw} in synchronous pair {} ({} hand): synchronous throws must be even",
                pair + 1,
                hand_name(*hand)
            ),
            Self::FractionalAverage { sum, period } => write!(
                f,
                "the average throw {sum}/{period} = {} is not a whole number, so no number of balls fits",
                trim_float(*sum as f64 / *period as f64)
            ),
            Self::Collision {
                beat,
                hand,
                juggler,
                throws,
                thrown,
            } => {
                // a huge multiplex lists its first few throws and how many more
                const SHOWN: usize = 6;
                let mut from: Vec<String> =
                    throws.iter().take(SHOWN).map(ThrowAt::to_string).collect();
                if throws.len() > SHOWN {
                    from.push(format!("{} more", throws.len() - SHOWN));
                }
                write!(
                    f,
                    "collision: {} land together on {}, which throws ",
                    join_and(&from),
                    Slot(*beat, *hand, *juggler)
                )?;
                if *thrown == 0 {
                    f.write_str("nothing")
                } else {
                    write!(f, "only {thrown}")
                }
            }
            Self::TooFewLandings {
                beat,
                hand,
                juggler,
                thrown,
                landing,
            } => write!(
                f,
                "{} throws {thrown} but only {landing} lands there",
                Slot(*beat, *hand, *juggler)
            ),
            Self::TooManyLandings {
                beat,
                hand,
                juggler,
                thrown,
                landing,
            } => write!(
                f,
                "{landing} balls land on {}, which throws only {thrown}",
                Slot(*beat, *hand, *juggler)
            ),
        }
    }
}

impl std::error::Error for InvalidSiteswap {}

/// A pattern given as text that cannot be juggled: unreadable, or read but invalid.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum PatternError {
    /// The text is not siteswap notation.
    #[error("cannot read the pattern {}: {source}", quote_at(pattern, source.position))]
    Unreadable {
        /// The text.
        pattern: String,
        /// Why and where.
        source: ParseError,
    },
    /// The pattern reads but cannot be juggled.
    #[error("{} is not a valid pattern: {source}{}", quote_at(pattern, *position), at_position(source, *position))]
    Invalid {
        /// The text.
        pattern: String,
        /// 1-based character position of the beat the reason is about (1 where it is
        /// about the whole pattern, as a fractional average is).
        position: usize,
        /// Why.
        source: InvalidSiteswap,
    },
}

/// A pattern that can be juggled, with its number of balls and its throws placed in
/// time. Only [`Siteswap::validate`] (and [`ValidSiteswap::parse`]) make one, so holding
/// one proves the pattern valid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ValidSiteswap {
    siteswap: Siteswap,
    balls: u32,
    placed: Vec<PlacedThrow>,
}

/// The analysis of a pattern (the `cascade siteswap --json` document). Fields are in
/// alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// Number of balls (when valid; for an invalid pattern with a whole average, that average).
    pub balls: Option<u32>,
    /// The ground state for this number of balls (valid only).
    pub ground: Option<String>,
    /// Passes through the ground state.
    pub ground_state: bool,
    /// Number of jugglers.
    pub jugglers: u32,
    /// Largest throw value.
    pub max_throw: u32,
    /// The shortest period that repeats the throws (e.g. 2 for "5151").
    pub minimal_period: u64,
    /// Contains a multiplex.
    pub multiplex: bool,
    /// The orbits: sets of throws that the same balls follow (values in pattern order).
    pub orbits: Vec<Orbit>,
    /// The pattern as given.
    pub pattern: String,
    /// Period in beats as written (sync pairs count two beats, one with `!`; `*` doubles).
    pub period: u64,
    /// When invalid for a reason about one beat, the 1-based character position of the
    /// throw it is about (None for a reason about the whole pattern, or when valid).
    pub position: Option<usize>,
    /// Visits no state twice within its period.
    pub prime: bool,
    /// Why not, when invalid (the [`InvalidSiteswap`] in words).
    pub reason: Option<String>,
    /// The states it passes through, one per throwing beat, in order (valid only).
    pub states: Vec<String>,
    /// Synchronous notation only (pairs, no `!`).
    pub synchronous: bool,
    /// Whether it can be juggled.
    pub valid: bool,
    /// Vanilla: no pair and no hand specifier after the first beat (the beat decides
    /// the hand).
    pub vanilla: bool,
}

/// One orbit. Fields are in alphabetical order, the order of the JSON keys.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Orbit {
    /// Balls on it.
    pub balls: u32,
    /// The beats (within the period) of those throws.
    pub beats: Vec<u64>,
    /// The throws of the orbit, as written (e.g. "5", "1", "4x").
    pub throws: Vec<String>,
}

/// The states of a valid pattern and what follows from them.
struct States {
    texts: Vec<String>,
    ground: String,
    ground_state: bool,
    prime: bool,
}

/// A value below 36 as one character: 0-9, then a-z.
fn digit_char(v: u32) -> char {
    char::from_digit(v, 36).unwrap_or('?')
}

/// Appends a ball count of a state, or a throw value: `0`-`9`, `a`-`z` (10-35), then
/// `{36}`, `{37}`, … (the generator and the transitions write theirs with it too).
pub(crate) fn push_count(out: &mut String, c: u32) {
    if c < 36 {
        out.push(digit_char(c));
    } else {
        out.push('{');
        out.push_str(&c.to_string());
        out.push('}');
    }
}

/// Appends `text` (throws as written), with a space first where its leading `x` (the
/// value 33) or `p` (25) would otherwise read as the crossing or pass of the throw
/// before it: after anything but the start, `[ ( < | , / R L` or a space.
pub(crate) fn push_separated(out: &mut String, text: &str) {
    if text.starts_with(['x', 'p']) && out.chars().last().is_some_and(|c| !"[(<|,/ RL".contains(c))
    {
        out.push(' ');
    }
    out.push_str(text);
}

// ---------------------------------------------------------------------------------
// Reading: text → a tree (subpatterns, sequences, passing groups), then the tree
// written out into events.

/// A pattern or `( )` subpattern: its parts and whether a `*` ends it.
struct Pat {
    items: Vec<Item>,
    star: bool,
}

enum Item {
    /// `( pattern ^n )`.
    Group { pat: Pat, repeats: u64 },
    /// One solo element.
    Solo(Solo),
    /// `< a | b | … >`: each juggler's elements.
    Passing(Vec<Vec<Solo>>),
}

/// What one juggler writes at one place: a throw (or multiplex), a pair, or a hand.
enum Solo {
    Multi(Multi),
    Pair {
        left: Multi,
        right: Multi,
        bang: bool,
    },
    Hand {
        left: bool,
    },
}

struct Multi {
    throws: Vec<Throw>,
    /// Each throw's 1-based character position.
    positions: Vec<usize>,
    position: usize,
}

impl Solo {
    fn beats(&self) -> u64 {
        match self {
            Solo::Multi(_) => 1,
            Solo::Pair { bang: true, .. } => 1,
            Solo::Pair { .. } => 2,
            Solo::Hand { .. } => 0,
        }
    }
}

struct Reader {
    chars: Vec<(usize, char)>,
    pos: usize,
    len: usize,
    /// Subpatterns open around the reader.
    depth: usize,
}

impl Reader {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).map(|(_, c)| *c)
    }
    /// The next character that is not white space (white space skipped).
    fn next_char(&mut self) -> Option<char> {
        while matches!(self.peek(), Some(c) if c.is_whitespace()) {
            self.pos += 1;
        }
        self.peek()
    }
    fn at(&self) -> usize {
        self.chars
            .get(self.pos)
            .map(|(i, _)| *i)
            .unwrap_or(self.len + 1)
    }
    fn err<T>(&self, kind: ParseErrorKind) -> Result<T, ParseError> {
        Err(ParseError {
            kind,
            position: self.at(),
        })
    }
    fn bump(&mut self) {
        self.pos += 1;
    }
    /// Decimal digits right here (no white space); None when there are none. A number
    /// too large for a u32 reads as u32::MAX.
    fn number(&mut self) -> Option<u64> {
        let mut n: Option<u64> = None;
        while let Some(d) = self.peek().and_then(|c| c.to_digit(10)) {
            n = Some(
                n.unwrap_or(0)
                    .saturating_mul(10)
                    .saturating_add(d as u64)
                    .min(u32::MAX as u64),
            );
            self.bump();
        }
        n
    }
    /// Whether the `(` here opens a subpattern rather than a pair: no `,` directly
    /// inside it (Juggling Lab tries the subpattern first).
    fn opens_group(&self) -> bool {
        let mut depth = 0usize;
        for (_, c) in &self.chars[self.pos..] {
            match c {
                '(' | '[' | '<' => depth += 1,
                ')' | ']' | '>' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        return true;
                    }
                }
                ',' if depth == 1 => return false,
                _ => {}
            }
        }
        true
    }
}

/// A one-character throw value: 0-9 and lower-case a-z (base 36; `p` and `x` at the
/// start of a throw are 25 and 33, as in Juggling Lab).
fn value_of(c: char) -> Option<u32> {
    match c {
        '0'..='9' | 'a'..='z' => c.to_digit(36),
        _ => None,
    }
}

/// The error for a character that cannot start a throw.
fn not_a_throw(c: char) -> ParseErrorKind {
    use ParseErrorKind as K;
    match c {
        ']' => K::UnopenedMultiplex,
        '}' => K::UnopenedBraces,
        ')' => K::UnopenedPair,
        '>' => K::UnopenedPassing,
        '|' => K::StrayBar,
        ',' => K::StrayComma,
        '?' => K::Wildcard,
        '!' => K::BangWithoutPair,
        'R' | 'L' => K::HandSpecifierMisplaced(c),
        'A'..='Z' => K::ModifierWithoutThrow(c),
        _ => K::UnknownCharacter(c),
    }
}

/// A modifier read from its upper-case letters (the first not `L` or `R`), or the
/// index of the first letter that makes it none of Juggling Lab's (`B`…`B` then
/// nothing, `L`, `F`, `HL` or `HF`; `F`; `H`; `T`).
fn modifier_of(s: &[char]) -> Result<Modifier, usize> {
    fn parse(s: &[char]) -> Option<Modifier> {
        match s {
            ['H'] => return Some(Modifier::Hold),
            ['T'] => return Some(Modifier::Throw),
            ['F'] => {
                return Some(Modifier::Bounce {
                    bounces: 1,
                    style: Some(BounceStyle::Force),
                })
            }
            _ => {}
        }
        let bounces = s.iter().take_while(|&&c| c == 'B').count();
        let style = match &s[bounces..] {
            [] => None,
            ['L'] => Some(BounceStyle::Lift),
            ['F'] => Some(BounceStyle::Force),
            ['H', 'L'] => Some(BounceStyle::HyperLift),
            ['H', 'F'] => Some(BounceStyle::HyperForce),
            _ => return None,
        };
        (bounces > 0).then(|| Modifier::Bounce {
            bounces: u32::try_from(bounces).unwrap_or(u32::MAX),
            style,
        })
    }
    /// Whether some modifier starts with `s`.
    fn prefix(s: &[char]) -> bool {
        let bounces = s.iter().take_while(|&&c| c == 'B').count();
        match (bounces, &s[bounces..]) {
            (0, ['H'] | ['T'] | ['F']) => true,
            (b, [] | ['L'] | ['F'] | ['H'] | ['H', 'L'] | ['H', 'F']) => b > 0,
            _ => false,
        }
    }
    if let Some(m) = parse(s) {
        return Ok(m);
    }
    Err((1..=s.len())
        .find(|&k| !prefix(&s[..k]))
        .map(|k| k - 1)
        .unwrap_or(s.len().saturating_sub(1)))
}

/// One throw: value, `x`, `p`/`pN` (in passing), modifier, `/`.
fn parse_single(r: &mut Reader, passing: bool) -> Result<(Throw, usize), ParseError> {
    use ParseErrorKind as K;
    let position = r.at();
    let Some(c) = r.peek() else {
        return r.err(K::UnexpectedEnd);
    };
    let value = if c == '{' {
        // `{ 49 }`: a decimal value
        r.bump();
        r.next_char();
        let Some(n) = r.number() else {
            return r.err(K::BraceValue);
        };
        match r.next_char() {
            Some('}') => r.bump(),
            None => return r.err(K::UnclosedBraces),
            Some(_) => return r.err(K::BraceValue),
        }
        if n > MAX_THROW as u64 {
            return Err(ParseError {
                kind: K::ThrowTooLarge(MAX_THROW),
                position,
            });
        }
        n as u32
    } else {
        let Some(value) = value_of(c) else {
            return r.err(not_a_throw(c));
        };
        r.bump();
        value
    };
    let mut t = Throw::new(value);
    if r.peek() == Some('x') {
        t.cross = true;
        r.bump();
    }
    if r.peek() == Some('p') {
        if !passing {
            return r.err(K::PassOutsidePassing);
        }
        r.bump();
        t.pass = Some(match r.number() {
            None => Pass::Next,
            Some(n) => Pass::To(n as u32),
        });
    }
    if matches!(r.peek(), Some(c) if c.is_ascii_uppercase() && c != 'L' && c != 'R') {
        let start = r.pos;
        let mut letters = Vec::new();
        while let Some(c) = r.peek().filter(char::is_ascii_uppercase) {
            letters.push(c);
            r.bump();
        }
        match modifier_of(&letters) {
            Ok(m) => t.modifier = Some(m),
            Err(i) => {
                r.pos = start + i;
                return r.err(K::UnknownModifier(letters[i]));
            }
        }
    }
    if t.value == 0 && (t.cross || t.pass.is_some()) {
        return Err(ParseError {
            kind: K::ZeroMarked,
            position,
        });
    }
    if r.peek() == Some('/') {
        r.bump();
    }
    Ok((t, position))
}

/// A single throw or a multiplex `[..]` / `{..}`.
fn parse_multi(r: &mut Reader, passing: bool) -> Result<Multi, ParseError> {
    use ParseErrorKind as K;
    let next = r.next_char();
    let position = r.at();
    let close = match next {
        Some('[') => ']',
        Some(_) => {
            let (t, p) = parse_single(r, passing)?;
            return Ok(Multi {
                throws: vec![t],
                positions: vec![p],
                position,
            });
        }
        None => return r.err(K::UnexpectedEnd),
    };
    r.bump();
    let (mut throws, mut positions) = (Vec::new(), Vec::new());
    loop {
        match r.next_char() {
            Some(c) if c == close => {
                if throws.is_empty() {
                    return r.err(K::EmptyMultiplex);
                }
                r.bump();
                return Ok(Multi {
                    throws,
                    positions,
                    position,
                });
            }
            Some('[') => return r.err(K::NestedMultiplex),
            Some(_) => {
                let (t, p) = parse_single(r, passing)?;
                throws.push(t);
                positions.push(p);
            }
            None => return r.err(K::UnclosedMultiplex),
        }
    }
}

/// `( a , b )` and an optional `!`; the reader is at the `(`.
fn parse_pair(r: &mut Reader, passing: bool) -> Result<Solo, ParseError> {
    use ParseErrorKind as K;
    r.bump();
    let left = parse_multi(r, passing)?;
    match r.next_char() {
        Some(',') => r.bump(),
        None => return r.err(K::PairMissingComma),
        Some(c) => return r.err(K::PairExpectedComma(c)),
    }
    let right = parse_multi(r, passing)?;
    match r.next_char() {
        Some(')') => r.bump(),
        None => return r.err(K::UnclosedPair),
        Some(c) => return r.err(K::PairExpectedClose(c)),
    }
    let bang = r.next_char() == Some('!');
    if bang {
        r.bump();
    }
    Ok(Solo::Pair { left, right, bang })
}

/// One solo element at the reader (white space skipped): a hand, a pair or a throw.
fn parse_solo(r: &mut Reader, passing: bool) -> Result<Solo, ParseError> {
    match r.next_char() {
        Some('R') | Some('L') => {
            let left = r.peek() == Some('L');
            r.bump();
            Ok(Solo::Hand { left })
        }
        Some('(') => parse_pair(r, passing),
        _ => Ok(Solo::Multi(parse_multi(r, passing)?)),
    }
}

/// `< a | b | … >`; the reader is at the `<`.
fn parse_passing(r: &mut Reader) -> Result<Vec<Vec<Solo>>, ParseError> {
    use ParseErrorKind as K;
    r.bump();
    let mut jugglers: Vec<Vec<Solo>> = vec![Vec::new()];
    let mut first_beats = None;
    loop {
        match r.next_char() {
            None => return r.err(K::UnclosedPassing),
            Some(c @ ('|' | '>')) => {
                let this = jugglers.last().map(Vec::as_slice).unwrap_or(&[]);
                if this.is_empty() {
                    return r.err(K::EmptyJuggler);
                }
                let beats: u64 = this.iter().map(Solo::beats).sum();
                match first_beats {
                    None => first_beats = Some(beats),
                    Some(first) if first != beats => {
                        return r.err(K::InconsistentBeats { first, this: beats })
                    }
                    _ => {}
                }
                r.bump();
                if c == '>' {
                    return Ok(jugglers);
                }
                jugglers.push(Vec::new());
            }
            Some('<') => return r.err(K::NestedPassing),
            Some(_) => {
                let s = parse_solo(r, true)?;
                if let Some(j) = jugglers.last_mut() {
                    j.push(s);
                }
            }
        }
    }
}

/// Jugglers of an item (a solo element: 1).
fn jugglers_of(item: &Item) -> u32 {
    match item {
        Item::Group { pat, .. } => pat.items.first().map(jugglers_of).unwrap_or(1),
        Item::Solo(_) => 1,
        Item::Passing(js) => u32::try_from(js.len()).unwrap_or(u32::MAX),
    }
}

/// A pattern up to its end (`top`) or the `)` / `^` of its subpattern.
fn parse_pattern(r: &mut Reader, top: bool) -> Result<Pat, ParseError> {
    use ParseErrorKind as K;
    let mut items = Vec::new();
    let mut star = false;
    let mut jugglers: Option<u32> = None;
    while let Some(c) = r.next_char() {
        if star {
            if !top && matches!(c, ')' | '^') {
                break;
            }
            return r.err(K::StarNotLast);
        }
        let at = r.at();
        let item = match c {
            '*' => {
                if items.is_empty() {
                    return r.err(K::UnexpectedEnd);
                }
                star = true;
                r.bump();
                continue;
            }
            ')' | '^' if !top => break,
            ')' => return r.err(K::UnopenedPair),
            '^' => return r.err(K::CaretOutsideGroup),
            '(' if r.opens_group() => {
                if r.depth >= MAX_NESTING {
                    return r.err(K::TooDeep(MAX_NESTING));
                }
                r.bump();
                r.depth += 1;
                let pat = parse_pattern(r, false)?;
                r.depth -= 1;
                if pat.items.is_empty() {
                    return r.err(K::EmptyGroup);
                }
                let mut repeats = 1;
                if r.next_char() == Some('^') {
                    r.bump();
                    match r.number() {
                        Some(n) if n >= 1 => repeats = n,
                        _ => return r.err(K::RepeatCount),
                    }
                }
                match r.next_char() {
                    Some(')') => r.bump(),
                    None => return r.err(K::UnclosedGroup),
                    Some(c) => return r.err(K::GroupExpectedClose(c)),
                }
                Item::Group { pat, repeats }
            }
            '<' => Item::Passing(parse_passing(r)?),
            _ => Item::Solo(parse_solo(r, false)?),
        };
        let this = jugglers_of(&item);
        match jugglers {
            None => jugglers = Some(this),
            Some(before) if before != this => {
                return Err(ParseError {
                    kind: K::InconsistentJugglers { before, this },
                    position: at,
                })
            }
            _ => {}
        }
        items.push(item);
    }
    if !top && r.peek().is_none() {
        return r.err(K::UnclosedGroup);
    }
    Ok(Pat { items, star })
}

/// Beats and throws a pattern expands to (saturating), to refuse a huge one before
/// writing it out.
fn size_of(pat: &Pat) -> (u64, u64) {
    let solo = |s: &Solo| -> (u64, u64) {
        match s {
            Solo::Multi(m) => (1, m.throws.len() as u64),
            Solo::Pair { left, right, .. } => {
                (s.beats(), (left.throws.len() + right.throws.len()) as u64)
            }
            Solo::Hand { .. } => (0, 0),
        }
    };
    let (mut beats, mut throws) = (0u64, 0u64);
    for item in &pat.items {
        let (b, t) = match item {
            Item::Group { pat, repeats } => {
                let (b, t) = size_of(pat);
                (b.saturating_mul(*repeats), t.saturating_mul(*repeats))
            }
            Item::Solo(s) => solo(s),
            Item::Passing(js) => {
                let b = js
                    .first()
                    .map(|j| j.iter().map(Solo::beats).sum())
                    .unwrap_or(0);
                let t = js.iter().flatten().map(|s| solo(s).1).sum();
                (b, t)
            }
        };
        beats = beats.saturating_add(b);
        throws = throws.saturating_add(t);
    }
    if pat.star {
        (beats.saturating_mul(2), throws.saturating_mul(2))
    } else {
        (beats, throws)
    }
}

/// Writes the tree out into events, as Juggling Lab's two passes do: hands from the
/// alternation (`right_on_even` per juggler, moved by hand specifiers in reading
/// order), a `*` half mirrored with the hands swapped.
struct Expander {
    events: Vec<Event>,
    right_on_even: Vec<bool>,
    vanilla: bool,
    pairs: bool,
    bang: bool,
    written_beats: u64,
    /// Inside a `*` or repeat copy (its throwing beats are not written ones).
    copy: u32,
}

impl Expander {
    fn solo(&mut self, juggler: u32, s: &Solo, beat: u64) -> u64 {
        let j = juggler as usize;
        match s {
            Solo::Multi(m) => {
                let left = if beat % 2 == 0 {
                    !self.right_on_even[j]
                } else {
                    self.right_on_even[j]
                };
                self.events.push(Event {
                    beat,
                    juggler,
                    hand: left as u8,
                    throws: m.throws.clone(),
                    synchronous: false,
                    position: m.position,
                });
                if self.copy == 0 && juggler == 0 {
                    self.written_beats += 1;
                }
            }
            Solo::Pair { left, right, bang } => {
                for (hand, m) in [(1u8, left), (0u8, right)] {
                    self.events.push(Event {
                        beat,
                        juggler,
                        hand,
                        throws: m.throws.clone(),
                        synchronous: true,
                        position: m.position,
                    });
                }
                self.pairs = true;
                self.bang |= *bang;
                if self.copy == 0 && juggler == 0 {
                    self.written_beats += 1;
                }
            }
            Solo::Hand { left } => {
                self.right_on_even[j] = if beat % 2 == 0 { !left } else { *left };
                if beat > 0 {
                    self.vanilla = false;
                }
            }
        }
        s.beats()
    }

    fn pattern(&mut self, pat: &Pat, start: u64) -> u64 {
        let first = self.events.len();
        let mut beat = start;
        for item in &pat.items {
            beat += match item {
                Item::Group { pat, repeats } => {
                    let len = self.pattern(pat, beat);
                    self.copy += 1;
                    for k in 1..*repeats {
                        self.pattern(pat, beat + k * len);
                    }
                    self.copy -= 1;
                    repeats * len
                }
                Item::Solo(s) => self.solo(0, s, beat),
                Item::Passing(js) => {
                    let mut beats = 0;
                    for (j, items) in js.iter().enumerate() {
                        let mut b = beat;
                        for s in items {
                            b += self.solo(j as u32, s, b);
                        }
                        if j == 0 {
                            beats = b - beat;
                        }
                    }
                    beats
                }
            };
        }
        let half = beat - start;
        if pat.star {
            self.mirror(first, half);
            2 * half
        } else {
            half
        }
    }

    /// Appends the events from `first` on again, `half` beats later with hands swapped.
    fn mirror(&mut self, first: usize, half: u64) {
        let n = self.events.len();
        for k in first..n {
            let mut e = self.events[k].clone();
            e.hand ^= 1;
            e.beat += half;
            self.events.push(e);
        }
    }
}

/// Where a throw from `hand` lands: the same hand for an even value, the other for an
/// odd one, and the other of those with `x`.
fn landing_hand(hand: u8, t: &Throw) -> u8 {
    hand ^ (t.value % 2 == 1) as u8 ^ t.cross as u8
}

/// The catching juggler (0-based) of a throw by `juggler`; passes are checked in range.
fn landing_juggler(juggler: u32, jugglers: u32, t: &Throw) -> u32 {
    match t.pass {
        None => juggler,
        Some(Pass::Next) => (juggler + 1) % jugglers.max(1),
        Some(Pass::To(n)) => n.saturating_sub(1).min(jugglers.saturating_sub(1)),
    }
}

/// The first pass to a juggler the pattern does not have.
fn check_passes(pat: &Pat, jugglers: u32) -> Result<(), ParseError> {
    let multi = |m: &Multi| -> Result<(), ParseError> {
        for (t, &position) in m.throws.iter().zip(&m.positions) {
            if let Some(Pass::To(n)) = t.pass {
                if n == 0 || n > jugglers {
                    return Err(ParseError {
                        kind: ParseErrorKind::JugglerOutOfRange {
                            juggler: n,
                            jugglers,
                        },
                        position,
                    });
                }
            }
        }
        Ok(())
    };
    let solo = |s: &Solo| -> Result<(), ParseError> {
        match s {
            Solo::Multi(m) => multi(m),
            Solo::Pair { left, right, .. } => multi(left).and(multi(right)),
            Solo::Hand { .. } => Ok(()),
        }
    };
    for item in &pat.items {
        match item {
            Item::Group { pat, .. } => check_passes(pat, jugglers)?,
            Item::Solo(s) => solo(s)?,
            Item::Passing(js) => {
                for s in js.iter().flatten() {
                    solo(s)?;
                }
            }
        }
    }
    Ok(())
}

impl Siteswap {
    /// Parses a pattern.
    pub fn parse(text: &str) -> Result<Siteswap, ParseError> {
        use ParseErrorKind as K;
        // the limit first, so that a huge text costs no more than the limit to refuse
        if text.len() > MAX_PATTERN_CHARS && text.chars().nth(MAX_PATTERN_CHARS).is_some() {
            return Err(ParseError {
                kind: K::TooLong(MAX_PATTERN_CHARS),
                position: MAX_PATTERN_CHARS + 1,
            });
        }
        let chars: Vec<(usize, char)> = text.chars().enumerate().map(|(i, c)| (i + 1, c)).collect();
        let mut r = Reader {
            len: chars.len(),
            chars,
            pos: 0,
            depth: 0,
        };
        if r.next_char().is_none() {
            return r.err(K::Empty);
        }
        let pat = parse_pattern(&mut r, true)?;
        let jugglers = pat.items.first().map(jugglers_of).unwrap_or(1).max(1);
        check_passes(&pat, jugglers)?;
        let (beats, throws) = size_of(&pat);
        let too_many = |n: u64| ParseError {
            kind: K::TooManyBeats(MAX_BEATS),
            position: n as usize,
        };
        // an odd vanilla period doubles: bound twice the beats
        if beats.saturating_mul(2).saturating_mul(jugglers as u64) > MAX_BEATS
            || throws.saturating_mul(2) > MAX_BEATS
        {
            return Err(too_many(1));
        }
        if beats == 0 {
            return Err(ParseError {
                kind: K::Empty,
                position: r.len + 1,
            });
        }
        let mut x = Expander {
            events: Vec::new(),
            right_on_even: vec![true; jugglers as usize],
            vanilla: true,
            pairs: false,
            bang: false,
            written_beats: 0,
            copy: 0,
        };
        let period = x.pattern(&pat, 0);
        let vanilla = x.vanilla && !x.pairs;
        let cycle = if vanilla && !pat.star && period % 2 == 1 {
            x.mirror(0, period);
            2 * period
        } else {
            period
        };
        let mut events = x.events;
        // time order; at one beat by juggler, the left hand first
        events.sort_by_key(|e| (e.beat, e.juggler, 1 - e.hand));
        let hands_free = vanilla && events.iter().all(|e| e.throws.iter().all(|t| !t.cross));
        let synchronous = x.pairs && !x.bang && events.iter().all(|e| e.synchronous);
        let h = events
            .iter()
            .flat_map(|e| &e.throws)
            .map(|t| t.value as u64)
            .max();
        if period * h.unwrap_or(0).max(1) * 2 * jugglers as u64 > MAX_STATE_COUNTS {
            return Err(ParseError {
                kind: K::TooLargeStates(MAX_STATE_COUNTS),
                position: 1,
            });
        }
        Ok(Siteswap {
            text: text.to_string(),
            jugglers,
            period,
            cycle,
            events,
            vanilla,
            hands_free,
            synchronous,
            written_beats: x.written_beats,
        })
    }

    /// The text as given.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// What every hand throws, at every beat of [`Siteswap::hand_period`], in time order
    /// (at one beat by juggler, the left hand first).
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Number of jugglers.
    pub fn jugglers(&self) -> u32 {
        self.jugglers
    }

    /// Whether the pattern is synchronous: pairs only, none with `!`.
    pub fn is_synchronous(&self) -> bool {
        self.synchronous
    }

    /// Whether it is vanilla: no pair and no hand specifier after its first beat (the
    /// beat decides the hand, and `x` crosses from it).
    pub fn is_vanilla(&self) -> bool {
        self.vanilla
    }

    /// Period in beats as written (a synchronous pair counts two beats, one with `!`;
    /// `*` doubles).
    pub fn period(&self) -> u64 {
        self.period
    }

    /// Beats over which the hand assignment repeats too: an odd vanilla period is
    /// doubled (each repetition starts from the other hand).
    pub fn hand_period(&self) -> u64 {
        self.cycle
    }

    /// Every throw as written in one period.
    fn throws(&self) -> impl Iterator<Item = &Throw> {
        self.events
            .iter()
            .filter(|e| e.beat < self.period)
            .flat_map(|e| e.throws.iter())
    }

    /// Largest throw value.
    pub fn max_throw(&self) -> u32 {
        self.throws().map(|t| t.value).max().unwrap_or(0)
    }

    /// Whether a hand ever throws several balls at once.
    pub fn is_multiplex(&self) -> bool {
        self.events.iter().any(|e| e.throws.len() > 1)
    }

    /// Whether some throw bounces off the floor.
    pub fn has_bounces(&self) -> bool {
        self.throws().any(Throw::is_bounce)
    }

    /// The sum of all throw values in one period as written.
    fn throw_sum(&self) -> u64 {
        self.throws().map(|t| t.value as u64).sum()
    }

    /// Every throw over one hand period, in time order.
    pub fn placed_throws(&self) -> Vec<PlacedThrow> {
        let mut out = Vec::with_capacity(self.events.len());
        for (index, e) in self.events.iter().enumerate() {
            for (sub, t) in e.throws.iter().enumerate() {
                out.push(PlacedThrow {
                    beat: e.beat,
                    hand: e.hand,
                    value: t.value,
                    land_beat: e.beat + t.value as u64,
                    land_hand: landing_hand(e.hand, t),
                    index,
                    sub,
                    juggler: e.juggler,
                    land_juggler: landing_juggler(e.juggler, self.jugglers, t),
                });
            }
        }
        out
    }

    /// The throw as written behind a placed throw ("5", "4x"), or None for a placed
    /// throw that is not from this pattern.
    pub fn written_throw(&self, t: &PlacedThrow) -> Option<Throw> {
        self.events.get(t.index)?.throws.get(t.sub).copied()
    }

    fn throw_label(&self, t: &PlacedThrow) -> String {
        self.written_throw(t)
            .map(|w| w.to_string())
            .unwrap_or_default()
    }

    /// The slot (juggler, hand, beat in the cycle) as one index.
    fn slot(&self, juggler: u32, hand: u8, beat: u64) -> usize {
        (((beat % self.cycle) * self.jugglers as u64 + juggler as u64) * 2 + hand as u64) as usize
    }

    /// Whether the hands do not matter: vanilla asynchronous (no pairs, no hand
    /// specifier after the first beat) and no `x`.
    pub fn is_hands_free(&self) -> bool {
        self.hands_free
    }

    /// Whether the pattern can be juggled: the valid pattern, or the first reason why
    /// not (odd synchronous throws, then the average, then the landings beat by beat).
    pub fn validate(&self) -> Result<ValidSiteswap, InvalidSiteswap> {
        // 1. odd values in a pattern of pairs only
        if self.synchronous {
            for e in self.events.iter().filter(|e| e.beat < self.period) {
                if let Some(t) = e.throws.iter().find(|t| t.value % 2 == 1) {
                    return Err(InvalidSiteswap::OddSynchronousThrow {
                        pair: (e.beat / 2) as usize,
                        hand: e.hand,
                        throw: *t,
                    });
                }
            }
        }
        // 2. the average must be whole
        let (sum, period) = (self.throw_sum(), self.period);
        if sum % period != 0 {
            return Err(InvalidSiteswap::FractionalAverage { sum, period });
        }
        // 3. landings: every (beat, juggler, hand) slot must catch as many balls as it
        // throws
        let placed = self.placed_throws();
        self.check_landings(&placed)?;
        Ok(ValidSiteswap {
            siteswap: self.clone(),
            // sum ≤ 35 · MAX_BEATS: it fits
            balls: u32::try_from(sum / period).unwrap_or(u32::MAX),
            placed,
        })
    }

    fn check_landings(&self, placed: &[PlacedThrow]) -> Result<(), InvalidSiteswap> {
        let slots = (self.cycle * self.jugglers as u64 * 2) as usize;
        let mut thrown = vec![0u32; slots];
        let mut landing: Vec<Vec<&PlacedThrow>> = vec![Vec::new(); slots];
        for t in placed {
            if t.value == 0 {
                continue;
            }
            let c = &mut thrown[self.slot(t.juggler, t.hand, t.beat)];
            *c = c.saturating_add(1);
            landing[self.slot(t.land_juggler, t.land_hand, t.land_beat)].push(t);
        }
        let at = |s: usize| -> (u64, Option<u8>, Option<u32>) {
            let hand = (s % 2) as u8;
            let juggler = ((s / 2) as u64 % self.jugglers as u64) as u32;
            let beat = (s / 2) as u64 / self.jugglers as u64 % self.period;
            (
                beat,
                (!self.hands_free).then_some(hand),
                (self.jugglers > 1).then_some(juggler),
            )
        };
        // at one beat and juggler, the left hand (1) first, as pairs are written
        for s in (0..slots).map(|k| k ^ 1) {
            let arriving = u32::try_from(landing[s].len()).unwrap_or(u32::MAX);
            if arriving > thrown[s] && arriving >= 2 {
                let (beat, hand, juggler) = at(s);
                return Err(InvalidSiteswap::Collision {
                    beat,
                    hand,
                    juggler,
                    throws: landing[s]
                        .iter()
                        .filter_map(|t| {
                            Some(ThrowAt {
                                throw: self.written_throw(t)?,
                                beat: t.beat % self.period,
                            })
                        })
                        .collect(),
                    thrown: thrown[s],
                });
            }
        }
        for s in (0..slots).map(|k| k ^ 1) {
            let arriving = u32::try_from(landing[s].len()).unwrap_or(u32::MAX);
            if arriving != thrown[s] {
                let (beat, hand, juggler) = at(s);
                return Err(if arriving < thrown[s] {
                    InvalidSiteswap::TooFewLandings {
                        beat,
                        hand,
                        juggler,
                        thrown: thrown[s],
                        landing: arriving,
                    }
                } else {
                    InvalidSiteswap::TooManyLandings {
                        beat,
                        hand,
                        juggler,
                        thrown: thrown[s],
                        landing: arriving,
                    }
                });
            }
        }
        Ok(())
    }

    /// The notation-level analysis: validity (and why not), balls, period, states,
    /// ground state, primality and orbits; made from [`Siteswap::validate`]'s result.
    pub fn analyze(&self) -> Analysis {
        match self.validate() {
            Ok(v) => v.analysis(),
            Err(e) => {
                // the balls an invalid pattern would have, where its average is whole
                // and was computed (the odd-throw check comes first)
                let (sum, period) = (self.throw_sum(), self.period);
                let balls = match e {
                    InvalidSiteswap::OddSynchronousThrow { .. } => None,
                    _ => {
                        (sum % period == 0).then(|| u32::try_from(sum / period).unwrap_or(u32::MAX))
                    }
                };
                Analysis {
                    balls,
                    ground: None,
                    ground_state: false,
                    jugglers: self.jugglers,
                    max_throw: self.max_throw(),
                    minimal_period: self.minimal_period(),
                    multiplex: self.is_multiplex(),
                    orbits: Vec::new(),
                    pattern: self.text.clone(),
                    period,
                    position: e.about_a_beat().then(|| self.position_of(&e)),
                    prime: false,
                    reason: Some(e.to_string()),
                    states: Vec::new(),
                    synchronous: self.synchronous,
                    valid: false,
                    vanilla: self.vanilla,
                }
            }
        }
    }

    /// The events of each beat of one period (the hand left out where the beat decides
    /// it), to compare beats.
    fn beat_keys(&self) -> Vec<Vec<(u32, u8, &[Throw])>> {
        let mut keys: Vec<Vec<(u32, u8, &[Throw])>> = vec![Vec::new(); self.period as usize];
        for e in self.events.iter().filter(|e| e.beat < self.period) {
            let hand = if self.vanilla { 0 } else { e.hand };
            keys[e.beat as usize].push((e.juggler, hand, &e.throws));
        }
        keys
    }

    /// The shortest period that repeats the throws (e.g. 2 for "5151").
    pub fn minimal_period(&self) -> u64 {
        // the shortest period p of the sequence is n - (longest proper border), found
        // with the Knuth-Morris-Pratt failure function in O(n); it repeats the whole
        // pattern when it divides n
        let b = self.beat_keys();
        let n = b.len();
        let mut fail = vec![0usize; n];
        let mut k = 0;
        for i in 1..n {
            while k > 0 && b[i] != b[k] {
                k = fail[k - 1];
            }
            if b[i] == b[k] {
                k += 1;
            }
            fail[i] = k;
        }
        let p = match n {
            0 => 0,
            _ if n % (n - fail[n - 1]) == 0 => n - fail[n - 1],
            _ => n,
        };
        p as u64
    }

    /// The 1-based character position of the beat a reason is about (1 for a reason
    /// about the whole pattern: see [`InvalidSiteswap::about_a_beat`]).
    pub fn position_of(&self, e: &InvalidSiteswap) -> usize {
        let at_beat = |beat: u64| {
            self.events
                .iter()
                .find(|ev| ev.beat >= beat)
                .map(|ev| ev.position)
                .unwrap_or(1)
        };
        match e {
            InvalidSiteswap::OddSynchronousThrow { pair, hand, .. } => self
                .events
                .iter()
                .find(|ev| ev.beat == 2 * *pair as u64 && ev.hand == *hand)
                .map(|ev| ev.position)
                .unwrap_or(1),
            InvalidSiteswap::FractionalAverage { .. } => 1,
            InvalidSiteswap::Collision { beat, .. }
            | InvalidSiteswap::TooFewLandings { beat, .. }
            | InvalidSiteswap::TooManyLandings { beat, .. } => at_beat(*beat),
        }
    }
}

impl TryFrom<Siteswap> for ValidSiteswap {
    type Error = InvalidSiteswap;
    fn try_from(s: Siteswap) -> Result<Self, InvalidSiteswap> {
        s.validate()
    }
}

impl ValidSiteswap {
    /// Parses and validates a pattern.
    pub fn parse(text: &str) -> Result<Self, PatternError> {
        let ss = Siteswap::parse(text).map_err(|source| PatternError::Unreadable {
            pattern: text.to_string(),
            source,
        })?;
        ss.validate().map_err(|source| PatternError::Invalid {
            pattern: text.to_string(),
            position: ss.position_of(&source),
            source,
        })
    }

    /// The pattern as parsed.
    pub fn siteswap(&self) -> &Siteswap {
        &self.siteswap
    }

    /// The text as given.
    pub fn text(&self) -> &str {
        &self.siteswap.text
    }

    /// Number of balls: the average throw value.
    pub fn balls(&self) -> u32 {
        self.balls
    }

    /// Number of jugglers.
    pub fn jugglers(&self) -> u32 {
        self.siteswap.jugglers
    }

    /// Period in beats (a synchronous pair counts two beats).
    pub fn period(&self) -> u64 {
        self.siteswap.period
    }

    /// Beats over which the hand assignment repeats too (see [`Siteswap::hand_period`]).
    pub fn hand_period(&self) -> u64 {
        self.siteswap.cycle
    }

    /// Whether the pattern is synchronous.
    pub fn is_synchronous(&self) -> bool {
        self.siteswap.synchronous
    }

    /// Whether a hand ever throws several balls at once.
    pub fn is_multiplex(&self) -> bool {
        self.siteswap.is_multiplex()
    }

    /// Largest throw value.
    pub fn max_throw(&self) -> u32 {
        self.siteswap.max_throw()
    }

    /// Every throw over one hand period, in time order.
    pub fn placed_throws(&self) -> &[PlacedThrow] {
        &self.placed
    }

    /// The throw as written ("5", "4x") of one of [`ValidSiteswap::placed_throws`].
    pub fn label(&self, t: &PlacedThrow) -> String {
        self.siteswap.throw_label(t)
    }

    /// Whether Shannon's theorem in its uniform form applies: one juggler, the pattern
    /// written as one throw (or one pair) whose value is the number of balls, no
    /// multiplex ("3", "(4,4)"). A uniform pattern written out twice ("33") is not
    /// recognised.
    pub fn is_uniform(&self) -> bool {
        self.max_throw() == self.balls
            && !self.is_multiplex()
            && self.siteswap.jugglers == 1
            && self.siteswap.written_beats == 1
            && (self.siteswap.synchronous || self.siteswap.vanilla)
    }

    /// The states it passes through, one per throwing beat of the period: how many balls
    /// land at offsets 0, 1, 2, … (asynchronous "11100"; synchronous "(10,10)", left and
    /// right at even offsets; see the module's notes for mixed and passing patterns).
    pub fn states(&self) -> Vec<String> {
        self.state_summary().texts
    }

    /// The ground state for this number of balls (the balls land as early as possible).
    pub fn ground(&self) -> String {
        self.state_summary().ground
    }

    /// Whether the pattern passes through the ground state.
    pub fn is_ground_state(&self) -> bool {
        self.state_summary().ground_state
    }

    /// Whether it visits no state twice within its period.
    pub fn is_prime(&self) -> bool {
        self.state_summary().prime
    }

    /// The whole analysis.
    pub fn analysis(&self) -> Analysis {
        let ss = &self.siteswap;
        let st = self.state_summary();
        Analysis {
            balls: Some(self.balls),
            ground: Some(st.ground),
            ground_state: st.ground_state,
            jugglers: ss.jugglers,
            max_throw: ss.max_throw(),
            minimal_period: ss.minimal_period(),
            multiplex: ss.is_multiplex(),
            orbits: self.orbits(),
            pattern: ss.text.clone(),
            period: ss.period,
            position: None,
            prime: st.prime,
            reason: None,
            states: st.texts,
            synchronous: ss.synchronous,
            valid: true,
            vanilla: ss.vanilla,
        }
    }

    /// A state as text from its counts, `counts[(offset · jugglers + juggler) · 2 +
    /// hand]` over `width` offsets (see the module's notes for the forms).
    fn state_text(&self, counts: &[u32], width: usize) -> String {
        let ss = &self.siteswap;
        let jugglers = ss.jugglers as usize;
        let c = |o: usize, j: usize, h: usize| counts[(o * jugglers + j) * 2 + h];
        let mut parts = Vec::with_capacity(jugglers);
        for j in 0..jugglers {
            let mut text = String::with_capacity(width + 3);
            if ss.hands_free {
                (0..width)
                    .for_each(|o| push_count(&mut text, c(o, j, 0).saturating_add(c(o, j, 1))));
            } else {
                // pairs only land on even offsets
                let step = if ss.synchronous { 2 } else { 1 };
                text.push('(');
                (0..width)
                    .step_by(step)
                    .for_each(|o| push_count(&mut text, c(o, j, 1)));
                text.push(',');
                (0..width)
                    .step_by(step)
                    .for_each(|o| push_count(&mut text, c(o, j, 0)));
                text.push(')');
            }
            parts.push(text);
        }
        if jugglers == 1 {
            parts.pop().unwrap_or_default()
        } else {
            format!("<{}>", parts.join("|"))
        }
    }

    /// States at each throwing beat of one period: what lands at offsets 0, 1, 2, …
    /// from throws made before that beat (the periodic pattern extended backwards), and
    /// the ground state: the balls in the earliest slots where the pattern's rhythm
    /// throws (one per slot; at the last beat filled, any of its slots).
    ///
    /// A throw lands at most h = the largest throw beats later, so the state at beat t
    /// depends only on the throws of the h beats before it: O(h) beats per state, each
    /// throw looked at h times in all.
    fn state_summary(&self) -> States {
        let ss = &self.siteswap;
        let placed = &self.placed;
        let jugglers = ss.jugglers as usize;
        let balls = usize::try_from(self.balls).unwrap_or(usize::MAX);
        let cycle = usize::try_from(ss.cycle).unwrap_or(usize::MAX);
        let period = usize::try_from(ss.period).unwrap_or(usize::MAX);
        let h = ss.max_throw().max(1) as usize;
        // the throws made at beat s of the cycle: placed[starts[s]..starts[s + 1]], and
        // the events likewise (both in time order)
        let mut starts = vec![0usize; cycle + 1];
        for p in placed {
            starts[p.beat as usize + 1] += 1;
        }
        let mut event_starts = vec![0usize; cycle + 1];
        for e in &ss.events {
            event_starts[e.beat as usize + 1] += 1;
        }
        for s in 0..cycle {
            starts[s + 1] += starts[s];
            event_starts[s + 1] += event_starts[s];
        }
        let throwing = |beat: usize| &ss.events[event_starts[beat]..event_starts[beat + 1]];
        // a multiple of the cycle at least h, so t + wrap - back is never negative
        let wrap = cycle * (h / cycle + 1);
        let idx = |o: usize, j: u32, hand: u8| (o * jugglers + j as usize) * 2 + hand as usize;
        // the rhythm's slots from beat t in time order (at one beat: by juggler, the
        // left hand first), as (offset, index), up to `n` slots or `max_offset`
        let rhythm = |t: usize, n: usize, max_offset: usize| -> Vec<(usize, usize)> {
            let mut out = Vec::new();
            let mut o = 0;
            while out.len() < n && o <= max_offset {
                for e in throwing((t + o) % cycle) {
                    out.push((o, idx(o, e.juggler, e.hand)));
                }
                o += 1;
            }
            out
        };
        let mut counts = vec![0u32; h * jugglers * 2];
        let mut texts = Vec::new();
        let mut ground_state = false;
        for t in (0..period).filter(|&t| event_starts[t] < event_starts[t + 1]) {
            counts.iter_mut().for_each(|c| *c = 0);
            for back in 1..=h {
                let s = (t + wrap - back) % cycle;
                for p in &placed[starts[s]..starts[s + 1]] {
                    // thrown at t - back, lands at t - back + value: offset value - back
                    if let Some(offset) = (p.value as usize).checked_sub(back) {
                        let c = &mut counts[idx(offset, p.land_juggler, p.land_hand)];
                        *c = c.saturating_add(1);
                    }
                }
            }
            texts.push(self.state_text(&counts, h));
            if !ground_state && balls <= counts.len() {
                // ground: no slot holds two, and every rhythm slot before the last
                // offset that holds a ball holds one
                let last = (0..counts.len())
                    .filter(|&i| counts[i] > 0)
                    .map(|i| i / (jugglers * 2))
                    .max();
                ground_state = counts.iter().all(|&c| c <= 1)
                    && match last {
                        None => true,
                        Some(last) => rhythm(t, usize::MAX, last)
                            .iter()
                            .all(|&(o, i)| o == last || counts[i] == 1),
                    };
            }
        }
        // the ground state at the first throwing beat
        let first = ss.events.first().map(|e| e.beat as usize).unwrap_or(0);
        let mut slots = rhythm(first, balls, usize::MAX);
        slots.truncate(balls);
        let width = slots.last().map(|&(o, _)| o + 1).unwrap_or(0).max(h);
        let mut g = vec![0u32; width * jugglers * 2];
        for &(_, i) in &slots {
            g[i] = 1;
        }
        let ground = self.state_text(&g, width);
        let mut seen = std::collections::HashSet::with_capacity(texts.len());
        let prime = texts.iter().all(|s| seen.insert(s.as_str()));
        States {
            texts,
            ground,
            ground_state,
            prime,
        }
    }

    /// Orbits: connected sets of throws, linking each throw to the throws made from the
    /// slot where it lands. The slot is (juggler, beat mod the period) where the beat
    /// decides the hand, else (juggler, hand, beat mod the hand period). Union-find over
    /// the throws: near-linear.
    pub fn orbits(&self) -> Vec<Orbit> {
        let ss = &self.siteswap;
        let (first, groups, span) = self.orbit_groups();
        groups
            .into_iter()
            .map(|members| Orbit {
                balls: u32::try_from(
                    members.iter().map(|&i| first[i].value as u64).sum::<u64>() / span,
                )
                .unwrap_or(u32::MAX),
                beats: members.iter().map(|&i| first[i].beat % ss.period).collect(),
                throws: members.iter().map(|&i| ss.throw_label(first[i])).collect(),
            })
            .collect()
    }

    /// The orbit slot of a throw made at (juggler, hand, beat).
    fn orbit_slot(&self, juggler: u32, hand: u8, beat: u64) -> usize {
        let ss = &self.siteswap;
        if ss.hands_free {
            ss.slot(juggler, 0, beat % ss.period)
        } else {
            ss.slot(juggler, hand, beat)
        }
    }

    /// The orbit (an index into [`ValidSiteswap::orbits`]) of each of
    /// [`ValidSiteswap::placed_throws`], None for a 0.
    pub fn throw_orbits(&self) -> Vec<Option<usize>> {
        let (first, groups, _) = self.orbit_groups();
        let mut of_slot = std::collections::HashMap::new();
        for (g, members) in groups.iter().enumerate() {
            for &i in members {
                let t = first[i];
                of_slot.insert(self.orbit_slot(t.juggler, t.hand, t.beat), g);
            }
        }
        self.placed
            .iter()
            .map(|t| {
                (t.value != 0)
                    .then(|| {
                        of_slot
                            .get(&self.orbit_slot(t.juggler, t.hand, t.beat))
                            .copied()
                    })
                    .flatten()
            })
            .collect()
    }

    /// The throws of one span (the period where the beat decides the hand, else the
    /// hand period; no 0s), their orbits as lists of indices into them, and the span.
    fn orbit_groups(&self) -> (Vec<&PlacedThrow>, Vec<Vec<usize>>, u64) {
        let ss = &self.siteswap;
        let span = if ss.hands_free { ss.period } else { ss.cycle };
        let first: Vec<&PlacedThrow> = self
            .placed
            .iter()
            .filter(|t| t.beat < span && t.value != 0)
            .collect();
        let n = first.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], i: usize) -> usize {
            let mut i = i;
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        fn union(p: &mut [usize], i: usize, j: usize) {
            let (a, b) = (find(p, i), find(p, j));
            p[a] = b;
        }
        // the throws made from one slot are linked to every throw landing there, so to
        // each other: link them to the slot's first throw, then each landing to that
        let mut from = std::collections::HashMap::with_capacity(n);
        for (i, t) in first.iter().enumerate() {
            let s = self.orbit_slot(t.juggler, t.hand, t.beat);
            match from.get(&s) {
                None => {
                    from.insert(s, i);
                }
                Some(&j) => union(&mut parent, i, j),
            }
        }
        for (i, t) in first.iter().enumerate() {
            if let Some(&j) = from.get(&self.orbit_slot(t.land_juggler, t.land_hand, t.land_beat)) {
                union(&mut parent, i, j);
            }
        }
        // groups in order of their first throw, members in pattern order
        let mut group_of = std::collections::HashMap::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for i in 0..n {
            let root = find(&mut parent, i);
            let g = *group_of.entry(root).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push(i);
        }
        (first, groups, span)
    }
}

fn trim_float(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn join_and(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        _ => format!(
            "{} and {}",
            items[..items.len() - 1].join(", "),
            items[items.len() - 1]
        ),
    }
}

/// Parses and analyzes in one step.
pub fn analyze(text: &str) -> Result<Analysis, ParseError> {
    Ok(Siteswap::parse(text)?.analyze())
}
