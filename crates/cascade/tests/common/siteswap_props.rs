//! What the siteswap proptests (`tests/siteswap.rs`) and the `siteswap` fuzz target
//! (`fuzz/fuzz_targets/siteswap.rs`) read back from the analysis, written once.

/// The ball counts of a state ("11{40}0" → [1, 1, 40, 0]; a synchronous "(1{37},10)"
/// gives both hands' counts in turn, a passing "<111|111>" both jugglers'): base-36
/// digits below 36, `{n}` from 36 on (a count below 36 in braces is a wrong state),
/// brackets, commas and bars skipped.
pub fn state_counts(s: &str) -> Vec<u32> {
    let mut out = Vec::new();
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        match c {
            '{' => {
                let n: String = chars.by_ref().take_while(|&c| c != '}').collect();
                let v: u32 = n.parse().unwrap_or_else(|_| panic!("{s}: {{{n}}}"));
                assert!(v >= 36, "{{{v}}} below 36 in {s}");
                out.push(v);
            }
            '(' | ')' | ',' | '<' | '|' | '>' => {}
            c => out.push(c.to_digit(36).unwrap_or_else(|| panic!("{s}: '{c}'"))),
        }
    }
    out
}
