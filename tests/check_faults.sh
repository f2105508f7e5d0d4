#!/usr/bin/env bash
# tests/check_faults.sh BUILD - zkd when the controller PC misbehaves (SPEC
# 7), in private network namespaces made here and deleted afterwards
# (tools/scripts/netns.sh; ttl=0): a late network (zkd started before the
# multicast route exists waits, retrying with its backoff, tells systemd so,
# and answers once the route is added; SIGTERM while it waits exits 0), a
# malformed URL (from --lcm-url or LCM_DEFAULT_URL) is a bad option (exit 2
# naming it, at once), the URL in use is logged whatever it came from, and
# a flood of 1 MiB packets during a long request (VmHWM bounded, the valid
# requests among them answered, one after it answered). Every wait is
# bounded.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
ZKD=$(realpath "$B/bin/zkd")
PY=$B/venv/bin/python
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
zk_netns_check faults "zk-late-$$"
. tests/checklib.sh

if [ "$(id -u)" -ne 0 ]; then no "the LCM tests need root for a private network namespace"; exit 1; fi
zk_netns_up "$NS" || { no "a private network namespace with a multicast lo"; exit 1; }
in_ns() { ip netns exec "$NS" "$@"; }
cp tests/data/brick_cycle.json "$tmp/req.json"

# --- malformed URLs: exit 2 at once, one line naming the URL's fault (run
# in the namespace all the same: a check that let one through must not
# reach the host's network)
bad_url() { # NAME FRAGMENT URL [ENV...]
    local name=$1 frag=$2 url=$3
    shift 3
    expect_error "$name" 2 "$frag" in_ns timeout 5 env "$@" "$ZKD" --lcm-url "$url"
}
bad_url "zkd: a port beyond 65535 is a bad option" "port '99999' is not 1-65535" 'udpm://239.255.76.67:99999?ttl=0'
bad_url "zkd: a unicast address is a bad option" "1.2.3.4 is not a multicast address" 'udpm://1.2.3.4:7667?ttl=0'
bad_url "zkd: an unknown provider is a bad option" "unknown provider 'udp'" 'udp://239.255.76.67:7667'
bad_url "zkd: a misspelt URL option is a bad option" "unknown option 'tll'" 'udpm://239.255.76.67:7667?tll=0'
bad_url "zkd: a ttl that is not a number is a bad option" "ttl 'x' is not 0-255" 'udpm://239.255.76.67:7667?ttl=x'
bad_url "zkd: no :// is a bad option" "not PROVIDER://NETWORK" '239.255.76.67:7667'
# (LCM says why on its own line first)
in_ns timeout 5 "$ZKD" --lcm-url "file://$tmp/none/x.log?mode=r" > /dev/null 2> "$tmp/file.err"; rc=$?
[ "$rc" -eq 2 ] && grep -qxF "zkd: cannot open LCM at 'file://$tmp/none/x.log?mode=r'" "$tmp/file.err" \
    && ok "zkd: an LCM log file that does not open is a bad option (exit 2, not waited for)" \
    || no "zkd with an unopenable file:// URL: exit $rc, $(head -c 300 "$tmp/file.err")"
expect_error "zkd: a malformed LCM_DEFAULT_URL is a bad option, naming the variable" 2 \
    "LCM_DEFAULT_URL: LCM URL 'udpm://239.255.76.67:7667?ttl=one'" \
    in_ns timeout 5 env LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=one' "$ZKD"

# --- the URL in use is logged, from LCM_DEFAULT_URL as from --lcm-url
url_logged() { # NAME FROM ARGS...: zkd started with ARGS logs the URL and FROM
    local name=$1 from=$2 p
    shift 2
    ip netns exec "$NS" "$@" > /dev/null 2> "$tmp/url.log" &
    p=$!
    pids+=("$p")
    # 20 s: a loaded machine (the bound only matters when it fails)
    wait_line "serving ZK_OPTIMIZE_REQUEST on " 20 "$tmp/url.log"
    grep -qF "serving ZK_OPTIMIZE_REQUEST on $URL ($from; model" "$tmp/url.log" \
        && ok "$name" || no "$name: $(grep serving "$tmp/url.log" || tail -5 "$tmp/url.log")"
    kill -TERM "$p"; zk_wait_bounded "$p" 10 "zkd after SIGTERM"
}
url_logged "zkd logs the URL in use when it comes from LCM_DEFAULT_URL" LCM_DEFAULT_URL \
    env LCM_DEFAULT_URL="$URL" "$ZKD"
url_logged "zkd logs the URL in use (and that it came from --lcm-url)" --lcm-url "$ZKD" --lcm-url "$URL"

# --- a late network: a namespace whose lo is up without the multicast route
LATE=zk-late-$$
ip netns add "$LATE" && ip netns exec "$LATE" ip link set lo up && ip netns exec "$LATE" ip link set lo multicast on \
    || { no "a second namespace"; exit 1; }
SOCK=$tmp/notify.sock
zk_notify_listen "$SOCK" "$tmp/notify.log" 60
ip netns exec "$LATE" env NOTIFY_SOCKET="$SOCK" "$ZKD" --lcm-url "$URL" > /dev/null 2> "$tmp/late.log" &
LP=$!
pids+=("$LP")
wait_line "try 3" 10 "$tmp/late.log"
kill -0 "$LP" 2>/dev/null && ok "zkd started before the multicast route: still running after 3 tries" \
    || no "zkd without a route exited: $(tail -3 "$tmp/late.log")"
