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

# The plots' pictures (tools/wall/wall-plots.sh). png_colours FILE: its
# colours and how many pixels of each (every 2nd pixel each way), read
# back by gnuplot (libgd: the plots' own dependency), into FILE.colours;
# prints the count of distinct colours
png_colours() {
    gnuplot -e "set table '$1.px'; plot '$1' binary filetype=png every 2:2 with rgbalpha" 2> /dev/null
    awk 'NF >= 6 && $1 !~ /^#/ {c[$3 " " $4 " " $5]++} END {for (k in c) print k, c[k]}' "$1.px" 2> /dev/null \
        > "$1.colours"
    rm -f "$1.px"
    wc -l < "$1.colours"
}
# has_area FILE "R G B": at least 1000 sampled pixels of that colour (a
# shaded region, not a line's antialiasing); after png_colours
has_area() { awk -v c="$2" '$1 " " $2 " " $3 == c && $4 >= 1000 {f = 1} END {exit !f}' "$1.colours" 2> /dev/null; }
INFEASIBLE_SHADE="248 224 224" # cycles.png: an infeasible cycle's column
NEGATIVE_SHADE="244 200 200"   # clearance.png: below 0 m
SLICE_GREY="160 160 160"       # slice.png: no admissible path
# plots_drawn NAME DIR PNG...: wall-plots.sh DIR exits 0 and draws exactly
# these PNGs, none empty, none blank (one or two colours)
plots_drawn() {
    local name=$1 d=$2 bad="" f n got want
    shift 2
    got=$(tools/wall/wall-plots.sh "$d" 2> "$d/plots.err") || bad="exit $?: $(tail -2 "$d/plots.err" | tr '\n' ' ')"
    got=$(echo "$got" | sed 's|.*/||' | sort | tr '\n' ' ')
    want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
    [ "$got" = "$want" ] || bad="$bad drew [$got] want [$want]"
    for f in "$@"; do
        if [ ! -s "$d/$f" ]; then bad="$bad $f empty or missing"; continue; fi
        n=$(png_colours "$d/$f")
        [ "$n" -gt 2 ] || bad="$bad $f blank ($n colours)"
    done
    [ -z "$bad" ] && ok "$name: $* drawn, none empty or blank" || no "$name: plots:$bad"
}
# the blank check can fail: a picture of one colour
gnuplot -e "set terminal pngcairo size 200,100; set output '$tmp/blank.png'; unset border; unset tics; unset key; plot [0:1] [0:1] 2" &&
    [ -s "$tmp/blank.png" ] && [ "$(png_colours "$tmp/blank.png")" -le 2 ] &&
    ok "a blank PNG counts as one or two colours" || no "the blank check: $(png_colours "$tmp/blank.png") colours"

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
plots_drawn "section 8" "$tmp/out" track_hist.png distance_hist.png cycles.png slice.png progress.png
grep -qx 'distance_row_first,6' "$tmp/out/study.csv" && grep -qx 'distance_row_last,10' "$tmp/out/study.csv" &&
    grep -q '"distance_rows_6_10_min": [0-9]' "$tmp/in.json" && ok "section 8: |t - x| over rows 6-10, its JSON key as it was" ||
    no "section 8's distance rows: $(grep distance "$tmp/out/study.csv")"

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
expect_error "--workspace: an unknown region" 2 "--workspace: 'circles' must be thesis or derived" \
    "$ZK" wall --workspace circles
expect_error "--workspace: not with --lcm-url" 2 "--workspace does not go with --lcm-url" \
    "$ZK" wall --workspace derived --lcm-url "$URL"

# --workspace (SPEC 12.4): thesis is the GP180's default, table for table
# (the optimizer-time column aside) plus the line that says so; derived
# runs the study on the derived region, says so in the table and JSON, and
# every cycle stays feasible inside its (other) intervals
"$ZK" wall --workspace thesis > "$tmp/ws_t.txt" 2>/dev/null || no "zk wall --workspace thesis"
grep -q '^workspace:' "$tmp/in.txt" && no "the default table names no region" || ok "the default table names no region"
if diff <(cut -c1-115 "$tmp/in.txt") <(grep -v '^workspace:' "$tmp/ws_t.txt" | cut -c1-115) > /dev/null &&
   [ "$(grep -c '^workspace: thesis' "$tmp/ws_t.txt")" -eq 1 ]; then
    ok "--workspace thesis: the default study, and the line naming it"
