#!/usr/bin/env bash
# tests/check_cli.sh BUILD - the zk kinematics commands of SPEC 6.3: output
# values, round trips through the command line, and bad input answered
# with one line on stderr and exit 2.
set -u
B=${1:-build}
ZK=$B/bin/zk
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

. tests/checklib.sh

# close A B TOL: every number of line A within TOL of line B
close() {
    awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN {
        n = split(a, x, " "); m = split(b, y, " ");
        if (n != m || n == 0) exit 1;
        for (i = 1; i <= n; i++) { d = x[i] - y[i]; if (d < 0) d = -d; if (d > t) exit 1 }
    }'
}

out=$($ZK fk 0 0 0 0 0 0 0)
close "$out" "2.14 0 2.556 0 0.7071067811865476 0 0.7071067811865476" 1e-12 \
    && ok "fk at q = 0 is SPEC 1.1's pose" || no "fk at q = 0: $out"

# printed quaternions: w > 0, or w = 0 and the first nonzero of x y z > 0
# (SPEC 6.3): a half turn printed "0 -0.7071067811865475 0 0.7071067811865476"
ht=$($ZK fk -0.5 0 0 3.141592653589793 -4.71238898038469 0 4.71238898038469 2>/dev/null)
echo "$ht" | awk '{exit !($4 == "0" && $5 > 0.7071 && $6 == "0" && $7 < -0.7071)}' \
    && ok "fk of a half turn: w = 0, x > 0 ($ht)" || no "fk half turn: $ht"
python3 -c "
import random
random.seed(7)
for _ in range(150):
    print(' '.join(['%.4f' % random.uniform(-1.1, 1.1)] + [random.choice(['%.4f' % random.uniform(-6.2, 6.2), '3.141592653589793', '-1.5707963267948966', '0', '4.71238898038469']) for _ in range(6)]))
" > "$tmp/joints"
bad_w=0
while read -r jl; do
    $ZK fk $jl 2>/dev/null | awk '{ w = $4 + 0; x = $5 + 0; y = $6 + 0; z = $7 + 0
        f = (x != 0) ? x : (y != 0) ? y : z
        exit !(substr($4, 1, 1) != "-" && (w > 0 || (w == 0 && f > 0))) }' || bad_w=$((bad_w + 1))
done < "$tmp/joints"
[ "$bad_w" -eq 0 ] && ok "fk at 150 joint sets (half turns among them): every quaternion in the canonical hemisphere" \
    || no "fk: $bad_w of 150 quaternions outside the canonical hemisphere"

q="0.3 0.4 0.2 -0.3 1.0 -0.7 0.5"
pose=$($ZK fk $q)
first=$($ZK ik $pose 0.3 | head -1)
close "$first" "0.4 0.2 -0.3 1.0 -0.7 0.5" 1e-9 \
    && ok "ik of fk gives q back first" || no "ik round trip: $first"

n=$($ZK ik $pose 0.3 --all | grep -c 'front up')
[ "$n" -ge 2 ] && ok "ik --all lists branches with flags ($n front-up lines)" \
    || no "ik --all flags"
$ZK ik $pose 0.3 --all | grep -q 'back down' && ok "ik --all includes back/down branches" \
    || no "ik --all back/down"

# bulge settings select different solutions for a tool-down pose
u=$($ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config U | head -1)
d=$($ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config D | head -1)
[ -n "$u" ] && [ -n "$d" ] && [ "$u" != "$d" ] && ok "ik --config U and D differ" \
    || no "ik --config: '$u' vs '$d'"

c=$($ZK cond $q)
echo "$c" | awk '{exit !(NF == 2 && $1 >= 1 && $2 >= 1)}' && ok "cond prints two numbers >= 1" \
    || no "cond: $c"
w=$($ZK cond $q --mode wrist)
[ "$w" != "$c" ] && ok "cond --mode wrist differs from rows" || no "cond wrist: $w"

# singular blocks are infinite (SPEC 3: sigma_min <= n eps sigma_max), printed
# inf and null in JSON; the wrist mode at q = 0 printed 8.711389406220654e+48
w0=$($ZK cond 0 0 0 0 0 0 0 --mode wrist)
echo "$w0" | awk '{exit !(NF == 2 && $1 + 0 > 1 && $1 + 0 < 10 && $2 == "inf")}' \
    && ok "cond --mode wrist at q5 = 0: cond_r inf ($w0)" || no "cond wrist at q = 0: $w0"
sh=$($ZK cond 0 0 -0.23692964521631843 1.2 0 0 0)
echo "$sh" | awk '{exit !(NF == 2 && $1 == "inf" && $2 + 0 < 100)}' \
    && ok "cond at the shoulder singularity (tool0 on the S axis): cond_t inf ($sh)" || no "cond shoulder: $sh"
