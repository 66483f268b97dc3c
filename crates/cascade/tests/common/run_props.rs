//! The property every merged Monte Carlo run has, shared by the proptests
//! (`tests/noise.rs`) and the `shard` fuzz target (`fuzz/fuzz_targets/shard.rs`).

use cascade::noise::Run;

/// The properties every merged run has, derived independently from its printed numbers:
/// causes add up to the failures, at most every trial fails, the survival curve starts at
/// 1 (or 0 without trials), never rises and stays in [0, 1], the mean and median lie in
/// [0, N], and every histogram counts no more values than N per trial.
pub fn assert_run_is_consistent(run: &Run) {
    let c = &run.failures_by_cause;
    assert_eq!(
        c.reach as u128 + c.hand_busy as u128 + c.collision as u128,
        run.failed_trials as u128
    );
    assert!(run.failed_trials <= run.trials);
    let s = &run.survival;
    assert_eq!(s.len() as u64, run.throws + 1);
    assert!(s[0] == 1.0 || (run.trials == 0 && s[0] == 0.0));
    assert!(s.windows(2).all(|w| w[1] <= w[0]), "survival rises");
    assert!(s.iter().all(|x| (0.0..=1.0).contains(x)));
    if let Some(m) = run.mean_throws_to_failure {
        assert!(m >= 0.0 && m <= run.throws as f64 * (1.0 + 1e-12), "{m}");
    }
    if let Some(m) = run.median_throws_to_failure {
        assert!(m <= run.throws);
    }
    for h in [&run.timing_error_s, &run.landing_error_m] {
        let n: u128 =
            h.counts.iter().map(|&c| c as u128).sum::<u128>() + h.above as u128 + h.below as u128;
        assert_eq!(n, h.count as u128);
        assert!(n <= run.trials as u128 * run.throws as u128);
        for x in [h.mean, h.rms, h.sd].into_iter().flatten() {
            assert!(x.is_finite(), "{x}");
        }
        assert!(h.sd.is_none_or(|x| x >= 0.0));
        assert!(h.bin_edges.iter().all(|x| x.is_finite()));
    }
    assert!(run.totals().consistent());
}
