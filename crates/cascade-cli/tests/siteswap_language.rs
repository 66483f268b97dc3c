//! The whole siteswap language through the real binary (issue 16): Juggling Lab's
//! notation read with its ball counts, bad input with its exit code, position and reason,
//! the generator and transitions, passing and bounced patterns flown.

mod common;
use common::{cascade, json, stderr, stdout};

/// Juggling Lab's documentation examples (html/ssnotation.html) and unit tests
/// (SiteswapPatternTest.kt), each with the number of balls ("paths") and jugglers
/// Juggling Lab gives for it.
#[test]
fn juggling_lab_examples_read_with_its_ball_counts() {
    let cases: &[(&str, u64, u64)] = &[
        ("3", 3, 1),
        ("51", 3, 1),
        ("42", 3, 1),
        ("441", 3, 1),
        ("531", 3, 1),
        ("55500", 3, 1),
        ("24[54]", 5, 1),
        ("26[76]", 7, 1),
        ("(4,4)", 4, 1),
        ("(4x,4x)", 4, 1),
        ("(4x,2x)", 3, 1),
        ("(4,2x)(2x,4)", 3, 1),
        ("(6,6)(6x,2x)", 5, 1),
        ("(6x,6x)(2x,2x)", 4, 1),
        ("(4,4)(4,0)", 3, 1),
        ("(4,2)(2x,[44x])", 4, 1),
        ("<3|3|3|3>", 12, 4),
        ("<3p|3p>", 6, 2),
        ("<3p2|3p1>", 6, 2),
        ("<3p|3p><3|3>", 6, 2),
        ("<3p|3p><3|3><3p|3p><4p|3><2|3p><3|3>", 6, 2),
        ("<2|3p><2p|3><[3p/2]|3p><3|3>", 6, 2),
        ("<(4x,4xp)|(4x,4xp)>", 8, 2),
        ("<(2p3,4x)|(2xp3,4p1)|(2xp2,4xp2)>", 9, 3),
        ("(3^10)(531^2)", 3, 1),
        ("<3p 3|3p 3>", 6, 2),
        ("(4,2x)*", 3, 1),
        ("42T3", 3, 1),
        ("<(2p3,4xBL)|(2xp3,4p1BL)|(2xp2,4xp2BL)>", 9, 3),
        ("41x(4x,3)", 3, 1),
        ("55556x56x1x(6x,4)(4,6x)(6x,4)(5x,7)(6x,4)", 5, 1),
        ("(5^4)6x56x1x((6x,4)*^1)(6x,4)(5x,7)(6x,4)", 5, 1),
        ("<R|L><4xp|3><3|4xp>", 7, 2),
        ("L75", 6, 1),
        ("R3R3xL3L3x", 3, 1),
        ("868671", 6, 1),
        ("(4,3x)!(2,0)!(3x,0)!", 4, 1),
        ("(0,6x)!(0,0)!(6x,0)!(0,0)!", 3, 1),
        ("4x1(4x,3x)*", 3, 1),
        ("([42],4x)*", 5, 1),
        ("([20],[20])([20],[20])", 2, 1),
        ("([40],[40])([40],[40])([40],[40])", 4, 1),
        ("[60][60][60][60]", 6, 1),
        ("([20],[20])", 2, 1),
        ("([40],[40])", 4, 1),
        ("[60]", 6, 1),
        ("[60][60]", 6, 1),
        ("24[504]", 5, 1),
        ("(645^2)65x6x1x((6x,4)*^2)(7,5x)(4,1x)!", 5, 1),
        (
            "<([2xp/2x],[2xp/2])|(2,[2/2xp])><(2,[2p/2])|([2/2p],[2/2p])>",
            7,
            2,
        ),
        ("{49}1", 25, 1),
        ("3BB", 3, 1),
        ("(4,5x)(4,1x)!R5x41x", 4, 1),
        ("0", 0, 1),
        ("<0|0>", 0, 2),
        ("[53] 22", 4, 1),
        ("[5 3  ] 2 2 ", 4, 1),
        (" (2,4x) ([4x 4] , 2) ", 4, 1),
        ("{5}{1}", 3, 1),
        ("5{1}", 3, 1),
        ("{5}1{5}1", 3, 1),
    ];
    for &(pattern, balls, jugglers) in cases {
        let out = cascade(&["siteswap", "--json", "--", pattern]);
        let v = json(&out);
        assert_eq!(v["valid"], true, "{pattern}: {:?}", v["reason"]);
        assert_eq!(v["balls"], balls, "{pattern}");
        assert_eq!(v["jugglers"], jugglers, "{pattern}");
        assert_eq!(out.status.code(), Some(0), "{pattern}");
    }
    // Juggling Lab's "bad average" case
    let out = cascade(&["siteswap", "23"]);
    assert_eq!(out.status.code(), Some(1));
}

