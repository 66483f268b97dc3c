//! Siteswap validity, ball counts, states and orbits against the standard results of
//! juggling mathematics (Buhler et al. 1994; the Juggling Lab pattern library).

use cascade::pattern::siteswap::{
    analyze, InvalidSiteswap, ParseErrorKind, PatternError, Siteswap, Throw, ThrowAt, ValidSiteswap,
};
use proptest::prelude::*;

#[path = "common/siteswap_props.rs"]
mod siteswap_props;
use siteswap_props::state_counts;

fn valid(p: &str) -> u32 {
    let a = analyze(p).unwrap_or_else(|e| panic!("{p}: {e}"));
    assert!(a.valid, "{p} should be valid: {:?}", a.reason);
    a.balls.unwrap()
}

fn invalid(p: &str) -> String {
    let a = analyze(p).unwrap_or_else(|e| panic!("{p}: {e}"));
    assert!(!a.valid, "{p} should be invalid");
    a.reason.unwrap()
}

/// Well-known patterns and their ball counts (average throw value).
#[test]
fn known_valid_patterns() {
    let cases = [
        ("3", 3),
        ("441", 3),
        ("531", 3),
        ("51", 3),
        ("0", 0),
        ("1", 1),
        ("20", 1),
        ("330", 2),
        ("423", 3),
        ("42", 3),
        ("5", 5),
        ("645", 5),
        ("744", 5),
        ("97531", 5),
        ("b97531", 6),
        ("db97531", 7),
        ("633", 4),
        ("552", 4),
        ("71", 4),
        ("53", 4),
        ("741", 4),
        ("7531", 4),
        ("55500", 3),
        ("50505", 3),
        ("(4,4)", 4),
        ("(4,2x)*", 3),
        ("(6x,4)*", 5),
        ("(4x,4x)", 4),
        ("(2x,4x)", 3),
        ("(6,4x)(4x,2)", 4),
        ("[43]23", 4),
        ("24[54]", 5),
        ("[33]", 6),
        ("[32]", 5),
        ("[22]", 4),
        ("[43]14", 4),
        ("([44],[44])", 8),
        ("(4,[44])", 6),
        ("([4x4],2)*", 5),
        ("(2,2)", 2),
        ("(2x,0)*", 1),
        ("(4,4)(4x,0)(4,4)(0,4x)", 3),
    ];
    for (p, balls) in cases {
        assert_eq!(valid(p), balls, "{p}");
    }
}

/// The invalid examples, each with its reason.
#[test]
fn known_invalid_patterns_say_why() {
    let r = invalid("23");
    assert!(r.contains("5/2 = 2.5 is not a whole number"), "{r}");
    let r = invalid("432");
    assert!(
        r.starts_with(
            "collision: 4 at beat 0, 3 at beat 1 and 2 at beat 2 land together on beat 1"
        ),
        "{r}"
    );
    let r = invalid("(3,3)");
    assert!(r.starts_with("odd throw 3 in synchronous pair 1"), "{r}");
    for p in [
        "321", "543", "6", "4441", "(4,3x)", "(2x,2)", "[53]2", "(0,2)*",
    ] {
        let a = analyze(p).unwrap();
        if p == "6" {
            assert!(a.valid);
            continue;
        }
        assert!(!a.valid, "{p}");
    }
}

fn why(p: &str) -> InvalidSiteswap {
    Siteswap::parse(p)
        .unwrap_or_else(|e| panic!("{p}: {e}"))
        .validate()
        .expect_err(p)
}

fn t(value: u32) -> Throw {
    Throw::new(value)
}

