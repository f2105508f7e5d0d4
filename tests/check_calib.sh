#!/usr/bin/env bash
# tests/check_calib.sh BUILD - the calibration commands end to end (SPEC 9):
# zk genposes -> zk simulate-measurements (10 % outliers, 0.3 mm sag) ->
# zk calibrate with --report; the report's shape and figures; the model
# file in zk, zk optimize and zkd (over LCM in a private network namespace,
# as in check_lcm.sh); bad input answered with one line naming the place.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
ZKD=$(realpath "$B/bin/zkd")
SETUP=tests/data/calib_setup.json
tmp=$(mktemp -d)
NS=zk-cal-$$
pids=()
. tests/checklib.sh
cleanup() {
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
    [ -n "${NSUP:-}" ] && zk_netns_down "$NS"
    rm -rf "$tmp"
}
trap cleanup EXIT
bad() { expect_error "$1" 2 "$2" "${@:3}"; } # name, fragment, command...

# ---- genposes ---------------------------------------------------------------
if "$ZK" genposes --setup "$SETUP" --out "$tmp/poses.csv" 2> "$tmp/summary"; then
    n=$(($(grep -vc '^#' "$tmp/poses.csv") - 1))
    kept=$(awk '$1 == "total" {print $3}' "$tmp/summary")
    if [ "$n" -gt 400 ] && [ "$n" -eq "$kept" ] && grep -q '^grid_0 ' "$tmp/summary"; then
        ok "genposes: $n poses, the summary agrees"
    else
        no "genposes: $n poses, summary says '$kept'"
    fi
else
    no "genposes ran"
fi
"$ZK" genposes --setup "$SETUP" --explain > /dev/null 2> "$tmp/explain"
if grep -q ': self: ' "$tmp/explain" && grep -q ': cage: .*cage box' "$tmp/explain" &&
   grep -q ': facing: reflector' "$tmp/explain"; then
    ok "genposes --explain names each drop's culprit"
else
    no "genposes --explain"
fi

# ---- simulate and calibrate ------------------------------------------------------
"$ZK" simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --seed 5 --outliers 0.1 \
    --deflection 0.0003 --out "$tmp/meas.csv" --truth "$tmp/truth.json" \
    --truth-model "$tmp/truth.model" || no "simulate-measurements ran"
"$ZK" calibrate "$tmp/meas.csv" --setup "$SETUP" --out "$tmp/cal.model" \
    --report "$tmp/report.json" > "$tmp/table" 2> "$tmp/progress"
rc=$?
[ $rc -eq 0 ] && ok "calibrate ran" || no "calibrate exit $rc: $(tail -2 "$tmp/progress")"
if grep -q '^zk calibrate: stage 1 iter   1 ' "$tmp/progress" &&
   grep -q '^zk calibrate: stage 2 iter ' "$tmp/progress"; then
    ok "a progress line per iteration on stderr"
else
    no "progress lines"
fi
if grep -q '^val after  (stage 2)' "$tmp/table" && grep -q '^joint2.beta ' "$tmp/table"; then
    ok "the error and parameter tables on stdout"
else
    no "tables"
fi
if python3 - "$tmp/report.json" "$tmp/truth.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = json.load(open(sys.argv[2]))
assert set(r) >= {"kept", "dropped", "splits", "parameters", "unidentifiable"}, r.keys()
nout = len(t["outliers"])
assert r["dropped"]["missing"] + r["dropped"]["distance"] == nout, (r["dropped"], nout)
for s in ("cal", "val"):
    for w in ("before", "after"):
        assert set(r["splits"][s][w]) >= {"mean", "max", "s34"}
v = r["splits"]["val"]
assert v["before"]["mean"] > 1.5e-3 and v["after"]["mean"] < 0.2e-3, v
names = [p["name"] for p in r["parameters"]]
assert "joint2.beta" in names and "tracker.tx" in names and len(names) == len(set(names))
for p in r["parameters"]:
    assert set(p) >= {"name", "value", "sigma", "identifiable"}
assert r["unidentifiable"] == [] and r["converged"] == [True, True]
PY
then ok "the --report JSON: shape, every outlier dropped, val mean under 0.2 mm"; else no "report JSON"; fi

