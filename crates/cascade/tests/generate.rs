//! The generator against brute force: every sequence of throws counted by the
//! permutation test (Buhler et al. 1994), rotations folded by comparing them, states
//! flown from the periodic pattern; and the closed form (b+1)^p − b^p.

use cascade::pattern::generate::{generate, GenerateError, GenerateSpec, Ground};
use cascade::pattern::siteswap::ValidSiteswap;
use std::collections::{HashMap, HashSet};

/// What brute force finds for one (balls, max throw, period): counts of patterns up to
/// rotation (all, prime, ground, excited) and of sequences (every rotation).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Counts {
    necklaces: u64,
    prime: u64,
    ground: u64,
    excited: u64,
    prime_ground: u64,
    sequences: u64,
}

/// The permutation test: i ↦ (i + t_i) mod p is a permutation.
fn valid(ts: &[u32]) -> bool {
    let p = ts.len();
    let mut seen = vec![false; p];
    ts.iter().enumerate().all(|(i, &t)| {
        let j = (i + t as usize) % p;
        !std::mem::replace(&mut seen[j], true)
    })
}

/// The states at each beat, flown from the periodic pattern: bit k set when a ball
/// thrown before beat t lands at t + k.
fn states(ts: &[u32]) -> Vec<u64> {
    let p = ts.len() as i64;
    let h = *ts.iter().max().unwrap() as i64;
    (0..p)
        .map(|t| {
            let mut s = 0u64;
            for back in 1..=h.max(1) * 2 + p {
                let beat = t - back;
                let v = ts[beat.rem_euclid(p) as usize] as i64;
                let lands = beat + v;
                if v > 0 && lands >= t {
                    s |= 1 << (lands - t);
                }
            }
            s
        })
        .collect()
}