/// Callers can tell every reason apart by matching, and each carries the numbers that
/// make it (worked out by hand below); `Display` is the reason `Analysis` reports.
#[test]
fn invalid_patterns_are_typed() {
    // "54": 5 + 4 = 9 over a period of 2 beats, 4.5 is no number of balls
    assert_eq!(
        why("54"),
        InvalidSiteswap::FractionalAverage { sum: 9, period: 2 }
    );
    // "4441": 13 / 4 = 3.25
    assert_eq!(
        why("4441"),
        InvalidSiteswap::FractionalAverage { sum: 13, period: 4 }
    );
    // "432": the 4 (beat 0), the 3 (beat 1) and the 2 (beat 2) all land at beat 4, which
    // is beat 1 of the next period, where only one ball (the 3) is thrown
    assert_eq!(
        why("432"),
        InvalidSiteswap::Collision {
            beat: 1,
            hand: None,
            juggler: None,
            throws: vec![
                ThrowAt {
                    throw: t(4),
                    beat: 0
                },
                ThrowAt {
                    throw: t(3),
                    beat: 1
                },
                ThrowAt {
                    throw: t(2),
                    beat: 2
                },
            ],
            thrown: 1,
        }
    );
    // "321": 0+3, 1+2 and 2+1 all land at beat 3 = beat 0
    assert!(matches!(
        why("321"),
        InvalidSiteswap::Collision { beat: 0, hand: None, juggler: None, ref throws, thrown: 1 } if throws.len() == 3
    ));
    // "(2x,2)": the left 2x crosses to the right hand (hand 0) at beat 2 (= beat 0 of
    // the next pair), where the right 2 lands too; the right hand throws one ball there
    assert_eq!(
        why("(2x,2)"),
        InvalidSiteswap::Collision {
            beat: 0,
            hand: Some(0),
            juggler: None,
            throws: vec![
                ThrowAt {
                    throw: t(2).crossed(),
                    beat: 0
                },
                ThrowAt {
                    throw: t(2),
                    beat: 0
                },
            ],
            thrown: 1,
        }
    );
    // "(3,3)": an odd value in the first pair, left hand (hand 1) first
    assert_eq!(
        why("(3,3)"),
        InvalidSiteswap::OddSynchronousThrow {
            pair: 0,
            hand: 1,
            throw: t(3)
        }
    );
    // "(4,3x)": the right throw of the first pair
    assert_eq!(
        why("(4,3x)"),
        InvalidSiteswap::OddSynchronousThrow {
            pair: 0,
            hand: 0,
            throw: t(3).crossed()
        }
    );
    // "[21]00" (3 / 3 = 1 ball on average): the multiplex throws 2 balls at beat 0, but
    // nothing lands there (its own 2 and 1 land at beats 2 and 1, the 0s throw nothing):
    // an unbalanced multiplex
    assert_eq!(
        why("[21]00"),
        InvalidSiteswap::TooFewLandings {
            beat: 0,
            hand: None,
            juggler: None,
            thrown: 2,
            landing: 0
        }
    );
    // "(0,2)*" = (0,2)(2,0): the right 2 at beat 0 lands in the right hand at beat 2 and
    // the left 2 at beat 2 in the left hand (hand 1) at beat 4 = beat 0, where the left
    // hand throws a 0 (nothing)
    assert_eq!(
        why("(0,2)*"),
        InvalidSiteswap::TooManyLandings {
            beat: 0,
            hand: Some(1),
            juggler: None,
            thrown: 0,
            landing: 1
        }
    );
}

/// The typed reasons in words: exactly the messages `cascade siteswap` has always
/// printed (its end-to-end outputs), and `Analysis::reason` is that text.
#[test]
fn reasons_in_words() {
    for (p, words) in [
        ("54", "the average throw 9/2 = 4.5 is not a whole number, so no number of balls fits"),
        ("4441", "the average throw 13/4 = 3.25 is not a whole number, so no number of balls fits"),
        ("432", "collision: 4 at beat 0, 3 at beat 1 and 2 at beat 2 land together on beat 1, which throws only 1"),
        ("(2x,2)", "collision: 2x at beat 0 and 2 at beat 0 land together on beat 0 in the right hand, which throws only 1"),
        ("(3,3)", "odd throw 3 in synchronous pair 1 (left hand): synchronous throws must be even"),
        ("(4,3x)", "odd throw 3x in synchronous pair 1 (right hand): synchronous throws must be even"),
        ("[21]00", "beat 0 throws 2 but only 0 lands there"),
        ("(0,2)*", "1 balls land on beat 0 in the left hand, which throws only 0"),
    ] {
        assert_eq!(why(p).to_string(), words, "{p}");
        let a = analyze(p).unwrap();
        assert_eq!(a.reason.as_deref(), Some(words), "{p}");
    }
    // an invalid pattern whose average is whole still reports it; a fractional or odd one
    // has none: 4+3+2 = 9 over 3 beats is 3
    assert_eq!(analyze("432").unwrap().balls, Some(3));
    assert_eq!(analyze("54").unwrap().balls, None);
    assert_eq!(analyze("(3,3)").unwrap().balls, None);
}