/// Unreadable text exits 2 with the position; readable but invalid exits 1 with the
/// reason.
#[test]
fn bad_input_says_where_and_why() {
    for (pattern, position, words) in [
        ("[43", 4, "unbalanced '['"),
        ("(4,4", 5, "unbalanced '('"),
        ("<3p|3p", 7, "unbalanced '<'"),
        ("3p", 2, "'p' (a pass) is only used inside '< | >'"),
        (
            "<3p3|3p>",
            2,
            "juggler 3 does not exist: the pattern has jugglers 1 to 2",
        ),
        ("<3|33>", 6, "the same number of beats"),
        ("3Q", 2, "unknown throw modifier"),
    ] {
        let out = cascade(&["siteswap", "--", pattern]);
        assert_eq!(out.status.code(), Some(2), "{pattern}");
        let e = stderr(&out);
        assert!(
            e.contains(words) && e.contains(&format!("at position {position}")),
            "{pattern}: {e}"
        );
    }
    // the position is the throw the reason is about: the 3 of (3,4), the throw at the
    // colliding beat, the 3x of the second pair
    for (pattern, words, position) in [
        (
            "(3,4)",
            "odd throw 3 in synchronous pair 1 (left hand): synchronous throws must be even",
            Some(2),
        ),
        ("<3p|3>", "collision", Some(2)),
        (
            "432",
            "collision: 4 at beat 0, 3 at beat 1 and 2 at beat 2 land together on beat 1",
            Some(2),
        ),
        (
            "(4,2x)(4,3x)",
            "odd throw 3x in synchronous pair 2",
            Some(10),
        ),
        ("23", "is not a whole number", None),
    ] {
        let out = cascade(&["siteswap", "--", pattern]);
        assert_eq!(out.status.code(), Some(1), "{pattern}");
        let text = stdout(&out);
        assert!(text.contains(words), "{pattern}: {text}");
        match position {
            Some(p) => assert!(text.contains(&format!("(at position {p})")), "{text}"),
            None => assert!(!text.contains("at position"), "{text}"),
        }
        let out = cascade(&["siteswap", "--json", "--", pattern]);
        assert_eq!(out.status.code(), Some(1), "{pattern}");
        let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        assert_eq!(v["position"].as_u64(), position, "{pattern}");
    }
    // a pattern command names the position and the reason too
    let out = cascade(&["pattern", "(3,4)", "--beat", "0.3", "--dwell-ratio", "0.3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("odd throw 3 in synchronous pair 1"),
        "{}",
        stderr(&out)
    );
}

/// The generator's output: the 3-ball patterns of period 3 with throws up to 5 worked out
/// by hand (each as its greatest rotation), their count, the JSON object; bad flags.
#[test]
fn generate_lists_counts_and_refuses() {
    let out = cascade(&[
        "generate",
        "--balls",
        "3",
        "--max-throw",
        "5",
        "--period",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let mut got: Vec<String> = stdout(&out).lines().map(String::from).collect();
    got.sort();
    assert_eq!(got, ["333", "423", "441", "504", "522", "531"]);
    let out = cascade(&[
        "generate",
        "--balls",
        "3",
        "--max-throw",
        "5",
        "--period",
        "3",
        "--count",
    ]);
    assert_eq!(stdout(&out).trim(), "6");
    let v = json(&cascade(&[
        "generate",
        "--balls",
        "3",
        "--max-throw",
        "5",
        "--period",
        "1-3",
        "--json",
    ]));
    // period 1: 3; period 2: 33, 42, 51 (repetitions count); period 3: the six above
    assert_eq!(v["count"], 1 + 3 + 6);
    assert_eq!(v["patterns"].as_array().unwrap().len(), 10);
    for (args, words) in [
        (
            vec!["--balls", "3", "--max-throw", "5"],
            "a period is needed",
        ),
        (
            vec!["--balls", "3", "--max-throw", "40", "--period", "3"],
            "max-throw = 40 is out of range: 1 to 35",
        ),
        (
            vec!["--balls", "3", "--max-throw", "5", "--period", "4-2"],
            "is empty",
        ),
        (
            vec!["--balls", "3", "--max-throw", "5", "--period", "x"],
            "is not a period",
        ),
    ] {
        let mut a = vec!["generate"];
        a.extend(args);
        let out = cascade(&a);
        assert_eq!(out.status.code(), Some(2), "{a:?}");
        assert!(stderr(&out).contains(words), "{a:?}: {}", stderr(&out));
    }
}

/// Juggling Lab's generator tests (SiteswapGeneratorTest.kt) through the binary, its
/// flags written as ours: the counts it asserts. Exact.
#[test]
fn generate_matches_juggling_labs_tests() {
    let count = |args: &[&str]| -> u64 {
        let mut a = vec!["generate", "--count"];
        a.extend(args);
        let out = cascade(&a);
        assert_eq!(out.status.code(), Some(0), "{a:?}: {}", stderr(&out));
        stdout(&out).trim().parse().unwrap()
    };
    let mp = [
        "--balls",
        "5",
        "--max-throw",
        "5",
        "--period",
        "3",
        "--multiplex",
        "2",
    ];
    for (args, want) in [
        (
            vec!["--balls", "3", "--max-throw", "5", "--period", "6"],
            55,
        ),
        (vec!["--balls", "5", "--max-throw", "7", "--prime"], 337),
        (
            vec![
                "--balls",
                "4",
                "--max-throw",
                "24",
                "--period",
                "6",
                "--prime",
            ],
            1663,
        ),
        (
            vec![
                "--balls",
                "4",
                "--max-throw",
                "12",
                "--period",
                "3",
                "--rotations",
            ],
            5u64.pow(3) - 4u64.pow(3),
        ),
        (
            vec![
                "--balls",
                "5",
                "--max-throw",
                "3",
                "--period",
                "4",
                "--jugglers",
                "2",
                "--connected",
                "--exclude",
                "<3p|.*>",
            ],
            7,
        ),
        (
            vec!["--balls", "5", "--max-throw", "7", "--period", "4"],
            17,
        ),
        (
            vec![
                "--balls",
                "5",
                "--max-throw",
                "7",
                "--period",
                "4",
                "--multiplex",
                "2",
                "--exclude",
                "[",
            ],
            17,
        ),
        (mp.to_vec(), 23),
        ([&mp[..], &["--true-multiplex"]].concat(), 16),
        (
            [&mp[..], &["--true-multiplex", "--no-clusters"]].concat(),
            5,
        ),
    ] {
        assert_eq!(count(&args), want, "{args:?}");
    }
}

#[test]
fn transition_between_two_patterns() {
    let v = json(&cascade(&["transition", "3", "51", "--json"]));
    assert_eq!(v["into"][0], "4");
    assert_eq!(v["back"][0], "2");
    assert_eq!(v["in_a_row"], "34512");
    // synchronous, mixed and passing pairs: the row is one valid pattern of the balls
    for (from, to) in [
        ("(4,4)", "(4x,4x)"),
        ("3", "(4,2x)*"),
        ("(6x,4)*", "5"),
        ("<3|3>", "<4p|2p>"),
    ] {
        let v = json(&cascade(&["transition", from, to, "--json"]));
        let row = v["in_a_row"].as_str().unwrap();
        let check = json(&cascade(&["siteswap", "--json", "--", row]));
        assert_eq!(check["valid"], true, "{from} {to}: {row}");
        assert_eq!(check["balls"], v["balls"], "{row}");
    }
    let out = cascade(&["transition", "3", "4"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("FROM has 3 balls and TO 4"),
        "{}",
        stderr(&out)
    );
}

/// `<3p|3p><3|3>` with drag: both jugglers' throws planned, every launch re-flown to its
/// catch point within 1e-9 of its size (the report's residual); a bounced 3B flown.
#[test]
fn passing_and_bounces_fly() {
    let v = json(&cascade(&[
        "pattern",
        "<3p|3p><3|3>",
        "--beat",
        "0.3",
        "--dwell-ratio",
        "0.5",
        "--quadratic-drag",
        "0.02",
        "--json",
    ]));
    let throws = v["throws"].as_array().unwrap();
    let hands: std::collections::HashSet<u64> =
        throws.iter().map(|t| t["hand"].as_u64().unwrap()).collect();
    assert_eq!(hands.len(), 4, "all four hands throw");
    for t in throws {
        assert!(t["residual"].as_f64().unwrap() <= 1e-9, "{t}");
    }
    assert_eq!(v["hands"]["hands"].as_array().unwrap().len(), 4);
    let v = json(&cascade(&[
        "pattern",
        "3B",
        "--beat",
        "0.3",
        "--dwell-ratio",
        "0.4",
        "--json",
    ]));
    let b = &v["throws"][0]["bounce"];
    assert_eq!(b["floor_point_m"][1], -1.0);
    assert!(b["miss_m"].as_f64().unwrap() < 1e-9);
    // the viewer draws one juggler and one arc per throw: it says so
    for p in ["<3p|3p><3|3>", "3B"] {
        let dir = common::tmpdir("animate-refuses");
        let o = dir.join("x.html");
        let out = cascade(&[
            "animate",
            p,
            "--beat",
            "0.3",
            "--dwell-ratio",
            "0.4",
            "--out",
            o.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{p}");
        assert!(
            stderr(&out).contains("in the viewer are not supported yet"),
            "{p}: {}",
            stderr(&out)
        );
        assert!(!o.exists());
    }
    let out = cascade(&["pattern", "3BB", "--beat", "0.3", "--dwell-ratio", "0.4"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("bounced more than once"),
        "{}",
        stderr(&out)
    );
}
