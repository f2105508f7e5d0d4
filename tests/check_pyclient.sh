#!/usr/bin/env bash
# tests/check_pyclient.sh BUILD - the Python client (tools/python/zednik_client.py)
# on LCM's own bindings (BUILD/venv) and the generated types
# (BUILD/lcmgen/python), end to end against zkd in a private network
# namespace (its own lo with multicast, ttl=0; nothing reaches the host's
# network): valid requests answer as zk optimize does (the start as joints,
# every optional field), invalid ones come back with the error status
# naming the field, a field error is raised before sending, ids and
# retries as zk send's (in-process over memq://), and with no zkd a
# Timeout after the timeout. The checks are in tests/pyclient_tool.py.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
ZKD=$(realpath "$B/bin/zkd")
PY=$(cd "$B" && pwd)/venv/bin/python # not realpath: the venv is its symlink
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
zk_netns_check pyc "zk-pyc-noroute-$$"
. tests/checklib.sh

if [ "$(id -u)" -ne 0 ]; then no "the LCM tests need root for a private network namespace"; exit 1; fi
"$PY" -c 'import lcm' 2>/dev/null || { no "LCM's Python bindings in $B/venv (tools/scripts/install-deps.sh)"; exit 1; }
[ -f "$B/lcmgen/python/zednik/__init__.py" ] || { no "the generated Python types in $B/lcmgen/python (make)"; exit 1; }
export PYTHONPATH=$(realpath tools/python):$(realpath "$B/lcmgen/python")
export PYTHONDONTWRITEBYTECODE=1
tool() { "$PY" tests/pyclient_tool.py "$@"; }

# the client is the tree's, its types the build's
where=$("$PY" -c 'import zednik_client, zednik; print(zednik_client.__file__, zednik.__file__)')
[ "$where" = "$(realpath tools/python/zednik_client.py) $(realpath "$B/lcmgen/python/zednik/__init__.py")" ] &&
    ok "the client and the types come from the tree and the build" || no "imported from: $where"

# the criteria counts are the schema's (NCRIT, NCRIT_BASE and its arrays),
# NCRIT_BASE the library's: the criteria of an answer without obstacles
nb=$("$ZK" optimize tests/data/brick_cycle.json 2>/dev/null | python3 -c 'import json, sys; print(len(json.load(sys.stdin)["criteria"]))')
"$PY" - "$nb" <<'PY' && ok "the client's criteria counts are the schema's and the library's ($nb)" || no "criteria counts"
import sys, zednik, zednik_client as c
r, a = zednik.optimize_request_t(), zednik.optimize_response_t()
assert (c.NCRIT, c.NCRIT_BASE) == (r.NCRIT, r.NCRIT_BASE), (c.NCRIT, c.NCRIT_BASE)
assert c.NCRIT == len(r.criteria_coefficients) == len(a.criteria) and c.NCRIT_BASE == int(sys.argv[1])
PY

# --- in-process (memq://, no network): ids, retries, timeout split
tool memq

# --- the requests: valid ones with zk optimize's answers, invalid ones
# (zkd answers an error status), field errors (the client refuses them;
# zk optimize's stderr line says the same)
d=$tmp/req
mkdir -p "$d"
python3 - "$d" tests/data/brick_cycle.json <<'PY'
import json, sys
d, src = sys.argv[1], sys.argv[2]
brick = json.load(open(src))
def put(name, req, text=None):
    with open("%s/%s.json" % (d, name), "w") as f:
        f.write(text if text is not None else json.dumps(req))
def bad(name, req):
    with open("%s/%s.bad.json" % (d, name), "w") as f:
        json.dump(req, f)
def edit(**kw):
    r = json.loads(json.dumps(brick))
    for k, v in kw.items():
        if v is None and k != "joint_state_seed":
            del r[k]
        else:
            r[k] = v
    return r
put("brick", brick, open(src).read())
j = edit(); j["poses"][0] = None  # the start as joints (start_from_joints)
put("joints", j)
n = len(brick["poses"])
put("full", edit(configuration=["-"] * (n - 1) + ["U"], cond_mode="wrist", exact_intervals=True,
                 extaxis_bounds=[-1.0, 1.0], criteria_coefficients=[1, 2, 1, 1, 0.5],
                 max_joint_speeds=[1.5, 2.0, 2.0, 2.0, 3.0, 3.0, 4.0], max_feval=30,
                 interpolation_points=3, time_limit_s=10, start_extaxis=0.0, joint_state_seed=None))
put("defaults", {"poses": brick["poses"], "group_sizes": brick["group_sizes"]})
# obstacles (SPEC 10), a margin and the sixth weight
stand = [2.2, 0, 0.5, 0.05, 0.05, 0.5, 1, 0, 0, 0]      # the nozzle's stand
pallet = [0.7, -1.6, 0.075, 0.5, 0.6, 0.075, 1, 0, 0, 0]  # a pallet's base
put("obstacles", edit(obstacles=[stand, pallet], clearance_margin=0.01,
                      criteria_coefficients=[1, 1, 1, 1, 1, 2]))