/// The valid type and the text-level error.
#[test]
fn valid_siteswap_from_text() {
    let v = ValidSiteswap::parse("531").unwrap();
    assert_eq!(v.balls(), 3);
    assert_eq!(v.analysis(), analyze("531").unwrap());
    assert_eq!(
        ValidSiteswap::try_from(Siteswap::parse("441").unwrap())
            .unwrap()
            .balls(),
        3
    );
    match ValidSiteswap::parse("432").unwrap_err() {
        PatternError::Invalid {
            pattern, source, ..
        } => {
            assert_eq!(pattern, "432");
            assert!(matches!(source, InvalidSiteswap::Collision { beat: 1, .. }));
        }
        e => panic!("{e}"),
    }
    let e = ValidSiteswap::parse("3)").unwrap_err();
    assert_eq!(
        e.to_string(),
        "cannot read the pattern '3)': unbalanced ')' at position 2"
    );
    // one throw equal to the number of balls is uniform; 531 and 33 are not recognised
    // as uniform (the second is written out twice)
    assert!(ValidSiteswap::parse("3").unwrap().is_uniform());
    assert!(ValidSiteswap::parse("(4,4)").unwrap().is_uniform());
    assert!(!ValidSiteswap::parse("531").unwrap().is_uniform());
    assert!(!ValidSiteswap::parse("[33]").unwrap().is_uniform());
}

/// Parse errors carry a kind and the 1-based position of the offending character (one
/// past the end when the text stops too early).
#[test]
fn parse_errors_are_typed() {
    use ParseErrorKind as K;
    for (p, kind, position) in [
        ("3)", K::UnopenedPair, 2),
        ("[43", K::UnclosedMultiplex, 4),
        ("(4,4", K::UnclosedPair, 5),
        ("(4", K::UnclosedGroup, 3),
        ("(4 5", K::UnclosedGroup, 5),
        // no ',' inside: a subpattern, where ';' is no throw
        ("(4;4)", K::UnknownCharacter(';'), 3),
        ("(4 5;4)", K::UnknownCharacter(';'), 5),
        ("(4 5,4)", K::PairExpectedComma('5'), 4),
        ("(4,4]", K::PairExpectedClose(']'), 5),
        ("3]", K::UnopenedMultiplex, 2),
        ("5#1", K::UnknownCharacter('#'), 2),
        ("(4,4)*3", K::StarNotLast, 7),
        // upper-case letters are modifiers (Juggling Lab): X cannot start a throw
        ("(X,4)", K::ModifierWithoutThrow('X'), 2),
        ("3Q", K::UnknownModifier('Q'), 2),
        ("3BHX", K::UnknownModifier('X'), 4),
        ("3BLL", K::UnknownModifier('L'), 4),
        ("3p", K::PassOutsidePassing, 2),
        ("<3p|3p", K::UnclosedPassing, 7),
        ("3>", K::UnopenedPassing, 2),
        ("3|3", K::StrayBar, 2),
        ("<3|<3>>", K::NestedPassing, 4),
        ("<3||3>", K::EmptyJuggler, 4),
        ("<3|33>", K::InconsistentBeats { first: 1, this: 2 }, 6),
        ("<3|3>3", K::InconsistentJugglers { before: 2, this: 1 }, 6),
        (
            "<3p3|3p>",
            K::JugglerOutOfRange {
                juggler: 3,
                jugglers: 2,
            },
            2,
        ),
        (
            "<3p0|3p>",
            K::JugglerOutOfRange {
                juggler: 0,
                jugglers: 2,
            },
            2,
        ),
        ("0x", K::ZeroMarked, 1),
        ("(3^0)", K::RepeatCount, 5),
        ("(3^)", K::RepeatCount, 4),
        ("3^2", K::CaretOutsideGroup, 2),
        ("(3^2", K::UnclosedGroup, 5),
        ("(3^2 4)", K::GroupExpectedClose('4'), 6),
        ("()", K::EmptyGroup, 2),
        ("3!", K::BangWithoutPair, 2),
        ("(R4,4)", K::HandSpecifierMisplaced('R'), 2),
        ("?3", K::Wildcard, 1),
        ("{43", K::UnclosedBraces, 4),
        ("{4 3}", K::BraceValue, 4),
        ("{}", K::BraceValue, 2),
        ("{10001}", K::ThrowTooLarge(10_000), 1),
        ("3}", K::UnopenedBraces, 2),
        ("RL", K::Empty, 3),
        // 65 subpatterns inside each other: deeper than the limit, refused where the
        // 65th opens (no recursion without bound)
        (
            &format!("{}3{}", "(".repeat(65), ")".repeat(65)),
            K::TooDeep(64),
            65,
        ),
        (
            "(((3^1000)^1000)^10)",
            K::TooManyBeats(cascade::pattern::siteswap::MAX_BEATS),
            1,
        ),
        ("  ", K::Empty, 3),
        ("[]", K::EmptyMultiplex, 2),
        ("[4[3]]", K::NestedMultiplex, 3),
        ("3,", K::StrayComma, 2),
        ("(4,", K::UnexpectedEnd, 4),
    ] {
        let e = Siteswap::parse(p).unwrap_err();
        assert_eq!((e.kind, e.position), (kind, position), "{p}: {e}");
    }
}

