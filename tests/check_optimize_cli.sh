#!/usr/bin/env bash
# tests/check_optimize_cli.sh BUILD - zk intervals / loss / optimize on a
# brick-cycle request (the wall's first cycle, tests/data/), the JSON
# response's shape, loss consistency, and bad input (exit 2, one line
# naming the field; exit 1 when no feasible path exists); with obstacles
# (SPEC 10) zk loss, zk optimize and zk clearance agree, and bad obstacles
# are refused naming the obstacle and the field.
set -u
B=${1:-build}
ZK=$B/bin/zk
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

cp tests/data/brick_cycle.json "$tmp/req.json" # the wall's first cycle

iv=$($ZK intervals "$tmp/req.json")
echo "$iv" | awk 'NF != 2 || $1 > $2 || $1 < -1 || $2 > 1 {bad = 1} END {exit bad || NR != 3}' \
    && ok "intervals: three groups inside the bounds" || no "intervals: $iv"

$ZK optimize "$tmp/req.json" > "$tmp/resp.json"
rc=$?
[ "$rc" -eq 0 ] && ok "optimize exits 0" || no "optimize exit $rc"
check=$(python3 - "$tmp/resp.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
keys = ["minimization_status", "status", "status_message", "solutions", "loss",
        "criteria", "fevals", "elapsed_s", "joint_path", "path_labels"]
missing = [k for k in keys if k not in r]
assert not missing, missing
assert r["status"] in ("converged", "budget"), r["status"]
assert r["minimization_status"] == (r["status"] == "converged")
assert 1 <= r["fevals"] <= 50
assert len(r["solutions"]) == 3 and len(r["criteria"]) == 5
# start + 3 pick + (5 + 5) foam + (5 + 3) lay
assert len(r["joint_path"]) == 1 + 3 + 10 + 8, len(r["joint_path"])
assert all(len(p) == 7 for p in r["joint_path"])
# the labels: the layout without recomputing it (group 0 a joint move)
lab = r["path_labels"]
assert len(lab) == len(r["joint_path"])
want = [["start", -1, 0]] + [["pose", 0, i] for i in (1, 2, 3)] \
    + [["entry", 1, j] for j in range(1, 6)] + [["pose", 1, i] for i in range(4, 9)] \
    + [["entry", 2, j] for j in range(1, 6)] + [["pose", 2, i] for i in (9, 10, 11)]
assert lab == want, lab
# the clearance fields come last, null without obstacles (SPEC 10.3)
assert list(r)[-3:] == ["path_labels", "clearance", "clearance_at"], list(r)
assert r["clearance"] is None and r["clearance_at"] is None
print(" ".join(repr(t) for t in r["solutions"]), repr(r["loss"]))
PY
)
if [ $? -eq 0 ]; then ok "optimize: the JSON response of SPEC 6.2"; else no "optimize JSON: $check"; fi
ts=${check% *}
loss=${check##* }
got=$($ZK loss "$tmp/req.json" $ts | cut -d' ' -f1)
python3 -c "import sys; sys.exit(float('$got') != float('$loss'))" \
    && ok "loss at the solution equals the response's loss ($loss)" || no "loss $got vs $loss"
[ "$($ZK optimize "$tmp/req.json" | sed 's/"elapsed_s":[^,]*,//')" = "$(sed 's/"elapsed_s":[^,]*,//' "$tmp/resp.json")" ] \
    && ok "optimize is deterministic (same JSON but elapsed_s)" || no "optimize not deterministic"

bad() { expect_error "bad input: $1" "$3" "$2" "${@:4}"; } # name, fragment, exit, command...
sed 's/"max_feval": 50/"max_fevals": 50/' "$tmp/req.json" > "$tmp/typo.json"
bad "unknown field" "request: unknown key 'max_fevals'" 2 $ZK optimize "$tmp/typo.json"
grep -q '"status":"parse"' "$tmp/expect.out" && ok "an invalid request still gets a JSON answer" \
    || no "no JSON answer for an invalid request: $(cat "$tmp/expect.out")"
printf '{"poses": [' > "$tmp/trunc.json"
bad "malformed JSON" "JSON line 1" 2 $ZK optimize "$tmp/trunc.json"
sed 's/"group_sizes": \[3, 5, 3\]/"group_sizes": [3, 5, 2]/' "$tmp/req.json" > "$tmp/sizes.json"
bad "group sizes that do not add up" "group_sizes: sum 10" 2 $ZK optimize "$tmp/sizes.json"
# a lin_interpolation count the wire cannot carry: zk send refuses it as
# zk optimize does, before anything is sent (it was padded with false)
sed 's/"lin_interpolation": \[false, true, true\]/"lin_interpolation": [false, true]/' "$tmp/req.json" > "$tmp/lin2.json"
bad "lin_interpolation for 2 of 3 groups (optimize)" "lin_interpolation: 2 entries for 3 groups" 2 $ZK optimize "$tmp/lin2.json"
bad "lin_interpolation for 2 of 3 groups (send, nothing sent)" "zk send: lin_interpolation: 2 entries for 3 groups" 2 $ZK send --lcm-url memq:// --timeout 0.2 "$tmp/lin2.json"
# what zk send refuses before sending gets zk optimize's error answer on
# stdout (it printed nothing) and its exit status and stderr line; nothing
# is sent: over memq:// no zkd answers, a request sent would time out (exit 3)
printf '{"poses": [[2.14, 0, 2.556], [1.6, 0.3, 1.2, 0, 1, 0, 0]], "group_sizes": [1]}' > "$tmp/shortpose.json"
nojson() { sed 's/"elapsed_s":[^,]*,//' "$1"; }
# same_answer NAME FILE [ZK OPTIONS]: zk send FILE and zk optimize FILE
# print the same JSON (elapsed_s aside), the same stderr line, the same exit
# (FILE -: each reads $tmp/stdin.json on its stdin)
same_answer() {
    local name=$1 f=$2 in=/dev/null orc src
    shift 2
    [ "$f" = - ] && in=$tmp/stdin.json
    $ZK optimize "$f" "$@" < "$in" > "$tmp/o.json" 2> "$tmp/o.err"; orc=$?
    timeout 20 $ZK send --lcm-url memq:// --timeout 2 --retries 0 "$f" "$@" < "$in" > "$tmp/s.json" 2> "$tmp/s.err"; src=$?
    if [ "$orc" -eq 2 ] && [ "$src" -eq 2 ] && [ -s "$tmp/s.json" ] && [ "$(nojson "$tmp/s.json")" = "$(nojson "$tmp/o.json")" ] &&
       [ "$(sed 's/^zk send: //' "$tmp/s.err")" = "$(sed 's/^zk optimize: //' "$tmp/o.err")" ] &&
       [ "$(wc -l < "$tmp/s.err")" -eq 1 ]; then
        ok "zk send, $name: zk optimize's error answer and exit 2, nothing sent"
    else
        no "zk send, $name: exit $src (optimize $orc), stdout '$(head -c 200 "$tmp/s.json")', stderr '$(head -c 200 "$tmp/s.err")'"
    fi
}
same_answer "a JSON syntax error" "$tmp/trunc.json"
same_answer "an unknown field" "$tmp/typo.json"
same_answer "a short pose" "$tmp/shortpose.json"
same_answer "lin_interpolation for 2 of 3 groups" "$tmp/lin2.json"
cp "$tmp/trunc.json" "$tmp/stdin.json"
same_answer "a JSON syntax error from stdin" -
# --model FILE: validated against that model as zk optimize --model FILE
# does before sending; the start given as joints, a higher carriage puts
# poses[10] out of reach (the nominal model reaches it), a track starting
# at 0.145 puts start_extaxis 0 outside its limits
python3 -c "import json, sys; r = json.load(open(sys.argv[1])); r['poses'][0] = None; json.dump(r, open(sys.argv[2], 'w'))" \
    "$tmp/req.json" "$tmp/joints.json"
$ZK model > "$tmp/nominal.model"
# edited numbers: the hash line goes, zk model writes the new one
# (the carriage and the arm on it raised together, row 1's d with it: still
# a GP180-120, SPEC 12.4's circles)
sed '/^hash = /d; s/^carriage_height = .*/carriage_height = 1.1/; s/^d = 1.106$/d = 1.75/' "$tmp/nominal.model" |
    $ZK model --model - 2> /dev/null > "$tmp/high.model"
sed '/^hash = /d; 0,/^min = .*/s//min = 0.1454740894716009/' "$tmp/nominal.model" |
    $ZK model --model - 2> /dev/null > "$tmp/short.model"
same_answer "--model with a pose out of its reach" "$tmp/joints.json" --model "$tmp/high.model"
grep -qF '"status":"unreachable","status_message":"poses[10]: out of reach' "$tmp/s.json" \
    && ok "zk send --model: the unreachable pose named (status unreachable)" || no "zk send --model reach: $(head -c 200 "$tmp/s.json")"
same_answer "--model with start_extaxis outside its track limits" "$tmp/req.json" --model "$tmp/short.model"
grep -qF '"status":"range","status_message":"start_extaxis: 0 outside the track limits' "$tmp/s.json" \
    && ok "zk send --model: the track limit named (status range)" || no "zk send --model limits: $(head -c 200 "$tmp/s.json")"
# a request valid for the model is sent: over memq:// nobody answers (exit 3)
timeout 20 $ZK send --lcm-url memq:// --timeout 0.3 --retries 0 "$tmp/joints.json" --model "$tmp/nominal.model" > "$tmp/s.json" 2> "$tmp/s.err"
rc=$?
[ "$rc" -eq 3 ] && [ ! -s "$tmp/s.json" ] && grep -q "no response for request_id" "$tmp/s.err" \
    && ok "zk send --model: a request valid for that model is sent (no zkd: exit 3)" || no "zk send --model valid: exit $rc, $(cat "$tmp/s.err")"
expect_error "zk send --model with a missing model file: exit 2 naming it" 2 "nope.model" $ZK send --lcm-url memq:// "$tmp/req.json" --model "$tmp/nope.model"
sed 's/\[-1.75, 2.0, 0.3,/[-1.75, 4.6, 0.3,/' "$tmp/req.json" > "$tmp/far.json"
bad "a pose no track position reaches: unreachable, naming the pose" "poses[10]: out of reach from every track position [-1.132, 1.203] (SPEC 4)" 2 $ZK intervals "$tmp/far.json"
$ZK optimize "$tmp/far.json" 2>/dev/null | grep -q '"status":"unreachable"' \
    && ok "an unreachable pose: status unreachable (not empty_interval)" || no "unreachable: $($ZK optimize "$tmp/far.json" 2>&1 | head -c 300)"
# each pick pose reachable, never together: the group's empty interval
sed 's/\[0.7, -1.0, 1.9,/[3.5, -1.0, 1.9,/; s/\[1.3, -1.0, 1.9,/[-2.3, -1.0, 1.9,/' "$tmp/req.json" > "$tmp/apart.json"
bad "a group that can stand nowhere" "group_sizes[0]: the group can stand nowhere on the track [-1, 1] (empty from poses[3] on)" 2 $ZK intervals "$tmp/apart.json"
$ZK optimize "$tmp/apart.json" 2>/dev/null | grep -q '"status":"empty_interval"' \
    && ok "poses apart: status empty_interval" || no "empty_interval: $($ZK optimize "$tmp/apart.json" 2>&1 | head -c 300)"
sed 's/"max_feval": 50/"max_feval": 1000000/' "$tmp/req.json" > "$tmp/budget.json"
bad "an absurd budget" "max_feval: 1000000 exceeds the maximum" 2 $ZK optimize "$tmp/budget.json"
bad "loss with too few values" "want 3 track values" 2 $ZK loss "$tmp/req.json" 0 0
bad "loss outside the bounds" "t_2: 1.5 outside the track bounds" 2 $ZK loss "$tmp/req.json" 0 1.5 0
bad "missing file" "nope.json" 2 $ZK optimize "$tmp/nope.json"
# the last lay pose with tool x pointing back at the track axis: no
# admissible IK anywhere (the cable), a valid request without a feasible path
sed 's/\[-1.75, 1.65, 0.3, 0, [^]]*\]/[1.6, 0, 1.2, 0, 0, 1, 0]/' "$tmp/req.json" > "$tmp/cable.json"
bad "no feasible path" "without an admissible IK solution" 1 $ZK optimize "$tmp/cable.json"
# weights or speeds that overflow the loss: every loss was +inf and the
# answer was t = 0 (never evaluated, outside the box) with exit 0; now
# refused before any evaluation, naming the field, the value and the rule
speeds() { sed "s/\"max_feval\": 50/\"max_feval\": 50, \"max_joint_speeds\": [$1]/" "$tmp/req.json"; }
speeds '5e-324, 5e-324, 5e-324, 5e-324, 5e-324, 5e-324, 5e-324' > "$tmp/slow.json"
bad "speeds of 5e-324" "max_joint_speeds[0]: 4.94065645841247e-324 is below the minimum 1e-06" 2 $ZK optimize "$tmp/slow.json"
grep -q '"status":"range"' "$tmp/expect.out" && grep -q '"solutions":\[\]' "$tmp/expect.out" \
    && ok "speeds of 5e-324: a range answer without solutions" || no "speeds: $(cat "$tmp/expect.out")"
speeds '0.422, 2.18, 2.01, 2.18, 3.18, 3.05, 1e-7' > "$tmp/slow6.json"
bad "a speed below 1e-6" "max_joint_speeds[6]: 1e-07 is below the minimum 1e-06" 2 $ZK optimize "$tmp/slow6.json"
weights() { sed "s/\"max_feval\": 50/\"max_feval\": 50, \"criteria_coefficients\": [$1]/" "$tmp/req.json"; }
weights '1.7e308, 1, 1, 1, 1' > "$tmp/heavy.json"
bad "a weight of 1.7e308" "criteria_coefficients[0]: 1.7e+308 outside [0, 1e+06]" 2 $ZK optimize "$tmp/heavy.json"
weights '1, 1, 1, 1, 1.8e308' > "$tmp/inf.json"
bad "a weight of 1.8e308 (beyond a double: the JSON decoder)" "real number overflow near '1.8e308'" 2 $ZK optimize "$tmp/inf.json"
# at the limits: a large, finite loss and solutions inside the intervals
weights '1e6, 1e6, 1e6, 1e6, 1e6' | sed 's/"max_feval": 50/"max_feval": 50, "max_joint_speeds": [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6]/' > "$tmp/edge.json"
$ZK optimize "$tmp/edge.json" > "$tmp/edge.out" 2>/dev/null
rc=$?
python3 - "$tmp/edge.out" <<'PY' && [ "$rc" -eq 0 ] && ok "weights 1e6 and speeds 1e-6: exit 0, finite loss, solutions in the intervals" || no "edge: exit $rc $(head -c 300 "$tmp/edge.out")"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["status"] in ("converged", "budget"), r["status"]
assert isinstance(r["loss"], float) and math.isfinite(r["loss"]) and r["loss"] > 1e6
assert all(lo <= t <= hi for t, (lo, hi) in zip(r["solutions"], r["intervals"]))
PY
# a valid request where every loss is +inf: the lay group can only stand at
# the end of its interval, made the track's lower limit (criterion 5 = 1/0);
# it answered t = 0 (outside the box and the limits) with exit 0
$ZK model | sed '/^hash = /d; 0,/^min = .*/s//min = 0.1454740894716009/' |
    $ZK model --model - 2> /dev/null > "$tmp/short.model" # an edited number: a new hash line
python3 - "$tmp/req.json" > "$tmp/edge_only.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for k in ("extaxis_bounds", "joint_state_seed"):
    r.pop(k, None)
r.update(start_extaxis=0.5, interpolation_points=0)
print(json.dumps(r))
PY
expect_error "every loss +inf: exit 1, one line naming the criterion" 1 "no finite loss in 50 evaluations; at the best t: track = +inf (a joint on its limit)" \
    $ZK optimize "$tmp/edge_only.json" --model "$tmp/short.model"
python3 - "$tmp/expect.out" <<'PY' && ok "every loss +inf: no_finite_loss, null loss, evaluated solutions inside the box" || no "every loss +inf: $(head -c 400 "$tmp/expect.out")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "no_finite_loss" and r["minimization_status"] is False, r["status"]
assert r["loss"] is None and r["criteria"][4] is None and r["fevals"] == 50
assert all(lo <= t <= hi for t, (lo, hi) in zip(r["solutions"], r["intervals"]))
assert all(t >= 0.1454740894716009 for t in r["solutions"])
assert r["joint_path"]
PY
# error answers without an evaluation: null loss and criteria, not zeros
$ZK optimize "$tmp/typo.json" 2>/dev/null | grep -qF '"loss":null,"criteria":[null,null,null,null,null],"fevals":0' \
    && $ZK optimize "$tmp/sizes.json" 2>/dev/null | grep -qF '"loss":null,"criteria":[null,null,null,null,null],"fevals":0' \
    && ok "error answers (parse, validation): null loss and criteria" || no "error answers: $($ZK optimize "$tmp/sizes.json" 2>/dev/null | head -c 300)"
# the start given as joints (poses[0] null): on a calibrated model (joint
# 2's dtheta = 0.003) the nominal start pose misses the seed's FK by
# millimetres and is refused with what to do; as joints it is the model's
# FK of the seed, and the path starts at the seed
$ZK model | awk '/^hash = / { next } /^\[joint2\]/ { j = 1 } /^\[joint3\]/ { j = 0 } j && /^dtheta =/ { $0 = "dtheta = 0.003" } { print }' |
    $ZK model --model - 2> /dev/null > "$tmp/cal.model" # an edited number: a new hash line
expect_error "a calibrated model refuses the nominal start pose, saying what to do" 2 \
    "rad (needs 0.001 / 0.001); give the start as joints (poses[0] null, joint_state_seed, start_extaxis) or recompute poses[0] with \`zk fk --model\`" \
    $ZK optimize "$tmp/req.json" --model "$tmp/cal.model"
python3 - "$tmp/req.json" > "$tmp/joints.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["poses"][0] = None
print(json.dumps(r))
PY
$ZK optimize "$tmp/joints.json" --model "$tmp/cal.model" > "$tmp/joints.out"; rc=$?
python3 - "$tmp/joints.out" <<'PY' && [ "$rc" -eq 0 ] && ok "the start as joints on a calibrated model: exit 0, the path starts at the seed" || no "start as joints: exit $rc $(head -c 300 "$tmp/joints.out")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] in ("converged", "budget") and r["infeasible"] == 0, r["status"]
assert r["joint_path"][0] == [0.0] * 7, r["joint_path"][0]
PY
# on the nominal model the start as joints answers as the start pose does
[ "$($ZK optimize "$tmp/joints.json" | sed 's/"elapsed_s":[^,]*,//')" = "$(sed 's/"elapsed_s":[^,]*,//' "$tmp/resp.json")" ] \
    && ok "nominal model: the start as joints gives the same answer as the start pose" || no "start as joints differs on the nominal model"
python3 - "$tmp/req.json" > "$tmp/joints_noseed.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["poses"][0] = None
r["joint_state_seed"] = None
print(json.dumps(r))
PY
expect_error "the start as joints without joint_state_seed: named" 2 \
    "joint_state_seed: missing; the start given as joints (poses[0] null, start_from_joints) needs it" \
    $ZK optimize "$tmp/joints_noseed.json"
# an infeasible answer names its points; a tool-up pose the approximate
# intervals (SPEC 4) cannot place is found by the exact ones, and the
# message says to try them
printf '%s\n' '{"poses": [[2.14, 0, 2.556, 0, 0.7071067811865476, 0, 0.7071067811865476], [0.5, -1.8, 1.5, 1, 0, 0, 0]],' \
    ' "group_sizes": [1], "joint_state_seed": [0, 0, 0, 0, 0, 0]}' > "$tmp/up.json"
expect_error "infeasible: the point named, exact_intervals suggested" 1 \
    "1 path point without an admissible IK solution at the best t found: path[6] = poses[1] of group 0; the approximate intervals of SPEC 4 are wider than where IK is admissible (group 0: [-1.132, -1.03735]): try exact_intervals true" \
    $ZK optimize "$tmp/up.json"
sed 's/}$/, "exact_intervals": true}/' "$tmp/up.json" > "$tmp/up_exact.json"
$ZK optimize "$tmp/up_exact.json" > "$tmp/up_exact.out"; rc=$?
python3 - "$tmp/up_exact.out" <<'PY' && [ "$rc" -eq 0 ] && ok "the same pose with exact_intervals true: converged at t = -1.108" || no "exact: exit $rc $(head -c 300 "$tmp/up_exact.out")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "converged" and r["infeasible"] == 0, r["status"]
assert abs(r["solutions"][0] + 1.108) < 1e-3, r["solutions"]
PY
$ZK optimize "$tmp/cable.json" 2>/dev/null | grep -qF '"status_message":"1 path point without an admissible IK solution at the best t found: path[21] = poses[11] of group 2"' \
    && ok "infeasible where no track value is admissible: the point named, no exact_intervals hint" || no "cable message: $($ZK optimize "$tmp/cable.json" 2>&1 | tail -1)"
# a message the library cut inside a multi-byte character (a long unknown
# key of é): status_message stays in the JSON, valid UTF-8 (it went missing)
for pre in a aa; do
    python3 -c 'import json, sys; print(json.dumps({sys.argv[1] + "é" * 400: 1}, ensure_ascii=False))' "$pre" \
        > "$tmp/utf8.json"
    $ZK optimize "$tmp/utf8.json" 2>/dev/null > "$tmp/utf8.out"
    python3 - "$tmp/utf8.out" <<'PY' && ok "a message cut inside a character ($pre): status_message kept" || no "utf8 cut ($pre): $(head -c 200 "$tmp/utf8.out")"
import json, sys
r = json.load(open(sys.argv[1], encoding="utf-8"))
assert r["status"] == "parse" and r["status_message"].startswith("request: unknown key"), r
PY
done

# --- obstacles (SPEC 10)
[ "$($ZK loss "$tmp/req.json" 0 0 0 | wc -w)" -eq 7 ] && ok "loss without obstacles: the seven numbers of before" \
    || no "loss without obstacles: $($ZK loss "$tmp/req.json" 0 0 0)"
python3 - "$tmp/req.json" "$tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); d = sys.argv[2]
# the nozzle's stand, a pallet's base, the first wall row (SPEC 10.4), a box turned 30 deg about z
obst = [[2.2, 0, 0.5, 0.05, 0.05, 0.5, 1, 0, 0, 0], [0.7, -1.6, 0.075, 0.5, 0.6, 0.075, 1, 0, 0, 0],
        [0, 2.0, 0.125, 2.0, 0.15, 0.125, 1, 0, 0, 0],
        [1.2, -0.2, 0.4, 0.2, 0.1, 0.4, 0.9659258262890683, 0, 0, 0.25881904510252074]]
json.dump(dict(r, obstacles=obst, clearance_margin=0.01), open(d + "/obst.json", "w"))
# far away, criterion 6 weighted 0: the answer of the request without obstacles
json.dump(dict(r, obstacles=[[0, 0, 30, 1, 1, 1, 1, 0, 0, 0]], criteria_coefficients=[1, 1, 1, 1, 1, 0]),
          open(d + "/far0.json", "w"))
def bad(name, **kw):
    b = json.loads(json.dumps(dict(r, obstacles=obst)))
    for k, v in kw.items():
        if k == "obst":
            b["obstacles"][1] = v
        else:
            b[k] = v
    json.dump(b, open(d + "/bad_" + name + ".json", "w"))
bad("short", obst=[0.7, -1.6, 0.075, 0.5, 0.6, 0.075, 1, 0, 0])
bad("string", obst=[0.7, -1.6, 0.075, 0.5, "0.6", 0.075, 1, 0, 0, 0])
bad("flat", obst=[0.7, -1.6, 0.075, 0.5, 0, 0.075, 1, 0, 0, 0])
bad("negative", obst=[0.7, -1.6, 0.075, 0.5, 0.6, -0.075, 1, 0, 0, 0])
bad("quat", obst=[0.7, -1.6, 0.075, 0.5, 0.6, 0.075, 1, 0.1, 0, 0])
bad("many", obstacles=[obst[0]] * 65)
bad("margin", clearance_margin="0.01")
bad("margin_neg", clearance_margin=-0.5)
bad("margin_big", clearance_margin=1e300)
bad("weights7", criteria_coefficients=[1] * 7)
PY
$ZK optimize "$tmp/obst.json" > "$tmp/obst.out"; rc=$?
info=$(python3 - "$tmp/obst.out" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] in ("converged", "budget") and r["infeasible"] == 0, r["status"]
assert len(r["criteria"]) == 6 and r["clearance"] > 0.01, (r["criteria"], r["clearance"])
at = r["clearance_at"]
assert list(at) == ["point", "joint_move", "link", "obstacle"], at
assert 1 <= at["point"] < len(r["joint_path"]) and at["joint_move"] >= 0, at
assert at["link"] in ("base", "lower_arm", "elbow", "forearm") and 0 <= at["obstacle"] < 4, at
assert abs(r["criteria"][5] - 0.1 / r["clearance"]) <= 1e-12 * r["criteria"][5], r["criteria"]
print(" ".join(repr(t) for t in r["solutions"]), repr(r["loss"]), repr(r["clearance"]))
PY
)
[ $? -eq 0 ] && [ "$rc" -eq 0 ] && ok "optimize with obstacles: six criteria, clearance > margin, clearance_at ($info)" \
    || no "optimize with obstacles: exit $rc, $info $(head -c 300 "$tmp/obst.out")"
