//! Siteswap validity, ball counts, states and orbits against the standard results of
//! juggling mathematics (Buhler et al. 1994; the Juggling Lab pattern library).

use cascade::pattern::siteswap::{
    analyze, InvalidSiteswap, ParseErrorKind, PatternError, Siteswap, Throw, ThrowAt, ValidSiteswap,
};
use proptest::prelude::*;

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
    Throw {
        value,
        cross: false,
    }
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
        InvalidSiteswap::Collision { beat: 0, hand: None, ref throws, thrown: 1 } if throws.len() == 3
    ));
    // "(2x,2)": the left 2x crosses to the right hand at beat 2 (= beat 0 of the next
    // pair), where the right 2 lands too; the right hand throws one ball there
    assert_eq!(
        why("(2x,2)"),
        InvalidSiteswap::Collision {
            beat: 0,
            hand: Some(1),
            throws: vec![
                ThrowAt {
                    throw: Throw {
                        value: 2,
                        cross: true
                    },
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
    // "(3,3)": an odd value in the first pair, left hand first
    assert_eq!(
        why("(3,3)"),
        InvalidSiteswap::OddSynchronousThrow {
            pair: 0,
            hand: 0,
            throw: t(3)
        }
    );
    // "(4,3x)": the right throw of the first pair
    assert_eq!(
        why("(4,3x)"),
        InvalidSiteswap::OddSynchronousThrow {
            pair: 0,
            hand: 1,
            throw: Throw {
                value: 3,
                cross: true
            }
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
            thrown: 2,
            landing: 0
        }
    );
    // "(0,2)*" = (0,2)(2,0): the right 2 at beat 0 lands in the right hand at beat 2 and
    // the left 2 at beat 2 in the left hand at beat 4 = beat 0, where the left hand
    // throws a 0 (nothing)
    assert_eq!(
        why("(0,2)*"),
        InvalidSiteswap::TooManyLandings {
            beat: 0,
            hand: Some(0),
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
        ("(2x,2)", "collision: 2x at beat 0 and 2 at beat 0 land together on beat 0 in hand 1, which throws only 1"),
        ("(3,3)", "odd throw 3 in synchronous pair 1 (left hand): synchronous throws must be even"),
        ("(4,3x)", "odd throw 3x in synchronous pair 1 (right hand): synchronous throws must be even"),
        ("[21]00", "beat 0 throws 2 but only 0 lands there"),
        ("(0,2)*", "1 balls land on beat 0 in hand 0, which throws only 0"),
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
        PatternError::Invalid { pattern, source, .. } => {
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
        ("(4", K::PairMissingComma, 3),
        ("(4;4)", K::PairExpectedComma(';'), 3),
        ("(4,4]", K::PairExpectedClose(']'), 5),
        ("3]", K::UnopenedMultiplex, 2),
        ("5#1", K::UnknownCharacter('#'), 2),
        ("(4,4)3", K::AsyncAfterPair, 6),
        ("3(4,4)", K::PairAfterAsync, 2),
        ("3*", K::StarWithoutPairs, 2),
        ("(4,4)*3", K::StarNotLast, 7),
        ("4x", K::CrossOutsidePair, 2),
        // lower-case x is the throw value 33; only an upper-case X stands alone
        ("(X,4)", K::CrossWithoutValue, 2),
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
        ("(4,4)3", "cannot mix"),
        ("3*", "'*' only follows synchronous pairs"),
        ("4x", "only used inside synchronous pairs"),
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