# a path point at q = 0 in wrist mode, the track pinned to [0, 1e-300]:
# every loss is +inf, cond_r null in the JSON (it was a finite 6.3e15)
cat > "$tmp/sing.json" <<'JSON'
{"poses": [[2.14, 0, 2.556, 0, 0.7071067811865476, 0, 0.7071067811865476],
           [2.14, 0, 2.556, 0, 0.7071067811865476, 0, 0.7071067811865476]],
 "group_sizes": [1], "joint_state_seed": [0, 0, 0, 0, 0, 0], "cond_mode": "wrist",
 "extaxis_bounds": [0, 1e-300], "interpolation_points": 0}
JSON
l=$($ZK loss "$tmp/sing.json" 0)
echo "$l" | awk '{exit !($1 == "inf" && $4 == "inf" && $3 + 0 < 10)}' \
    && ok "loss at a singular path point: loss and cond_r inf" || no "loss singular: $l"
$ZK optimize "$tmp/sing.json" > "$tmp/sing.out" 2>/dev/null; rc=$?
python3 - "$tmp/sing.out" <<'PY' && [ "$rc" -eq 1 ] && ok "optimize at a singular path point: exit 1, cond_r and loss null" || no "optimize singular: exit $rc $(head -c 300 "$tmp/sing.out")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "no_finite_loss", r["status"]
assert r["loss"] is None and r["criteria"][2] is None and r["criteria"][1] is not None
PY

# the model file: print, reload, same answers
$ZK model > "$tmp/nominal.model"
[ "$($ZK fk $q --model "$tmp/nominal.model")" = "$($ZK fk $q)" ] \
    && ok "model printed and reloaded gives identical fk" || no "model round trip"

# a joint outside the model's limits: the pose as always, exit 0, and one
# warning line naming the joint and its limits (it said nothing)
$ZK fk 0 0 2 0 0 0 0 > "$tmp/fk.out" 2> "$tmp/fk.err"; rc=$?
# (an edited number: the hash line goes, zk model writes the new one)
sed '/^hash = /d; /^\[joint2\]/,/^max/s/^max = .*/max = 2.5/' "$tmp/nominal.model" |
    $ZK model --model - 2> /dev/null > "$tmp/wide.model"
$ZK fk 0 0 2 0 0 0 0 --model "$tmp/wide.model" > "$tmp/fk_wide.out" 2> "$tmp/fk_wide.err"
[ "$rc" -eq 0 ] && [ "$(wc -l < "$tmp/fk.err")" -eq 1 ] && cmp -s "$tmp/fk.out" "$tmp/fk_wide.out" &&
    [ ! -s "$tmp/fk_wide.err" ] && grep -qF "zk fk: warning: q2 = 2 is outside its limits [-1.0472, 1.32645] rad" "$tmp/fk.err" \
    && ok "fk beyond a joint limit: the same pose, exit 0, one warning line" \
    || no "fk beyond a limit: exit $rc, stderr '$(cat "$tmp/fk.err")', wide stderr '$(cat "$tmp/fk_wide.err")'"
$ZK fk 1.5 0 -2 0 0 0 9 2> "$tmp/fk.err" > /dev/null
[ "$(wc -l < "$tmp/fk.err")" -eq 1 ] && grep -qF "q0 = 1.5 is outside its limits [-1.132, 1.203] m; q2 = -2" "$tmp/fk.err" \
    && grep -qF "q6 = 9 is outside" "$tmp/fk.err" && ok "fk beyond three limits: still one line, each joint named" \
    || no "fk beyond three limits: $(cat "$tmp/fk.err")"
$ZK fk 1.203 0 1.3264502315156905 1.5707963267948966 0 0 0 2> "$tmp/fk.err" > /dev/null
[ ! -s "$tmp/fk.err" ] && ok "fk on the limits themselves: no warning" || no "fk on the limits: $(cat "$tmp/fk.err")"

# zk clearance (SPEC 10.3) is listed, reads its request from stdin, and
# its least clearance is the least of the four links
$ZK --help | grep -q '^  clearance  ' && ok "zk --help lists clearance" || no "zk --help: no clearance"
printf '%s\n' '{"poses": [[2.14, 0, 2.556, 0, 0.7071067811865476, 0, 0.7071067811865476],' \
    '[1.6, 0.3, 1.2, 0, 1, 0, 0]], "group_sizes": [1], "obstacles": [[1.2, 0.4, 2.4, 0.1, 0.2, 0.3, 1, 0, 0, 0]]}' \
    > "$tmp/box.json"
cl=$($ZK clearance - $q < "$tmp/box.json")
echo "$cl" | awk 'NR <= 4 { if (NR == 1 || $2 < m) { m = $2; l = $1 } if ($3 != 0) bad = 1 }
    NR == 5 { if ($1 != "least" || $2 != m || $3 != l || $4 != 0) bad = 1 } END { exit bad || NR != 5 }' \
    && ok "zk clearance from stdin: four links, the least of them last" || no "zk clearance: $cl"

