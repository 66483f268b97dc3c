#![no_main]
//! Arbitrary text into the siteswap parser and, for what parses, the whole analysis.
//!
//! Properties: no panic; a parse error's position lies in the text or one past its end;
//! no message is longer than a few hundred characters however long the text; valid iff
//! every slot of one period (beat, and hand for synchronous patterns) catches as many
//! balls as it throws, with no odd synchronous throw (the permutation test, generalised
//! to multiplex and sync: counted here independently of the library); balls = the
//! average throw; one state per throwing beat, each holding every ball; prime iff no
//! state repeats; the ground state is reported when one state is the ground; the orbits
//! share out the balls and the throws; the minimal period divides the period and
//! repeats the beats. Time: the text is capped (libFuzzer's -max_len, and here at the
//! library's own limit plus a little, to reach the length check too).
use cascade::pattern::siteswap::{Beat, Siteswap, ValidSiteswap, MAX_PATTERN_CHARS};
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/siteswap_props.rs"]
mod siteswap_props;
use siteswap_props::state_counts;

/// Slots of one period and their throws (value, crosses): async one per beat, sync two
/// per pair (left, right).
fn slots(ss: &Siteswap) -> Vec<Vec<(u32, bool)>> {
    let mut out = Vec::new();
    for b in ss.beats() {
        match b {
            Beat::Async(ts) => out.push(ts.iter().map(|t| (t.value, t.cross)).collect()),
            Beat::Sync(l, r) => {
                out.push(l.iter().map(|t| (t.value, t.cross)).collect());
                out.push(r.iter().map(|t| (t.value, t.cross)).collect());
            }
        }
    }
    out
}

fn counted_valid(ss: &Siteswap, slots: &[Vec<(u32, bool)>]) -> bool {
    let sync = ss.is_synchronous();
    if sync && slots.iter().flatten().any(|t| t.0 % 2 == 1) {
        return false;
    }
    let n = slots.len();
    let mut arriving = vec![0usize; n];
    for (i, ts) in slots.iter().enumerate() {
        for &(v, x) in ts.iter().filter(|t| t.0 > 0) {
            let to = if sync {
                2 * ((i / 2 + v as usize / 2) % (n / 2)) + ((i % 2) ^ x as usize)
            } else {
                (i + v as usize) % n
            };
            arriving[to] += 1;
        }
    }
    (0..n).all(|i| arriving[i] == slots[i].iter().filter(|t| t.0 > 0).count())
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
    let slots = slots(&ss);
    let a = ss.analyze();
    let n = slots.len() as u64;
    assert_eq!(a.period, n);
    assert!(a.minimal_period >= 1 && n % a.minimal_period == 0);
    let per = if ss.is_synchronous() { 2 } else { 1 };
    let m = a.minimal_period as usize;
    assert!(
        (0..slots.len()).all(|i| slots[i] == slots[i % m]),
        "{text}: minimal period {m}"
    );
    assert_eq!(
        a.valid,
        counted_valid(&ss, &slots),
        "{text}: {:?}",
        a.reason
    );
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
    let sum: u64 = slots.iter().flatten().map(|t| t.0 as u64).sum();
    assert_eq!(balls as u64 * n, sum, "{text}");
    assert_eq!(a.states.len() as u64, n / per as u64);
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
    let throws = slots.iter().flatten().filter(|t| t.0 > 0).count();
    assert_eq!(
        a.orbits.iter().map(|o| o.throws.len()).sum::<usize>(),
        throws
    );
});
