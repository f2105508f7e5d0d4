#!/usr/bin/env bash
# tests/check_fuzz.sh BUILD - a bounded libFuzzer run (ASan + UBSan) of the
# request decoding, validation and preparation: no crash, no leak, no
# sanitizer report within ZK_FUZZ_SECONDS (default 20).
set -u
B=${1:-build}
F=$B/fuzz/fuzz_request
secs=${ZK_FUZZ_SECONDS:-20}
if [ ! -x "$F" ]; then echo "FAIL: fuzz target not built ($F; run make fuzz)"; exit 1; fi
mkdir -p "$B/fuzz/corpus"
if "$F" -max_total_time="$secs" -max_len=4096 -timeout=5 -rss_limit_mb=2048 \
        -print_final_stats=1 "$B/fuzz/corpus" tests/fuzz_corpus > "$B/fuzz/run.log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$B/fuzz/run.log")
    echo "PASS: fuzz request decode + validate + prepare (${runs:-?} inputs in ${secs} s)"
else
    echo "FAIL: the fuzzer found a problem (log: $B/fuzz/run.log)"
    tail -30 "$B/fuzz/run.log"
    exit 1
fi
