#!/usr/bin/env bash
# tests/check_job.sh BUILD - jobs as data (SPEC 11) from the command line:
# zk job check on the shipped jobs (exit 0) and on bad and unreachable
# ones (exit 2, the key or the pair named); zk wall --job on the section-8
# job equals zk wall bit for bit (table, JSON, requests; timing aside) and
# needs no file at run time; the example jobs run, their requests carry
# the obstacles and replay through zk optimize; options against the job;
# a job naming its model (SPEC 12.3) on a shifted and a turned track.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
tmp=$(mktemp -d)
. tests/checklib.sh
trap 'rm -rf "$tmp"' EXIT
ZKN=$(realpath "$B/bin/zk") # native: the whole-wall runs (too slow under valgrind)

# (every shipped job's baseline chain feasible, with and without obstacles:
# reference 11.5 evaluates it either way)
for j in section8 door_window corner house irb4600_wall; do
    for o in "" --obstacles; do
        out=$("$ZK" job check $o "jobs/$j.json" 2>&1)
        rc=$?
        [ "$rc" -eq 0 ] && [ "$(echo "$out" | wc -l)" -eq 2 ] && echo "$out" | head -1 | grep -q "every pose reachable$" &&
            echo "$out" | tail -1 | grep -q "^jobs/$j.json: every baseline cycle has a feasible path (" &&
            ok "zk job check $o jobs/$j.json: $(echo "$out" | tail -1 | sed 's/^[^:]*: //')" || no "zk job check $o jobs/$j.json (exit $rc): $out"
    done
done

# bad files: one line naming the key, exit 2
printf '{"format": "zednik-job-1", "walls": [{}, {"direction_deg": 195}], "pallets": [{}, {"centre_x": -0.7}]}' > "$tmp/angle.json"
expect_error "a wall at 195 deg is named" 2 "walls[1].direction_deg: 195 must be within (-180, 180]" \
    "$ZK" job check "$tmp/angle.json"
printf '{"format": "zednik-job-1", "walls": [{}], "pallets": [{}]}' > "$tmp/few.json"
expect_error "too few pallet pairs" 2 "pallets: 40 pairs for the walls' 80 laid pairs" "$ZK" job check "$tmp/few.json"
printf '{"format": "zednik-job-1", "walls": [{"opening": []}], "pallets": [{}, {}]}' > "$tmp/key.json"
expect_error "an unknown key" 2 "walls[0]: unknown key 'opening'" "$ZK" job check "$tmp/key.json"
# issue 19: a brick that breaks every derived position is blamed on the brick
# (main: "walls[0].start: ... y = -nan"); a value past its bound shows it
printf '{"format": "zednik-job-1", "brick": [1e308, 0.3, 0.25], "walls": [{}], "pallets": [{}, {}]}' > "$tmp/brick.json"
expect_error "a brick of 1e308 m is named" 2 "brick.json: brick[0]: 1e+308 m must be <= 2 m" "$ZK" job check "$tmp/brick.json"
printf '{"format": "zednik-job-1", "walls": [{"start": [-2, 1e300]}], "pallets": [{}, {}]}' > "$tmp/far.json"
expect_error "a wall 1e300 m away is named, in few digits" 2 "walls[0].start[1]: 1e+300 m must be within [-100, 100] m" \
    "$ZK" job check "$tmp/far.json"
printf '{"format": "zednik-job-1", "walls": [{}], "pallets": [{}, {}], "request": {"clearance_margin": 1.0000001}}' > "$tmp/margin.json"
expect_error "a margin just past 1 m shows it" 2 "request.clearance_margin: 1.0000001 m outside [0, 1]" \
    "$ZK" job check "$tmp/margin.json"
# SPEC 11.4: values that would make invalid obstacles and openings outside
# their wall are one line naming the job key, never blamed on reach; a job's
# syntax error has its line and column, as a request's has
job() { printf '{"format": "zednik-job-1", "walls": [%s], "pallets": [%s]%s}' "$1" "$2" "${3:-}" > "$tmp/$4.json"; }
job '{}' '{"base": 0}, {"centre_x": -0.7}' '' base0
expect_error "pallet base 0 with obstacles on is named" 2 \
    "base0.json: pallets[0].base: 0 m must be >= 0.001 m (1 mm) with obstacles on: the pallet's base is an obstacle box" \
    "$ZK" job check "$tmp/base0.json"
job '{}' '{"base": 0}, {"centre_x": -0.7}' ', "request": {"obstacles": false}' base0n
"$ZK" wall --job "$tmp/base0n.json" --obstacles > /dev/null 2> "$tmp/base0n.err"
[ $? -eq 2 ] && [ "$(head -1 "$tmp/base0n.err")" = "pallets[0].base: 0 m must be >= 0.001 m (1 mm) with obstacles on: the pallet's base is an obstacle box" ] &&
    ! grep -q "half_extents" "$tmp/base0n.err" && ok "zk wall --obstacles refuses base 0 of a job without obstacles, by key" ||
    no "base 0 with --obstacles: $(head -2 "$tmp/base0n.err")"
job '{"pairs": 8, "rows": 8, "openings": [[2250, 3250, 0, 1500]]}' '{}, {"centre_x": -0.7}' '' mm
expect_error "openings in millimetres are refused, the order and units named" 2 \
    "mm.json: walls[0].openings[0]: [2250, 3250, 0, 1500] lies outside the wall: want [u0, u1, z0, z1] in metres" \
    "$ZK" job check "$tmp/mm.json"
job '{}' '{}, {"centre_x": -0.7}' ', "nozzle": {"position": [2.2, 0, -0.5]}' nozzle
expect_error "a nozzle below the floor is named" 2 "nozzle.position[2]: -0.5 must be > 0 (above the floor)" \
    "$ZK" job check "$tmp/nozzle.json"
job '{}' '{}, {"centre_x": -0.7}' ', "brick": [0.25, 0.0003, 0.25]' brick0
expect_error "a degenerate brick is named" 2 "brick[1]: 0.0003 m must be >= 0.001 m (1 mm): want metres" \
    "$ZK" job check "$tmp/brick0.json"
job '{"direction_deg": -90}' '{}, {"centre_x": -0.7}' '' face
expect_error "a perpendicular wall without its face is named" 2 "face.json: walls[0].face: missing (want \"left\" or \"right\"" \
    "$ZK" job check "$tmp/face.json"
printf '{"format": "zednik-job-1",\n "walls": [{}]\n "pallets": [{}, {}]}\n' > "$tmp/syntax.json"
expect_error "a job's syntax error has its line and column" 2 "syntax.json: JSON line 3 column 10: '}' expected near '\"pallets\"'" \
    "$ZK" job check "$tmp/syntax.json"
