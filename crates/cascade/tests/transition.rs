//! Transitions against brute force: every listed way makes FROM + into + TO + back a
//! valid pattern (checked by the notation's own validity test), and no shorter throw
//! sequence does (every sequence one throw shorter tried, throws up to the bound any
//! way can use).

use cascade::pattern::siteswap::{Siteswap, ValidSiteswap};
use cascade::pattern::transition::{transition, TransitionError};

/// Whether `text` is a valid pattern.
fn valid(text: &str) -> bool {
    ValidSiteswap::parse(text).is_ok()
}

/// Whether `f` holds for some sequence of `len` indices below `n` (all n^len tried).
fn any_sequence(len: usize, n: usize, mut f: impl FnMut(&[usize]) -> bool) -> bool {
    let mut idx = vec![0usize; len];
    loop {
        if f(&idx) {
            return true;
        }
        let mut i = 0;
        loop {
            if i == len {
                return false;
            }
            idx[i] += 1;
            if idx[i] < n {
                break;
            }
            idx[i] = 0;
            i += 1;
        }
    }
}

/// Whether some sequence of `k` single throws (values up to `h`) between FROM and TO
/// makes FROM + way + TO + `other` valid; brute force over (h + 1)^k sequences.
fn some_way(from: &str, to: &str, other: &str, k: usize, h: u32, into: bool) -> bool {
    any_sequence(k, h as usize + 1, |ts| {
        let way: String = ts
            .iter()
            .map(|&t| char::from_digit(t as u32, 36).unwrap())
            .collect();
        let text = if into {
            format!("{from}{way}{to}{other}")
        } else {
            format!("{from}{other}{to}{way}")
        };
        valid(&text)
    })
}

#[test]
fn transitions_are_valid_and_shortest() {
    let pairs = [
        ("[33]", "6"),
        ("[43]23", "4"),
        ("3", "51"),
        ("3", "441"),
        ("531", "3"),
        ("3", "55500"),
        ("441", "531"),
        ("5", "744"),
        ("51", "42"),
        ("4", "53"),
        ("3", "3"),
        ("6316", "4"),
        ("b97531", "6"),
    ];
    for (from, to) in pairs {
        let t = transition(from, to, true).unwrap_or_else(|e| panic!("{from} {to}: {e}"));
        assert!(!t.into.is_empty() && !t.back.is_empty());
        for way in &t.into {
            for back in &t.back {
                let text = format!("{from}{way}{to}{back}");
                assert!(valid(&text), "{from} -> {to}: {text}");
            }
            let beats = if way.is_empty() {
                0
            } else {
                Siteswap::parse(way).unwrap().period()
            };
            assert_eq!(beats, t.into_beats, "{way}");
        }
        // all listed are distinct
        let mut seen = t.into.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), t.into.len());
        // none shorter: with the back way fixed, no sequence one throw shorter works
        let h = 12;
        if t.into_beats > 0 {
            assert!(
                !some_way(from, to, &t.back[0], t.into_beats as usize - 1, h, true),
                "{from} -> {to}: a shorter way in than {}",
                t.into_beats
            );
        }
        if t.back_beats > 0 {
            assert!(
                !some_way(from, to, &t.into[0], t.back_beats as usize - 1, h, false),
                "{to} -> {from}: a shorter way back than {}",
                t.back_beats
            );
        }
    }
    // known ones: 3 → 51 is "4" (111 → 1101), back "2"; the same pattern needs none
    let t = transition("3", "51", false).unwrap();
    assert_eq!(
        (t.into, t.back),
        (vec!["4".to_string()], vec!["2".to_string()])
    );
    let t = transition("3", "3", false).unwrap();
    assert_eq!((t.into, t.back), (vec![String::new()], vec![String::new()]));
    // with --all every shortest way: 441 starts in 111 and 51 in 1101, so one throw,
    // landing at 3: "4" only
    let t = transition("441", "51", true).unwrap();
    assert_eq!(t.into, ["4"]);
}

