#![no_main]
//! Arbitrary text into the siteswap parser and, for what parses, the whole analysis.
//!
//! Properties: no panic; a parse error's position lies in the text or one past its end;
//! no message is longer than a few hundred characters however long the text; valid iff
//! every slot (juggler, hand, beat) catches as many balls as it throws, with no odd
//! throw in a pattern of pairs only (the permutation test, generalised to multiplex,
//! sync, mixed and passing: landings counted here from the notation's rules); balls =
//! the average throw; one state per throwing beat, each holding every ball; prime iff
//! no state repeats; the ground state is reported when one state is the ground; the
//! orbits share out the balls; the minimal period divides the period. Time: the text is capped (libFuzzer's -max_len, and here at the
//! library's own limit plus a little, to reach the length check too).
use cascade::pattern::siteswap::{Pass, Siteswap, ValidSiteswap, MAX_PATTERN_CHARS};
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/siteswap_props.rs"]
mod siteswap_props;
use siteswap_props::state_counts;

/// Valid iff every (juggler, hand, beat) slot of the hand period catches as many balls
/// as it throws, the landing worked out here from the notation's rules (even values
/// stay in the hand, odd ones cross, `x` the other way; `p` to the next juggler, `pN`
/// to juggler N), and no odd throw in a pattern of pairs only.
fn counted_valid(ss: &Siteswap) -> bool {
    if ss.is_synchronous() && ss.events().iter().flat_map(|e| &e.throws).any(|t| t.value % 2 == 1) {
        return false;
    }
    let (cycle, jugglers) = (ss.hand_period(), ss.jugglers() as u64);
    if ss.events().iter().filter(|e| e.beat < ss.period()).flat_map(|e| &e.throws).map(|t| t.value as u64).sum::<u64>() % ss.period() != 0 {
        return false;
    }
    let slot = |j: u64, h: u64, beat: u64| (((beat % cycle) * jugglers + j) * 2 + h) as usize;
    let mut balance = vec![0i64; (cycle * jugglers * 2) as usize];
    for e in ss.events() {
        for t in e.throws.iter().filter(|t| t.value > 0) {
            balance[slot(e.juggler as u64, e.hand as u64, e.beat)] += 1;
            let hand = e.hand as u64 ^ (t.value as u64 % 2) ^ t.cross as u64;
            let juggler = match t.pass {
                None => e.juggler as u64,
                Some(Pass::Next) => (e.juggler as u64 + 1) % jugglers,
                Some(Pass::To(n)) => n as u64 - 1,
            };
            balance[slot(juggler, hand, e.beat + t.value as u64)] -= 1;
        }
    }
    balance.iter().all(|&b| b == 0)
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let chars = text.chars().count();
    if chars > MAX_PATTERN_CHARS + 16 {
        return;
    }
    let ss = match Siteswap::parse(&text) {
        Ok(ss) => ss,
        Err(e) => {
            assert!(
                e.position >= 1 && e.position <= chars + 1,
                "{e} in {chars} chars"
            );
            let msg = ValidSiteswap::parse(&text).unwrap_err().to_string();
            assert!(msg.chars().count() < 400, "{} chars: {msg}", msg.len());
            return;
        }
    };
    let a = ss.analyze();
    let n = ss.period();
    assert_eq!(a.period, n);
    assert!(a.minimal_period >= 1 && n % a.minimal_period == 0);
    assert_eq!(a.valid, counted_valid(&ss), "{text}: {:?}", a.reason);
    assert_eq!(a.valid, a.reason.is_none());
    match ValidSiteswap::parse(&text) {
        Ok(v) => {
            assert!(a.valid);
            assert_eq!(v.analysis(), a);
        }
        Err(e) => {
            assert!(!a.valid);
            let msg = e.to_string();
            // the reason (a collision lists at most 6 throws) and a window of the text
            assert!(msg.chars().count() < 600, "{} chars: {msg}", msg.len());
        }
    }
    if !a.valid {
        return;
    }
    let balls = a.balls.expect("a valid pattern has balls");
    let first = ss.events().iter().filter(|e| e.beat < n);
    let sum: u64 = first.clone().flat_map(|e| &e.throws).map(|t| t.value as u64).sum();
    assert_eq!(balls as u64 * n, sum, "{text}");
    let mut beats: Vec<u64> = first.map(|e| e.beat).collect();
    beats.dedup();
    assert_eq!(a.states.len(), beats.len());
    for s in &a.states {
        assert_eq!(
            state_counts(s).iter().sum::<u32>(),
            balls,
            "{text}: state {s}"
        );
    }
    let ground = a
        .ground
        .clone()
        .expect("a valid pattern has a ground state");
    assert_eq!(
        state_counts(&ground).iter().sum::<u32>(),
        balls,
        "{text}: ground {ground}"
    );
    if a.states.contains(&ground) {
        assert!(a.ground_state, "{text}");
    }
    let distinct: std::collections::HashSet<&String> = a.states.iter().collect();
    assert_eq!(a.prime, distinct.len() == a.states.len(), "{text}");
    assert_eq!(
        a.orbits.iter().map(|o| o.balls as u64).sum::<u64>(),
        balls as u64
    );
    assert!(a.orbits.iter().all(|o| !o.throws.is_empty() && o.throws.len() == o.beats.len()));
});