# warnings a commissioner must see: a tracker far from where the setup says,
# a stage cut short by max_iterations
python3 - "$SETUP" "$tmp/far.json" "$tmp/short.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
json.dump(dict(d, tracker_position_world_approx=[1.2, -2.0, 1.4]), open(sys.argv[2], "w"))
json.dump(dict(d, max_iterations=2), open(sys.argv[3], "w"))
PY
"$ZK" calibrate "$tmp/meas.csv" --setup "$tmp/far.json" --out /dev/null --quiet > /dev/null 2> "$tmp/w1"
"$ZK" calibrate "$tmp/meas.csv" --setup "$tmp/short.json" --out /dev/null --quiet > /dev/null 2> "$tmp/w2"
if grep -q 'warning: the fit puts the tracker at .* 3.0. m from tracker_position_world_approx' "$tmp/w1" &&
   grep -q 'warning: stage 2 stopped at max_iterations (2)' "$tmp/w2" &&
   ! grep -q warning "$tmp/progress"; then
    ok "warnings: tracker far from its approximate position, a stage cut short (none otherwise)"
else
    no "warnings: $(cat "$tmp/w1" "$tmp/w2" | head -3)"
fi

# ---- the calibrated model in the tools ----------------------------------------
q="0.2 0.3 0.1 -0.2 0.4 0.5 -0.3"
if "$ZK" model --model "$tmp/cal.model" > "$tmp/again.model" &&
   [ "$("$ZK" fk $q --model "$tmp/again.model")" = "$("$ZK" fk $q --model "$tmp/cal.model")" ] &&
   [ "$("$ZK" fk $q --model "$tmp/cal.model")" != "$("$ZK" fk $q)" ]; then
    ok "the model file loads, re-emits exactly and differs from nominal"
else
    no "model file"
fi
# IK on the calibrated model (Newton) reproduces FK to 1e-9
pose=$("$ZK" fk $q --model "$tmp/cal.model")
sol=$("$ZK" ik $pose 0.2 --model "$tmp/cal.model" | head -1)
if python3 - "$q" "$sol" <<'PY'
import sys
q = [float(x) for x in sys.argv[1].split()][1:]
s = [float(x) for x in sys.argv[2].split()]
assert max(abs(a - b) for a, b in zip(q, s)) < 1e-9, (q, s)
PY
then ok "zk ik on the calibrated model returns the configuration to 1e-9"; else no "ik on the calibrated model: $sol"; fi
# a request whose start pose is the calibrated robot's pose at q = 0
start=$("$ZK" fk 0 0 0 0 0 0 0 --model "$tmp/cal.model")
python3 - "$start" tests/data/brick_cycle.json "$tmp/req.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[2]))
r["poses"][0] = [float(x) for x in sys.argv[1].split()]
json.dump(r, open(sys.argv[3], "w"))
PY
"$ZK" optimize "$tmp/req.json" --model "$tmp/cal.model" > "$tmp/resp.json"
rc=$?
last=$(python3 -c 'import json,sys; print(*json.load(open(sys.argv[1]))["joint_path"][-1])' "$tmp/resp.json" 2>/dev/null)
want=$(python3 -c 'import json,sys; print(*json.load(open(sys.argv[1]))["poses"][-1])' "$tmp/req.json")
got=$("$ZK" fk $last --model "$tmp/cal.model" 2>/dev/null)
if [ $rc -eq 0 ] && python3 - "$got" "$want" <<'PY'
import sys
g = [float(x) for x in sys.argv[1].split()]; w = [float(x) for x in sys.argv[2].split()]
d = max(abs(a - b) for a, b in zip(g[:3], w[:3]))
# the same rotation: q or -q
e = min(max(abs(a - b) for a, b in zip(g[3:], w[3:])), max(abs(a + b) for a, b in zip(g[3:], w[3:])))
assert d < 1e-9 and e < 1e-9, (d, e)
PY
then ok "zk optimize --model: the path's last point reaches the last pose to 1e-9"; else no "optimize on the calibrated model (exit $rc)"; fi

# zkd on the calibrated model answers the same path
if [ "$(id -u)" -eq 0 ]; then
    . tools/scripts/netns.sh
    if zk_netns_up "$NS"; then
        NSUP=1
        ip netns exec "$NS" "$ZKD" --lcm-url "$ZK_LCM_URL" --model "$tmp/cal.model" \
            > /dev/null 2> "$tmp/zkd.log" &
        zpid=$!
        pids+=("$zpid")
        sleep 0.5
        ip netns exec "$NS" timeout 30 "$ZK" send "$tmp/req.json" --lcm-url "$ZK_LCM_URL" \
            --model "$tmp/cal.model" --timeout 20 --retries 5 > "$tmp/lcm.json"
        if python3 - "$tmp/resp.json" "$tmp/lcm.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