# bad input: exit 2, exactly one line on stderr naming the problem
bad() { ZK_EXPECT_QUIET=1 expect_error "bad input: $1" 2 "$2" "${@:3}"; } # name, fragment, command...
bad "fk with 2 values" "want 7 joint values" $ZK fk 1 2
bad "fk with NaN" "q3: 'nan' is not a finite number" $ZK fk 0 0 0 nan 0 0 0
bad "fk with garbage" "q1: '1x' is not" $ZK fk 0 1x 0 0 0 0 0
bad "ik non-unit quaternion" "quaternion" $ZK ik 1.6 0.3 1.2 0 1.2 0 0 0
bad "ik unreachable" "out of reach" $ZK ik 9 0 1 0 1 0 0 0
bad "ik track outside limits" "t: 2 is outside the track limits" $ZK ik 1.6 0.3 1.2 0 1 0 0 2
bad "ik bad config" "--config: 'X'" $ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config X
# tool x pointing back at the track axis: the cable constraint forbids it
bad "ik no admissible" "none admissible" $ZK ik 1.6 0 1.2 0 0 1 0 0
bad "cond bad mode" "--mode: 'diag'" $ZK cond $q --mode diag
bad "missing model file" "nope.model" $ZK fk $q --model "$tmp/nope.model"
sed 's/^vmax = 0.422/vmax = fast/' "$tmp/nominal.model" > "$tmp/bad.model"
line=$(grep -n '^vmax = fast' "$tmp/bad.model" | cut -d: -f1)
bad "model with a bad value names the line" "line $line: not a number for 'vmax'" \
    $ZK fk $q --model "$tmp/bad.model"
bad "unknown option" "unknown option --fast" $ZK fk $q --fast
bad "unknown command" "unknown command" $ZK frobnicate

# --- zk status --model FILE: whether a running zkd serves FILE (its hash
# against the heartbeat's); zkd (the nominal model) in a private network
# namespace (tools/scripts/netns.sh: its own lo, ttl=0), every wait bounded
expect_error "zk status --model with a missing model file: exit 2 naming it" 2 "nope.model" \
    $ZK status --lcm-url memq:// --timeout 0.1 --model "$tmp/nope.model"
if [ "$(id -u)" -ne 0 ]; then
    no "zk status --model against zkd needs root for a private network namespace"
else
    . tools/scripts/netns.sh
    NS=zk-cli-$$
    trap 'zk_netns_down "$NS"; rm -rf "$tmp"' EXIT
    if ! zk_netns_up "$NS"; then
        no "a private network namespace with a multicast lo"
    else
        ip netns exec "$NS" "$B/bin/zkd" --lcm-url "$ZK_LCM_URL" > /dev/null 2> "$tmp/zkd.log" &
        status() { ip netns exec "$NS" timeout 30 $ZK status --lcm-url "$ZK_LCM_URL" --timeout 10 "$@"; }
        # an edited number: the hash line goes, zk model writes the new one
        sed '/^hash = /d; s/^carriage_height = .*/carriage_height = 1.1/' "$tmp/nominal.model" |
            $ZK model --model - 2> /dev/null > "$tmp/other.model"
        nh=$(sed -n 's/^# Poses: .* Hash \([0-9a-f]\{16\}\)\.$/\1/p' "$tmp/nominal.model")
        oh=$($ZK model --model "$tmp/other.model" | sed -n 's/^# Poses: .* Hash \([0-9a-f]\{16\}\)\.$/\1/p')
        status --model "$tmp/nominal.model" > "$tmp/st.out" 2> "$tmp/st.err"; rc=$?
        [ "$rc" -eq 0 ] && [ ! -s "$tmp/st.err" ] && grep -qxF "  serves $tmp/nominal.model (hash $nh)" "$tmp/st.out" \
            && ok "zk status --model, the model zkd serves: exit 0, 'serves FILE (hash $nh)'" \
            || no "zk status --model (same): exit $rc, $(tail -2 "$tmp/st.out") $(cat "$tmp/st.err")"
        status --model "$tmp/other.model" > "$tmp/st.out" 2> "$tmp/st.err"; rc=$?
        [ "$rc" -eq 4 ] && [ "$(wc -l < "$tmp/st.err")" -eq 1 ] && grep -q "^  model hash: *$nh$" "$tmp/st.out" &&
            grep -qxF "zk status: zkd serves another model ('GP180-120 nominal' hash $nh; $tmp/other.model is 'GP180-120 nominal' hash $oh)" "$tmp/st.err" \
            && ok "zk status --model, another model: exit 4 naming both hashes" \
            || no "zk status --model (other): exit $rc, $(cat "$tmp/st.err")"
        status --model "$tmp/other.model" --watch --count 3 > "$tmp/st.out" 2> "$tmp/st.err"; rc=$?
        [ "$rc" -eq 4 ] && [ "$(wc -l < "$tmp/st.out")" -eq 1 ] && [ "$(wc -l < "$tmp/st.err")" -eq 1 ] \
            && ok "zk status --watch --model, another model: stops at the first heartbeat, exit 4" \
            || no "zk status --watch --model (other): exit $rc, $(wc -l < "$tmp/st.out") lines, $(cat "$tmp/st.err")"
    fi
fi