#[test]
fn bad_pairs_say_why() {
    assert_eq!(
        transition("3", "4", false).unwrap_err(),
        TransitionError::Balls { from: 3, to: 4 }
    );
    assert_eq!(
        transition("<3|3>", "(4,2x)(2x,4)<3|3>", false).unwrap_err(),
        TransitionError::Pattern {
            which: "TO",
            source: cascade::pattern::siteswap::ValidSiteswap::parse("(4,2x)(2x,4)<3|3>")
                .unwrap_err()
        }
    );
    assert_eq!(
        transition("<3|3>", "(4,2x)*", false).unwrap_err(),
        TransitionError::Balls { from: 6, to: 3 }
    );
    assert_eq!(
        transition("<3|3>", "6", false).unwrap_err(),
        TransitionError::Jugglers { from: 2, to: 1 }
    );
    let e = transition("3", "432", false).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("TO: '432' is not a valid pattern"),
        "{e}"
    );
}

/// `text` in parentheses when it ends in `*`, so that another pattern may follow it.
fn wrap(text: &str) -> String {
    if text.trim_end().ends_with('*') {
        format!("({text}^1)")
    } else {
        text.to_string()
    }
}

/// Whether some way of `k` beats, each a `(left,right)!` pair of single throws up to
/// `h` (with or without x; 0 for none), then `R` when TO begins asynchronously, makes
/// FROM + way + TO + `other` valid (or FROM + `other` + TO + way for the way back).
fn some_pair_way(from: &str, to: &str, other: &str, k: usize, h: u32, into: bool) -> bool {
    let mut options = vec!["0".to_string()];
    for v in 1..=h {
        options.push(v.to_string());
        options.push(format!("{v}x"));
    }
    let next_async = |p: &str| !p.trim_start().starts_with('(');
    any_sequence(2 * k, options.len(), |idx| {
        let mut way: String = (0..k)
            .map(|b| format!("({},{})!", options[idx[2 * b]], options[idx[2 * b + 1]]))
            .collect();
        let next = if into { to } else { from };
        if k > 0 && next_async(next) {
            way.push('R');
        }
        let text = if into {
            format!("{}{way}{}{other}", wrap(from), wrap(to))
        } else {
            format!("{}{other}{}{way}", wrap(from), wrap(to))
        };
        valid(&text)
    })
}

