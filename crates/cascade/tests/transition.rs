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

/// Whether some sequence of `k` single throws (values up to `h`) between FROM and TO
/// makes FROM + way + TO + `other` valid; brute force over (h + 1)^k sequences.
fn some_way(from: &str, to: &str, other: &str, k: usize, h: u32, into: bool) -> bool {
    let mut ts = vec![0u32; k];
    loop {
        let way: String = ts
            .iter()
            .map(|&t| char::from_digit(t, 36).unwrap())
            .collect();
        let text = if into {
            format!("{from}{way}{to}{other}")
        } else {
            format!("{from}{other}{to}{way}")
        };
        if valid(&text) {
            return true;
        }
        let mut i = 0;
        loop {
            if i == k {
                return false;
            }
            ts[i] += 1;
            if ts[i] <= h {
                break;
            }
            ts[i] = 0;
            i += 1;
        }
    }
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
    let e = transition("(4,4)", "4", false).unwrap_err();
    assert!(
        matches!(e, TransitionError::NotVanilla { which: "FROM", .. }),
        "{e}"
    );
    let e = transition("3", "432", false).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("TO: '432' is not a valid pattern"),
        "{e}"
    );
}
