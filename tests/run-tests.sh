#!/usr/bin/env bash
# tests/run-tests.sh BUILD - runs every test of `make test`: each cmocka
# executable (and the Eigen oracle) under valgrind memcheck with leaks
# fatal, then the shell checks. Prints one line per suite and the closing
# "N passed, N failed"; exits 1 when anything failed.
set -u
B=${1:-build}
LOGS=$B/test-logs
mkdir -p "$LOGS"
pass=0
fail=0
VG=(valgrind --quiet --error-exitcode=1 --leak-check=full
    --errors-for-leak-kinds=definite --suppressions=tests/valgrind.supp)

count() { # $1 = pattern, $2 = log: sum of the numbers cmocka prints
    sed -n "s/^\[  $1  \] \([0-9][0-9]*\) test.*/\1/p" "$2" | awk '{s += $1} END {print s + 0}'
}

for t in "$B"/tests/test_* "$B"/tests/oracle_eigen; do
    [ -x "$t" ] || continue
    name=$(basename "$t")
    log=$LOGS/$name.log
    "${VG[@]}" "$t" >"$log" 2>&1
    rc=$?
    p=$(count PASSED "$log")
    f=$(count FAILED "$log")
    extra=""
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
        extra=" (exit $rc: valgrind errors or a crash; see the log)"
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; extra=" (ran no test)"; fi
    pass=$((pass + p))
    fail=$((fail + f))
    printf '%-24s %3d passed, %d failed%s\n' "$name" "$p" "$f" "$extra"
    if [ "$f" -ne 0 ]; then sed 's/^/    /' "$log" | tail -40; fi
done

for s in tests/check_*.sh; do
    name=$(basename "$s" .sh)
    log=$LOGS/$name.log
    bash "$s" "$B" >"$log" 2>&1
    rc=$?
    p=$(grep -c '^PASS: ' "$log")
    f=$(grep -c '^FAIL: ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    pass=$((pass + p))
    fail=$((fail + f))
    printf '%-24s %3d passed, %d failed\n' "$name" "$p" "$f"
    if [ "$f" -ne 0 ]; then grep -v '^PASS: ' "$log" | sed 's/^/    /' | tail -40; fi
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
