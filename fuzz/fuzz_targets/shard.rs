#![no_main]
//! The shard reader and merge on arbitrary text: `Shard::from_json` never panics; a shard
//! it accepts writes and reads back; merged alone or with valid shards of a small run
//! (replacing one of them), it gives a typed error or a run whose numbers are consistent:
//! causes add up to the failures (at most every trial), survival starts at 1, never rises
//! and stays in [0, 1], mean and median lie in [0, N], histograms count their values and
//! no more than N per trial, every moment is finite. Seeds: fuzz/seeds/shard/ (valid
//! shards to mutate).
use cascade::flight::{Ideal, Model};
use cascade::noise::{self, Criteria, MonteCarlo, Noise, Shard};
use cascade::pattern::juggle::{Dwell, Hands, Juggle, Timing};
use cascade::pattern::siteswap::ValidSiteswap;
use libfuzzer_sys::fuzz_target;

#[path = "../../crates/cascade/tests/common/run_props.rs"]
mod run_props;
use run_props::assert_run_is_consistent;
use std::sync::OnceLock;

/// Shards 0/2, 1/2 and 0/1 of one small run.
fn valid() -> &'static [Shard] {
    static V: OnceLock<Vec<Shard>> = OnceLock::new();
    V.get_or_init(|| {
        let model = Model::Ideal(Ideal::new(9.81).unwrap());
        let timing = Timing::new(0.25, Dwell::Ratio(0.65)).unwrap();
        let j = Juggle::new(
            ValidSiteswap::parse("3").unwrap(),
            timing,
            Hands::default(),
            model,
        )
        .unwrap();
        let mc = MonteCarlo::builder()
            .noise(Noise::default().with_sigma_time_s(0.03).unwrap())
            .criteria(Criteria::default().with_ball_radius_m(0.02).unwrap())
            .trials(41)
            .throws(30)
            .seed(9)
            .build(&j)
            .unwrap();
        let mut v: Vec<Shard> = (0..2).map(|i| mc.run_shard(i, 2, None).unwrap()).collect();
        v.push(mc.run_shard(0, 1, None).unwrap());
        v
    })
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let s = match Shard::from_json(&text, "fuzz") {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let back = Shard::from_json(&s.to_json(), "back").expect("a shard read writes back");
    assert_eq!(back.slice(), s.slice());
    assert_eq!(back.totals(), s.totals());
    let v = valid();
    let sets = [
        vec![s.clone()],
        vec![s.clone(), v[1].clone()],
        vec![v[0].clone(), s.clone()],
        vec![v[2].clone(), s.clone()],
    ];
    for set in &sets {
        if let Ok(run) = noise::merge(set) {
            assert_run_is_consistent(&run);
        }
    }
});
