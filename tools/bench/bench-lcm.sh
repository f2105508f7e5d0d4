#!/usr/bin/env bash
# tools/bench/bench-lcm.sh BUILD - `make bench`'s LCM part, inside a private
# network namespace (ttl=0, own lo; deleted afterwards): round-trip latency
# of a brick-cycle request at 50 evaluations through zkd (p50, p99 over
# 2000 sequential requests), and sustained throughput with 4 concurrent
# clients x 1000 requests, every one answered; zkd's memory after the load
# (VmRSS and its peak VmHWM from /proc); the flood figure (241 random 1 MiB
# packets during a 6 s request, as tests/check_faults.sh: VmHWM before and
# after against the bound of reference section 7). Needs root (ip netns). Every step
# is bounded in time (timeout, zk_wait_bounded).
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk"); ZKD=$(realpath "$B/bin/zkd")
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
NS=zk-bench-$$
tmp=$(mktemp -d)
if [ "$(id -u)" -ne 0 ]; then echo "LCM round trip: skipped (needs root for ip netns)"; exit 0; fi
cleanup() { zk_netns_down "$NS"; rm -rf "$tmp"; }
trap cleanup EXIT
zk_netns_up "$NS" || exit 1
cp tests/data/brick_cycle.json "$tmp/req.json" # the wall's first cycle
ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --log-level warn 2>/dev/null &
zpid=$!
sleep 0.5
zsend() { ip netns exec "$NS" timeout 120 "$ZK" send --lcm-url "$URL" "$tmp/req.json" --timeout 10 "$@"; }
echo "LCM round trip through zkd (private namespace, brick-cycle request at 50 evaluations)"
lat=$(zsend --repeat 2000 --stats --id 1 | tail -1)
echo "  sequential, 2000 requests: $lat   (targets p50 <= 2 ms, p99 <= 10 ms)"
t0=$(date +%s.%N)
cl=()
for c in 1 2 3 4; do zsend --repeat 1000 --id $((c * 1000000)) > "$tmp/c$c" 2>&1 & cl+=($!); done
for c in 1 2 3 4; do zk_wait_bounded "${cl[$((c - 1))]}" 150 "load client $c"; done
t1=$(date +%s.%N)
n=0; for c in 1 2 3 4; do grep -q "1000 responses" "$tmp/c$c" && n=$((n + 1000)); done
awk -v n="$n" -v a="$t0" -v b="$t1" 'BEGIN { printf "  4 concurrent clients: %d of 4000 answered in %.2f s: %.0f requests/s with zero loss (target >= 500)\n", n, b - a, n / (b - a) }'
# what the README's memory figure is: resident now, and the peak
awk '/^VmRSS|^VmHWM/ { v[$1] = $2 } END { printf "  zkd memory after the load: VmRSS %.1f MiB, VmHWM (peak) %.1f MiB\n", v["VmRSS:"] / 1024, v["VmHWM:"] / 1024 }' \
    "/proc/$zpid/status"
kill -TERM "$zpid"; zk_wait_bounded "$zpid" 10 "zkd on SIGTERM"
# the flood: zkd's socket with a 4 MiB receive buffer, so nearly every
# fragment arrives (the kernel's default drops most of a 1 MiB message)
ip netns exec "$NS" "$ZKD" --lcm-url "$URL&recv_buf_size=4194304" --log-level error 2>/dev/null &
zpid=$!
sleep 0.5
ip netns exec "$NS" timeout 120 "$B/venv/bin/python" tests/lcm_tool.py flood "$URL" "$zpid" 241 1048576 6 24 \
    > "$tmp/flood" 2>/dev/null
sed -n 's/^flood-figure: packets=\([0-9]*\) size=\([0-9]*\) undecodable=\([0-9]*\) hwm_before_mib=\([0-9.]*\) hwm_after_mib=\([0-9.]*\) seconds=\([0-9]*\)$/  flood during a 6 s request: \1 packets of \2 bytes in \6 s, \3 reached zkd (dropped, undecodable): VmHWM \4 -> \5 MiB (bound 24 MiB)/p' "$tmp/flood"
grep -q '^flood-figure' "$tmp/flood" || echo "  flood: did not run ($(grep FAIL "$tmp/flood" | head -2))"
kill -TERM "$zpid"; zk_wait_bounded "$zpid" 10 "zkd on SIGTERM"