grep -qF "cannot open LCM at $URL (try 1: no route to the group yet?); trying again in 0.5 s" "$tmp/late.log" &&
    grep -qF "(try 2: no route to the group yet?); trying again in 1.0 s" "$tmp/late.log" &&
    grep -qF "(try 3: no route to the group yet?); trying again in 2.0 s" "$tmp/late.log" \
    && ok "zkd logs one line per try, the backoff doubling (0.5, 1, 2 s)" || no "retry lines: $(grep -v '^connect\|^ ' "$tmp/late.log" | tail -4)"
# LCM's routing advice (a dozen lines) on the first try only: then one line a try
n1=$(grep -c 'LCM requires a valid multicast route' "$tmp/late.log")
tries=$(grep -c 'no route to the group yet' "$tmp/late.log")
other=$(awk '/trying again in 2.0 s/ { on = 1; next } on' "$tmp/late.log" | grep -vc 'no route to the group yet\|opened on try\|serving ')
[ "$n1" -eq 1 ] && [ "$tries" -ge 3 ] && [ "$other" -eq 0 ] \
    && ok "the journal: LCM's routing advice once, then one line per try ($tries tries)" \
    || no "log lines per try: LCM's advice $n1 times, $other other lines after try 3: $(tail -5 "$tmp/late.log")"
grep -q "EXTEND_TIMEOUT_USEC=.*|STATUS=waiting for the network: cannot open LCM at $URL (try 1)" "$tmp/notify.log" &&
    ! grep -q "READY=1" "$tmp/notify.log" \
    && ok "while it waits: EXTEND_TIMEOUT_USEC and STATUS= to systemd, no READY=1" || no "notifications while waiting: $(head -3 "$tmp/notify.log")"
ip netns exec "$LATE" ip route add 224.0.0.0/4 dev lo
if wait_line "READY=1" 20 "$tmp/notify.log"; then ok "the route added: READY=1 within the backoff"; else no "no READY=1 after the route came"; fi
ip netns exec "$LATE" timeout 30 "$ZK" send --lcm-url "$URL" "$tmp/req.json" > "$tmp/late.json"; rc=$?
[ "$rc" -eq 0 ] && grep -q '"status":"converged"\|"status":"budget"' "$tmp/late.json" \
    && ok "zkd started before the route answers a request once it is there" || no "late zkd: rc $rc $(head -c 200 "$tmp/late.json")"
grep -qE "LCM at .* opened on try [0-9]+" "$tmp/late.log" && ok "zkd logs the try that opened LCM" || no "no 'opened on try' line"
kill -TERM "$LP"; zk_wait_bounded "$LP" 10 "zkd after SIGTERM"; rc=$?
[ "$rc" -eq 0 ] && ok "zkd exits 0 on SIGTERM after a late start" || no "late zkd exit $rc"
# SIGTERM while it waits: exit 0 at once
ip netns exec "$LATE" ip route del 224.0.0.0/4 dev lo
ip netns exec "$LATE" "$ZKD" --lcm-url "$URL" > /dev/null 2> "$tmp/late2.log" &
LP=$!
pids+=("$LP")
wait_line "try 2" 10 "$tmp/late2.log"
t0=$SECONDS
kill -TERM "$LP"; zk_wait_bounded "$LP" 10 "zkd after SIGTERM while waiting"; rc=$?
[ "$rc" -eq 0 ] && [ $((SECONDS - t0)) -le 3 ] && grep -q "stopping (SIGTERM)" "$tmp/late2.log" \
    && ok "SIGTERM while waiting for the network: exit 0 at once" || no "SIGTERM while waiting: exit $rc after $((SECONDS - t0)) s"

# --- a flood: 241 random 1 MiB packets during a 6 s request. zkd's socket
# gets a 4 MiB receive buffer (LCM's recv_buf_size; the kernel's default
# drops most fragments of a 1 MiB message), so nearly every packet reaches
# it: before the receive thread and its bounded queue, VmHWM went from 5 MB
# to 247 MB here
ip netns exec "$NS" "$ZKD" --lcm-url "$URL&recv_buf_size=4194304" > /dev/null 2> "$tmp/flood.log" &
FP=$!
pids+=("$FP")
wait_line "serving ZK_OPTIMIZE_REQUEST" 10 "$tmp/flood.log"
[ "$(tr "\0" " " < /proc/$FP/cmdline | cut -d" " -f1)" = "$ZKD" ] || no "the flood check reads the wrong process"
in_ns timeout 120 "$PY" tests/lcm_tool.py flood "$URL" "$FP" 241 1048576 6 24 > "$tmp/flood.out" 2>&1
cat "$tmp/flood.out" | grep -v '^flood-figure'
grep -q '^flood-figure' "$tmp/flood.out" || no "the flood did not run: $(tail -3 "$tmp/flood.out")"
kill -0 "$FP" 2>/dev/null && ok "zkd survived the flood" || no "zkd died in the flood"
lines=$(grep -c 'undecodable packet' "$tmp/flood.log")
# zkd logs at most 10 such lines a second: over the flood's own seconds
# (6 on a quiet machine, more on a loaded one)
secs=$(sed -n 's/^flood-figure:.* seconds=\([0-9]*\).*/\1/p' "$tmp/flood.out")
bound=$((10 * (${secs:-6} + 1)))
[ "$lines" -le "$bound" ] && ok "the flood's log: $lines undecodable lines in ${secs:-?} s (at most 10 a second)" \
    || no "flood log: $lines lines in ${secs:-?} s (bound $bound)"
kill -TERM "$FP"; zk_wait_bounded "$FP" 10 "zkd after the flood"

[ "$fails" -eq 0 ]
