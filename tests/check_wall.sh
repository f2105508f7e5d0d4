#!/usr/bin/env bash
# tests/check_wall.sh BUILD - the wall study end to end: in-process against
# through zkd over LCM (a private network namespace made here), number for
# number (the section-8 study and a job with obstacles); every optimized
# cycle feasible, inside its intervals, within the budget; the written
# requests replay through zk optimize; the sweep and the plots; bad
# options.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk"); ZKD=$(realpath "$B/bin/zkd")
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
NS=zk-wall-$$
tmp=$(mktemp -d)
. tests/checklib.sh
cleanup() { zk_netns_down "$NS"; rm -rf "$tmp"; }
trap cleanup EXIT

"$ZK" wall --json "$tmp/in.json" --out "$tmp/out" --write-requests "$tmp/req" --slice 37 0 2 --step 0.1 \
    --progress 37 > "$tmp/in.txt" 2>/dev/null || no "zk wall in-process"
grep -q '^wall ' "$tmp/in.txt" && [ "$(grep -c '^[0-9]' "$tmp/in.txt")" -eq 10 ] \
    && ok "summary: 10 rows and the wall" || no "summary: $(head -3 "$tmp/in.txt")"

python3 - "$tmp/in.json" <<'PY' && ok "80 cycles: feasible, inside their intervals, fevals <= 50, better than the baseline in sum" || no "study checks"
import json, sys
d = json.load(open(sys.argv[1]))
c = d["cycles"]
assert len(c) == 80, len(c)
for x in c:
    assert x["infeasible"] == 0, x["cycle"]
    assert x["fevals"] <= 50
    for t, (lo, hi) in zip(x["t_optimized"], x["intervals"]):
        assert lo <= t <= hi, (x["cycle"], t, lo, hi)
t = d["total"]
assert t["loss_optimized"] < 0.85 * t["loss_baseline"], t
assert t["time_optimized"] < t["time_baseline"], t
PY

n=$(ls "$tmp/req" | wc -l)
[ "$n" -eq 80 ] && ok "--write-requests: 80 request files" || no "--write-requests wrote $n"
# the written cycle 37 replays to the study's answer
python3 - "$tmp/in.json" <("$ZK" optimize "$tmp/req/cycle_37.json") <<'PY' && ok "a written request replays through zk optimize to the same t" || no "replay of cycle 37"
import json, sys
study = json.load(open(sys.argv[1]))["cycles"][36]["t_optimized"]
resp = json.load(open(sys.argv[2]))["solutions"]
assert study == resp, (study, resp)
PY

for f in cycles.csv path.csv slice.csv progress.csv; do [ -s "$tmp/out/$f" ] || no "missing $f"; done
[ "$(wc -l < "$tmp/out/progress.csv")" -eq 51 ] && ok "--progress: 50 evaluations traced" || no "progress.csv"
if tools/wall/wall-plots.sh "$tmp/out" > "$tmp/plots.txt" 2>&1 && [ "$(grep -c png "$tmp/plots.txt")" -eq 5 ]; then
    ok "the five plots are drawn"
else
    no "plots: $(cat "$tmp/plots.txt")"
fi

out=$("$ZK" wall --rows 5-5 --sweep-time-weight 1,5 2>/dev/null)
[ "$(echo "$out" | grep -c '^[15] ')" -eq 2 ] && ok "--sweep-time-weight: one row per weight" || no "sweep: $out"

# through zkd over LCM: the same study, number for number
if [ "$(id -u)" -eq 0 ] && zk_netns_up "$NS"; then
    ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --log-level warn 2>/dev/null &
    zpid=$!
    sleep 0.3
    ip netns exec "$NS" timeout 120 "$ZK" wall --lcm-url "$URL" --json "$tmp/lcm.json" > /dev/null 2>&1 \
        || no "zk wall --lcm-url"
    python3 - "$tmp/in.json" "$tmp/lcm.json" <<'PY' && ok "the study through zkd equals the in-process one number for number" || no "LCM study differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
a["total"].pop("optimizer_s"); b["total"].pop("optimizer_s")
assert a == b
PY
    # a job with openings, three pallets and its obstacles, through zkd
    "$ZK" wall --job jobs/door_window.json --json "$tmp/dw_in.json" > /dev/null 2>&1 || no "zk wall --job in-process"
    ip netns exec "$NS" timeout 120 "$ZK" wall --job jobs/door_window.json --lcm-url "$URL" --json "$tmp/dw_lcm.json" \
        > /dev/null 2>&1 || no "zk wall --job --lcm-url"
    python3 - "$tmp/dw_in.json" "$tmp/dw_lcm.json" <<'PY' && ok "a job with obstacles through zkd equals the in-process one" || no "LCM job study differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
a["total"].pop("optimizer_s"); b["total"].pop("optimizer_s")
assert len(a["cycles"]) == 37 and a == b
PY
    # a sweep through zkd: every run needs fresh request ids (zkd caches by id)
    a=$(ip netns exec "$NS" timeout 60 "$ZK" wall --lcm "$URL" --rows 5-5 --sweep-time-weight 1,5 2>/dev/null)
    b=$("$ZK" wall --rows 5-5 --sweep-time-weight 1,5 2>/dev/null)
    [ -n "$a" ] && [ "$a" = "$b" ] && ok "a sweep through zkd equals the in-process sweep" || no "LCM sweep: $a"
    kill -TERM "$zpid"; zk_wait_bounded "$zpid" 10 "zkd on SIGTERM" || no "zkd did not stop cleanly"
else
    no "the LCM study needs root and a network namespace"
fi

bad() { expect_error "bad option: $*" 2 "" "$ZK" wall "$@"; }
bad --rows 0-3
bad --weights 1,2
bad --slice 99,0,1 --out "$tmp/out"
bad --max-feval 0
