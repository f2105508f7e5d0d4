#!/usr/bin/env bash
# tests/check_exec.sh BUILD - SPEC 13's executed time: `zk wall --accel K`
# against its reference (section 8 at a_i = 2 v_i: 848.473 s baseline,
# 809.982 s optimized, -4.54 %), recomputed apart from the library from
# the paths and requests the run writes, the model's amax in place of K,
# the rest of the output as without --accel, and bad values refused.
set -u
B=${1:-build}
ZK=$B/bin/zk
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

$ZK wall --accel 2 --json "$tmp/a.json" --out "$tmp/out" --write-requests "$tmp/req" > "$tmp/a.txt" 2>/dev/null \
    && ok "zk wall --accel 2 exits 0" || no "zk wall --accel 2 failed"
python3 - "$tmp/a.json" <<'PY' && ok "reference: 848.473 s baseline, 809.982 s optimized, -4.54 %" || no "reference"
import json, sys
t = json.load(open(sys.argv[1]))["total"]
b, o = t["exec_time_baseline"], t["exec_time_optimized"]
print("executed %.3f %.3f %.2f%%" % (b, o, 100 * (o / b - 1)))
assert t["accel_factor"] == 2
assert "%.3f" % b == "848.473" and "%.3f" % o == "809.982", (b, o)
assert "%.2f" % (100 * (o / b - 1)) == "-4.54"
PY
grep -q '^row .* exec_b   exec_o   change$' "$tmp/a.txt" && grep -q '^wall .* 848.47   809.98    -4.5%$' "$tmp/a.txt" \
    && ok "the table's executed-time columns" || no "table: $(tail -1 "$tmp/a.txt")"

# SPEC 13 recomputed from path.csv and the requests: stops at the start and
# every pose, entry points inside linear moves
python3 - "$tmp" <<'PY' && ok "executed time recomputed from the paths, every cycle, both chains" || no "recomputed"
import csv, json, math, sys
d = sys.argv[1]
paths = {}
for r in csv.DictReader(open(d + "/out/path.csv")):
    paths.setdefault((int(r["cycle"]), r["kind"]), []).append([float(r["q%d" % i]) for i in range(7)])
cyc = json.load(open(d + "/a.json"))["cycles"]
def T(x, v, a):
    return x / v + v / a if x >= v * v / a else 2 * math.sqrt(x / a)
worst = 0
for c in cyc:
    k = c["cycle"]
    req = json.load(open(d + "/req/cycle_%02d.json" % k))
    v = req.get("max_joint_speeds")
    assert v and len(v) == 7
    a = [2 * x for x in v]
    n = req.get("interpolation_points", 5)
    stop = [True]  # the start
    for g, size in enumerate(req["group_sizes"]):
        stop += [False] * (n if req["lin_interpolation"][g] else 0) + [True] * size
    for kind, key in (("baseline", "exec_time_baseline"), ("optimized", "exec_time_optimized")):
        q = paths[(k, kind)]
        assert len(q) == len(stop), (k, len(q), len(stop))
        tot, segs, L, vs = 0, 0, [0] * 7, 0
        for p in range(1, len(q)):
            dq = [abs(q[p][i] - q[p - 1][i]) for i in range(7)]
            vs += max(dq[i] / v[i] for i in range(7))
            L = [L[i] + dq[i] for i in range(7)]
            segs += 1
            if stop[p]:
                if segs == 1:
                    tot += max(T(L[i], v[i], a[i]) for i in range(7))
                else:
                    tot += vs + max(T(L[i], v[i], a[i]) - L[i] / v[i] for i in range(7))
                segs, L, vs = 0, [0] * 7, 0
        worst = max(worst, abs(tot - c[key]))
print("largest difference %.2e s" % worst)
assert worst < 1e-6, worst
PY

# the model's amax in place of K: amax = 2 vmax on every joint gives the
# same times whatever K says
$ZK model | grep -v '^hash = ' | python3 -c '
import sys
for l in sys.stdin:
    sys.stdout.write(l)
    if l.startswith("vmax = "):
        v = float(l.split("=")[1].split("#")[0])
        print("amax = %r" % (2 * v))' > "$tmp/amax.model"
$ZK wall --model "$tmp/amax.model" --accel 7 --json "$tmp/m.json" > /dev/null 2>&1
python3 - "$tmp/a.json" "$tmp/m.json" <<'PY' && ok "amax = 2 vmax in the model: the same times (K ignored)" || no "model amax"
import json, sys
a, m = (json.load(open(f))["total"] for f in sys.argv[1:])
assert a["exec_time_baseline"] == m["exec_time_baseline"], (a, m)
assert a["exec_time_optimized"] == m["exec_time_optimized"]
PY

# everything else as without --accel: only the new keys and columns added
$ZK wall --json "$tmp/v.json" > "$tmp/v.txt" 2>/dev/null
python3 - "$tmp/a.json" "$tmp/v.json" <<'PY' && ok "--json: only the exec keys added" || no "--json differs beyond the exec keys"
import json, sys
a, v = (json.load(open(f)) for f in sys.argv[1:])
drop = {"exec_time_baseline", "exec_time_optimized", "accel_factor", "optimizer_s"}
strip = lambda o: {k: x for k, x in o.items() if k not in drop}
assert [strip(c) for c in a["cycles"]] == [strip(c) for c in v["cycles"]]
assert strip(a["total"]) == strip(v["total"])
PY
! grep -q exec_ "$tmp/v.txt" "$tmp/v.json" && ok "without --accel: no exec columns or keys" || no "exec without --accel"