/// Transitions where the hands matter (synchronous, mixed, x, hand specifiers) and
/// passing: every listed way makes FROM + into + TO + back valid (by the notation's
/// own validity test), its beats are its period, and for the solo ones no way one beat
/// shorter, of `(a,b)!` pairs with throws up to 6, does (brute force, up to 2 beats:
/// 169² ways).
#[test]
fn transitions_by_hand_are_valid_and_shortest() {
    let pairs = [
        ("3", "(4,2x)*"),
        ("(4,2x)*", "3"),
        ("(4,4)", "(4x,4x)"),
        ("(4x,4x)", "(4,4)(4x,4x)"),
        ("5", "(6x,4)*"),
        ("(6x,4)*", "5"),
        ("R3R3xL3L3x", "3"),
        ("4", "(4,4)"),
        ("(6,6)(6x,2x)", "5"),
        ("51", "(4,2x)*"),
        ("4x1(4x,3x)*", "3"),
        ("(4,2)(2x,[44x])", "4"),
        ("<3|3>", "<4p|2p>"),
        ("<3p|3p><3|3>", "<3|3>"),
        ("<3|3|3>", "<3p2|3p3|3p1>"),
        ("<(4x,4xp)|(4x,4xp)>", "<(4,4)|(4,4)>"),
        ("<4p|3><2|3p>", "<3|3>"),
    ];
    for (from, to) in pairs {
        let t = transition(from, to, true).unwrap_or_else(|e| panic!("{from} {to}: {e}"));
        assert!(!t.into.is_empty() && !t.back.is_empty(), "{from} {to}");
        assert!(valid(&t.in_a_row), "{}", t.in_a_row);
        for way in &t.into {
            for back in &t.back {
                let text = format!("{}{way}{}{back}", wrap(from), wrap(to));
                assert!(valid(&text), "{from} -> {to}: {text}");
            }
            let beats = if way.is_empty() {
                0
            } else {
                Siteswap::parse(way).unwrap().period()
            };
            assert_eq!(beats, t.into_beats, "{way}");
        }
        for back in &t.back {
            let beats = if back.is_empty() {
                0
            } else {
                Siteswap::parse(back).unwrap().period()
            };
            assert_eq!(beats, t.back_beats, "{back}");
        }
        let solo = !from.contains('<');
        let multiplex = from.contains('[') || to.contains('[');
        if solo && !multiplex {
            if (1..=3).contains(&t.into_beats) {
                assert!(
                    !some_pair_way(from, to, &t.back[0], t.into_beats as usize - 1, 6, true),
                    "{from} -> {to}: a shorter way in than {}",
                    t.into_beats
                );
            }
            if (1..=3).contains(&t.back_beats) {
                assert!(
                    !some_pair_way(from, to, &t.into[0], t.back_beats as usize - 1, 6, false),
                    "{to} -> {from}: a shorter way back than {}",
                    t.back_beats
                );
            }
        }
    }
    // the same state needs no throw; the shower into the box needs two beats
    let t = transition("(4,4)", "(4x,4x)", false).unwrap();
    assert_eq!((t.into_beats, t.back_beats), (0, 0));
    let t = transition("3", "(4,2x)*", false).unwrap();
    assert_eq!(t.into_beats, 2);
    // vanilla passing ignores the hands: <3p|3p> into <3|3> needs nothing
    let t = transition("<3p|3p>", "<3|3>", false).unwrap();
    assert_eq!((t.into_beats, t.back_beats), (0, 0));
}

/// Between every pair of generated 3-ball patterns (asynchronous, synchronous, with x)
/// and 4-ball passing patterns, the transitions give one valid pattern in a row.
#[test]
fn generated_pairs_join() {
    use cascade::pattern::generate::{generate, GenerateSpec};
    let list = |spec: GenerateSpec| generate(&spec, false, None).unwrap().patterns;
    let mut solo = list(GenerateSpec::new(3, 5).period(1, 3));
    solo.extend(list(GenerateSpec::new(3, 6).period(2, 4).sync(true)));
    solo.extend(["41x(4x,3)".to_string(), "R3R3xL3L3x".to_string()]);
    let passing = list(GenerateSpec::new(4, 3).period(1, 2).jugglers(2));
    let mut checked = 0;
    for set in [&solo, &passing] {
        for a in set.iter() {
            for b in set.iter().step_by(3) {
                let t = transition(a, b, false).unwrap_or_else(|e| panic!("{a} {b}: {e}"));
                assert!(valid(&t.in_a_row), "{a} -> {b}: {}", t.in_a_row);
                checked += 1;
            }
        }
    }
    assert!(checked > 300, "{checked}");
}

/// Rows where a value written x (33) or p (25) follows another throw, and a passing
/// pattern whose second juggler starts with the left hand: each row reads back valid.
#[test]
fn rows_read_back() {
    for (from, to) in [
        ("1", "00000000000000000000000000000000 x"),
        ("1", "000000000000000000000000 p"),
        ("<R3|L3>", "<3p|3p>"),
        ("<3p|3p>", "<R3|L3>"),
        ("[11]", "00000000000000000000000000000000{40}000000{40}"),
    ] {
        let t = transition(from, to, false).unwrap_or_else(|e| panic!("{from} {to}: {e}"));
        assert!(valid(&t.in_a_row), "{from} -> {to}: {}", t.in_a_row);
    }
}