#[test]
fn parse_errors_name_the_position() {
    for (p, msg) in [
        ("3)", "unbalanced ')' at position 2"),
        ("[43", "unbalanced '[': missing ']' at position 4"),
        ("(4,4", "unbalanced '(': missing ')' at position 5"),
        ("5#1", "unknown character '#'"),
        ("3p", "'p' (a pass) is only used inside '< | >'"),
        (
            "<3p3|3p>",
            "juggler 3 does not exist: the pattern has jugglers 1 to 2 at position 2",
        ),
        ("", "empty pattern"),
        ("[]", "empty multiplex"),
    ] {
        let e = Siteswap::parse(p).unwrap_err().to_string();
        assert!(e.contains(msg), "{p}: {e}");
    }
    // white space is ignored
    assert_eq!(valid(" 5 3 1 "), 3);
    assert_eq!(valid("( 4 , 2x ) *"), 3);
}

/// Ground state and excited patterns; states as landing schedules.
#[test]
fn states_ground_and_prime() {
    let a = analyze("3").unwrap();
    assert_eq!(a.states, vec!["111"]);
    assert!(a.ground_state && a.prime);
    let a = analyze("441").unwrap();
    assert!(a.ground_state);
    assert_eq!(a.states, vec!["1110", "1101", "1011"]);
    // 51 is excited (states 11010, 10101; it is entered from 3 by a 2-throw transition)
    let a = analyze("51").unwrap();
    assert!(!a.ground_state);
    assert_eq!(a.states, vec!["11010", "10101"]);
    // 55500 passes through 11100
    assert!(analyze("55500").unwrap().ground_state);
    let a = analyze("4").unwrap();
    assert_eq!(a.states, vec!["1111"]);
    // 5151 is 51 twice: not prime (it visits each state twice), minimal period 2
    let a = analyze("5151").unwrap();
    assert!(!a.prime && a.minimal_period == 2 && a.period == 4);
    assert!(analyze("(4,4)").unwrap().ground_state);
}

/// Orbits: 531 has the orbit {5, 1} with 2 balls and {3} with 1; in 441 the permutation
/// 0↦1, 1↦2, 2↦0 is one cycle: one orbit of 3 balls.
#[test]
fn orbits() {
    let a = analyze("531").unwrap();
    let mut o: Vec<(Vec<String>, u32)> = a
        .orbits
        .iter()
        .map(|o| (o.throws.clone(), o.balls))
        .collect();
    o.sort();
    assert_eq!(
        o,
        vec![
            (vec!["3".to_string()], 1),
            (vec!["5".to_string(), "1".to_string()], 2)
        ]
    );
    let a = analyze("441").unwrap();
    assert_eq!(a.orbits.len(), 1);
    assert_eq!(a.orbits[0].balls, 3);
    let total: u32 = analyze("(4,2x)*")
        .unwrap()
        .orbits
        .iter()
        .map(|o| o.balls)
        .sum();
    assert_eq!(total, 3);
}

