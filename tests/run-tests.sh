#!/usr/bin/env bash
# tests/run-tests.sh BUILD [test|deep] - runs the suites of `make test`
# (default) or of `make test-deep`, a job pool of ZK_TEST_JOBS at a time
# (default: the number of CPUs), and prints one line per suite, with its
# time, in a fixed order (the cmocka executables, then the shell checks, by
# name), then the closing "N passed, N failed"; exits 1 when anything
# failed. New tests/test_*.c (built into BUILD/tests/) and tests/check_*.sh
# are picked up by their names. ZK_TEST_ONLY=REGEX runs only the suites
# whose label (as printed) matches it.
#
# make test (every guard once):
#  - each cmocka executable and the Eigen oracles (oracle_*) under valgrind memcheck
#    (errors and definite leaks fatal, tests/valgrind.supp);
#  - each cmocka executable natively with MALLOC_PERTURB_ (glibc fills fresh
#    and freed heap memory, so reads of uninitialised or freed memory show;
#    valgrind ignores it) - a second of CPU for all of them; the oracles'
#    native run is their full one, ZK_ORACLE_DEEP=1 (4096 IK poses per arm,
#    10000 FK configurations; the tests' headers say which) with
#    ZK_ORACLE_MODELS=$ZK_ORACLE_MODELS (model files, default models/*.model);
#  - each shell check once with MALLOC_PERTURB_; those of VG_TEST with
#    every zk command under valgrind (ZK_VALGRIND, tests/checklib.sh: one
#    report per process, each non-empty one a failure), the others
#    natively; check_fuzz.sh's bounded run (15 s per target).
# make test-deep (the heavy passes, run by .ci/run after make test):
#  - the checks of VG_TEST again, natively with MALLOC_PERTURB_;
#  - the checks of VG_DEEP (natively in make test: too slow under valgrind
#    for its budget) with every zk command under valgrind;
#  - check_wall.sh with ZK_WALL_DEEP=1 (every job's plots at the jobs' own
#    budgets and --pareto's default grid)
#  - check_fuzz.sh for ZK_FUZZ_DEEP_SECONDS per target (default 300, 20
#    times make test's), each target a suite of its own.
# The times of each target are in README.md ("Tests and benchmarks"); make
# test has a budget of about 5 minutes on a quiet 2-core machine: a new
# check whose zk commands are too slow under valgrind for it goes to
# VG_DEEP, not VG_TEST.
#
# Suites start longest first (the times of the last run, in
# BUILD/test-logs/times); each namespace check makes its own namespace
# named by its PID, so parallel checks never share one.
set -u
B=${1:-build}
MODE=${2:-test}
LOGS=$B/test-logs
RES=$LOGS/run.$MODE
mkdir -p "$LOGS"
rm -rf "$RES"
mkdir -p "$RES"
JOBS=${ZK_TEST_JOBS:-$(nproc)}
VG=(valgrind --quiet --error-exitcode=1 --leak-check=full
    --errors-for-leak-kinds=definite --suppressions=tests/valgrind.supp)
# 165 = 0xa5: malloc fills with ~0xa5 = 0x5a, free with 0xa5
PERTURB=165
# checks whose zk commands run under valgrind in make test: many short
# runs, each under 3 s under valgrind (check_lcm runs zkd under valgrind
# itself, check_calib a capped run of its own)
VG_TEST="check_cli check_optimize_cli"
# checks whose zk commands run under valgrind in make test-deep only (and
# natively in make test): calibrations and whole walls, up to 20 s a run
# under valgrind (test_calib and test_job run that code under valgrind in
# make test), and the option, write-error and doc checks (about 300 runs)
VG_DEEP="check_calib check_job check_options check_write_errors check_model_cli check_doc_fields"
DEEP_FUZZ=${ZK_FUZZ_DEEP_SECONDS:-300}

in_list() { case " $2 " in *" $1 "*) return 0 ;; esac; return 1; }

count() { # $1 = pattern, $2 = log: sum of the numbers cmocka prints
    sed -n "s/^\[  $1  \] \([0-9][0-9]*\) test.*/\1/p" "$2" | awk '{s += $1} END {print s + 0}'
}

# Each suite writes its line (and the log's tail on failure) on stdout and
# "PASSED FAILED" into the file $1.