set -- $info
ts="$1 $2 $3"; want_loss=$4; want_c=$5
l=$($ZK loss "$tmp/obst.json" $ts)
echo "$l" | python3 -c "
import sys
v = sys.stdin.read().split()
sys.exit(not (len(v) == 8 and float(v[0]) == $want_loss and v[6] == '0' and float(v[7]) == $want_c))" \
    && ok "loss with obstacles: loss and clearance after infeasible equal the response's ($l)" || no "loss with obstacles: $l"
# zk clearance at every path point: the least of each >= c_min, equal where
# c_min is (when it lies on a path point, not on a joint move)
python3 - "$tmp/obst.out" > "$tmp/points" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
at = r["clearance_at"]
for k, q in enumerate(r["joint_path"]):
    if k >= 1:
        print(k, 1 if k == at["point"] and at["joint_move"] == 0 else 0, " ".join(repr(x) for x in q))
PY
cl_ok=1; cl_eq=0
while read -r k here q; do
    out=$($ZK clearance "$tmp/obst.json" $q) || { cl_ok=0; break; }
    echo "$out" | awk 'NR <= 4 { if (NF != 3 || $1 != (NR == 1 ? "base" : NR == 2 ? "lower_arm" : NR == 3 ? "elbow" : "forearm") || $3 < 0 || $3 > 3) bad = 1; m = (NR == 1 || $2 < m) ? $2 : m }
        NR == 5 { if (NF != 4 || $1 != "least" || $2 != m) bad = 1 } END { exit bad || NR != 5 }' || { cl_ok=0; echo "$out"; break; }
    least=$(echo "$out" | awk 'NR == 5 {print $2}')
    python3 -c "import sys; sys.exit(not float('$least') >= $want_c)" || { cl_ok=0; break; }
    if [ "$here" = 1 ]; then
        python3 -c "import sys; sys.exit(float('$least') != $want_c)" && cl_eq=1 || { cl_ok=0; break; }
    fi
