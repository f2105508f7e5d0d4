#!/usr/bin/env bash
# tools/scripts/demo.sh BUILD - `make demo`: the wall study end to end. zkd runs in
# a private network namespace (own lo, multicast route, ttl=0; deleted
# afterwards), `zk wall` sends it the 80 brick cycles over LCM, prints the
# summary against the baseline rule, and the plots land in BUILD/demo/;
# then the clearance study against the cell's obstacles (BUILD/demo/obstacles/)
# and a second cell, another arm on its track (BUILD/demo/cell2/), and a
# building of four walls (jobs/house.json, BUILD/demo/house/).
# Without root (no namespace) the study runs in-process instead. Then the
# calibration: genposes, simulated tracker data, zk calibrate with its
# plots (BUILD/demo/calib/).
set -eu
B=${1:-build}
D=$B/demo
ZK=$(realpath "$B/bin/zk"); ZKD=$(realpath "$B/bin/zkd")
mkdir -p "$D"
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
NS=zk-demo-$$
args=(--out "$D" --json "$D/wall.json" --slice 37 0 2 --step 0.05 --progress 37)
if [ "$(id -u)" -eq 0 ]; then
    trap 'zk_netns_down "$NS"' EXIT
    zk_netns_up "$NS"
    ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --log-level warn 2> "$D/zkd.log" &
    zpid=$!
    sleep 0.3
    echo "zk wall through zkd over LCM (private network namespace $NS)"
    # bounded: a hung step fails with its name instead of hanging
    ip netns exec "$NS" timeout 600 "$ZK" wall --lcm-url "$URL" "${args[@]}"
    kill -TERM "$zpid"
    zk_wait_bounded "$zpid" 10 "zkd on SIGTERM"
else
    echo "zk wall in-process (not root: no private network namespace for zkd)"
    "$ZK" wall "${args[@]}"
fi
echo
echo "columns: time_b/o = time criterion [s] baseline/optimized, loss_b/o, worst cond_t/cond_r"
echo "(optimized), |t-x| min and mean [m] for rows 6-10, trk_b/o = track travel [m], fevals, opt_ms"
echo
echo "plots:"
tools/wall/wall-plots.sh "$D" | sed 's/^/  /'
echo "data: $D/cycles.csv $D/path.csv $D/wall.json"

# The same wall against the cell's obstacles (SPEC 10.4), in-process: the
# three runs of zk wall --obstacles; the clearance table and its plot.
echo
echo "zk wall --obstacles: the least clearance [m] against the cell (runs a: none, b: criterion 6, c: weight 0)"
mkdir -p "$D/obstacles"
"$ZK" wall --obstacles --out "$D/obstacles" 2>/dev/null > "$D/obstacles/summary.txt"
sed -n '/^least clearance/,$p' "$D/obstacles/summary.txt"
tools/wall/wall-plots.sh "$D/obstacles" | grep clearance | sed 's/^/  /'

# A second cell (SPEC 12): another shipped arm on its track, its own wall
# (the job names its model), with the cell's obstacles; in-process.
J=jobs/irb4600_wall.json
echo
echo "a second cell: $J (an ABB IRB4600-60/2.05 on the track, obstacles on)"
mkdir -p "$D/cell2"
"$ZK" job check "$J" | sed 's/^/  /'
"$ZK" wall --job "$J" --out "$D/cell2" --json "$D/cell2/wall.json" 2>/dev/null
tools/wall/wall-plots.sh "$D/cell2" | sed 's/^/  /'

# A commissioner's own building (SPEC 11.4): four walls at right angles
# (directions 0, 90, 180, -90; the end walls with their face), a door and two
# windows, on the +y side of the track; checked, then studied; in-process.
J=jobs/house.json
echo
echo "a building: $J (four walls at right angles, a door and two windows, obstacles on)"
mkdir -p "$D/house"
"$ZK" job check "$J" | sed 's/^/  /'
"$ZK" job draw "$J" --out "$D/house/drawing" | sed 's/^/  /'
"$ZK" wall --job "$J" --out "$D/house" --json "$D/house/wall.json" 2>/dev/null | sed 's/^/  /'
tools/wall/wall-plots.sh "$D/house" | sed 's/^/  /'

# The commissioning side (SPEC 9): measurable poses of the cell, simulated
# laser-tracker data with outliers and an unmodelled sag, the calibration
# with its sign-off (chi-square, tolerance, model hash) and its plots.
S=tests/data/calib_setup.json
C=$D/calib
mkdir -p "$C"
echo
echo "calibration: zk genposes -> zk simulate-measurements (10 % outliers, 0.3 mm sag) -> zk calibrate"
"$ZK" genposes --setup "$S" --out "$C/poses.csv" 2> "$C/genposes.txt"
sed 's/^/  /' "$C/genposes.txt"
"$ZK" simulate-measurements "$C/poses.csv" --setup "$S" --outliers 0.1 --deflection 0.0003 \
    --out "$C/measurements.csv" --truth "$C/truth.json"
"$ZK" calibrate "$C/measurements.csv" --setup "$S" --out "$C/calibrated.model" \
    --report "$C/report.json" --plots "$C" --tolerance 0.5 --quiet \
    > "$C/tables.txt"
sed -n '1,12p;/^validation against/p;/^warning/p;/^model written/p' "$C/tables.txt" | sed 's/^/  /'
echo "  the parameter table (value, sigma, sigma_scaled): $C/tables.txt"
echo "  provenance (the model file's first lines):"
sed -n '/^# zednik kinematic model/q;p' "$C/calibrated.model" | sed 's/^/    /'
echo "plots and data:"
ls "$C"/*.png "$C"/*.csv "$C"/*.json "$C"/calibrated.model | sed 's/^/  /'
