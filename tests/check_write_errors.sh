#!/usr/bin/env bash
# tests/check_write_errors.sh BUILD - every write is checked: each command
# with stdout on /dev/full, and each file option pointing at /dev/full, exits 2 with one line on stderr
# naming the stream or the file. Before, they exited 0 and lost the output.
set -u
B=${1:-build}
ZK=$B/bin/zk
ZKD=$B/bin/zkd
BENCH=$B/bin/zk-bench
SETUP=tests/data/calib_setup.json
REQ=tests/data/brick_cycle.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

[ -w /dev/full ] || { no "no /dev/full on this machine"; exit 1; }
q="0.3 0.4 0.2 -0.3 1.0 -0.7 0.5"

# inputs for the calibration commands
$ZK genposes --setup "$SETUP" --out "$tmp/poses.csv" 2> /dev/null &&
$ZK simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --out "$tmp/meas.csv" \
    || no "calibration inputs"

# write_fails NAME OUT WANT CMD...: CMD with stdout to OUT exits 2 and its
# last stderr line (a command's own progress may come first) contains WANT
write_fails() {
    local name=$1 out=$2 want=$3
    shift 3
    "$@" > "$out" 2> "$tmp/err"
    local rc=$?
    if [ "$rc" -eq 2 ] && tail -1 "$tmp/err" | grep -q -- "$want"; then
        ok "$name: exit 2 naming ${want%%:*}"
    else
        no "$name (exit $rc, stderr: $(tail -1 "$tmp/err"))"
    fi
}
# full NAME CMD...: stdout on /dev/full; file NAME CMD...: a file option at it
full() { write_fails "$1 > /dev/full" /dev/full "stdout: write error: No space left on device" "${@:2}"; }
file() { write_fails "$1" /dev/null "/dev/full" "${@:2}"; }
full "zk fk" $ZK fk $q
full "zk ik" $ZK ik 1.6 0.3 1.2 0 1 0 0 0
full "zk ik --all" $ZK ik 1.6 0.3 1.2 0 1 0 0 0 --all
full "zk cond" $ZK cond $q
full "zk model" $ZK model
full "zk intervals" $ZK intervals "$REQ"
full "zk loss" $ZK loss "$REQ" 0 0 0
full "zk optimize" $ZK optimize "$REQ"
full "zk wall" $ZK wall --rows 1-1
full "zk wall --sweep-time-weight" $ZK wall --rows 1-1 --sweep-time-weight 1
full "zk genposes" $ZK genposes --setup "$SETUP"
full "zk simulate-measurements" $ZK simulate-measurements "$tmp/poses.csv" --setup "$SETUP"
full "zk calibrate (the tables)" $ZK calibrate "$tmp/meas.csv" --setup "$SETUP" --out "$tmp/c.model" --quiet
full "zk calibrate --out - (the model)" $ZK calibrate "$tmp/meas.csv" --setup "$SETUP" --out - --quiet
full "zk --help" $ZK --help
full "zk --version" $ZK --version
full "zk fk --help" $ZK fk --help
full "zk send --help" $ZK send --help
full "zkd --help" $ZKD --help
full "zkd --version" $ZKD --version
full "zk-bench --help" $BENCH --help

file "zk wall --json /dev/full" $ZK wall --rows 1-1 --json /dev/full
file "zk wall --out /dev/full" $ZK wall --rows 1-1 --out /dev/full
file "zk wall --write-requests /dev/full" $ZK wall --rows 1-1 --write-requests /dev/full
file "zk genposes --out /dev/full" $ZK genposes --setup "$SETUP" --out /dev/full
file "zk simulate-measurements --out /dev/full" \
    $ZK simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --out /dev/full
file "zk simulate-measurements --truth /dev/full" \
    $ZK simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --out "$tmp/m2.csv" --truth /dev/full
file "zk simulate-measurements --truth-model /dev/full" \
    $ZK simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --out "$tmp/m2.csv" --truth-model /dev/full
file "zk calibrate --out /dev/full" $ZK calibrate "$tmp/meas.csv" --setup "$SETUP" --out /dev/full --quiet
file "zk calibrate --report /dev/full" \
    $ZK calibrate "$tmp/meas.csv" --setup "$SETUP" --out "$tmp/c.model" --report /dev/full --quiet

# the exact message (after the progress lines), the table still on stdout
$ZK wall --rows 1-1 --json /dev/full > "$tmp/w.txt" 2> "$tmp/err"; rc=$?
[ "$rc" -eq 2 ] && [ "$(tail -1 "$tmp/err")" = "zk wall: /dev/full: write error: No space left on device" ] \
    && ok "zk wall --json /dev/full: the message" || no "zk wall --json /dev/full: $(tail -1 "$tmp/err")"
# an unwritable path is named too
ZK_EXPECT_QUIET=1 expect_error "an unwritable --out" 2 "cannot write $tmp/no/such/dir.model" \
    $ZK calibrate "$tmp/meas.csv" --setup "$SETUP" --out "$tmp/no/such/dir.model" --quiet

# and the good case still exits 0 with everything written
$ZK wall --rows 1-1 --json "$tmp/w.json" > "$tmp/w.txt" 2> /dev/null && [ -s "$tmp/w.json" ] && [ -s "$tmp/w.txt" ] \
    && ok "zk wall to real files: exit 0" || no "zk wall to real files"

echo "check_write_errors: $fails failures"
exit $((fails > 0))