put("badobstacle", edit(obstacles=[stand[:6] + [0, 0, 0, 0]]))
bad("obstacle9", edit(obstacles=[stand, pallet[:9]]))
bad("weights7", edit(criteria_coefficients=[1] * 7))
put("badsum", edit(group_sizes=[3, 5, 2]))
q = edit(); q["poses"][4] = [2.2, -0.4, 1.35, 0, 0, 0, 0]
put("badquat", q)
put("badfeval", edit(max_feval=0))
put("badconfig", edit(configuration=["U", "D"]))
p = edit(); p["poses"][2] = p["poses"][2][:6]
bad("p2short", p)
p = edit(); p["poses"][1] = None
bad("p1null", p)
p = edit(); p["poses"][3][2] = "1.9"
bad("p3string", p)
bad("unknown", edit(colour="red"))
bad("nogroups", edit(group_sizes=None))
bad("fevalreal", edit(max_feval=50.5))
bad("linshort", edit(lin_interpolation=[True, True]))
bad("seedbool", edit(joint_state_seed=[0, 0, 0, 0, 0, True]))
bad("condmode", edit(cond_mode="cols"))
bad("weights4", edit(criteria_coefficients=[1, 1, 1, 1]))
# SPEC 13: the executed time as criterion 1; without amax or a factor refused
put("accel", edit(time_model="accel", accel_factor=2))
put("accelnone", edit(time_model="accel"))
bad("timemodel", edit(time_model="fast"))
PY
for f in "$d"/*.json; do
    case $f in
    *.bad.json)
        "$ZK" optimize "$f" > /dev/null 2> "${f%.bad.json}.err"; rc=$?
        [ "$rc" -eq 2 ] || no "zk optimize $(basename "$f"): exit $rc, want 2" ;;
    *)
        "$ZK" optimize "$f" > "${f%.json}.out" 2> /dev/null ;;
    esac
done
grep -q '"status":"converged"\|"status":"budget"' "$d/joints.out" &&
    ok "zk optimize answers the start as joints" || no "zk optimize on the start as joints: $(head -c 200 "$d/joints.out")"
grep -q '"clearance":[0-9].*"clearance_at":{"point":' "$d/obstacles.out" &&
    ok "zk optimize answers the obstacles with their clearance" || no "the obstacles' answer: $(head -c 300 "$d/obstacles.out")"
grep -q '"status":"size"' "$d/badsum.out" && grep -q '"status":"quaternion"' "$d/badquat.out" &&
    ok "zk optimize answers the invalid requests with an error status" || no "the invalid requests' answers"

zk_netns_up "$NS" || { no "a private network namespace with a multicast lo"; exit 1; }
in_ns() { ip netns exec "$NS" "$@"; }

# --- a namespace without the multicast route (the cell's network
# misconfigured): the client says it cannot open LCM, as zk send does
NS2=zk-pyc-noroute-$$
if ip netns add "$NS2" 2>/dev/null && ip netns exec "$NS2" ip link set lo up; then
    out=$(ip netns exec "$NS2" timeout 10 "$PY" -c 'import sys, zednik_client
try:
    zednik_client.Client(url=sys.argv[1])
except OSError as e:
    print(e)' "$URL" 2>/dev/null)
    [ "$out" = "cannot open LCM at '$URL'" ] && ok "no multicast route: OSError '$out'" ||
        no "no multicast route: '$out'"
    ip netns del "$NS2"
else
    no "a second namespace"
fi

# --- no zkd: a Timeout after the timeout, every try sent
in_ns timeout 20 "$PY" tests/pyclient_tool.py timeout "$URL" 1.5 2

# --- zkd in the namespace
# ip netns exec execs: $! is the daemon (a shell function would fork)
ip netns exec "$NS" "$ZKD" --lcm-url "$URL" > /dev/null 2> "$tmp/zkd.log" &
ZKD_PID=$!
pids+=("$ZKD_PID")
up=0
for _ in $(seq 50); do
    in_ns timeout 2 "$PY" tests/lcm_tool.py status "$URL" > /dev/null 2>&1 && { up=1; break; }
    sleep 0.1
done
[ "$up" = 1 ] && ok "zkd is up in the namespace" || { no "zkd did not start: $(tail -3 "$tmp/zkd.log")"; exit 1; }
in_ns timeout 120 "$PY" tests/pyclient_tool.py against "$URL" "$d"
for n in badsum badquat badfeval badconfig badobstacle; do
    msg=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status_message"])' "$d/$n.out")
    case $msg in
    *poses*|*group_sizes*|*max_feval*|*configuration*|*obstacles*) ok "$n: the answer names the field ($msg)" ;;
    *) no "$n: the status_message names no field ($msg)" ;;
    esac
done
in_ns timeout 60 "$PY" tests/pyclient_tool.py fielderrors "$URL" "$d"
# every request the client sent was answered and logged by zkd
grep -q 'quaternion' "$tmp/zkd.log" && ok "zkd logged the invalid requests" || no "zkd's log: $(tail -3 "$tmp/zkd.log")"

kill -TERM "$ZKD_PID"
zk_wait_bounded "$ZKD_PID" 10 "zkd after SIGTERM"; rc=$?
[ "$rc" -eq 0 ] && ok "zkd exits 0 on SIGTERM after the client's requests" || no "zkd exited $rc"

[ "$fails" -eq 0 ]
