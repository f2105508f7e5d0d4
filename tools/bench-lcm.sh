#!/usr/bin/env bash
# tools/bench-lcm.sh BUILD - `make bench`'s LCM part, inside a private
# network namespace (ttl=0, own lo; deleted afterwards): round-trip latency
# of a brick-cycle request at 50 evaluations through zkd (p50, p99 over
# 2000 sequential requests), and sustained throughput with 4 concurrent
# clients x 1000 requests, every one answered. Needs root (ip netns).
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk"); ZKD=$(realpath "$B/bin/zkd")
URL="udpm://239.255.76.67:7667?ttl=0"
NS=zk-bench-$$
tmp=$(mktemp -d)
if [ "$(id -u)" -ne 0 ]; then echo "LCM round trip: skipped (needs root for ip netns)"; exit 0; fi
cleanup() { ip netns pids "$NS" 2>/dev/null | xargs -r kill -9 2>/dev/null; ip netns del "$NS" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
ip netns add "$NS" && ip netns exec "$NS" ip link set lo up && ip netns exec "$NS" ip link set lo multicast on \
    && ip netns exec "$NS" ip route add 224.0.0.0/4 dev lo || exit 1
s=0.7071067811865476
cat > "$tmp/req.json" <<JSON
{"poses": [[2.14, 0, 2.556, 0, $s, 0, $s],
  [0.7, -1.0, 1.9, 0, $s, -$s, 0], [0.95, -1.15, 1.45, 0, $s, -$s, 0], [1.3, -1.0, 1.9, 0, $s, -$s, 0],
  [2.2, -0.4, 1.35, 0, 1, 0, 0], [2.2, 0.4, 1.35, 0, 1, 0, 0], [2.2, -0.4, 1.35, 0, 1, 0, 0],
  [2.2, 0.4, 1.35, 0, 1, 0, 0], [1.6, 1.0, 1.8, 0, $s, $s, 0],
  [-1.4, 1.65, 0.5, 0, $s, $s, 0], [-1.75, 2.0, 0.3, 0, $s, $s, 0], [-1.75, 1.65, 0.3, 0, $s, $s, 0]],
 "group_sizes": [3, 5, 3], "lin_interpolation": [false, true, true], "start_extaxis": 0.0,
 "joint_state_seed": [0, 0, 0, 0, 0, 0], "max_feval": 50, "extaxis_bounds": [-1.0, 1.0]}
JSON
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
wait "${cl[@]}"
t1=$(date +%s.%N)
n=0; for c in 1 2 3 4; do grep -q "1000 responses" "$tmp/c$c" && n=$((n + 1000)); done
awk -v n="$n" -v a="$t0" -v b="$t1" 'BEGIN { printf "  4 concurrent clients: %d of 4000 answered in %.2f s: %.0f requests/s with zero loss (target >= 500)\n", n, b - a, n / (b - a) }'
kill -TERM "$zpid"; wait "$zpid" 2>/dev/null
