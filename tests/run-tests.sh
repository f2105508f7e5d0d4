#!/usr/bin/env bash
# tests/run-tests.sh BUILD - runs every test of `make test`: each cmocka
# executable (and the Eigen oracle) under valgrind memcheck with leaks
# fatal, then again natively with MALLOC_PERTURB_ (valgrind ignores it: it
# makes glibc fill fresh and freed memory, so reads of uninitialised or
# freed heap memory show), then the shell checks natively with
# MALLOC_PERTURB_, then the CLI checks once more with every zk command under
# valgrind (tests/checklib.sh, ZK_VALGRIND). Prints one line per suite
# with its time and the closing "N passed, N failed"; exits 1 when anything
# failed.
set -u
B=${1:-build}
LOGS=$B/test-logs
mkdir -p "$LOGS"
pass=0
fail=0
VG=(valgrind --quiet --error-exitcode=1 --leak-check=full
    --errors-for-leak-kinds=definite --suppressions=tests/valgrind.supp)
# 165 = 0xa5: malloc fills with ~0xa5 = 0x5a, free with 0xa5
PERTURB=165
# the checks whose zk commands also run under valgrind: the CLI ones
# (check_lcm runs zkd under valgrind itself; check_wall is too slow)
VG_CHECKS="check_cli check_optimize_cli check_calib check_job"

count() { # $1 = pattern, $2 = log: sum of the numbers cmocka prints
    sed -n "s/^\[  $1  \] \([0-9][0-9]*\) test.*/\1/p" "$2" | awk '{s += $1} END {print s + 0}'
}

# cmocka NAME LOG CMD...: runs one executable, adds its counts, prints its
# line (and the log's tail on failure)
cmocka() {
    local name=$1 log=$2 t0=$SECONDS
    shift 2
    "$@" >"$log" 2>&1
    local rc=$?
    local p f extra=""
    p=$(count PASSED "$log")
    f=$(count FAILED "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
        extra=" (exit $rc: valgrind errors or a crash; see the log)"
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; extra=" (ran no test)"; fi
    pass=$((pass + p))
    fail=$((fail + f))
    printf '%-40s %3d passed, %d failed%s [%ds]\n' "$name" "$p" "$f" "$extra" $((SECONDS - t0))
    if [ "$f" -ne 0 ]; then sed 's/^/    /' "$log" | tail -40; fi
}

# check NAME LOG SCRIPT: runs one shell check, counts its PASS:/FAIL: lines
# (a non-zero exit without a FAIL line, or no line at all, is one failure)
check() {
    local name=$1 log=$2 s=$3 t0=$SECONDS
    bash "$s" "$B" >"$log" 2>&1
    local rc=$?
    local p f
    p=$(grep -c '^PASS: ' "$log")
    f=$(grep -c '^FAIL: ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then echo "FAIL: $s exited $rc" >> "$log"; f=1; fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then echo "FAIL: $s printed no result" >> "$log"; f=1; fi
    pass=$((pass + p))
    fail=$((fail + f))
    printf '%-40s %3d passed, %d failed [%ds]\n' "$name" "$p" "$f" $((SECONDS - t0))
    if [ "$f" -ne 0 ]; then grep -v '^PASS: ' "$log" | sed 's/^/    /' | tail -40; fi
}

for t in "$B"/tests/test_* "$B"/tests/oracle_eigen; do
    [ -x "$t" ] || continue
    name=$(basename "$t")
    cmocka "$name" "$LOGS/$name.log" "${VG[@]}" "$t"
done

for t in "$B"/tests/test_* "$B"/tests/oracle_eigen; do
    [ -x "$t" ] || continue
    name=$(basename "$t")
    cmocka "$name (MALLOC_PERTURB_)" "$LOGS/$name.perturb.log" env MALLOC_PERTURB_=$PERTURB "$t"
done

for s in tests/check_*.sh; do
    name=$(basename "$s" .sh)
    MALLOC_PERTURB_=$PERTURB check "$name (MALLOC_PERTURB_)" "$LOGS/$name.log" "$s"
done

for name in $VG_CHECKS; do
    s=tests/$name.sh
    log=$LOGS/$name.valgrind.log
    dir=$LOGS/$name.valgrind
    rm -rf "$dir"
    ZK_VALGRIND=$dir check "$name (valgrind)" "$log" "$s"
    # every zk process left a report; each non-empty one is a failure
    runs=0
    bad=()
    for r in "$dir"/zk.*.log; do
        [ -e "$r" ] || continue
        runs=$((runs + 1))
        [ -s "$r" ] && bad+=("$r")
    done
    f=${#bad[@]}
    if [ "$runs" -eq 0 ]; then f=1; fi
    fail=$((fail + f))
    printf '%-40s %3d zk runs, %d failed (valgrind reports)\n' "  $name" "$runs" "$f"
    [ "$runs" -eq 0 ] && echo "    FAIL: no zk command ran under valgrind"
    for r in "${bad[@]}"; do
        echo "    FAIL: $r:"
        sed 's/^/      /' "$r" | head -30
    done
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