else
    no "--workspace thesis differs from the default study"
fi
"$ZK" wall --workspace derived --json "$tmp/ws_d.json" > "$tmp/ws_d.txt" 2>/dev/null || no "zk wall --workspace derived"
grep -q '^workspace: derived' "$tmp/ws_d.txt" && ok "--workspace derived: the table says so" || no "derived table"
python3 - "$tmp/in.json" "$tmp/ws_d.json" <<'PY' && ok "--workspace derived: JSON says so; 80 feasible cycles inside other intervals" || no "derived study checks"
import json, sys
t, d = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert "workspace" not in t and d["workspace"] == "derived", d.get("workspace")
assert len(d["cycles"]) == 80
for x in d["cycles"]:
    assert x["infeasible"] == 0, x["cycle"]
    for v, (lo, hi) in zip(x["t_optimized"], x["intervals"]):
        assert lo <= v <= hi, (x["cycle"], v, lo, hi)
assert any(a["intervals"] != b["intervals"] for a, b in zip(t["cycles"], d["cycles"]))
assert d["total"]["loss_optimized"] < 0.85 * d["total"]["loss_baseline"]
PY

# --pareto (SPEC 11, issue 12): a small grid over row 5; the printed set is
# non-dominated among every point of pareto.csv, the printed numbers are the
# CSV's, and the default weights' point is printed (marked) exactly when no
# point dominates it
"$ZK" wall --pareto 0,1 --rows 5-5 --out "$tmp/par" > "$tmp/par.txt" 2>/dev/null || no "zk wall --pareto"
python3 - "$tmp/par.txt" "$tmp/par/pareto.csv" <<'PY' && ok "--pareto: the printed set is non-dominated, the default's point in it when not dominated" || no "--pareto set: $(head -5 "$tmp/par.txt")"
import csv, sys
rows = [l.split() for l in open(sys.argv[1]) if l[:1] == " " and l.split()[0][0].isdigit()]
pts = list(csv.DictReader(open(sys.argv[2])))
assert len(pts) == 4, len(pts)  # 1 x {0,1}^2, clearance moot without obstacles
key = lambda p: [float(p[k]) for k in ("time", "cond_t", "cond_r", "limits")]
sense = [1, 1, 1, -1]
def dom(a, b):
    return all(s * x <= s * y for s, x, y in zip(sense, a, b)) and any(s * x < s * y for s, x, y in zip(sense, a, b))
nd = [p for p in pts if not any(dom(key(q), key(p)) for q in pts)]
assert len(rows) == len(nd), (rows, nd)
printed = {tuple(float(x) for x in r[:4]) for r in rows}
want = {tuple(float(p[k]) for k in ("w_time", "w_cond", "w_limits", "w_clearance")) for p in nd}
assert printed == want, (printed, want)
for r in rows:  # the printed numbers are the point's, to the printed digits
    p = next(p for p in pts if tuple(float(p[k]) for k in ("w_time", "w_cond", "w_limits", "w_clearance")) == tuple(float(x) for x in r[:4]))
    assert abs(float(r[4]) - float(p["time"])) < 0.006 and abs(float(r[7]) - float(p["limits"])) < 6e-5, (r, p)
d = [p for p in pts if p["default"] == "1"]
assert len(d) == 1 and d[0]["w_cond"] == "1" and d[0]["w_limits"] == "1"
marked = [r for r in rows if "default" in r]
assert (len(marked) == 1) == (d[0] in nd), (marked, d)
PY
out=$("$ZK" wall --pareto --grid 1,2/0/0/0 --rows 5-5 2>/dev/null)
echo "$out" | grep -q '^3 weight vectors' && echo "$out" | grep -q 'default' \
    && ok "--pareto --grid: a grid without the default gets it added" || no "--grid: $out"