# a wall across the track's strip: named, exit 2, before any pose; zk wall too
job '{"rows": 8}, {"start": [-0.5, -1.0], "direction_deg": 90, "face": "right", "pairs": 4, "rows": 1}' '{}, {"centre_x": -0.7}' '' strip
"$ZK" job check "$tmp/strip.json" > "$tmp/strip.out" 2> /dev/null
rc=$?
[ "$rc" -eq 2 ] && grep -q "^walls\[1\]: its footprint (from (-0.5000, -1.0000) to (-0.5000, 1.0000), 0.3 m deep) crosses the track's strip" "$tmp/strip.out" &&
    [ "$(grep -c '^cycle' "$tmp/strip.out")" -eq 0 ] && ok "a wall across the track's strip is refused by name" ||
    no "the strip (exit $rc): $(head -2 "$tmp/strip.out")"
"$ZK" wall --job "$tmp/strip.json" > /dev/null 2> "$tmp/strip.err"
[ $? -eq 2 ] && grep -q "^walls\[1\]: its footprint" "$tmp/strip.err" && ok "zk wall --job refuses it too" ||
    no "zk wall --job on the strip job: $(head -2 "$tmp/strip.err")"
# walls laid through each other are refused, naming both and the row;
# walls that touch (one's pairs ending where the next one's begin, its even
# rows too) and a corner's interleaved rows (jobs/corner.json) are not
job '{"start": [-2.0, 2.0], "pairs": 6, "rows": 3}, {"start": [-0.5, 1.0], "direction_deg": 90, "face": "left", "pairs": 3, "rows": 2}' \
    '{}, {"centre_x": -0.7}' '' crossing
out=$("$ZK" job check "$tmp/crossing.json" 2>/dev/null)
[ $? -eq 2 ] && echo "$out" | grep -qx "walls\[0\] and walls\[1\]: their pairs of row 1 overlap (the walls would be laid through each other); move one: walls may touch, as at a corner, not cross" &&
    ok "walls laid through each other are refused, naming both and the row" || no "crossing walls: $out"
job '{"start": [-2.0, 2.0], "pairs": 2, "rows": 4}, {"start": [-1.0, 2.0], "pairs": 2, "rows": 4}' '{}, {"centre_x": -0.7}' '' touching
out=$("$ZK" job check "$tmp/touching.json" 2>/dev/null)
[ $? -eq 0 ] && ! echo "$out" | grep -q "overlap" && "$ZK" job check jobs/corner.json > /dev/null 2>&1 &&
    ok "walls that touch, and a corner's interleaved rows, are not refused" || no "touching walls: $out"
# an explicit face away from the track axis fails as reach: the check adds a
# hint naming the key (once, after the poses; the default face gets none)
job '{"face": "left"}' '{}, {"centre_x": -0.7}' '' faceaway
out=$("$ZK" job check "$tmp/faceaway.json" 2>/dev/null)
[ $? -eq 2 ] && [ "$(echo "$out" | grep -c '^walls\[0\].face: "left" is the face away from the track axis, so the robot would reach over the wall; its poses above may want "right"')" -eq 1 ] &&
    ! "$ZK" job check jobs/corner.json 2>&1 | grep -q 'face away' &&
    ok "an explicit face away from the track gets a hint naming walls[0].face" || no "the face hint: $(echo "$out" | tail -2)"
# a wall standing on a pallet or on the nozzle's stand: named, summed up as what it is
job '{"start": [0.0, -1.5], "pairs": 2, "rows": 2}' '{}, {"centre_x": -0.7}' '' onpallet
out=$("$ZK" job check "$tmp/onpallet.json" 2> "$tmp/onpallet.err")
[ $? -eq 2 ] && echo "$out" | grep -qx "walls\[0\] and pallets\[0\]: the wall's bottom row stands on the pallet's footprint; move one of them" &&
    grep -qx "zk job: $tmp/onpallet.json: 1 wall on a pallet or the nozzle's stand" "$tmp/onpallet.err" &&
    ok "a wall on a pallet is refused, naming both" || no "a wall on a pallet: $out $(cat "$tmp/onpallet.err")"
job '{"start": [2.2, 1.0], "direction_deg": 90, "face": "right", "pairs": 2, "rows": 2}' '{}, {"centre_x": -0.7}' \
    ', "nozzle": {"position": [2.2, 1.5, 1.0]}' onnozzle
out=$("$ZK" job check "$tmp/onnozzle.json" 2>/dev/null)
[ $? -eq 2 ] && echo "$out" | grep -q "^walls\[0\] and nozzle.position: the wall's bottom row stands on the nozzle's stand" &&
    ok "a wall on the nozzle's stand is refused" || no "a wall on the nozzle: $out"
# refusals before the reach check are said as what they are, never as reach
# (the issue: "NOT reachable", "1 poses or groups out of reach"): a wall
# into the strip, a pallet base 0 with --obstacles, a settings refusal
summary() { # NAME WHAT FILE CYCLES WALL [ARGS..]: zk job check's summary lines, exit 2; zk wall's last
    # line (WALL "same": the same phrase; else a pattern it must match), exit 2; no "reach" in either
    local n=$1 what=$2 f=$3 nc=$4 wall=$5; shift 5
    "$ZK" job check "$@" "$tmp/$f.json" > "$tmp/$f.s.out" 2> "$tmp/$f.s.err"
    local rc=$?
    "$ZK" wall --job "$tmp/$f.json" "$@" > /dev/null 2> "$tmp/$f.w.err"
    local rcw=$?
    [ "$wall" = same ] && wall="^zk wall: $tmp/$f.json: $what (listed above; see zk job check)\$"
    [ "$rc" -eq 2 ] && [ "$rcw" -eq 2 ] &&
        [ "$(tail -1 "$tmp/$f.s.out")" = "$tmp/$f.json: $nc cycles (0 pairs skipped at openings), refused before the reach check (above)" ] &&
        [ "$(cat "$tmp/$f.s.err")" = "zk job: $tmp/$f.json: $what" ] && tail -1 "$tmp/$f.w.err" | grep -q "$wall" &&
        ! grep -q "reach" "$tmp/$f.s.err" "$tmp/$f.w.err" && ok "$n: '$what', never reach" ||
        no "$n (exit $rc, $rcw): $(tail -1 "$tmp/$f.s.out"; cat "$tmp/$f.s.err"; tail -1 "$tmp/$f.w.err")"
}
job '{"start": [-2, 0.6499]}' '{}, {"centre_x": -0.7}' '' strip1
summary "a wall into the strip" "1 wall crosses the track's strip" strip1 80 same
job '{"start": [-2, 0.6499], "rows": 2}, {"start": [2, -0.6499], "direction_deg": 180, "rows": 2}' '{}, {"centre_x": -0.7}' '' strip2
summary "two walls into the strip" "2 walls cross the track's strip" strip2 32 same
summary "pallet base 0 with --obstacles on a job without them" "1 job value refused" base0n 80 same --obstacles
summary "walls laid through each other" "1 pair of walls laid through each other" crossing 24 same
python3 - "$tmp/accel.json" <<'PY' || no "writing the accel job"
import json, sys
j = json.load(open("jobs/section8.json"))
j.setdefault("request", {})["time_model"] = "accel"
json.dump(j, open(sys.argv[1], "w"))
PY
# (zk wall refuses the setting first, naming the key: its own line)
summary "section 8 with time_model accel (a settings refusal)" "1 job value refused" accel 80 \
    '^zk wall: .*request.time_model: "accel" needs acceleration limits'