/// The permutation test for vanilla patterns: valid iff i ↦ (i + t_i) mod p is a
/// permutation (and then the average is automatically whole).
fn permutation_test(ts: &[u32]) -> bool {
    let p = ts.len();
    let mut seen = vec![false; p];
    for (i, &t) in ts.iter().enumerate() {
        let j = (i + t as usize) % p;
        if seen[j] {
            return false;
        }
        seen[j] = true;
    }
    true
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn validity_agrees_with_the_permutation_test(ts in proptest::collection::vec(0u32..16, 1..9)) {
        let text: String = ts.iter().map(|&t| std::char::from_digit(t, 36).unwrap()).collect();
        let a = analyze(&text).unwrap();
        prop_assert_eq!(a.valid, permutation_test(&ts), "{}: {:?}", text, a.reason);
        if a.valid {
            let sum: u32 = ts.iter().sum();
            prop_assert_eq!(a.balls.unwrap() as usize * ts.len(), sum as usize);
            let orbit_balls: u32 = a.orbits.iter().map(|o| o.balls).sum();
            prop_assert_eq!(orbit_balls, a.balls.unwrap());
        }
    }
}

/// A count written as a state writes it, independently: base 36 below 36, else {n}.
fn count_text(c: u32) -> String {
    if c < 36 {
        std::char::from_digit(c, 36).unwrap().to_string()
    } else {
        format!("{{{c}}}")
    }
}

/// A pattern built from parts, with everything worked out by brute force, independently
/// of the library: validity by counting the balls thrown from and landing on every slot
/// of one period, and the states by flying the periodic pattern from far back.
#[derive(Debug, Clone)]
struct Built {
    text: String,
    /// async: one slot per beat; sync: two per pair (left, right). Each slot's throws
    /// as (value, crosses).
    slots: Vec<Vec<(u32, bool)>>,
    sync: bool,
}

impl Built {
    fn async_(beats: Vec<Vec<u32>>) -> Self {
        let mut text = String::new();
        for b in &beats {
            let digits: String = b
                .iter()
                .map(|&v| std::char::from_digit(v, 36).unwrap())
                .collect();
            if b.len() > 1 {
                text.push_str(&format!("[{digits}]"));
            } else {
                text.push_str(&digits);
            }
        }
        let slots = beats
            .into_iter()
            .map(|b| b.into_iter().map(|v| (v, false)).collect())
            .collect();
        Self {
            text,
            slots,
            sync: false,
        }
    }

    fn sync(pairs: Vec<[Vec<(u32, bool)>; 2]>, star: bool) -> Self {
        let hand = |ts: &[(u32, bool)]| -> String {
            let s: String = ts
                .iter()
                .map(|&(v, x)| {
                    format!(
                        "{}{}",
                        std::char::from_digit(v, 36).unwrap(),
                        if x { "x" } else { "" }
                    )
                })
                .collect();
            if ts.len() > 1 {
                format!("[{s}]")
            } else {
                s
            }
        };
        let mut text: String = pairs
            .iter()
            .map(|[l, r]| format!("({},{})", hand(l), hand(r)))
            .collect();
        let mut all = pairs.clone();
        if star {
            text.push('*');
            all.extend(pairs.into_iter().map(|[l, r]| [r, l]));
        }
        let slots = all.into_iter().flatten().collect();
        Self {
            text,
            slots,
            sync: true,
        }
    }

    /// Beats per period.
    fn period(&self) -> usize {
        self.slots.len()
    }

    /// (beat within the period, hand or 0 for async) where a throw from slot i lands.
    fn lands(&self, i: usize, v: u32, x: bool) -> usize {
        let n = self.slots.len();
        if self.sync {
            // slot 2k + h: pair k at beat 2k; lands v beats later, same hand unless x
            let (k, h) = (i / 2, i % 2);
            let pairs = n / 2;
            2 * ((k + v as usize / 2) % pairs) + (h ^ x as usize)
        } else {
            (i + v as usize) % n
        }
    }

    fn valid(&self) -> bool {
        if self.sync && self.slots.iter().flatten().any(|&(v, _)| v % 2 == 1) {
            return false;
        }
        let n = self.slots.len();
        let mut arriving = vec![0usize; n];
        for (i, ts) in self.slots.iter().enumerate() {
            for &(v, x) in ts.iter().filter(|t| t.0 > 0) {
                arriving[self.lands(i, v, x)] += 1;
            }
        }
        (0..n).all(|i| arriving[i] == self.slots[i].iter().filter(|t| t.0 > 0).count())
    }

    fn sum(&self) -> u64 {
        self.slots.iter().flatten().map(|t| t.0 as u64).sum()
    }