assert a["joint_path"] == b["joint_path"] and a["solutions"] == b["solutions"], "differ"
PY
        then ok "zkd --model: the same joint path over LCM"; else no "zkd on the calibrated model"; fi
        kill -TERM "$zpid"; zk_wait_bounded "$zpid" 10 "zkd --model on SIGTERM" || no "zkd --model did not stop cleanly"
    else
        no "a private network namespace"
    fi
else
    no "zkd check needs root for a private network namespace"
fi

# ---- bad input ---------------------------------------------------------------
head -5 "$tmp/meas.csv" > "$tmp/bad.csv"
echo "grid_0,0,0,0,zero,0,0,0,,,,,,,,,,cal" >> "$tmp/bad.csv"
bad "malformed CSV names the line" "line 6: field 'q3'" \
    "$ZK" calibrate "$tmp/bad.csv" --setup "$SETUP" --out "$tmp/x.model"
printf 'set,q0\n' > "$tmp/bad2.csv"
bad "a wrong header" "line 1: header" "$ZK" calibrate "$tmp/bad2.csv" --setup "$SETUP"
bad "no setup" "--setup SETUP.json is required" "$ZK" calibrate "$tmp/meas.csv"
echo '{"reflectors_nominal_tool0": [[0,0,0]]}' > "$tmp/bad.json"
bad "a bad setup names the key" "reflectors_nominal_tool0" \
    "$ZK" calibrate "$tmp/meas.csv" --setup "$tmp/bad.json"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); del d["sets"]; json.dump(d, open(sys.argv[2], "w"))' \
    "$SETUP" "$tmp/nosets.json"
bad "genposes without sets" "sets: none defined" "$ZK" genposes --setup "$tmp/nosets.json"
bad "simulate: a bad option" "--outliers" \
    "$ZK" simulate-measurements "$tmp/poses.csv" --setup "$SETUP" --outliers 2
# joints far beyond the limits (were NaN estimates "converged" and a
# nominal model written as calibrated): refused naming the line and field
awk -F, 'BEGIN { OFS = "," } !/^#/ && ++n == 3 { $2 = "1e308" } { print }' "$tmp/meas.csv" > "$tmp/j308.csv"
line=$(awk '!/^#/ && ++n == 3 { print NR }' "$tmp/meas.csv")
bad "joints 1e308 refused" "line $line: field 'q0': 1e+308 is beyond the joint limits" \
    "$ZK" calibrate "$tmp/j308.csv" --setup "$SETUP" --out "$tmp/x.model"
awk -F, 'BEGIN { OFS = "," } !/^#/ && ++n == 3 { $5 = "1e10" } { print }' "$tmp/meas.csv" > "$tmp/j10.csv"
bad "joints 1e10 refused" "line $line: field 'q3': 1e+10 is beyond the joint limits" \
    "$ZK" calibrate "$tmp/j10.csv" --setup "$SETUP" --out "$tmp/x.model"
bad "simulate: joints 1e308 refused" "line $line: field 'q0'" \
    "$ZK" simulate-measurements "$tmp/j308.csv" --setup "$SETUP" --out "$tmp/x.csv"
# out of memory while reading (was: an unset message buffer read and
# printed): under valgrind with the address space capped, a 40 MB file
if command -v valgrind > /dev/null; then
    head -c 40000000 /dev/zero | tr '\0' '#' > "$tmp/big.csv"
    bad "out of memory reading a file: a defined message" "big.csv: out of memory" \
        bash -c 'ulimit -v 180000; exec valgrind -q --error-exitcode=9 "$@"' _ \
        "$ZK_BIN" calibrate "$tmp/big.csv" --setup "$SETUP" --out "$tmp/x.model"
    rm -f "$tmp/big.csv"
else
    no "valgrind for the out-of-memory check"
fi
bad "too few poses" "calibration poses left" \
    "$ZK" calibrate "$tmp/poses.csv" --setup "$SETUP" --out "$tmp/x.model"
[ ! -e "$tmp/x.model" ] && ok "no model file written on failure" || no "a model file after a failure"
exit $((fails > 0))