/// Brute force over all (h + 1)^p sequences, by balls.
fn brute(h: u32, p: usize) -> HashMap<u32, Counts> {
    let mut out: HashMap<u32, Counts> = HashMap::new();
    let mut ts = vec![0u32; p];
    loop {
        if valid(&ts) {
            let b = ts.iter().sum::<u32>() / p as u32;
            let c = out.entry(b).or_default();
            c.sequences += 1;
            // the greatest rotation stands for its pattern
            let canonical = (0..p).all(|r| {
                let rot: Vec<u32> = (0..p).map(|i| ts[(i + r) % p]).collect();
                rot <= ts
            });
            if canonical {
                let st = states(&ts);
                let prime = st.iter().collect::<HashSet<_>>().len() == p;
                let ground = st.contains(&((1u64 << b) - 1));
                c.necklaces += 1;
                c.prime += prime as u64;
                c.ground += ground as u64;
                c.excited += !ground as u64;
                c.prime_ground += (prime && ground) as u64;
            }
        }
        // next sequence
        let mut i = 0;
        loop {
            if i == p {
                return out;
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

fn count(spec: &GenerateSpec) -> u64 {
    let g = generate(spec, false, None).unwrap_or_else(|e| panic!("{spec:?}: {e}"));
    assert_eq!(g.count, g.patterns.len() as u64);
    g.count
}

/// Every (B, H, P) with B ≤ 4, H ≤ 7, P ≤ 6: the generator's counts equal brute
/// force's, plain, prime, ground, excited and with every rotation; every pattern listed
/// is valid, has B balls, period P and throws up to H, is its own greatest rotation, and
/// none is listed twice. Exact counts: no tolerance.
#[test]
fn counts_equal_brute_force() {
    for h in 1..=7u32 {
        for p in 1..=6usize {
            let bf = brute(h, p);
            for b in 0..=4u32 {
                let want = bf.get(&b).copied().unwrap_or_default();
                let spec = GenerateSpec::new(b, h).period(p as u64, p as u64);
                let g = generate(&spec, false, None).unwrap();
                let what = format!("b={b} h={h} p={p}");
                assert_eq!(g.count, want.necklaces, "{what}");
                let distinct: HashSet<&String> = g.patterns.iter().collect();
                assert_eq!(distinct.len(), g.patterns.len(), "{what}: a pattern twice");
                for text in &g.patterns {
                    let v = ValidSiteswap::parse(text).unwrap_or_else(|e| panic!("{what}: {e}"));
                    assert_eq!((v.balls(), v.period()), (b, p as u64), "{what}: {text}");
                    assert!(v.max_throw() <= h, "{what}: {text}");
                    let ts: Vec<u32> = text.chars().map(|c| c.to_digit(36).unwrap()).collect();
                    assert!(
                        (0..p).all(|r| (0..p).map(|i| ts[(i + r) % p]).collect::<Vec<_>>() <= ts),
                        "{what}: {text} is not its greatest rotation"
                    );
                }
                assert_eq!(count(&spec.clone().prime(true)), want.prime, "{what} prime");
                assert_eq!(
                    count(&spec.clone().ground(Ground::Ground)),
                    want.ground,
                    "{what} ground"
                );
                assert_eq!(
                    count(&spec.clone().ground(Ground::Excited)),
                    want.excited,
                    "{what} excited"
                );
                assert_eq!(
                    count(&spec.clone().prime(true).ground(Ground::Ground)),
                    want.prime_ground,
                    "{what} prime ground"
                );
                assert_eq!(
                    count(&spec.clone().rotations(true)),
                    want.sequences,
                    "{what} rotations"
                );
            }
        }
    }
}

/// With throws up to b·p (no bound in effect), exactly (b+1)^p − b^p sequences of
/// length p have b balls (Buhler, Eisenbud, Graham & Wright 1994, Theorem 2).
#[test]
fn sequences_follow_the_closed_form() {
    for (b, p) in [
        (1u32, 5u32),
        (2, 4),
        (2, 5),
        (3, 3),
        (3, 4),
        (4, 3),
        (5, 2),
        (6, 2),
    ] {
        let spec = GenerateSpec::new(b, b * p)
            .period(p as u64, p as u64)
            .rotations(true);
        let want = (b as u64 + 1).pow(p) - (b as u64).pow(p);
        assert_eq!(count(&spec), want, "b={b} p={p}");
    }
}

/// Prime patterns with the period left open: every one found by brute force up to the
/// longest possible period (the number of states, C(h, b)), and the same as asking
/// period by period.
#[test]
fn prime_patterns_with_an_open_period() {
    for (b, h) in [(2u32, 4u32), (3, 5), (2, 5), (3, 6)] {
        let states = (1..=h as u64).product::<u64>()
            / ((1..=b as u64).product::<u64>() * (1..=(h - b) as u64).product::<u64>());
        let open = count(&GenerateSpec::new(b, h).prime(true));
        let by_period: u64 = (1..=states)
            .map(|p| count(&GenerateSpec::new(b, h).period(p, p).prime(true)))
            .sum();
        assert_eq!(open, by_period, "b={b} h={h}");
        // brute force where it is cheap: periods up to 6 hold every prime pattern of
        // C(4, 2) = 6 states
        if states <= 6 {
            let bf: u64 = (1..=states as usize)
                .map(|p| brute(h, p).get(&b).map(|c| c.prime).unwrap_or(0))
                .sum();
            assert_eq!(open, bf, "b={b} h={h}");
        }
    }
}

/// The simple cycles of the vanilla state graph (b balls among h heights), each counted
/// once from its least state: an independent count of the prime patterns.
fn simple_cycles(b: u32, h: u32) -> u64 {
    let states: Vec<u64> = (0u64..1 << h).filter(|s| s.count_ones() == b).collect();
    let next = |s: u64| -> Vec<u64> {
        if s & 1 == 0 {
            return vec![s >> 1];
        }
        (1..=h)
            .filter(|t| (s >> 1) & (1 << (t - 1)) == 0)
            .map(|t| (s >> 1) | (1 << (t - 1)))
            .collect()
    };
    let mut total = 0;
    for &start in &states {
        let mut stack = vec![(start, next(start), vec![start])];
        while let Some((_, todo, seen)) = stack.last_mut() {
            let Some(n) = todo.pop() else {
                stack.pop();
                continue;
            };
            if n < start {
                continue;
            }
            if n == start {
                total += 1;
                continue;
            }
            if seen.contains(&n) {
                continue;
            }
            let mut seen = seen.clone();
            seen.push(n);
            stack.push((n, next(n), seen));
        }
    }
    total
}

/// All prime patterns, the period left open, against the simple cycles of the state
/// graph counted independently: 337 for 5 balls with throws up to 7, and the same for 2
/// (balls and holes trade places); and more sizes.
#[test]
fn prime_counts_equal_the_simple_cycles() {
    for (b, h) in [(5u32, 7u32), (2, 7), (3, 7), (4, 7), (2, 6), (1, 6)] {
        let want = simple_cycles(b, h);
        let got = generate(&GenerateSpec::new(b, h).prime(true), true, None).unwrap();
        assert_eq!(got.count, want, "b={b} h={h}");
    }
    assert_eq!(simple_cycles(5, 7), 337);
}

/// Ranges, filters, the limit, multiplex, synchronous and passing patterns: what is
/// listed is valid, has the balls asked for and obeys the filters.
#[test]
fn options_list_valid_patterns() {
    // a period range is the union of its periods
    let range = count(&GenerateSpec::new(3, 5).period(2, 4));
    let sum: u64 = (2..=4)
        .map(|p| count(&GenerateSpec::new(3, 5).period(p, p)))
        .sum();
    assert_eq!(range, sum);
    // include / exclude are regular expressions over the text
    let g = generate(
        &GenerateSpec::new(3, 7)
            .period(1, 5)
            .include("^5")
            .exclude("0"),
        false,
        None,
    )
    .unwrap();
    assert!(
        !g.patterns.is_empty()
            && g.patterns
                .iter()
                .all(|p| p.starts_with('5') && !p.contains('0'))
    );
    // the limit stops the search
    assert_eq!(count(&GenerateSpec::new(3, 9).period(1, 8).limit(7)), 7);
    for spec in [
        GenerateSpec::new(4, 4).period(1, 3).multiplex(2),
        GenerateSpec::new(3, 4).period(2, 4).sync(true),
        GenerateSpec::new(4, 6).period(2, 4).sync(true).multiplex(2),
        GenerateSpec::new(6, 4).period(1, 2).jugglers(2),
        GenerateSpec::new(7, 4).period(1, 2).jugglers(2),
        GenerateSpec::new(8, 4).period(2, 2).jugglers(2).sync(true),
        GenerateSpec::new(9, 4).period(1, 1).jugglers(3),
        GenerateSpec::new(6, 3)
            .period(1, 2)
            .jugglers(2)
            .multiplex(2),
        GenerateSpec::new(9, 3)
            .period(1, 1)
            .jugglers(3)
            .multiplex(2),
    ] {
        let g = generate(&spec, false, None).unwrap();
        assert!(g.count > 0, "{spec:?}");
        let distinct: HashSet<&String> = g.patterns.iter().collect();
        assert_eq!(distinct.len(), g.patterns.len(), "{spec:?}");
        for text in &g.patterns {
            let v = ValidSiteswap::parse(text).unwrap_or_else(|e| panic!("{spec:?}: {e}"));
            assert_eq!(v.balls(), spec.balls, "{text}");
            assert_eq!(v.jugglers(), spec.jugglers, "{text}");
            assert!(v.max_throw() <= spec.max_throw, "{text}");
            assert_eq!(
                v.is_multiplex(),
                v.is_multiplex() && spec.multiplex > 1,
                "{text}"
            );
        }
    }
    // a known list, worked by hand: the 3-ball sync patterns of one pair with throws up
    // to 4 ((4,2x) alone lands two balls in the left hand; it needs its mirror)
    let mut g = generate(
        &GenerateSpec::new(3, 4).period(2, 2).sync(true),
        false,
        None,
    )
    .unwrap();
    g.patterns.sort();
    assert_eq!(g.patterns, ["(2,4)", "(2x,4x)", "(4,2)", "(4x,2x)"]);
}

/// Bad settings are refused with the value and what is allowed.
#[test]
fn bad_settings_say_why() {
    let e = generate(&GenerateSpec::new(3, 36).period(3, 3), false, None).unwrap_err();
    assert_eq!(e.to_string(), "max-throw = 36 is out of range: 1 to 35");
    let e = generate(&GenerateSpec::new(3, 5), false, None).unwrap_err();
    assert_eq!(e, GenerateError::NeedPeriod);
    let e = generate(&GenerateSpec::new(3, 5).period(4, 2), false, None).unwrap_err();
    assert_eq!(e, GenerateError::EmptyPeriodRange { min: 4, max: 2 });
    let e = generate(
        &GenerateSpec::new(3, 5).period(3, 3).sync(true),
        false,
        None,
    )
    .unwrap_err();
    assert!(matches!(e, GenerateError::OddSyncPeriod { .. }), "{e}");
    // no search deeper than 4096 steps: an open prime period over more states is
    // refused, and so is a longer period
    // (C(15, 6) = 5005 states)
    let e = generate(&GenerateSpec::new(6, 15).prime(true), true, None).unwrap_err();
    assert_eq!(
        e,
        GenerateError::OpenPeriodTooLong {
            states: 5005,
            max: 4096
        }
    );
    let e = generate(&GenerateSpec::new(3, 5).period(5000, 5000), true, None).unwrap_err();
    assert_eq!(e.to_string(), "period = 5000 is out of range: 1 to 4096");
    let e = generate(&GenerateSpec::new(12, 35).period(3, 3), false, None).unwrap_err();
    assert!(matches!(e, GenerateError::TooManyStates { .. }), "{e}");
    // the filters of multiplex and passing need them
    let e = generate(
        &GenerateSpec::new(3, 5).period(3, 3).true_multiplex(true),
        true,
        None,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "true-multiplex applies only with multiplex 2 or more"
    );
    let e = generate(
        &GenerateSpec::new(3, 5).period(3, 3).connected(true),
        true,
        None,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "connected applies only with jugglers 2 or more"
    );
    let e = generate(
        &GenerateSpec::new(3, 5).period(3, 3).include("\\("),
        false,
        None,
    )
    .unwrap_err();
    assert!(matches!(e, GenerateError::BadRegex { .. }), "{e}");
}

/// Juggling Lab's own generator tests (SiteswapGeneratorTest.kt, jkboyce/jugglinglab @
/// 0d854eb5): the counts it asserts, with its flags written as ours. Exact counts.
#[test]
fn juggling_labs_generator_tests() {
    // "3 5 6 -se -f": 55 patterns, 444042 among them
    let g = generate(&GenerateSpec::new(3, 5).period(6, 6), false, None).unwrap();
    assert_eq!(g.count, 55);
    assert!(g.patterns.iter().any(|p| p == "444042"));
    // "4 12 3 -f -rot -se" and "5 25 5 ...": (b+1)^p − b^p
    let rot = |b: u32, p: u32| {
        count(
            &GenerateSpec::new(b, b * p)
                .period(p as u64, p as u64)
                .rotations(true),
        )
    };
    assert_eq!(rot(4, 3), 5u64.pow(3) - 4u64.pow(3));
    assert_eq!(rot(5, 5), 6u64.pow(5) - 5u64.pow(5));
    // "5 7 - -prime -se": 337, the longest 777717077717707740 (period 18)
    let g = generate(&GenerateSpec::new(5, 7).prime(true), false, None).unwrap();
    assert_eq!(g.count, 337);
    let longest = "777717077717707740";
    let twice = format!("{longest}{longest}");
    assert!(g
        .patterns
        .iter()
        .any(|p| p.len() == longest.len() && twice.contains(p.as_str())));
    assert!(g.patterns.iter().all(|p| p.len() <= longest.len()));
    // "4 24 6 -prime -se": 1663 (Juggling Lab checked it against jprime)
    assert_eq!(
        count(&GenerateSpec::new(4, 24).period(6, 6).prime(true)),
        1663
    );
    // "5 3 4 -j 2 -f -cp -x <3p|.*>": 7
    assert_eq!(
        count(
            &GenerateSpec::new(5, 3)
                .period(4, 4)
                .jugglers(2)
                .connected(true)
                .exclude("<3p|.*>")
        ),
        7
    );
    // "5 7 4 -f" and "5 7 4 -m 2 -f -x [": 17 both
    assert_eq!(count(&GenerateSpec::new(5, 7).period(4, 4)), 17);
    assert_eq!(
        count(
            &GenerateSpec::new(5, 7)
                .period(4, 4)
                .multiplex(2)
                .exclude("[")
        ),
        17
    );
    // "5 5 3 -m 2 -f" 23, with -mt 16, with -mt -mc 5
    let mp = GenerateSpec::new(5, 5).period(3, 3).multiplex(2);
    assert_eq!(count(&mp), 23);
    assert_eq!(count(&mp.clone().true_multiplex(true)), 16);
    assert_eq!(count(&mp.true_multiplex(true).clusters(false)), 5);
}

/// One beat of a multiplex pattern: the values thrown, greatest first (empty: a 0).
type Beat = Vec<u32>;

/// Brute force over every sequence of multisets (at most `k` throws of 1..=h per beat),
/// by the landing count at each beat; with `filter`, a hand catches together only balls
/// of one throw (a 2 is a hold and does not count). Returns, by balls, the rotation
/// classes (as their greatest rotation).
fn brute_multiplex(h: u32, p: usize, k: usize, filter: bool) -> HashMap<u32, HashSet<Vec<Beat>>> {
    let mut options: Vec<Beat> = vec![vec![]];
    fn rec(k: usize, from: u32, cur: &mut Beat, out: &mut Vec<Beat>) {
        if cur.len() == k {
            return;
        }
        for v in (1..=from).rev() {
            cur.push(v);
            out.push(cur.clone());
            rec(k, v, cur, out);
            cur.pop();
        }
    }
    rec(k, h, &mut vec![], &mut options);
    let mut out: HashMap<u32, HashSet<Vec<Beat>>> = HashMap::new();
    let mut idx = vec![0usize; p];
    loop {
        let seq: Vec<Beat> = idx.iter().map(|&i| options[i].clone()).collect();
        let mut landing = vec![0usize; p];
        let mut source: Vec<HashSet<(usize, u32)>> = vec![HashSet::new(); p];
        for (i, b) in seq.iter().enumerate() {
            for &v in b {
                let j = (i + v as usize) % p;
                landing[j] += 1;
                if v != 2 {
                    source[j].insert((i, v));
                }
            }
        }
        let ok = (0..p).all(|j| landing[j] == seq[j].len())
            && (!filter || source.iter().all(|s| s.len() <= 1));
        if ok {
            let sum: u32 = seq.iter().flatten().sum();
            let best = (0..p)
                .map(|r| (0..p).map(|i| seq[(i + r) % p].clone()).collect::<Vec<_>>())
                .max()
                .unwrap();
            out.entry(sum / p as u32).or_default().insert(best);
        }
        let mut i = 0;
        loop {
            if i == p {
                return out;
            }
            idx[i] += 1;
            if idx[i] < options.len() {
                break;
            }
            idx[i] = 0;
            i += 1;
        }
    }
}

/// Reads generated multiplex text ("[43]41", "[22]0") into beats.
fn beats(text: &str) -> Vec<Beat> {
    let mut out = Vec::new();
    let mut group: Option<Beat> = None;
    for c in text.chars() {
        match c {
            '[' => group = Some(Vec::new()),
            ']' => {
                let mut g = group.take().unwrap();
                g.sort_unstable_by(|a, b| b.cmp(a));
                out.push(g);
            }
            d => {
                let v = d.to_digit(36).unwrap();
                match &mut group {
                    Some(g) => g.push(v),
                    None => out.push(if v == 0 { vec![] } else { vec![v] }),
                }
            }
        }
    }
    out
}

/// Multiplex listings against brute force for every B ≤ 4, H ≤ 5, P ≤ 4 with two
/// throws at once, with Juggling Lab's catch filter and without it: the same rotation
/// classes, each listed once. Exact.
#[test]
fn multiplex_counts_equal_brute_force() {
    for h in 1..=5u32 {
        for p in 1..=4usize {
            for filter in [true, false] {
                let bf = brute_multiplex(h, p, 2, filter);
                for b in 0..=4u32 {
                    let want = bf.get(&b).cloned().unwrap_or_default();
                    let spec = GenerateSpec::new(b, h)
                        .period(p as u64, p as u64)
                        .multiplex(2)
                        .simultaneous_catches(!filter);
                    let g = generate(&spec, false, None).unwrap();
                    let got: HashSet<Vec<Beat>> = g
                        .patterns
                        .iter()
                        .map(|t| {
                            let s = beats(t);
                            (0..p)
                                .map(|r| (0..p).map(|i| s[(i + r) % p].clone()).collect::<Vec<_>>())
                                .max()
                                .unwrap()
                        })
                        .collect();
                    assert_eq!(got.len() as u64, g.count, "{spec:?}: listed twice");
                    assert_eq!(got, want, "{spec:?}");
                }
            }
        }
    }
}

/// Passing: the default list holds one labelling of every pattern that
/// --juggler-permutations lists (up to rotation and swapping the two jugglers), and
/// --connected drops exactly the patterns in which a juggler never passes.
#[test]
fn juggler_relabellings_are_listed_once() {
    let swap = |t: &str| -> String {
        // "<a|b><c|d>" → "<b|a><d|c>"
        t.split('>')
            .filter(|s| !s.is_empty())
            .map(|beat| {
                let (a, b) = beat.trim_start_matches('<').split_once('|').unwrap();
                format!("<{b}|{a}>")
            })
            .collect()
    };
    // every rotation of a pattern, beat by beat
    let class = |t: &str| -> Vec<String> {
        assert!(ValidSiteswap::parse(t).is_ok(), "{t}");
        let beats: Vec<String> = t.split_inclusive('>').map(String::from).collect();
        let n = beats.len();
        (0..n)
            .map(|r| (0..n).map(|i| beats[(i + r) % n].clone()).collect())
            .collect()
    };
    for (balls, h, p) in [(6u32, 4u32, 2u64), (5, 4, 3), (7, 5, 2), (4, 3, 3)] {
        let spec = GenerateSpec::new(balls, h).period(p, p).jugglers(2);
        let all = generate(&spec.clone().juggler_permutations(true), false, None).unwrap();
        let some = generate(&spec.clone(), false, None).unwrap();
        assert!(some.count < all.count, "{spec:?}");
        let all_set: HashSet<&String> = all.patterns.iter().collect();
        assert!(some.patterns.iter().all(|t| all_set.contains(t)));
        let kept: HashSet<String> = some.patterns.iter().flat_map(|t| class(t)).collect();
        for t in &all.patterns {
            let sw = swap(t);
            assert!(
                kept.contains(t) || kept.contains(&sw),
                "{spec:?}: {t} and {sw} both dropped"
            );
        }
        let connected = generate(
            &spec.clone().juggler_permutations(true).connected(true),
            false,
            None,
        )
        .unwrap();
        // two jugglers are linked when both pass
        let passes = all.patterns.iter().filter(|t| {
            let (mut a, mut b) = (false, false);
            for beat in t.split('>').filter(|s| !s.is_empty()) {
                let (x, y) = beat.trim_start_matches('<').split_once('|').unwrap();
                a |= x.contains('p');
                b |= y.contains('p');
            }
            a && b
        });
        assert_eq!(connected.count, passes.count() as u64, "{spec:?}");
    }
}

/// One slot's throw at a step: (value in beats, flag: crossed or passed).
type Throw2 = (u32, bool);

/// Brute force over every sequence of `p` steps of two slots (the two hands of a
/// synchronous pair, or two passing jugglers), each slot 0 or a value of `values` with
/// or without its flag (crossing or passing: the landing slot is the other one), a step
/// `beats` beats long: each slot catches one ball where it throws one, none where it
/// throws 0. Returns, by balls (the sum over p · beats beats), the rotation classes.
fn two_slot_classes(values: &[u32], p: usize, beats: u32) -> HashMap<u32, u64> {
    let mut options: Vec<Throw2> = vec![(0, false)];
    for &v in values {
        options.push((v, false));
        options.push((v, true));
    }
    let mut classes: HashMap<u32, HashSet<Vec<(Throw2, Throw2)>>> = HashMap::new();
    let n = options.len();
    let mut idx = vec![0usize; 2 * p];
    loop {
        let seq: Vec<(Throw2, Throw2)> = (0..p)
            .map(|i| (options[idx[2 * i]], options[idx[2 * i + 1]]))
            .collect();
        let mut caught = vec![[0u32; 2]; p];
        for (i, &(a, b)) in seq.iter().enumerate() {
            for (slot, (v, flag)) in [(0usize, a), (1, b)] {
                if v > 0 {
                    caught[(i + (v / beats) as usize) % p][slot ^ flag as usize] += 1;
                }
            }
        }
        let ok = seq
            .iter()
            .zip(&caught)
            .all(|(&(a, b), c)| c[0] == (a.0 > 0) as u32 && c[1] == (b.0 > 0) as u32);
        if ok {
            let sum: u32 = seq.iter().map(|&(a, b)| a.0 + b.0).sum();
            let best = (0..p)
                .map(|r| (0..p).map(|i| seq[(i + r) % p]).collect::<Vec<_>>())
                .max()
                .unwrap();
            classes
                .entry(sum / (beats * p as u32))
                .or_default()
                .insert(best);
        }
        let mut i = 0;
        loop {
            if i == 2 * p {
                return classes
                    .into_iter()
                    .map(|(b, c)| (b, c.len() as u64))
                    .collect();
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

/// Synchronous listings against brute force: every sequence of p pairs (each hand 0 or
/// an even value up to H, crossed or not) checked by its landings, folded by rotation,
/// counted by balls, for every B ≤ 4, H ≤ 6, p ≤ 3. Exact.
#[test]
fn synchronous_counts_equal_brute_force() {
    for h in (2..=6u32).step_by(2) {
        let values: Vec<u32> = (2..=h).step_by(2).collect();
        for p in 1..=3usize {
            let classes = two_slot_classes(&values, p, 2);
            for b in 0..=4u32 {
                let want = classes.get(&b).copied().unwrap_or(0);
                let beats = 2 * p as u64;
                let spec = GenerateSpec::new(b, h).period(beats, beats).sync(true);
                let g = generate(&spec, false, None).unwrap();
                assert_eq!(g.count, want, "{spec:?}");
                for t in &g.patterns {
                    let v = ValidSiteswap::parse(t).unwrap_or_else(|e| panic!("{t}: {e}"));
                    assert_eq!((v.balls(), v.period()), (b, beats), "{t}");
                }
            }
        }
    }
}

/// Two-juggler asynchronous passing against brute force: every sequence of p beats
/// (each juggler 0 or a value up to H, passed or not) checked by its landings, folded
/// by rotation, counted by balls (over both jugglers), for every B ≤ 6, H ≤ 4, p ≤ 3,
/// with every relabelling of the jugglers listed (--juggler-permutations). Exact.
#[test]
fn passing_counts_equal_brute_force() {
    for h in 1..=4u32 {
        let values: Vec<u32> = (1..=h).collect();
        for p in 1..=3usize {
            let classes = two_slot_classes(&values, p, 1);
            for b in 0..=6u32 {
                let want = classes.get(&b).copied().unwrap_or(0);
                let spec = GenerateSpec::new(b, h)
                    .period(p as u64, p as u64)
                    .jugglers(2)
                    .juggler_permutations(true);
                let g = generate(&spec, false, None).unwrap();
                assert_eq!(g.count, want, "{spec:?}");
                for t in &g.patterns {
                    let v = ValidSiteswap::parse(t).unwrap_or_else(|e| panic!("{t}: {e}"));
                    assert_eq!((v.balls(), v.jugglers()), (b, 2), "{t}");
                }
            }
        }
    }
}