    /// The states by brute force: at each throwing beat t, the throws made in the
    /// 4·(h + period) beats before it that land in [t, t + h).
    fn states(&self) -> Vec<String> {
        let n = self.slots.len();
        let h = self
            .slots
            .iter()
            .flatten()
            .map(|t| t.0)
            .max()
            .unwrap_or(0)
            .max(1) as i64;
        let back = 4 * (h + n as i64);
        let step = if self.sync { 2 } else { 1 };
        let mut out = Vec::new();
        for t in (0..n as i64).step_by(step) {
            let mut counts = vec![[0u32; 2]; h as usize];
            for s in (t - back)..t {
                // the slots thrown at beat s (sync: only even beats throw, both hands)
                let beat = s.rem_euclid(n as i64) as usize;
                let from: Vec<(usize, usize)> = if self.sync {
                    if beat % 2 == 1 {
                        vec![]
                    } else {
                        vec![(beat, 0), (beat + 1, 1)]
                    }
                } else {
                    // async: the hand alternates with the absolute beat
                    vec![(beat, s.rem_euclid(2) as usize)]
                };
                for (slot, hand) in from {
                    for &(v, x) in &self.slots[slot] {
                        let land = s + v as i64;
                        if v > 0 && land >= t && land < t + h {
                            let land_hand = if self.sync {
                                hand ^ x as usize
                            } else {
                                (land.rem_euclid(2)) as usize
                            };
                            counts[(land - t) as usize][land_hand] += 1;
                        }
                    }
                }
            }
            out.push(if self.sync {
                let row = |hd: usize| -> String {
                    counts
                        .iter()
                        .step_by(2)
                        .map(|c| count_text(c[hd]))
                        .collect()
                };
                format!("({},{})", row(0), row(1))
            } else {
                counts.iter().map(|c| count_text(c[0] + c[1])).collect()
            });
        }
        out
    }

    /// The shortest period (in beats) that repeats the throws as written.
    fn minimal_period(&self) -> usize {
        let per = if self.sync { 2 } else { 1 };
        let units: Vec<Vec<Vec<(u32, bool)>>> =
            self.slots.chunks(per).map(|c| c.to_vec()).collect();
        let n = units.len();
        (1..=n)
            .find(|&d| n % d == 0 && (0..n).all(|i| units[i] == units[i % d]))
            .unwrap()
            * per
    }
}

/// Every property of the analysis of `b` against its brute-force reference.
fn check_built(b: &Built) -> Result<(), TestCaseError> {
    let a = analyze(&b.text).map_err(|e| TestCaseError::fail(format!("{}: {e}", b.text)))?;
    prop_assert_eq!(a.valid, b.valid(), "{}: {:?}", &b.text, &a.reason);
    prop_assert_eq!(a.period as usize, b.period(), "{}", &b.text);
    prop_assert_eq!(a.minimal_period as usize, b.minimal_period(), "{}", &b.text);
    if !a.valid {
        prop_assert!(a.reason.is_some() && a.states.is_empty());
        return Ok(());
    }
    let balls = a.balls.unwrap();
    // balls = the average throw
    prop_assert_eq!(balls as u64 * b.period() as u64, b.sum(), "{}", &b.text);
    // the states flown by brute force, one per throwing beat, each holding every ball
    prop_assert_eq!(&a.states, &b.states(), "{}", &b.text);
    for s in &a.states {
        prop_assert_eq!(
            state_counts(s).iter().sum::<u32>(),
            balls,
            "{}: {}",
            &b.text,
            s
        );
    }
    // prime: no state twice; ground state: the ground is one of them
    let distinct: std::collections::HashSet<&String> = a.states.iter().collect();
    prop_assert_eq!(a.prime, distinct.len() == a.states.len());
    let ground = a.ground.clone().unwrap();
    prop_assert_eq!(state_counts(&ground).iter().sum::<u32>(), balls);
    if a.states.contains(&ground) {
        prop_assert!(a.ground_state, "{}", &b.text);
    }
    // the orbits share out the balls and the nonzero throws of one period
    prop_assert_eq!(a.orbits.iter().map(|o| o.balls).sum::<u32>(), balls);
    let throws = b.slots.iter().flatten().filter(|t| t.0 > 0).count();
    prop_assert_eq!(
        a.orbits.iter().map(|o| o.throws.len()).sum::<usize>(),
        throws
    );
    Ok(())
}

