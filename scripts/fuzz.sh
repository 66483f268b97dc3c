#!/usr/bin/env bash
# Runs fuzz targets under fuzz/ for SECONDS each (default 30), from the committed seeds
# in fuzz/seeds/<target>/ plus the local corpus in fuzz/corpus/<target>/ (not committed).
# Needs a nightly toolchain; installs cargo-fuzz if it is missing.
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (default: every target)
# Fails if a target finds a crash, a hang (one input over 10 s), memory over 2 GB or a
# broken property; the reproducer is then in fuzz/artifacts/<target>/ and the log in
# fuzz/logs/<target>.log.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(siteswap expr flight csv shard)
fi
if ! command -v cargo-fuzz >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
cd fuzz
# release with debug assertions and overflow checks (cargo-fuzz's default)
cargo +nightly fuzz build
mkdir -p logs
status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "seeds/$t"
    # expressions long enough to reach the length limit (65 536 characters); the
    # siteswap limit (20 000) is the proptests' (the target's brute force is quadratic)
    case "$t" in
        expr) max_len=70000 ;;
        *) max_len=4096 ;;
    esac
    # fly_csv runs scoped worker threads on every call; libFuzzer's per-input leak
    # check races with their teardown (their closures and thread-locals, freed just
    # after the join) and reports them as leaks: a known false positive of threads
    # under LeakSanitizer (seen here at 32, 48 and 344 bytes, never on a rerun of the
    # input), so leak checking is off for that target only.
    leaks=1
    if [ "$t" = csv ]; then leaks=0; fi
    if cargo +nightly fuzz run "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -max_len="$max_len" -detect_leaks="$leaks" \
        >"logs/$t.log" 2>&1; then
        result=ok
    else
        result=FAILED
        status=1
    fi
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$' || echo "?")
    rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "logs/$t.log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz $t: $result, ${secs} s, $runs executions, peak RSS $rss MB"
    if [ "$result" = FAILED ]; then
        grep -E '^(==|SUMMARY|thread|Failing|artifact_prefix|Test unit written)' "logs/$t.log" | head -20 || true
    fi
done
exit $status