bad --pareto 1/x/1/1
bad --pareto --grid 1/1/1
bad --grid 1,2
bad --pareto --json "$tmp/p.json"

# --obstacles (SPEC 10.4, issue 11): three runs; run a's table is today's
# (zk wall's, the optimizer-time column aside); the clearance report and CSV
"$ZK" wall --obstacles --json "$tmp/obs.json" --out "$tmp/obs" > "$tmp/obs.txt" 2>/dev/null || no "zk wall --obstacles"
[ "$(grep -c '^== run [abc]:' "$tmp/obs.txt")" -eq 3 ] && ok "--obstacles: three runs" || no "runs: $(grep '^==' "$tmp/obs.txt")"
awk '/^== run a/ {on = 1; next} /^$/ {on = 0} on {NF--; print}' "$tmp/obs.txt" > "$tmp/obs_a.txt"
awk '{NF--; print}' "$tmp/in.txt" | diff -q - "$tmp/obs_a.txt" > /dev/null \
    && ok "--obstacles: run a's numbers are today's" || no "run a differs: $(head -3 "$tmp/obs_a.txt")"
grep -q '^pose-set: [0-9]* of [0-9]* measured' "$tmp/obs.txt" && grep -q '^the criterion buys clearance in' "$tmp/obs.txt" \
    && ok "--obstacles: the pose-set count and where the criterion buys clearance" || no "clearance report"
python3 - "$tmp/obs.json" "$tmp/in.json" "$tmp/obs/clearance.csv" <<'PY' && ok "--obstacles: JSON (run a = today's cycles) and clearance.csv columns" || no "--obstacles JSON / CSV"
import csv, json, sys
d = json.load(open(sys.argv[1]))
today = json.load(open(sys.argv[2]))
assert sorted(d["runs"]) == ["a", "b", "c"]
assert d["runs"]["a"]["cycles"] == today["cycles"]
assert len(d["clearance_cycles"]) == 80 and set(d["clearance_cycles"][0]["b"]) >= {"clearance_baseline", "clearance_optimized"}
for k in ("pose_set_cycles", "criterion_buys_cycles", "criterion_buys_time_s"):
    assert k in d["clearance_total"], k
rows = list(csv.DictReader(open(sys.argv[3])))
assert list(rows[0]) == ["cycle", "row", "run", "clearance_baseline", "clearance_optimized", "time_baseline",
                         "time_optimized", "link", "obstacle", "track_spread"], list(rows[0])
assert len(rows) == 240 and {r["run"] for r in rows} == {"a", "b", "c"}
b = {int(r["cycle"]): r for r in rows if r["run"] == "b"}
for c in d["clearance_cycles"]:  # the CSV's numbers are the JSON's
    assert abs(float(b[c["cycle"]]["clearance_optimized"]) - c["b"]["clearance_optimized"]) < 1e-8
PY
plots_drawn "section 8 --obstacles" "$tmp/obs" track_hist.png distance_hist.png cycles.png clearance.png
plots_drawn "section 8 --pareto" "$tmp/par" pareto.png
# nothing infeasible, nothing inside an obstacle: neither is marked
has_area "$tmp/out/cycles.png" "$INFEASIBLE_SHADE" || has_area "$tmp/obs/clearance.png" "$NEGATIVE_SHADE" &&
    no "section 8: an infeasible or negative-clearance mark where there is none" ||
    ok "section 8: no infeasible cycle and no negative clearance marked"
bad --obstacles --sweep-time-weight 1,2