for bad in 0 -1 nan 2000 x; do
    expect_error "--accel $bad refused" 2 "--accel" $ZK wall --accel "$bad"
done
# the runs without a place for its columns refuse it (never silently dropped)
expect_error "--accel with --pareto refused" 2 "--pareto runs alone (not with" $ZK wall --accel 2 --pareto
expect_error "--accel with --sweep-time-weight refused" 2 "--accel does not go with --sweep-time-weight" \
    $ZK wall --accel 2 --sweep-time-weight 1,2
# time_model "accel" in a request (SPEC 13): criterion 1 is the executed time
mk() { python3 -c 'import json, sys; r = json.load(open("tests/data/brick_cycle.json")); r.update(json.loads(sys.argv[1])); print(json.dumps(r))' "$1"; }
mk '{"time_model": "accel"}' > "$tmp/acc0.json"
mk '{"time_model": "accel", "accel_factor": 2}' > "$tmp/acc2.json"
expect_error "accel without amax or accel_factor refused naming time_model" 2 \
    'time_model: "accel" needs acceleration limits: joint 0 has no amax' $ZK optimize "$tmp/acc0.json"
mk '{"time_model": "fast"}' > "$tmp/bad.json"
expect_error "time_model \"fast\" refused" 2 'time_model: want "velocity" or "accel"' $ZK optimize "$tmp/bad.json"
mk '{"time_model": "accel", "accel_factor": -1}' > "$tmp/bad.json"
expect_error "accel_factor -1 refused" 2 "accel_factor: -1 1/s: want 0 (the model's amax only) or within [0.001, 1000]" $ZK optimize "$tmp/bad.json"
mk '{"time_model": "accel", "accel_factor": 1e-300}' > "$tmp/bad.json"
expect_error "accel_factor 1e-300 refused (as --accel below 0.001)" 2 "accel_factor: 1e-300 1/s: want 0" $ZK optimize "$tmp/bad.json"
$ZK optimize "$tmp/acc2.json" > "$tmp/acc2.out" && ok "optimize, accel_factor 2: exit 0" || no "optimize accel"
# zk loss at the velocity optimum of cycle 1 gives the wall's executed time
t=$(python3 -c 'import json, sys; print(*json.load(open(sys.argv[1]))["cycles"][0]["t_optimized"])' "$tmp/a.json")
$ZK loss "$tmp/acc2.json" $t > "$tmp/loss.out"
python3 - "$tmp/a.json" "$tmp/loss.out" "$tmp/acc2.out" <<'PY' && ok "accel: zk loss = zk wall --accel 2's cycle 1" || no "accel loss"
import json, sys
c = json.load(open(sys.argv[1]))["cycles"][0]
l = [float(x) for x in open(sys.argv[2]).read().split()]
assert abs(l[1] - c["exec_time_optimized"]) < 1e-12, (l, c)
PY
t=$(python3 -c 'import json, sys; print(*json.load(open(sys.argv[1]))["solutions"])' "$tmp/acc2.out")
$ZK loss "$tmp/acc2.json" $t > "$tmp/loss2.out"
python3 - "$tmp/acc2.out" "$tmp/loss2.out" "$tmp/a.json" <<'PY' && ok "accel: the answer's criterion 1 is the executed time at its optimum" || no "accel optimum"
import json, sys
r = json.load(open(sys.argv[1]))
l = [float(x) for x in open(sys.argv[2]).read().split()]
c = json.load(open(sys.argv[3]))["cycles"][0]
assert abs(r["criteria"][0] - l[1]) < 1e-12 and abs(r["loss"] - l[0]) < 1e-12, (r["criteria"], l)
# more than the velocity-only time, as every executed time is
assert r["criteria"][0] > c["time_optimized"] + 1
PY
# the model's amax instead of the factor
$ZK optimize --model "$tmp/amax.model" "$tmp/acc0.json" > "$tmp/accm.out" 2>/dev/null
cmp -s <(sed 's/"elapsed_s":[^,]*,//' "$tmp/accm.out") <(sed 's/"elapsed_s":[^,]*,//' "$tmp/acc2.out") \
    && ok "accel with amax = 2 vmax in the model: the answer of accel_factor 2" || no "model amax request"
# a job's request section; written requests carry the keys
python3 -c 'import json; j = json.load(open("jobs/section8.json")); j.setdefault("request", {}).update({"time_model": "accel", "accel_factor": 2}); print(json.dumps(j))' > "$tmp/job.json"
$ZK wall --job "$tmp/job.json" --rows 1-1 --write-requests "$tmp/jreq" > "$tmp/job.out" 2>/dev/null \
    && grep -q '"time_model": "accel"' "$tmp/jreq/cycle_01.json" && grep -q '"accel_factor": 2' "$tmp/jreq/cycle_01.json" \
    && ok "job request.time_model accel: the requests carry it" || no "job time_model"
python3 -c 'import json; j = json.load(open("jobs/section8.json")); j.setdefault("request", {})["time_model"] = "x"; print(json.dumps(j))' > "$tmp/job.json"
expect_error "job request.time_model bad" 2 'request.time_model: want "velocity" or "accel"' $ZK job check "$tmp/job.json"
python3 -c 'import json; j = json.load(open("jobs/section8.json")); j.setdefault("request", {})["time_model"] = "accel"; print(json.dumps(j))' > "$tmp/job.json"
expect_error "job accel without limits refused" 2 'time_model: "accel" needs acceleration limits' $ZK wall --job "$tmp/job.json"
[ "$fails" -eq 0 ]
