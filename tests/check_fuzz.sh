#!/usr/bin/env bash
# tests/check_fuzz.sh BUILD - bounded libFuzzer runs (ASan + UBSan + LSan) of
# the JSON request path, the daemon's LCM receive path and the calibration
# inputs (measurement CSV, setup JSON): no crash, no
# leak, no sanitizer report within ZK_FUZZ_SECONDS each (default 15). The
# targets are built with -fno-sanitize-recover=all and run with
# halt_on_error, so any ASan or UBSan report ends the run with a failure
# (not just a line in the log). Seeds: tests/fuzz_corpus* (committed;
# tests/fuzz_corpus_lcm holds the n_groups = 0 packet that made LCM's
# decoder run memcpy(NULL, buf, 0)). ZK_FUZZ_TARGETS picks targets (default
# "request lcm calib"; make test-deep runs each alone, in parallel, longer).
set -u
B=${1:-build}
secs=${ZK_FUZZ_SECONDS:-15}
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=0:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
rc=0
for t in ${ZK_FUZZ_TARGETS:-request lcm calib}; do
    F=$B/fuzz/fuzz_$t
    if [ ! -x "$F" ]; then echo "FAIL: fuzz target not built ($F; run make fuzz)"; rc=1; continue; fi
    corpus=$B/fuzz/corpus_$t
    mkdir -p "$corpus"
    seeds=()
    [ "$t" = request ] && seeds=(tests/fuzz_corpus)
    [ "$t" = lcm ] && seeds=(tests/fuzz_corpus_lcm)
    [ "$t" = calib ] && seeds=(tests/fuzz_corpus_calib)
    if "$F" -max_total_time="$secs" -max_len=4096 -timeout=5 -rss_limit_mb=2048 \
            -print_final_stats=1 "$corpus" "${seeds[@]}" > "$B/fuzz/run_$t.log" 2>&1; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$B/fuzz/run_$t.log")
        echo "PASS: fuzz $t (${runs:-?} inputs in ${secs} s)"
    else
        echo "FAIL: the $t fuzzer found a problem (log: $B/fuzz/run_$t.log)"
        tail -30 "$B/fuzz/run_$t.log"
        rc=1
    fi
done
exit $rc