# --pareto through zkd (fresh request ids per weight vector): the same set
NS2=zk-wallp-$$
trap 'cleanup; zk_netns_down "$NS2"' EXIT
if [ "$(id -u)" -eq 0 ] && zk_netns_up "$NS2"; then
    ip netns exec "$NS2" "$ZKD" --lcm-url "$URL" --log-level warn 2>/dev/null &
    zpid=$!
    sleep 0.3
    a=$(ip netns exec "$NS2" timeout 60 "$ZK" wall --lcm "$URL" --rows 5-5 --pareto 0,1 2>/dev/null)
    [ -n "$a" ] && [ "$a" = "$(cat "$tmp/par.txt")" ] && ok "--pareto through zkd equals the in-process set" || no "LCM pareto: $a"
    # the clearance study through zkd: the obstacles travel on the wire
    ip netns exec "$NS2" timeout 60 "$ZK" wall --lcm "$URL" --rows 5-5 --obstacles --json "$tmp/olcm.json" > /dev/null 2>&1
    "$ZK" wall --rows 5-5 --obstacles --json "$tmp/oin.json" > /dev/null 2>&1
    python3 - "$tmp/oin.json" "$tmp/olcm.json" <<'PY' && ok "--obstacles through zkd equals the in-process study" || no "LCM --obstacles differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    for r in d["runs"].values():
        r["total"].pop("optimizer_s")
assert a == b
assert a["clearance_total"]["b"]["clearance_optimized"] > 0
PY
    kill -TERM "$zpid"; zk_wait_bounded "$zpid" 10 "zkd on SIGTERM" || no "zkd did not stop cleanly"
else
    no "the LCM --pareto needs root and a network namespace"
fi

# --obstacles --write-requests: run b's requests carry their cycle's
# obstacles (SPEC 10.4: 13 to 22 boxes) and replay to run b's answer
"$ZK" wall --obstacles --rows 5-5 --write-requests "$tmp/oreq" --json "$tmp/oreq.json" > /dev/null 2>&1 || no "--obstacles --write-requests"
python3 - "$tmp/oreq" "$tmp/oreq.json" <("$ZK" optimize "$tmp/oreq/cycle_37.json") <<'PY' && ok "--obstacles --write-requests: the obstacles in every request, cycle 37 replays to run b's t" || no "--obstacles requests"
import glob, json, sys
files = sorted(glob.glob(sys.argv[1] + "/cycle_*.json"))
assert len(files) == 40, len(files)
for f in files:
    n = len(json.load(open(f)).get("obstacles", []))
    assert 13 <= n <= 22, (f, n)
b = [c for c in json.load(open(sys.argv[2]))["runs"]["b"]["cycles"] if c["cycle"] == 37][0]
r = json.load(open(sys.argv[3]))
assert r["solutions"] == b["t_optimized"], (r["solutions"], b["t_optimized"])
assert r["clearance"] > 0
PY

# a baseline on a track limit has an infinite loss (criterion 5): the JSON
# says null (it stays JSON), the table's change column "-" (not -nan%)
python3 -c "import json, sys; j = json.load(open('jobs/section8.json')); j['request']['extaxis_bounds'] = [-1.132, 1.203]; j['baseline']['follow_offset'] = 1.5; json.dump(j, open(sys.argv[1], 'w'))" "$tmp/lim.json"
"$ZK" wall --job "$tmp/lim.json" --json "$tmp/lim.out.json" > "$tmp/lim.txt" 2> /dev/null
python3 - "$tmp/lim.out.json" <<'PY' && grep -q '^wall .* inf .*  -  ' "$tmp/lim.txt" && ! grep -q nan "$tmp/lim.txt" \
    && ok "an infinite baseline loss: null in the JSON, '-' for its change in the table" || no "infinite loss: $(tail -1 "$tmp/lim.txt")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["total"]["loss_baseline"] is None
assert any(c["loss_baseline"] is None for c in d["cycles"])
PY