# cmocka COUNTS LABEL LOG CMD...: one executable
cmocka() {
    local counts=$1 name=$2 log=$3 t0=$SECONDS
    shift 3
    "$@" >"$log" 2>&1 </dev/null
    local rc=$?
    local p f extra=""
    p=$(count PASSED "$log")
    f=$(count FAILED "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1
        extra=" (exit $rc: valgrind errors or a crash; see the log)"
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; extra=" (ran no test)"; fi
    echo "$p $f" > "$counts"
    printf '%-40s %3d passed, %d failed%s [%ds]\n' "$name" "$p" "$f" "$extra" $((SECONDS - t0))
    if [ "$f" -ne 0 ]; then sed 's/^/    /' "$log" | tail -40; fi
}

# check COUNTS LABEL LOG SCRIPT [VGDIR]: one shell check, counting its
# PASS:/FAIL: lines (a non-zero exit without a FAIL line, or no line at
# all, is one failure); with VGDIR, its zk commands under valgrind, and
# each non-empty report (or no zk run at all) is one failure more
check() {
    local counts=$1 name=$2 log=$3 s=$4 dir=${5:-} t0=$SECONDS
    if [ -n "$dir" ]; then
        rm -rf "$dir"
        ZK_VALGRIND=$dir bash "$s" "$B" >"$log" 2>&1 </dev/null
    else
        bash "$s" "$B" >"$log" 2>&1 </dev/null
    fi
    local rc=$?
    local p f extra="" runs=0 r bad=()
    p=$(grep -c '^PASS: ' "$log")
    f=$(grep -c '^FAIL: ' "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then echo "FAIL: $s exited $rc" >> "$log"; f=1; fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then echo "FAIL: $s printed no result" >> "$log"; f=1; fi
    if [ -n "$dir" ]; then
        for r in "$dir"/zk.*.log; do
            [ -e "$r" ] || continue
            runs=$((runs + 1))
            [ -s "$r" ] && bad+=("$r")
        done
        f=$((f + ${#bad[@]}))
        [ "$runs" -eq 0 ] && f=$((f + 1))
        extra=" ($runs zk runs under valgrind, ${#bad[@]} reports)"
    fi
    echo "$p $f" > "$counts"
    printf '%-40s %3d passed, %d failed%s [%ds]\n' "$name" "$p" "$f" "$extra" $((SECONDS - t0))
    if [ "$f" -ne 0 ]; then grep -v '^PASS: ' "$log" | sed 's/^/    /' | tail -40; fi
    if [ -n "$dir" ] && [ "$runs" -eq 0 ]; then echo "    FAIL: no zk command ran under valgrind"; fi
    for r in "${bad[@]}"; do
        echo "    FAIL: $r:"
        sed 's/^/      /' "$r" | head -30
    done
}

# --- the suites of this target, in the order of the output: add LABEL
# [VAR=VALUE...] FUNCTION ARGS... (the function above, its arguments after
# COUNTS; the variables exported for it)
labels=()
cmds=()
add() {
    [[ $1 =~ ${ZK_TEST_ONLY:-.} ]] || return 0
    labels+=("$1")
    shift
    cmds+=("$(printf '%q ' "$@")")
}
cmocka_bins=()
oracles=()
for t in "$B"/tests/oracle_*; do [ -x "$t" ] && oracles+=("$t"); done
for t in "$B"/tests/test_* "${oracles[@]}"; do
    [ -x "$t" ] && cmocka_bins+=("$t")
done
checks=()
for s in tests/check_*.sh; do checks+=("$(basename "$s" .sh)"); done
case $MODE in
test)
    for t in "${cmocka_bins[@]}"; do
        n=$(basename "$t")
        add "$n" cmocka "$n" "$LOGS/$n.log" "${VG[@]}" "$t"
    done
    models=${ZK_ORACLE_MODELS-$(ls models/*.model 2>/dev/null | tr '\n' ' ')}
    for t in "${cmocka_bins[@]}"; do
        n=$(basename "$t")
        # the oracles' native run is their full one (4096 poses per arm and
        # per shipped model: about a second); valgrind runs the short one
        deep=()
        case $n in oracle_*) deep=(ZK_ORACLE_DEEP=1 "ZK_ORACLE_MODELS=$models") ;; esac
        add "$n (MALLOC_PERTURB_)" cmocka "$n (MALLOC_PERTURB_)" "$LOGS/$n.perturb.log" \
            env MALLOC_PERTURB_=$PERTURB "${deep[@]}" "$t"
    done
    for n in "${checks[@]}"; do
        if in_list "$n" "$VG_TEST"; then
            add "$n (zk under valgrind)" check "$n (zk under valgrind)" "$LOGS/$n.valgrind.log" \
                "tests/$n.sh" "$LOGS/$n.valgrind"
        else
            add "$n (MALLOC_PERTURB_)" check "$n (MALLOC_PERTURB_)" "$LOGS/$n.log" "tests/$n.sh"
        fi
    done
    ;;
deep)
    for n in "${checks[@]}"; do
        if in_list "$n" "$VG_TEST"; then
            add "$n (MALLOC_PERTURB_)" check "$n (MALLOC_PERTURB_)" "$LOGS/$n.log" "tests/$n.sh"
        elif in_list "$n" "$VG_DEEP"; then
            add "$n (zk under valgrind)" check "$n (zk under valgrind)" "$LOGS/$n.valgrind.log" \
                "tests/$n.sh" "$LOGS/$n.valgrind"
        elif [ "$n" = check_wall ]; then # every job's plots at its own budget, the default grid
            add "$n (ZK_WALL_DEEP)" ZK_WALL_DEEP=1 check "$n (ZK_WALL_DEEP)" "$LOGS/$n.deep.log" "tests/$n.sh"
        elif [ "$n" = check_fuzz ]; then
            for t in request lcm calib; do
                add "$n $t (${DEEP_FUZZ} s)" ZK_FUZZ_TARGETS=$t ZK_FUZZ_SECONDS=$DEEP_FUZZ \
                    check "$n $t (${DEEP_FUZZ} s)" "$LOGS/$n.deep_$t.log" "tests/$n.sh"
            done
        fi
    done
    ;;
*) echo "usage: tests/run-tests.sh BUILD [test|deep]" >&2; exit 2 ;;
esac
n=${#labels[@]}
if [ "$n" -eq 0 ]; then echo "no suite to run (ZK_TEST_ONLY=${ZK_TEST_ONLY:-})"; echo "0 passed, 1 failed"; exit 1; fi

# --- longest first: the last run's times, else a guess by kind
est() {
    local l=$1 t
    t=$(awk -F'\t' -v l="$l" '$1 == l { t = $2 } END { print t }' "$LOGS/times" 2>/dev/null)
    if [ -n "$t" ]; then echo "$t"; return; fi
    case $l in
        *"(zk under valgrind)") echo 200 ;;
        "check_fuzz "*) echo "$DEEP_FUZZ" ;;
        check_fuzz*) echo 45 ;;
        check_*) echo 20 ;;
        *"(MALLOC_PERTURB_)") echo 1 ;;
        *) echo 30 ;;
    esac
}
order=$(for ((i = 0; i < n; i++)); do printf '%s %d\n' "$(est "${labels[$i]}")" "$i"; done |
        sort -k1,1nr -k2,2n | awk '{print $2}')

# --- the pool: each suite in its own process group (set -m), so an
# interrupt can stop it and its children (the checks' EXIT traps then
# delete their namespaces)
set -m
pids=()
stop() {
    local p
    for p in "${pids[@]}"; do kill -TERM -- "-$p" 2>/dev/null; done
    exec 2>/dev/null # no "Terminated" notice per suite
    wait
    echo "interrupted"
    exit 130
}
trap stop INT TERM
run() { # I (in the background): suite I, its output in RES/I.out, its
    # counts in RES/I.counts, its time in RES/I.time, then RES/I.done
    local i=$1 t0=$SECONDS f
    eval "set -- ${cmds[$i]}"
    while [[ $1 == *=* ]]; do export "${1?}"; shift; done
    f=$1
    shift
    [ "$f" = check ] && export MALLOC_PERTURB_=$PERTURB
    "$f" "$RES/$i.counts" "$@" > "$RES/$i.out"
    [ -s "$RES/$i.counts" ] || { echo "0 1" > "$RES/$i.counts"; echo "FAIL: ${labels[$i]} did not finish" >> "$RES/$i.out"; }
    printf '%s\t%d\n' "${labels[$i]}" $((SECONDS - t0)) > "$RES/$i.time"
    touch "$RES/$i.done"
}
pass=0
fail=0
printed=0
flush() { # prints the finished suites that come next in the output's order
    local p f
    while [ "$printed" -lt "$n" ] && [ -e "$RES/$printed.done" ]; do
        cat "$RES/$printed.out"
        read -r p f < "$RES/$printed.counts"
        pass=$((pass + p))
        fail=$((fail + f))
        printed=$((printed + 1))
    done
}
# running: how many suites are running; one whose process is gone without
# its RES/I.done (killed) is a failure, so the pool never waits for it
running() {
    local k=0 i
    for i in "${started[@]}"; do
        [ -e "$RES/$i.done" ] && continue
        if kill -0 "${pid_of[$i]}" 2>/dev/null; then k=$((k + 1)); continue; fi
        [ -e "$RES/$i.done" ] && continue # it ended between the two looks
        echo "0 1" > "$RES/$i.counts"
        printf '%-40s ended without a result (killed?)\n' "${labels[$i]}" > "$RES/$i.out"
        touch "$RES/$i.done"
    done
    echo $k
}
started=()
pid_of=()
for i in $order; do
    while [ "$(running)" -ge "$JOBS" ]; do sleep 0.2; flush; done
    run "$i" &
    pids+=($!)
    pid_of[$i]=$!
    started+=("$i")
done
while [ "$(running)" -gt 0 ]; do sleep 0.2; flush; done
wait
flush
set +m
cat "$RES"/*.time > "$LOGS/times.new" 2>/dev/null
# keep the times of the other target's suites
if [ -e "$LOGS/times" ]; then
    awk -F'\t' 'NR == FNR { new[$1] = 1; print; next } !($1 in new)' "$LOGS/times.new" "$LOGS/times" > "$LOGS/times.tmp"
    mv "$LOGS/times.tmp" "$LOGS/times"
    rm -f "$LOGS/times.new"
else
    mv "$LOGS/times.new" "$LOGS/times"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