fn async_beats() -> impl Strategy<Value = Built> {
    proptest::collection::vec(proptest::collection::vec(0u32..14, 1..4), 1..8)
        .prop_map(Built::async_)
}

fn sync_pairs() -> impl Strategy<Value = Built> {
    // (a 0 cannot cross: "0x" is refused, as Juggling Lab does)
    let hand = proptest::collection::vec(
        ((0u32..7).prop_map(|v| 2 * v), any::<bool>()).prop_map(|(v, x)| (v, x && v > 0)),
        1..3,
    );
    (
        proptest::collection::vec([hand.clone(), hand], 1..5),
        any::<bool>(),
    )
        .prop_map(|(pairs, star)| Built::sync(pairs, star))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Multiplex and synchronous patterns (stars too): validity by counting each slot's
    /// throws and landings, balls, period, minimal period, states by brute force,
    /// primality, ground state, orbits.
    #[test]
    fn multiplex_analysis_agrees_with_brute_force(b in async_beats()) {
        check_built(&b)?;
    }

    #[test]
    fn synchronous_analysis_agrees_with_brute_force(b in sync_pairs()) {
        check_built(&b)?;
    }

    /// Vanilla patterns (the permutation test's domain) through the same checks.
    #[test]
    // (25 is 'p' and 33 'x', which after a throw read as a pass and a cross: left out)
    fn vanilla_analysis_agrees_with_brute_force(
        ts in proptest::collection::vec((0u32..34).prop_map(|v| if v >= 25 { v + 1 } else { v }).prop_map(|v| if v >= 33 { v + 1 } else { v }), 1..12)
    ) {
        check_built(&Built::async_(ts.into_iter().map(|t| vec![t]).collect()))?;
    }

    /// Any text: parsing never panics, an error's position lies in or just past the
    /// text, and whatever parses is analyzed without panicking.
    #[test]
    fn any_text_parses_or_says_where(text in "[0-9a-zA-Z\\[\\]\\(\\),*xX {}#<>|!^/?pRLBHT]{0,40}") {
        match Siteswap::parse(&text) {
            Ok(ss) => {
                let a = ss.analyze();
                prop_assert_eq!(a.valid, a.reason.is_none());
            }
            Err(e) => prop_assert!(e.position >= 1 && e.position <= text.chars().count() + 1, "{}: {}", text, e),
        }
    }
}

/// A state holds any count: one beat of 169 throws of 3 (a u8 overflowed at 169) lands
/// 169 balls on each of the next 3 beats, and 40 z's 40 on each of the next 35.
#[test]
fn states_hold_any_count() {
    let a = analyze(&format!("[{}]", "3".repeat(169))).unwrap();
    assert_eq!(
        (a.balls, a.states.clone()),
        (Some(507), vec!["{169}{169}{169}".to_string()])
    );
    let a = analyze(&format!("[{}]", "z".repeat(40))).unwrap();
    assert_eq!(a.states, vec!["{40}".repeat(35)]);
    // 35 stays one character
    let a = analyze(&format!("[{}]", "1".repeat(35))).unwrap();
    assert_eq!(a.states, vec!["z"]);
    // a throw made in code above the notation's 35 is written the same way
    assert_eq!(Throw::new(36).crossed().to_string(), "{36}x");
}

/// The length limit: the longest pattern is analyzed, one character more is refused at
/// the first character over, and messages quote a window of a long pattern, not all of it.
#[test]
fn long_patterns_are_capped_and_quoted_short() {
    use cascade::pattern::siteswap::MAX_PATTERN_CHARS as MAX;
    let e = Siteswap::parse(&"3".repeat(MAX + 1)).unwrap_err();
    assert_eq!(
        (e.kind, e.position),
        (ParseErrorKind::TooLong(MAX), MAX + 1)
    );
    assert_eq!(analyze(&"3".repeat(MAX)).unwrap().balls, Some(3));
    // an unreadable character in the middle of a long pattern: its window and position
    let mut text = "5".repeat(MAX);
    text.replace_range(9999..10000, ")");
    let msg = ValidSiteswap::parse(&text).unwrap_err().to_string();
    assert!(msg.starts_with("cannot read the pattern '...5555"), "{msg}");
    assert!(
        msg.contains("5)5") && msg.contains("at position 10000"),
        "{msg}"
    );
    assert!(msg.len() < 200, "{} characters: {msg}", msg.len());
    // an invalid one: the window is at the colliding beat (beat 3, position 4)
    let text = format!("5551{}", "3".repeat(100));
    let msg = ValidSiteswap::parse(&text).unwrap_err().to_string();
    assert!(msg.starts_with("'5551333333"), "{msg}");
    assert!(msg.contains("(104 characters)") && msg.len() < 200, "{msg}");
    // a collision of a huge multiplex lists 6 throws and how many more: 100 u's (30)
    // from beat 0, the 2 from beat 1 and the 1 from beat 2 all land on beat 0 (mod 3)
    let msg = analyze(&format!("[{}]21", "u".repeat(100)))
        .unwrap()
        .reason
        .unwrap();
    assert!(
        msg.contains("and 96 more land together on beat 0, which throws only 100"),
        "{msg}"
    );
}