# Every plot of every shipped job, of a 5-row job (no row after
# follow_from_row: no distance_hist.png, the JSON's distance_rows_none_*
# null), an 85-cycle job (follow_from_row 3: rows 4-10) and a job with
# infeasible cycles and negative clearance (10-layer stacks above the
# helpers): zk wall --obstacles with a slice and a trace, and --pareto.
# Small budgets here; make test-deep (ZK_WALL_DEEP=1): the jobs' own
# budgets and the default grid.
if [ "${ZK_WALL_DEEP:-0}" = 1 ]; then budget=(); grid=(--pareto); else budget=(--max-feval 5); grid=(--pareto 1/0,1/1/1); fi
# a job that collides or has infeasible cycles needs zk wall's --allow-* options where it has them
read -r -a allow <<< "$("$ZK" wall --help 2>&1 | grep -o -- '--allow-[a-z-]*' | sort -u | tr '\n' ' ')"
plots_job() { # NAME JOB SLICE_CYCLE [nopareto]
    local n=$1 j=$2 k=$3 d=$tmp/plots_$1 want
    "$ZK" wall --job "$j" --obstacles "${budget[@]}" "${allow[@]}" --out "$d" --json "$d/wall.json" \
        --slice "$k,0,2" --step 0.1 --progress "$k" > "$d.txt" 2>&1 || no "$n: zk wall --obstacles: $(tail -1 "$d.txt")"
    want=(track_hist.png cycles.png slice.png progress.png clearance.png)
    grep -qx 'distance_row_first,0' "$d/study.csv" 2> /dev/null || want+=(distance_hist.png)
    plots_drawn "$n" "$d" "${want[@]}"
    [ -z "${4:-}" ] || return 0
    "$ZK" wall --job "$j" --obstacles "${budget[@]}" "${allow[@]}" "${grid[@]}" --out "$d/par" > "$d.par.txt" 2>&1 ||
        no "$n: zk wall --pareto: $(tail -1 "$d.par.txt")"
    plots_drawn "$n --pareto" "$d/par" pareto.png
}
for j in jobs/*.json; do plots_job "$(basename "$j" .json)" "$j" 1; done
plots_job rows5 tests/data/job_5_rows.json 1
m="5 rows: no row after follow_from_row 5: distance_rows_none_* null, distance_hist.png not drawn and said so"
python3 - "$tmp/plots_rows5/wall.json" <<'PY' && grep -q '^wall-plots: distance_hist.png not drawn: no row after follow_from_row 5' "$tmp/plots_rows5/plots.err" && ok "$m" || no "$m: $(cat "$tmp/plots_rows5/plots.err")"
import json, sys
d = json.load(open(sys.argv[1]))
for r in d["runs"].values():
    t = r["total"]
    assert t["distance_rows_none_min"] is None and t["distance_rows_none_mean"] is None, t
    assert not [k for k in t if k.startswith("distance_rows_") and "none" not in k], t
assert len(d["runs"]["a"]["cycles"]) == 40
PY
plots_job cycles85 tests/data/job_85_cycles.json 81
m="85 cycles: the plots' extent is 85 cycles, |t - x| over rows 4-10 (distance_rows_4_10_*)"
python3 - "$tmp/plots_cycles85/wall.json" "$tmp/plots_cycles85/cycles.csv" "$tmp/plots_cycles85/study.csv" <<'PY' && ok "$m" || no "$m"
import csv, json, sys
d = json.load(open(sys.argv[1]))
t = d["runs"]["b"]["total"]
assert t["distance_rows_4_10_min"] >= 0 and t["distance_rows_4_10_mean"] > 0, t
assert max(int(r["cycle"]) for r in csv.DictReader(open(sys.argv[2]))) == 85
s = dict(l.strip().split(",") for l in open(sys.argv[3]))
assert (s["cycles"], s["follow_from_row"], s["distance_row_first"], s["distance_row_last"]) == ("85", "3", "4", "10"), s
PY
plots_job infeasible tests/data/job_infeasible.json 12 nopareto
f=$tmp/plots_infeasible
has_area "$f/cycles.png" "$INFEASIBLE_SHADE" && has_area "$f/clearance.png" "$NEGATIVE_SHADE" && has_area "$f/slice.png" "$SLICE_GREY" &&
    grep -q 'cycles without a feasible optimized path' "$f.txt" &&
    ok "infeasible cycles shaded in cycles.png, negative clearance in clearance.png, infeasible cells grey in slice.png" ||
    no "infeasible job: the marks are missing"

