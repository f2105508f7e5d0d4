# tests/checklib.sh - sourced by the shell checks (after they set ZK): the
# PASS:/FAIL: lines that tests/run-tests.sh counts, the bad-input rule of
# SPEC 6.3 (an exit status and one line on stderr naming the problem), and
# zk under valgrind when ZK_VALGRIND is set.
fails=0
ok() { echo "PASS: $1"; }
no() { echo "FAIL: $1"; fails=$((fails + 1)); }

# expect_error NAME RC FRAGMENT CMD...: CMD exits RC with exactly one line
# on stderr, which contains FRAGMENT (a fixed string; empty: any). With
# ZK_EXPECT_QUIET=1 stdout must be empty too. Its output stays in
# $tmp/expect.out and $tmp/expect.err.
expect_error() {
    local name=$1 want=$2 frag=$3
    shift 3
    "$@" > "$tmp/expect.out" 2> "$tmp/expect.err"
    local rc=$?
    if [ "$rc" -eq "$want" ] && [ "$(wc -l < "$tmp/expect.err")" -eq 1 ] &&
       grep -qF -- "$frag" "$tmp/expect.err" &&
       { [ "${ZK_EXPECT_QUIET:-0}" != 1 ] || [ ! -s "$tmp/expect.out" ]; }; then
        ok "$name"
    else
        no "$name (exit $rc, stderr: $(head -c 300 "$tmp/expect.err"))"
    fi
}

# With ZK_VALGRIND=DIR set, $ZK (the zk the sourcing check set) runs under
# valgrind memcheck, errors and definite leaks fatal (exit 99, a status zk
# never uses), one report per process in DIR/zk.PID.log; tests/run-tests.sh
# counts every non-empty report as a failure of the check. The wrapper is a
# script, so "$ZK", ip netns exec and timeout all run it unchanged.
# ZK_BIN stays the binary itself, for a check that runs its own valgrind.
ZK_BIN=${ZK:-}
if [ -n "${ZK_VALGRIND:-}" ] && [ -n "${ZK:-}" ]; then
    mkdir -p "$ZK_VALGRIND"
    zk__vg=$(realpath "$ZK_VALGRIND")
    zk__wrap=$zk__vg/zk-$$
    printf '#!/bin/sh\nexec valgrind --quiet --error-exitcode=99 --leak-check=full \\\n  --errors-for-leak-kinds=definite --suppressions=%s \\\n  --log-file=%s/zk.%%p.log %s "$@"\n' \
        "$(realpath tests/valgrind.supp)" "$zk__vg" "$(realpath "$ZK")" > "$zk__wrap"
    chmod +x "$zk__wrap"
    ZK=$zk__wrap
fi

# wait_line PATTERN SECS FILE: until a line of FILE matches (grep -E); 1
# after SECS seconds without one
wait_line() {
    local end=$((SECONDS + $2))
    while [ "$SECONDS" -le "$end" ]; do grep -qE -- "$1" "$3" 2>/dev/null && return 0; sleep 0.1; done
    return 1
}

# zk_notify_listen SOCK LOG SECS: systemd's side for the service checks: a
# unix datagram socket of the check's own at SOCK (for NOTIFY_SOCKET), each
# notification one line "TIME MESSAGE" of LOG (newlines as |), for at most
# SECS seconds; its pid joins the caller's pids (killed by the cleanup)
zk_notify_listen() {
    python3 - "$1" "$2" "$3" <<'PY' &
import socket, sys, time
path, out, life = sys.argv[1], sys.argv[2], float(sys.argv[3])
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(path)
end = time.time() + life
with open(out, "a", buffering=1) as f:
    while time.time() < end:
        s.settimeout(max(0.01, end - time.time()))
        try:
            d = s.recv(4096)
        except socket.timeout:
            break
        f.write("%.3f %s\n" % (time.time(), d.decode(errors="replace").replace("\n", "|")))
PY
    pids+=($!)
    disown $! # no job notice when the cleanup kills it
    for _ in $(seq 50); do [ -S "$1" ] && break; sleep 0.1; done
    : >> "$2"
}

# zk_slow_request FILE: a request that runs until its 3 s time limit (16
# groups of 15 poses, long entry lines: about 0.5 ms per evaluation, far
# from converging; its start is the nominal FK at q = 0), for the checks
# of what goes on during a long request.
zk_slow_request() {
    python3 - "$1" <<'PY'
import json, sys
s = 0.7071067811865476
poses = [[2.14, 0, 2.556, 0, s, 0, s]]
for g in range(16):
    poses += [[1.3, -1.0, 1.9, 0, s, -s, 0] if g % 2 == 0 else [1.0, 1.65, 0.8, 0, s, s, 0]] * 15
json.dump({"poses": poses, "group_sizes": [15] * 16, "lin_interpolation": [True] * 16,
           "joint_state_seed": [0] * 6, "max_feval": 100000, "interpolation_points": 32,
           "time_limit_s": 3.0, "extaxis_bounds": [-1, 1]}, open(sys.argv[1], "w"))
PY
}