# the issue's L-shaped job: a window, a wall at -60 deg, two unequal pallets, obstacles on
job '{"start": [-2.0, 2.0], "pairs": 5, "rows": 6, "openings": [[0.75, 1.75, 0.5, 1.0]]}, {"start": [0.7, 2.0], "direction_deg": -60, "pairs": 2, "rows": 6}' \
    '{"centre_x": 0.6, "depth_rows": 3, "layers": 6}, {"centre_x": -0.8, "depth_rows": 2, "layers": 4}' ', "request": {"obstacles": true}' ell
out=$("$ZK" job check "$tmp/ell.json" 2>&1)
[ $? -eq 0 ] && [ "$out" = "$tmp/ell.json: 36 cycles (6 pairs skipped at openings), every pose reachable
$tmp/ell.json: every baseline cycle has a feasible path (least clearance 0.0321 m)" ] &&
    ok "the L-shaped job (window, -60 deg, unequal pallets, obstacles) passes the check" || no "the L-shaped job: $out"
expect_error "zk wall refuses a bad job" 2 "$tmp/key.json: walls[0]: unknown key 'opening'" "$ZK" wall --job "$tmp/key.json"
expect_error "a missing job file" 2 "cannot open" "$ZK" job check "$tmp/none.json"
expect_error "zk job wants check" 2 "usage: zk job check JOB.json" "$ZK" job verify jobs/corner.json

# an unreachable eleventh row: named pair by pair, exit 2, and zk wall refuses it
printf '{"format": "zednik-job-1", "walls": [{"rows": 11}], "pallets": [{}, {"centre_x": -0.7}, {"centre_x": -2.0}]}' \
    > "$tmp/high.json"
"$ZK" job check "$tmp/high.json" > "$tmp/high.out" 2> "$tmp/high.err"
rc=$?
[ "$rc" -eq 2 ] && grep -q '^cycle 81: walls\[0\] row 11 pair 0 place at (-1.7500, 2.0000, 2.8000): no track position' "$tmp/high.out" &&
    ! grep -q 'row 10 ' "$tmp/high.out" && grep -q 'NOT reachable' "$tmp/high.out" &&
    [ "$(cat "$tmp/high.err")" = "zk job: $tmp/high.json: $(grep -c '^cycle' "$tmp/high.out") poses or groups out of reach" ] &&
    ok "an unreachable row: refused with its pairs named ($(grep -c '^cycle' "$tmp/high.out") poses)" ||
    no "unreachable row (exit $rc): $(head -3 "$tmp/high.out")"
"$ZK" wall --job "$tmp/high.json" > "$tmp/wall.out" 2> "$tmp/wall.err"
rc=$?
[ "$rc" -eq 2 ] && [ ! -s "$tmp/wall.out" ] && grep -q 'walls\[0\] row 11 pair 0 place' "$tmp/wall.err" &&
    tail -1 "$tmp/wall.err" | grep -q "out of reach" && ok "zk wall --job checks first and refuses the unreachable job" ||
    no "zk wall --job on an unreachable job (exit $rc): $(tail -2 "$tmp/wall.err")"

# SPEC 11.4: a job stacked too high (10-layer pallets: 2.65 m, above the
# helpers' z = 1.9) collides on its baseline; the check names the cycle,
# link, pallet stack and clearance, counts the cycles and refuses it (2)
# unless --allow-collisions; zk wall --job does the same, then exits 1 for
# its infeasible optimized cycles unless --allow-infeasible; no nan anywhere
printf '{"format": "zednik-job-1", "walls": [{}], "pallets": [{"layers": 10}, {"centre_x": -0.7, "layers": 10}]}' \
    > "$tmp/tall.json"
"$ZK" job check "$tmp/tall.json" > "$tmp/tall.out" 2> "$tmp/tall.err"
rc=$?
nb=$(sed -n 's/.*: \([0-9]*\) of 80 baseline cycles without a feasible path: \1 collide (clearance at or below request.clearance_margin 0 m, SPEC 10.3)$/\1/p' "$tmp/tall.out")
[ "$rc" -eq 2 ] && [ "${nb:-0}" -gt 0 ] && [ "$(grep -c '^cycle [0-9]* (walls\[0\] row 1 pair [0-9]): baseline clearance -0.1200 m (at or below the margin 0 m): forearm against pallets\[0\] depth row 1 \(right\|left\) stack, at the pallets\[0\] approach helper$' "$tmp/tall.out")" -eq "$nb" ] &&
    [ "$(wc -l < "$tmp/tall.err")" -eq 1 ] && grep -q "$nb of 80 baseline cycles without a feasible path (--allow-infeasible-baseline accepts them)" "$tmp/tall.err" &&
    ok "a job stacked too high: refused, $nb colliding baseline cycles named (link, pallet stack, clearance)" ||
    no "stacked too high (exit $rc): $(head -2 "$tmp/tall.out"; cat "$tmp/tall.err")"
for flag in --allow-infeasible-baseline --allow-collisions; do # (the old name stays)
    "$ZK" job check $flag "$tmp/tall.json" > "$tmp/tall2.out" 2> "$tmp/tall2.err"
    rc=$?
    [ "$rc" -eq 0 ] && [ ! -s "$tmp/tall2.err" ] && cmp -s "$tmp/tall.out" "$tmp/tall2.out" &&
        ok "zk job check $flag: the same list, exit 0" || no "$flag (exit $rc): $(cat "$tmp/tall2.err")"
done
"$ZKN" wall --job "$tmp/tall.json" > "$tmp/tw.out" 2> "$tmp/tw.err"
rc=$?
[ "$rc" -eq 2 ] && [ ! -s "$tmp/tw.out" ] && [ "$(grep -c '^cycle .*: baseline clearance' "$tmp/tw.err")" -eq "$nb" ] &&
    tail -1 "$tmp/tw.err" | grep -q "$nb of 80 baseline cycles without a feasible path .*--allow-infeasible-baseline runs it" &&
    ok "zk wall --job refuses the colliding job before any cycle (exit 2)" || no "zk wall --job tall (exit $rc): $(tail -1 "$tmp/tw.err")"
"$ZKN" wall --job "$tmp/tall.json" --allow-infeasible-baseline > "$tmp/tw.out" 2> "$tmp/tw.err"
rc=$?
ni=$(sed -n 's/^(\([0-9]*\) cycles without a feasible optimized path)$/\1/p' "$tmp/tw.out")
[ "$rc" -eq 1 ] && [ "${ni:-0}" -gt 0 ] && grep -q "^zk wall: $ni optimized cycles without a feasible path (see the table; --allow-infeasible accepts them)$" "$tmp/tw.err" &&
    grep -q "^obstacles: each cycle's (SPEC 11.2); least clearance -0.1200 m baseline, -0.1200 m optimized$" "$tmp/tw.out" &&
    ! grep -qi nan "$tmp/tw.out" "$tmp/tw.err" && grep -q '^wall ' "$tmp/tw.out" &&
    ok "--allow-infeasible-baseline: the study runs, exit 1 for its $ni infeasible optimized cycles, negative clearance as it is, no nan" ||
    no "zk wall --allow-collisions (exit $rc): $(tail -2 "$tmp/tw.out"; tail -1 "$tmp/tw.err")"
"$ZKN" wall --job "$tmp/tall.json" --allow-collisions --allow-infeasible --obstacles --json "$tmp/tw.json" > "$tmp/tw.out" 2> "$tmp/tw.err"
rc=$?
[ "$rc" -eq 0 ] && ! grep -qi nan "$tmp/tw.out" "$tmp/tw.err" "$tmp/tw.json" && grep -q '^wall .*-0.1200' "$tmp/tw.out" &&
    python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$tmp/tw.json" &&
    ok "--obstacles --allow-infeasible on it: exit 0, the clearance table negative as it is, no nan, JSON parses" ||
    no "zk wall --obstacles tall (exit $rc): $(grep -i nan "$tmp/tw.out" | head -2; tail -1 "$tmp/tw.err")"
# reference 11.5: the check's count is the study's "N cycles without a
# feasible baseline path", every such cycle named with its reason (a
# collision, path points without IK, a request that cannot be prepared):
# (A) the house without its nozzle key, (B) a wall perpendicular to the
# track on its right, the pallets moved off its footprint, (C) a wall at 180
# deg behind the pallets (6 rows); each with obstacles (the job's default)
# and without
python3 - "$tmp" <<'PY' || no "writing the jobs A, B, C"
import json, sys
h = json.load(open("jobs/house.json"))
del h["nozzle"]
P = [{}, {"centre_x": -0.7}]
jobs = {"A": h, "B": {"format": "zednik-job-1", "pallets": [{"centre_x": -0.7}, {"centre_x": -1.9}],
                      "walls": [{"start": [1, -1], "direction_deg": -90, "pairs": 2, "face": "left"}]},
        "C": {"format": "zednik-job-1", "pallets": P, "walls": [{"start": [2, -2.5], "direction_deg": 180, "rows": 6}]}}
for k, j in jobs.items():
    json.dump(j, open("%s/feas%s.json" % (sys.argv[1], k), "w"))
    j.setdefault("request", {})["obstacles"] = False
    json.dump(j, open("%s/feas%s0.json" % (sys.argv[1], k), "w"))
PY
for f in feasA feasB feasC feasA0 feasB0 feasC0; do
    "$ZK" job check "$tmp/$f.json" > "$tmp/$f.out" 2> "$tmp/$f.err"
    rc=$?
    nc=$(sed -n 's/^.*: \([0-9]*\) of [0-9]* baseline cycles without a feasible path: .*/\1/p' "$tmp/$f.out")
    "$ZKN" wall --job "$tmp/$f.json" --allow-infeasible-baseline --allow-infeasible > "$tmp/$f.w" 2> /dev/null
    ns=$(sed -n 's/^(\([0-9]*\) cycles without a feasible baseline path: .*/\1/p' "$tmp/$f.w")
    [ "$rc" -eq 2 ] && [ -n "$nc" ] && [ "$nc" = "${ns:-x}" ] && [ "$(grep -c '^cycle [0-9]* (walls\[[0-9]\] row [0-9]* pair [0-9]*): baseline ' "$tmp/$f.out")" -eq "$nc" ] &&
        grep -q "^zk job: $tmp/$f.json: $nc of [0-9]* baseline cycles without a feasible path (--allow-infeasible-baseline accepts them)$" "$tmp/$f.err" &&
        ok "$f: zk job check counts and names the study's $ns cycles without a feasible baseline path" ||
        no "$f (exit $rc): the check's $nc against the study's $ns: $(tail -1 "$tmp/$f.out")"
done
# their reasons: B has all three (cycles 2, 4, 6, 8: the start has no IK)
grep -q "^$tmp/feasB.json: 20 of 20 baseline cycles without a feasible path: 1 collides (clearance at or below request.clearance_margin 0 m, SPEC 10.3), 15 with path points without an admissible IK solution, 4 whose request cannot be prepared$" "$tmp/feasB.out" &&
    [ "$(grep -c '^cycle [2468] (walls\[0\] row [1-4] pair 1): baseline request cannot be prepared: poses\[0\]: start pose: no admissible IK solution at start_extaxis .*(poses\[0\]: the start, cycle [1357].s walls\[0\] row [1-4] pair 0 depart, at t = ' "$tmp/feasB.out")" -eq 4 ] &&
    grep -q '^cycle 1[0-6] (walls\[0\] row [5-8] pair [01]): baseline path: [0-9]* path points\? without an admissible IK solution at the baseline track values: the ' "$tmp/feasB.out" &&
    ok "B: collisions, points without IK and unprepared requests, each named" || no "B's reasons: $(grep -v '^cycle' "$tmp/feasB.out")"
grep -q '^cycle 17 (walls\[3\] row 1 pair 0): baseline path: 2 path points without an admissible IK solution at the baseline track values: the nozzle depart (walls\[3\] orientation) (t = 0.0000), entry point 1 of 5 toward the walls\[3\] row 1 pair 0 approach (t = -1.0000)$' "$tmp/feasA.out" &&
    ok "A: the house's default nozzle depart has no IK at the baseline's t, named" || no "A's reason: $(grep '^cycle 17' "$tmp/feasA.out")"
"$ZK" job check --allow-infeasible-baseline "$tmp/feasC.json" > "$tmp/feasC2.out" 2> "$tmp/feasC2.err"
rc=$?
"$ZKN" wall --job "$tmp/feasC.json" > /dev/null 2> "$tmp/feasC.werr"
rcw=$?
[ "$rc" -eq 0 ] && [ ! -s "$tmp/feasC2.err" ] && cmp -s "$tmp/feasC.out" "$tmp/feasC2.out" && [ "$rcw" -eq 2 ] &&
    [ "$(grep -c '^cycle .*: baseline ' "$tmp/feasC.werr")" -eq 37 ] &&
    tail -1 "$tmp/feasC.werr" | grep -q "^zk wall: $tmp/feasC.json: 37 of 48 baseline cycles without a feasible path (listed above; see zk job check; --allow-infeasible-baseline runs it)$" &&
    ok "C: --allow-infeasible-baseline accepts it (exit 0); zk wall --job refuses it first (exit 2)" ||
    no "C accepted / refused (exit $rc, $rcw): $(tail -1 "$tmp/feasC.werr")"
# a row with nothing feasible: its changes are "-" (0 / 0), never -nan%, in
# the table and the sweep's
printf '{"format": "zednik-job-1", "walls": [{"pairs": 7, "rows": 1}], "pallets": [{"layers": 10}]}' > "$tmp/row1.json"
"$ZKN" wall --job "$tmp/row1.json" --allow-collisions --allow-infeasible > "$tmp/r1.out" 2>&1 && 
    "$ZKN" wall --job "$tmp/row1.json" --allow-collisions --allow-infeasible --sweep-time-weight 1,2 >> "$tmp/r1.out" 2>&1 &&
    grep -q '^1 .* 0.00     0.00        -      0.00      0.00        -  ' "$tmp/r1.out" && grep -q '^2 .* 0.00        -  ' "$tmp/r1.out" &&
    ! grep -qi nan "$tmp/r1.out" && ok "a row with nothing feasible: '-' for its changes, no nan" ||
    no "nothing feasible: $(grep -i nan "$tmp/r1.out" | head -2)"
# eight default pallets: more boxes than a request holds, refused once
# naming the pallets (never merged: reference 11.4), not one line per cycle
printf '{"format": "zednik-job-1", "walls": [{}], "pallets": [{}, {}, {}, {}, {}, {}, {}, {}]}' > "$tmp/eight.json"
"$ZK" job check "$tmp/eight.json" > "$tmp/eight.out" 2> "$tmp/eight.err"
rc=$?
[ "$rc" -eq 2 ] && [ "$(grep -c '^request.obstacles: 80 cycles (1 .. 80) need more obstacle boxes than a request holds (64); .*: pallets\[0\] 9, .* pallets\[7\] 9; ' "$tmp/eight.out")" -eq 1 ] &&
    [ "$(wc -l < "$tmp/eight.out")" -eq 2 ] && ! grep -q "out of reach" "$tmp/eight.err" && [ "$(wc -l < "$tmp/eight.err")" -eq 1 ] &&
    ok "eight default pallets: refused once naming the pallets" || no "eight pallets (exit $rc): $(head -c 400 "$tmp/eight.out"; cat "$tmp/eight.err")"
"$ZK" wall --job "$tmp/eight.json" > /dev/null 2> "$tmp/eight.err"
rc=$?
[ "$rc" -eq 2 ] && [ "$(wc -l < "$tmp/eight.err")" -eq 2 ] && tail -1 "$tmp/eight.err" | grep -q "more obstacles in a cycle than a request holds" &&
    ok "zk wall --job refuses the eight pallets once" || no "zk wall eight pallets (exit $rc): $(cat "$tmp/eight.err")"
sed 's/"pallets"/"request": {"obstacles": false}, "pallets"/' "$tmp/eight.json" > "$tmp/eight_off.json"
"$ZK" job check "$tmp/eight_off.json" > /dev/null 2>&1 && ! "$ZK" job check --obstacles "$tmp/eight_off.json" > /dev/null 2>&1 &&
    ok "without obstacles the eight pallets pass; zk job check --obstacles checks them as zk wall --obstacles would" ||
    no "eight pallets without obstacles / --obstacles"

# the section-8 job is today's study, bit for bit; the embedded copy needs
# no file (run from another directory)
(cd "$tmp" && "$ZKN" wall --json "$tmp/a.json" --write-requests "$tmp/ra" > "$tmp/a.txt" 2>/dev/null) || no "zk wall"
"$ZKN" wall --job jobs/section8.json --json "$tmp/b.json" --write-requests "$tmp/rb" > "$tmp/b.txt" 2>/dev/null ||
    no "zk wall --job jobs/section8.json"
strip() { awk '{$NF = ""; print}' "$1"; } # the opt_ms column is timing
jstrip() { sed 's/"optimizer_s": [^}]*}/"optimizer_s": 0}/' "$1"; }
[ "$(strip "$tmp/a.txt")" = "$(strip "$tmp/b.txt")" ] && [ "$(jstrip "$tmp/a.json")" = "$(jstrip "$tmp/b.json")" ] &&
    diff -r "$tmp/ra" "$tmp/rb" > /dev/null && [ "$(ls "$tmp/ra" | wc -l)" -eq 80 ] &&
    ok "zk wall (embedded job, another directory) = zk wall --job jobs/section8.json: table, JSON, 80 requests" ||
    no "the section-8 job differs from zk wall"
# the stored requests of the old generator (tests/data) are the optimized chain's
python3 - "$tmp/ra" tests/data/section8_requests.jsonl <<'PY' && ok "the requests equal the old generator's, stored in tests/data" || no "requests vs the stored ones"
import json, sys
stored = [json.loads(l) for l in open(sys.argv[2])]
for k, s in enumerate(stored, 1):
    assert json.load(open("%s/cycle_%02d.json" % (sys.argv[1], k))) == s, k
PY

# the examples: obstacles in every request, a replay equals the study
for j in door_window corner house; do
    "$ZKN" wall --job "jobs/$j.json" --json "$tmp/$j.json" --write-requests "$tmp/r_$j" > "$tmp/$j.txt" 2>/dev/null ||
        no "zk wall --job jobs/$j.json"
    python3 - "$tmp/$j.json" "$tmp/r_$j" "$j" <<'PY' && ok "jobs/$j.json: every cycle feasible, obstacles in each request, better in sum" || no "jobs/$j.json study"
import json, os, sys
d = json.load(open(sys.argv[1]))
n = {"door_window": 37, "corner": 54, "house": 60}[sys.argv[3]]
assert len(d["cycles"]) == n and len(os.listdir(sys.argv[2])) == n
for c in d["cycles"]:
    assert c["infeasible"] == 0 and "infeasible_baseline" not in c, c["cycle"]
    r = json.load(open("%s/cycle_%02d.json" % (sys.argv[2], c["cycle"])))
    assert len(r["obstacles"]) >= 3, c["cycle"]
assert d["total"]["loss_optimized"] < d["total"]["loss_baseline"]
PY
    grep -Eq "^obstacles: each cycle's \(SPEC 11.2\); least clearance 0\.[0-9]{4} m baseline, 0\.[0-9]{4} m optimized$" "$tmp/$j.txt" \
        && ok "jobs/$j.json: the table says its obstacles went with the requests, with the least clearance" \
        || no "jobs/$j.json: no obstacles line under the table: $(tail -2 "$tmp/$j.txt")"
done
"$ZKN" wall --rows 1-1 > "$tmp/s8.txt" 2>/dev/null
grep -q '^obstacles:' "$tmp/s8.txt" && no "section 8 (no obstacles) prints an obstacles line" \
    || ok "section 8 without obstacles: no obstacles line"
python3 - "$tmp/corner.json" <("$ZK" optimize "$tmp/r_corner/cycle_07.json") <<'PY' && ok "a corner request (the angled wall, with obstacles) replays to the study's t" || no "replay of corner cycle 7"
import json, sys
assert json.load(open(sys.argv[1]))["cycles"][6]["t_optimized"] == json.load(open(sys.argv[2]))["solutions"]
PY
# a margin the pick poses cannot keep: baseline cycles without a feasible
# path are counted, left out of the totals, and the chain goes on
printf '{"format": "zednik-job-1", "walls": [{"rows": 4}], "pallets": [{}], "request": {"clearance_margin": 0.05}}' > "$tmp/margin.json"
# (SPEC 11.4: the check finds them first, the same count, so the run needs
# --allow-collisions, and --allow-infeasible for the optimized ones: exit 0)
"$ZKN" wall --job "$tmp/margin.json" --allow-collisions --allow-infeasible --json "$tmp/margin_out.json" > "$tmp/margin.txt" 2>/dev/null
rc=$?
n=$(sed -n 's/^(\([0-9]*\) cycles without a feasible baseline path: left out of the time and loss totals)$/\1/p' "$tmp/margin.txt")
nc=$("$ZK" job check "$tmp/margin.json" 2>/dev/null | sed -n 's/.*: \([0-9]*\) of 32 baseline cycles without a feasible path: .*/\1/p')
[ "${nc:-x}" = "${n:-y}" ] && ok "zk job check finds the study's infeasible baseline cycles ($nc)" ||
    no "zk job check's collisions ($nc) vs the study's infeasible baseline cycles ($n)"
python3 - "$tmp/margin_out.json" "${n:-0}" <<'PY' && [ "$rc" -eq 0 ] && ok "infeasible baseline cycles counted ($n of 32), left out, never a crash" || no "infeasible baseline (exit $rc): $(tail -2 "$tmp/margin.txt")"
import json, sys
d = json.load(open(sys.argv[1]))
n = int(sys.argv[2])
bad = [c for c in d["cycles"] if "infeasible_baseline" in c]
assert len(d["cycles"]) == 32 and 0 < n < 32 and len(bad) == n == d["total"]["infeasible_baseline_cycles"]
assert all(c["infeasible_baseline"] != 0 for c in bad)
PY
# the plots of a job's run
"$ZKN" wall --job jobs/corner.json --out "$tmp/plots" --slice 12,0,2 --progress 12 > /dev/null 2>&1 || no "zk wall --job --out"
if tools/wall/wall-plots.sh "$tmp/plots" > "$tmp/plots.txt" 2>&1 && [ "$(grep -c png "$tmp/plots.txt")" -eq 5 ]; then
    ok "the five plots of the corner job"
else
    no "plots: $(cat "$tmp/plots.txt")"
fi
# --obstacles on a job without them; --rows within the job's rows
out=$("$ZK" wall --rows 1-1 --obstacles --write-requests "$tmp/r_obs" 2>/dev/null)
python3 -c "import json,sys; assert len(json.load(open(sys.argv[1]))['obstacles']) == 19" "$tmp/r_obs/cycle_01.json" &&
    echo "$out" | grep -q '^wall ' && ok "--obstacles: section 8's cycle 1 carries its 19 boxes" || no "--obstacles"
expect_error "--rows beyond the job's rows" 2 "--rows: '1-7': want A-B within 1-6" "$ZK" wall --job jobs/corner.json --rows 1-7
expect_error "--progress beyond the job's cycles" 2 "--progress: cycle 55: the job has cycles 1 .. 54" \
    "$ZK" wall --job jobs/corner.json --progress 55 --out "$tmp/o"
expect_error "--slice beyond the cycles run" 2 "cycle 20 is beyond the cycles run (1 .. 9; see --rows)" \
    "$ZK" wall --job jobs/corner.json --rows 1-1 --slice 20,0,1 --out "$tmp/o"

# SPEC 12.3: a job names its model (a file next to it); job coordinates are
# the track's, so the section-8 job on a track shifted by (0.5, 0, 0) and
# the corner job (obstacles, an angled wall) on a track turned 90 deg about
# z_W give the nominal studies' track values (to round-off); --model
# overrides the job's model; a model that is nowhere is named
"$ZK" model | grep -v '^hash' | sed 's/^world_base = 0 0 0 /world_base = 0.5 0 0 /' > "$tmp/shifted.model"
"$ZK" model | grep -v '^hash' | sed 's/^world_base = .*/world_base = 0 0 0 0.7071067811865476 -0.7071067811865476 0 0/' \
    > "$tmp/turned.model"
"$ZK" model > "$tmp/nominal.model"
python3 - "$tmp" <<'PY' || no "writing the jobs with a model"
import json, sys
for src, dst, m in (("section8", "s8_shifted", "shifted.model"), ("corner", "corner_turned", "./turned.model"),
                    ("section8", "s8_nowhere", "no-such-arm")):
    j = json.load(open("jobs/%s.json" % src))
    j["model"] = m
    json.dump(j, open("%s/%s.json" % (sys.argv[1], dst), "w"))
PY
out=$("$ZK" job check "$tmp/s8_shifted.json" 2>/dev/null)
echo "$out" | grep -q "every pose reachable" && ok "zk job check: the job's model on a shifted track" || no "job check shifted: $out"
"$ZKN" wall --job "$tmp/s8_shifted.json" --json "$tmp/s8s.json" > /dev/null 2>&1 || no "zk wall --job on a shifted track"
"$ZKN" wall --job "$tmp/corner_turned.json" --json "$tmp/cot.json" > /dev/null 2>&1 || no "zk wall --job on a turned track"
python3 - "$tmp/a.json" "$tmp/s8s.json" "$tmp/corner.json" "$tmp/cot.json" <<'PY' && ok "the jobs on a shifted and a turned track: the nominal studies' track values (1e-12)" || no "jobs on moved tracks"
import json, sys
for a, b in ((sys.argv[1], sys.argv[2]), (sys.argv[3], sys.argv[4])):
    x, y = json.load(open(a)), json.load(open(b))
    assert len(x["cycles"]) == len(y["cycles"])
    for p, q in zip(x["cycles"], y["cycles"]):
        assert all(abs(u - v) <= 1e-12 for u, v in zip(p["t_optimized"], q["t_optimized"])), p["cycle"]
        assert p["infeasible"] == q["infeasible"] == 0
    assert abs(x["total"]["loss_optimized"] - y["total"]["loss_optimized"]) <= 1e-9
PY
"$ZKN" wall --job "$tmp/s8_shifted.json" --model "$tmp/nominal.model" --json "$tmp/s8o.json" > /dev/null 2>&1 ||
    no "zk wall --job --model"
[ "$(jstrip "$tmp/a.json")" = "$(jstrip "$tmp/s8o.json")" ] && ok "--model overrides the job's model: the section-8 study bit for bit" ||
    no "--model does not override the job's model"
# a pose out of reach is named in the job's own coordinates, whatever the track
python3 - "$tmp" <<'PY' || no "writing the far-wall jobs"
import json, sys
for dst, m in (("far_nominal", None), ("far_turned", "./turned.model")):
    j = json.load(open("jobs/section8.json"))
    j["walls"][0]["start"] = [-2.0, 3.6]
    if m:
        j["model"] = m
    json.dump(j, open("%s/%s.json" % (sys.argv[1], dst), "w"))
PY
"$ZK" job check "$tmp/far_nominal.json" 2> /dev/null | grep -o 'place at ([^)]*)' > "$tmp/far1.txt"
"$ZK" job check "$tmp/far_turned.json" 2> /dev/null | grep -o 'place at ([^)]*)' > "$tmp/far2.txt"
[ -s "$tmp/far1.txt" ] && grep -q 'place at (-1.7500, 3.6000, ' "$tmp/far1.txt" && cmp -s "$tmp/far1.txt" "$tmp/far2.txt" &&
    ok "zk job check names a pose out of reach in the job's coordinates, on a turned track too" ||
    no "job check coordinates: $(head -2 "$tmp/far2.txt")"
# a pose in reach but never admissible says which rule keeps it out: the
# IRB 4600's job with the GP180 cell's cable limit (other joint zeros)
sed 's/^cable_limit = none/cable_limit = 2.356194490192345/; /^hash = /d' models/irb4600-60-2.05.model > "$tmp/irb_cable.model"
"$ZK" job check jobs/irb4600_wall.json --model "$tmp/irb_cable.model" > "$tmp/cable.txt" 2> /dev/null
grep -q '^cycle 1: nozzle before at (1.8000, -0.4000, 1.2500): in reach for t in .* but no admissible IK solution there: of [0-9]* shoulder-front, elbow-up solutions at 9 track values, 0 break a joint limit, [0-9]* the cable limit |q4 + q6| <= 2.356 rad$' "$tmp/cable.txt" &&
    ok "zk job check: a pose never admissible names the rule (here the cable limit)" || no "the rule of an inadmissible pose: $(head -1 "$tmp/cable.txt")"
expect_error "a job's model that is nowhere is named" 2 "s8_nowhere.json: model: 'no-such-arm' is no file next to the job nor a shipped model" \
    "$ZK" job check "$tmp/s8_nowhere.json"
# reference 11.6: zk job draw on every shipped job and an L-shaped one (a window,
# a wall at -60 deg, two unequal pallets): a PNG per picture, none blank
# (more than two colours, counted in the decoded pixels); the error cases
png_colours() { # FILE: the number of distinct pixel values (0: not a PNG)
    python3 - "$1" <<'PY'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
if d[:8] != b"\x89PNG\r\n\x1a\n":
    print(0); sys.exit()
i, idat, hdr = 8, b"", None
while i < len(d):
    n, t = struct.unpack(">I4s", d[i:i + 8])
    if t == b"IHDR": hdr = struct.unpack(">IIBBBBB", d[i + 8:i + 21])
    if t == b"IDAT": idat += d[i + 8:i + 8 + n]
    i += 12 + n
w, h, depth, ctype = hdr[:4]
bpp = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype] * max(depth // 8, 1)
raw, stride, prev, seen, at = zlib.decompress(idat), w * bpp, bytearray(w * bpp), set(), 0
for y in range(h):
    f, row = raw[at], bytearray(raw[at + 1:at + 1 + stride]); at += 1 + stride
    for x in range(stride):
        a = row[x - bpp] if x >= bpp else 0; b = prev[x]; c = prev[x - bpp] if x >= bpp else 0
        if f == 1: row[x] = (row[x] + a) & 255
        elif f == 2: row[x] = (row[x] + b) & 255
        elif f == 3: row[x] = (row[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            row[x] = (row[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    seen.update(bytes(row[k:k + bpp]) for k in range(0, stride, bpp)); prev = row
print(len(seen))
PY
}
# the counter can fail: a one-colour PNG (as a blank picture) counts 1
python3 -c "
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d))
raw = b''.join(b'\\0' + b'\\xff' * 30 for _ in range(10))
open(sys.argv[1], 'wb').write(b'\\x89PNG\\r\\n\\x1a\\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 10, 10, 8, 2, 0, 0, 0))
                              + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))" "$tmp/blank.png"
[ "$(png_colours "$tmp/blank.png")" -eq 1 ] && ok "the PNG colour count sees a blank picture (1 colour)" || no "PNG colour count of a blank"
cat > "$tmp/l_shape.json" <<'JOB'
{"format": "zednik-job-1",
 "walls": [{"start": [-2.0, 2.0], "direction_deg": 0.0, "pairs": 6, "rows": 6,
            "openings": [[1.0, 2.0, 0.75, 1.25]]},
           {"start": [1.0, 2.0], "direction_deg": -60.0, "pairs": 2, "rows": 6}],
 "pallets": [{"centre_x": 0.7, "depth_rows": 4, "layers": 5},
             {"centre_x": -0.8, "depth_rows": 2, "layers": 6, "base": 0.3}],
 "request": {"obstacles": true}}
JOB
for f in jobs/*.json "$tmp/l_shape.json"; do
    b=$(basename "$f" .json)
    nw=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['walls']))" "$f")
    out=$("$ZK" job draw "$f" --out "$tmp/draw_$b" 2>&1)
    rc=$?
    bad=""
    pics="plan.png"
    for w in $(seq 1 "$nw"); do pics="$pics wall_$w.png"; done
    for p in $pics; do
        n=$([ -s "$tmp/draw_$b/$p" ] && png_colours "$tmp/draw_$b/$p" || echo 0)
        [ "$n" -gt 2 ] || bad="$bad $p($n colours)"
    done
    [ "$rc" -eq 0 ] && [ -z "$bad" ] && [ -s "$tmp/draw_$b/draw.gp" ] && [ ! -e "$tmp/draw_$b/wall_$((nw + 1)).png" ] &&
        echo "$out" | grep -qE ": $f drawn \($nw walls?, " && ok "zk job draw $f: $pics, none blank" ||
        no "zk job draw $f (exit $rc):$bad $out"
done
# the drawing follows the job's data: the -60 deg wall's row-1 pairs and its
# working face (toward the track: -n) where u and n put them
python3 - "$tmp/draw_l_shape" <<'PY' && ok "zk job draw: the -60 deg wall's pairs along u, its working face on the track's side" || no "the -60 deg wall's drawing"
import math, sys
d = sys.argv[1]
blocks = [b for b in open(d + "/plan_pairs.dat").read().split("\n\n") if b.strip()]
u = (math.cos(math.radians(-60)), math.sin(math.radians(-60))); n = (-u[1], u[0])
mids = [tuple(sum(float(l.split()[i]) for l in b.split("\n")[:4]) / 4 for i in (0, 1)) for b in blocks]
want = [(1.0 + c * u[0], 2.0 + c * u[1]) for c in (0.25, 0.75)]
assert len(mids) == 6 + 2, mids      # row 1: 6 + 2 pairs, none skipped (the window is above)
for w in want:
    assert any(abs(m[0] - w[0]) < 1e-4 and abs(m[1] - w[1]) < 1e-4 for m in mids), (w, mids)
face = [b for b in open(d + "/plan_face.dat").read().split("\n\n") if b.strip()][1].split("\n")
p = [tuple(map(float, l.split())) for l in face]
for q, c in zip(p, (-0.125, 1.0)):   # the face over both rows (even rows shifted -0.125): the centre line less D/2 n
    assert abs(q[0] - (1.0 + c * u[0] - 0.15 * n[0])) < 1e-4 and abs(q[1] - (2.0 + c * u[1] - 0.15 * n[1])) < 1e-4, p
PY
grep -q '^set label "skip"' "$tmp/draw_door_window/draw.gp" && [ "$(grep -c '^set label "skip"' "$tmp/draw_door_window/draw.gp")" -eq 27 ] &&
    ok "zk job draw: door_window's 27 skipped pairs marked in its elevation" || no "door_window's skipped pairs"
# the elevation as the robot sees it: u to the right from a right face, to
# the left from a left face (house.json: walls[0] right, walls[1..3] left),
# the x range itself in that order (gnuplot ignores `reverse` on a range)
order=$(awk '/^# ---- wall_/ { w = $3 } /^set xrange/ && w { s = $3; gsub(/[\[\];]/, "", s); split(s, r, ":"); print w, (r[1] + 0 < r[2] + 0 ? "up" : "down") }' \
    "$tmp/draw_house/draw.gp" | tr '\n' ' ')
[ "$order" = "wall_1.png: up wall_2.png: down wall_3.png: down wall_4.png: down " ] &&
    ok "zk job draw: a left-face wall's elevation runs right to left" || no "elevation directions: $order"
expect_error "zk job draw without --out" 2 "--out DIR is required" "$ZK" job draw jobs/corner.json
expect_error "zk job draw: a bad job names the key" 2 "walls[0]: unknown key 'opening'" "$ZK" job draw "$tmp/key.json" --out "$tmp/d_bad"
touch "$tmp/plainfile"
expect_error "zk job draw: --out under a file" 2 "--out: cannot make $tmp/plainfile/sub: Not a directory" \
    "$ZK" job draw jobs/corner.json --out "$tmp/plainfile/sub"
expect_error "zk job draw: --out a file" 2 "--out: cannot write $tmp/plainfile/draw.gp" \
    "$ZK" job draw jobs/corner.json --out "$tmp/plainfile"
ZK_GNUPLOT=/nonexistent/gnuplot expect_error "zk job draw: ZK_GNUPLOT not an executable" 1 \
    "/nonexistent/gnuplot (ZK_GNUPLOT) is not an executable: install gnuplot (Debian: apt-get install gnuplot-nox)" \
    "$ZK" job draw jobs/corner.json --out "$tmp/d_nognu"
[ -s "$tmp/d_nognu/draw.gp" ] && [ ! -e "$tmp/d_nognu/plan.png" ] && ok "zk job draw without gnuplot: the data and script stay" ||
    no "zk job draw without gnuplot: no script"
# no gnuplot on PATH (the binary itself: a valgrind wrapper needs PATH)
env -u ZK_GNUPLOT PATH=/nonexistent "$ZK_BIN" job draw jobs/corner.json --out "$tmp/d_nopath" > /dev/null 2> "$tmp/nopath.err"
rc=$?
[ "$rc" -eq 1 ] && grep -q "gnuplot is not on PATH: install it (Debian: apt-get install gnuplot-nox)" "$tmp/nopath.err" &&
    ok "zk job draw: gnuplot not on PATH, exit 1 saying how to install it" || no "no gnuplot on PATH (exit $rc): $(cat "$tmp/nopath.err")"
ZK_GNUPLOT=/bin/false expect_error "zk job draw: gnuplot failing is exit 1" 1 "/bin/false $tmp/d_false/draw.gp failed (exit 1)" \
    "$ZK" job draw jobs/corner.json --out "$tmp/d_false"

[ "$fails" -eq 0 ]