done < "$tmp/points"
at_jm=$(python3 -c "import json; print(json.load(open('$tmp/obst.out'))['clearance_at']['joint_move'])")
[ "$cl_ok" -eq 1 ] && { [ "$cl_eq" -eq 1 ] || [ "$at_jm" -gt 0 ]; } \
    && ok "zk clearance at every path point: 4 links + least, >= c_min, = c_min at clearance_at (joint_move $at_jm)" \
    || no "zk clearance along the path (eq $cl_eq, joint_move $at_jm)"
# by hand at q = 0 (SPEC 10.1): a box 0.2 m wide centred at (1, 0, 3) is
# 0.344 m above the forearm (z 2.556), 0.12 m its radius; a second box
# beside the base
cat > "$tmp/hand.json" <<'JSON'
{"poses": [[2.14, 0, 2.556, 0, 0.7071067811865476, 0, 0.7071067811865476],
           [1.6, 0.3, 1.2, 0, 1, 0, 0]], "group_sizes": [1],
 "obstacles": [[1.0, 0, 3.0, 0.1, 0.1, 0.1, 1, 0, 0, 0], [0, -1.0, 0.5, 0.2, 0.2, 0.5, 1, 0, 0, 0]]}
JSON
h=$($ZK clearance "$tmp/hand.json" 0 0 0 0 0 0 0)
echo "$h" | python3 -c "
import math, sys
L = {l.split()[0]: l.split()[1:] for l in sys.stdin.read().splitlines()}
near = lambda a, b: abs(float(a) - b) <= 1e-12
fore = 2.9 - 2.556 - 0.12                            # under the face z = 2.9
elbow = math.hypot(0.9 - 0.325, 2.9 - 2.556) - 0.15  # to the edge x = 0.9, z = 2.9
base = 0.8 - 0.30                                    # beside the face y = -0.8
lower = math.sqrt(0.125 ** 2 + 0.8 ** 2 + 0.106 ** 2) - 0.15  # frame 1 to the corner (0.2, -0.8, 1.0)
sys.exit(not (near(L['forearm'][0], fore) and L['forearm'][1] == '0' and near(L['elbow'][0], elbow) and
              L['elbow'][1] == '0' and near(L['base'][0], base) and L['base'][1] == '1' and
              near(L['lower_arm'][0], lower) and L['lower_arm'][1] == '1' and
              L['least'] == [L['forearm'][0], 'forearm', '0']))" \
    && ok "zk clearance at q = 0 by hand: forearm 0.224, elbow (obstacle 0), base 0.5, lower_arm (obstacle 1), least forearm" \
    || no "zk clearance by hand: $h"