/// The analysis is near-linear: the slowest patterns at the limit (long periods, big
/// multiplexes, odd periods that double, synchronous stars) take well under a second in
/// release; the quadratic states and orbits took 3.4 s for 20 000 nines alone.
#[test]
fn worst_patterns_at_the_limit_are_fast() {
    use cascade::pattern::siteswap::MAX_PATTERN_CHARS as MAX;
    let cases = [
        "9".repeat(MAX),
        "z".repeat(MAX - 1),
        format!("[{}]", "z".repeat(MAX - 2)),
        "[zy]".repeat(MAX / 4),
        "b97531".repeat(MAX / 6),
        format!("{}*", "([yy],[yy])".repeat((MAX - 1) / 11)),
        format!("[{}]21", "u".repeat(MAX - 4)),
    ];
    for p in &cases {
        let t = std::time::Instant::now();
        let a = analyze(p).unwrap();
        let s = t.elapsed().as_secs_f64();
        assert!(s < 2.0, "{}...: {s} s", &p[..10]);
        assert!(a.valid || a.reason.is_some());
    }
}

/// Every siteswap of Juggling Lab's pattern libraries and documentation
/// (`tests/data/jugglinglab-siteswaps.tsv`, 491 patterns): the valid ones read valid with
/// the balls and jugglers worked out independently (`make_jugglinglab_siteswaps.py`,
/// the total value over the beats) and orbits that hold every ball; the ones the
/// documentation shows failing are invalid; the four with a 'p' right after a throw
/// outside passing are refused at that 'p', and read as Juggling Lab reads them once a
/// space is put before it. Exact counts.
#[test]
fn juggling_labs_library_reads_with_its_counts() {
    let text = include_str!("data/jugglinglab-siteswaps.tsv");
    let (mut valid, mut invalid, mut refused) = (0, 0, 0);
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        let (pattern, status, balls, jugglers) = (f[0], f[1], f[2], f[3]);
        match status {
            "valid" => {
                let a = analyze(pattern).unwrap_or_else(|e| panic!("{pattern}: {e}"));
                assert!(a.valid, "{pattern}: {:?}", a.reason);
                assert_eq!(a.balls.unwrap().to_string(), balls, "{pattern}");
                assert_eq!(a.jugglers.to_string(), jugglers, "{pattern}");
                let in_orbits: u32 = a.orbits.iter().map(|o| o.balls).sum();
                assert_eq!(in_orbits, a.balls.unwrap(), "{pattern}: orbits");
                valid += 1;
            }
            "invalid" => {
                let a = analyze(pattern).unwrap_or_else(|e| panic!("{pattern}: {e}"));
                assert!(!a.valid, "{pattern}");
                invalid += 1;
            }
            "refused" => {
                let e = analyze(pattern).unwrap_err();
                assert_eq!(e.kind, ParseErrorKind::PassOutsidePassing, "{pattern}");
                assert_eq!(pattern.chars().nth(e.position - 1), Some('p'), "{pattern}");
                let spaced = pattern.replace('p', " p");
                let a = analyze(&spaced).unwrap_or_else(|e| panic!("{spaced}: {e}"));
                assert!(a.valid, "{spaced}: {:?}", a.reason);
                assert_eq!(a.balls.unwrap().to_string(), balls, "{spaced}");
                refused += 1;
            }
            s => panic!("unknown status {s}"),
        }
    }
    assert_eq!((valid, invalid, refused), (481, 6, 4));
}
