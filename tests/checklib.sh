# tests/checklib.sh - sourced by the shell checks: the PASS:/FAIL: lines that
# tests/run-tests.sh counts, and the bad-input rule of SPEC 6.3 (an exit
# status and one line on stderr naming the problem).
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