# a far obstacle weighted 0: the same answer as without obstacles (but the
# six criteria and the clearance fields)
$ZK optimize "$tmp/far0.json" > "$tmp/far0.out"
python3 - "$tmp/far0.out" "$tmp/resp.json" <<'PY' && ok "a far obstacle, criterion 6 weighted 0: solutions, loss, criteria, path as without obstacles" || no "far obstacle weighted 0: $(head -c 300 "$tmp/far0.out")"
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for k in ("status", "solutions", "loss", "fevals", "intervals", "infeasible", "joint_path", "path_labels"):
    assert a[k] == b[k], k
assert a["criteria"][:5] == b["criteria"] and len(a["criteria"]) == 6 and a["clearance"] > 25
PY
# bad obstacles, each field wrong in turn: exit 2, one line naming it
bad "an obstacle of 9 numbers" "obstacles[1]: want an array of 10 numbers, got 9" 2 $ZK optimize "$tmp/bad_short.json"
bad "an obstacle with a string" "obstacles[1][4]: want a number" 2 $ZK optimize "$tmp/bad_string.json"
bad "65 obstacles" "obstacles: want an array of at most 64 obstacles, got 65" 2 $ZK optimize "$tmp/bad_many.json"
bad "clearance_margin a string" "clearance_margin: want a number" 2 $ZK optimize "$tmp/bad_margin.json"
bad "7 weights" "criteria_coefficients: want an array of 5 or 6 numbers, got 7" 2 $ZK optimize "$tmp/bad_weights7.json"
# JSON has no NaN or infinity: a number beyond a double is the decoder's error
sed 's/\[0.7, -1.6, 0.075, 0.5, 0.6, 0.075,/[0.7, -1.6, 1.8e308, 0.5, 0.6, 0.075,/' "$tmp/obst.json" > "$tmp/bad_huge.json"
bad "an obstacle's centre of 1.8e308" "real number overflow near '1.8e308'" 2 $ZK optimize "$tmp/bad_huge.json"
# finite but absurd: refused by validation before a distance overflows
sed 's/\[0.7, -1.6, 0.075, 0.5, 0.6, 0.075,/[0.7, -1.6, 1.7e308, 0.5, 0.6, 0.075,/' "$tmp/obst.json" > "$tmp/bad_far.json"
bad "an obstacle's centre of 1.7e308" "obstacles[1]: centre[2]: 1.7e+308 m outside [-1000, 1000]" 2 $ZK optimize "$tmp/bad_far.json"
sed 's/\[0.7, -1.6, 0.075, 0.5, 0.6, 0.075,/[0.7, -1.6, 0.075, 0.5, 1e200, 0.075,/' "$tmp/obst.json" > "$tmp/bad_vast.json"
bad "an obstacle's half extent of 1e200" "obstacles[1]: half_extents[1]: 1e+200 m exceeds 1000" 2 $ZK optimize "$tmp/bad_vast.json"
for b in flat negative quat; do
    bad "obstacle $b: refused by validation, naming obstacles[1]" "obstacles[1]" 2 $ZK optimize "$tmp/bad_$b.json"
done
for b in margin_neg margin_big; do
    bad "$b: refused naming clearance_margin" "clearance_margin" 2 $ZK optimize "$tmp/bad_$b.json"
done
bad "clearance without obstacles" "obstacles: the request has none" 2 $ZK clearance "$tmp/req.json" 0 0 0 0 0 0 0
bad "clearance with 6 joints" "want 7 joint values q0 .. q6 after REQUEST.json, got 6" 2 $ZK clearance "$tmp/obst.json" 0 0 0 0 0 0
bad "clearance with a bad joint" "q3: 'x' is not a finite number" 2 $ZK clearance "$tmp/obst.json" 0 0 0 x 0 0 0
bad "clearance with a bad obstacle" "obstacles[1]" 2 $ZK clearance "$tmp/bad_flat.json" 0 0 0 0 0 0 0
