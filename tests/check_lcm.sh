#!/usr/bin/env bash
# tests/check_lcm.sh BUILD - zkd and its clients over real LCM, inside a
# private network namespace made here (its own lo with multicast, ttl=0;
# nothing reaches the host's network) and deleted afterwards: end to end
# against zk optimize, a Python client on LCM's own bindings (the start
# given as joints among its requests), obstacles (SPEC 10), a bounded
# load, 10,000 bad packets, SIGHUP (the nominal model reloaded), a log
# pipe whose reader goes away
# (SIGPIPE), kill -9 mid-request, SIGTERM during a long request (heartbeats
# go on, the best point is answered at once), a log replay, and one run
# under valgrind. Every wait is bounded (zk_wait_bounded): a hung step
# fails with its name.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
ZKD=$(realpath "$B/bin/zkd")
PY=$B/venv/bin/python
. tools/scripts/netns.sh
URL=$ZK_LCM_URL
zk_netns_check test
. tests/checklib.sh

if [ "$(id -u)" -ne 0 ]; then no "the LCM tests need root for a private network namespace"; exit 1; fi
msg=$(zk_lcm_tools_check) || { no "$msg"; exit 1; }
# an LCM installed from PyPI puts lcm-logger/lcm-logplayer wrappers first
# on PATH that do not pass SIGINT on (a wait on them never ended): fakes
# like them stand first on PATH here, and must never run
mkdir -p "$tmp/fakebin"
for t in lcm-logger lcm-logplayer; do
    printf '#!/bin/sh\necho "$0" >> "%s/fake_ran"\ntrap "" INT\nsleep 600\n' "$tmp" > "$tmp/fakebin/$t"
    chmod +x "$tmp/fakebin/$t"
done
export PATH="$tmp/fakebin:$PATH"
# the bounded wait itself: a step that hangs fails by name, in bounded time
out=$(sleep 60 & zk_wait_bounded $! 1 "a hung step"); rc=$?
[ "$rc" -eq 124 ] && [ "$out" = "FAIL: a hung step: did not end within 1 s (killed)" ] \
    && ok "zk_wait_bounded: a hung step is killed and named" || no "zk_wait_bounded: rc $rc, '$out'"
zk_netns_up "$NS" || { no "a private network namespace with a multicast lo"; exit 1; }
in_ns() { ip netns exec "$NS" "$@"; }

start_zkd() { # extra args...; sets ZKD_PID (ip netns exec execs: $! is the daemon)
    ip netns exec "$NS" "$@" > /dev/null 2>>"$tmp/zkd.log" &
    ZKD_PID=$!
    pids+=("$ZKD_PID")
    # ready when the first heartbeat is out
    for _ in $(seq 50); do
        in_ns timeout 2 "$PY" tests/lcm_tool.py status "$URL" > /dev/null 2>&1 && return 0
        sleep 0.1
    done
    return 1
}
send() { in_ns timeout 30 "$ZK" send --lcm-url "$URL" "$@"; }
strip() { sed 's/"elapsed_s":[^,]*,//' "$1"; }

cp tests/data/brick_cycle.json "$tmp/req.json" # the wall's first cycle
sed 's/"group_sizes": \[3, 5, 3\]/"group_sizes": [3, 5, 2]/' "$tmp/req.json" > "$tmp/bad.json"
zk_slow_request "$tmp/slow.json"

# --- a bad model file: a clear error, exit 2
printf 'format = zednik-model-1\nbogus = 1\n' > "$tmp/bad.model"
in_ns "$ZKD" --lcm-url "$URL" --model "$tmp/bad.model" > /dev/null 2> "$tmp/err"
rc=$?
[ "$rc" -eq 2 ] && grep -q "line 2: unknown key 'bogus'" "$tmp/err" && ok "zkd: a bad model file is refused (exit 2)" \
    || no "zkd bad model: rc $rc $(cat "$tmp/err")"

# --- logging the first session for the replay test
ip netns exec "$NS" "$ZK_LCM_LOGGER" -q -f --lcm-url="$URL" -c 'ZK_OPTIMIZE_.*' "$tmp/session.log" > /dev/null 2>&1 &
LOGGER=$!
pids+=("$LOGGER")
start_zkd "$ZKD" --lcm-url "$URL" --log-level info || no "zkd did not start"

# --- end to end: the same answer as zk optimize, valid and invalid
"$ZK" optimize "$tmp/req.json" > "$tmp/opt.json"
send "$tmp/req.json" > "$tmp/send.json"; rc=$?
[ "$rc" -eq 0 ] && [ "$(strip "$tmp/send.json")" = "$(strip "$tmp/opt.json")" ] \
    && ok "zk send equals zk optimize bit for bit (elapsed_s aside)" || no "zk send vs optimize (rc $rc)"
"$ZK" optimize "$tmp/bad.json" > "$tmp/opt_bad.json" 2>/dev/null
send "$tmp/bad.json" > "$tmp/send_bad.json" 2> "$tmp/send_bad.err"; rc=$?
[ "$rc" -eq 2 ] && [ "$(strip "$tmp/send_bad.json")" = "$(strip "$tmp/opt_bad.json")" ] && grep -q '"status":"size"' "$tmp/send_bad.json" \
    && ok "an invalid request: the same error answer over LCM" || no "invalid over LCM: $(cat "$tmp/send_bad.json")"
grep -q "group_sizes: sum 10" "$tmp/zkd.log" && ok "zkd logs the invalid request with its message" || no "zkd log"
# a repeated id: answered from the cache, same bytes
send "$tmp/req.json" --id 777 > "$tmp/a.json"; send "$tmp/req.json" --id 777 > "$tmp/b.json"
[ -s "$tmp/a.json" ] && cmp -s "$tmp/a.json" "$tmp/b.json" && grep -q "id=777 repeated: cached" "$tmp/zkd.log" \
    && ok "a repeated request_id gets the cached response" || no "idempotency"
# --opt=value through zkd, and the response's write checked (stdout full: exit 2)
send "$tmp/req.json" --id=777 --timeout=10 > "$tmp/c.json" && cmp -s "$tmp/a.json" "$tmp/c.json" \
    && ok "zk send --id=777 --timeout=10: the same cached answer" || no "zk send --id=777"
send "$tmp/req.json" --id 777 > /dev/full 2> "$tmp/full.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "zk send: stdout: write error" "$tmp/full.err" \
    && ok "zk send > /dev/full: exit 2 naming stdout" || no "zk send > /dev/full (exit $rc)"
# zk send --stats: one percentile rule (two samples: p99 was the smaller one)
st=$(send "$tmp/req.json" --repeat 2 --stats --id 5000000 | tail -1)
echo "$st" | awk '{ for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] } }
    END { exit !(v["rtt_p50_ms"] > 0 && v["rtt_p99_ms"] >= v["rtt_p50_ms"] && v["rtt_max_ms"] >= v["rtt_p99_ms"]) }' \
    && ok "zk send --stats: p50 <= p99 <= max ($st)" || no "zk send --stats: $st"

# --- SIGHUP without --model: the nominal model is reloaded (the reload
# with model files is tests/check_service.sh); zkd keeps serving
kill -HUP "$ZKD_PID"
sleep 0.3
send "$tmp/req.json" --id 778 --timeout 10 > "$tmp/hup.json"; rc=$?
[ "$rc" -eq 0 ] && kill -0 "$ZKD_PID" 2>/dev/null && grep -q "SIGHUP: reloading the nominal model (no --model)" "$tmp/zkd.log" &&
    grep -q "model reloaded: 'GP180-120 nominal' hash 5c33384c08ba09b2 serves from request" "$tmp/zkd.log" \
    && ok "SIGHUP without --model: the nominal model reloaded, logged, zkd keeps serving" || no "SIGHUP: send rc $rc, zkd $(kill -0 "$ZKD_PID" 2>&1 && echo alive || echo dead)"

# --- a Python client on LCM's own bindings
in_ns timeout 60 "$PY" tests/lcm_tool.py client "$URL"

# --- the start given as joints (start_from_joints; JSON poses[0] null):
# from Python and through zk send, the same answer as zk optimize
python3 - "$tmp/req.json" > "$tmp/joints.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["poses"][0] = None
print(json.dumps(r))
PY
"$ZK" optimize "$tmp/joints.json" > "$tmp/opt_joints.json"
in_ns timeout 60 "$PY" tests/lcm_tool.py joints "$URL" "$tmp/opt_joints.json"
send "$tmp/joints.json" > "$tmp/send_joints.json"; rc=$?
[ "$rc" -eq 0 ] && [ "$(strip "$tmp/send_joints.json")" = "$(strip "$tmp/opt_joints.json")" ] \
    && ok "zk send with poses[0] null (start_from_joints) equals zk optimize" || no "zk send start as joints (rc $rc)"

# --- obstacles (SPEC 10): zk send and the Python client get zk optimize's
# answer, clearance fields included; bad obstacles, 7 weights and 65
# obstacles on the wire are answered with the field named
python3 - "$tmp/req.json" "$tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); d = sys.argv[2]
# the nozzle's stand, a pallet's base, the first wall row (SPEC 10.4), one box turned 30 deg
obst = [[2.2, 0, 0.5, 0.05, 0.05, 0.5, 1, 0, 0, 0], [0.7, -1.6, 0.075, 0.5, 0.6, 0.075, 1, 0, 0, 0],
        [0, 2.0, 0.125, 2.0, 0.15, 0.125, 1, 0, 0, 0],
        [1.2, -0.2, 0.4, 0.2, 0.1, 0.4, 0.9659258262890683, 0, 0, 0.25881904510252074]]
ok = dict(r, obstacles=obst, clearance_margin=0.01, criteria_coefficients=[1, 1, 1, 1, 1, 2])
json.dump(ok, open(d + "/obst.json", "w"))
flat = json.loads(json.dumps(ok)); flat["obstacles"][2][5] = 0
json.dump(flat, open(d + "/obst_flat.json", "w"))
PY
"$ZK" optimize "$tmp/obst.json" > "$tmp/opt_obst.json"; orc=$?
send "$tmp/obst.json" > "$tmp/send_obst.json"; rc=$?
[ "$orc" -eq 0 ] && [ "$rc" -eq 0 ] && [ "$(strip "$tmp/send_obst.json")" = "$(strip "$tmp/opt_obst.json")" ] &&
    grep -q '"clearance_at":{"point":' "$tmp/send_obst.json" \
    && ok "obstacles: zk send equals zk optimize (clearance fields included)" || no "obstacles over LCM: optimize rc $orc, send rc $rc"
in_ns timeout 60 "$PY" tests/lcm_tool.py obstacles "$URL" "$tmp/obst.json" "$tmp/opt_obst.json"
"$ZK" optimize "$tmp/obst_flat.json" > "$tmp/opt_flat.json" 2> "$tmp/opt_flat.err"; orc=$?
send "$tmp/obst_flat.json" > "$tmp/send_flat.json" 2> "$tmp/send_flat.err"; rc=$?
[ "$orc" -eq 2 ] && [ "$rc" -eq 2 ] && [ "$(strip "$tmp/send_flat.json")" = "$(strip "$tmp/opt_flat.json")" ] &&
    grep -q '^zk send: obstacles\[2\]' "$tmp/send_flat.err" \
    && ok "a flat obstacle over LCM: zkd's answer names obstacles[2] as zk optimize does" \
    || no "flat obstacle over LCM: optimize rc $orc, send rc $rc, $(cat "$tmp/send_flat.err")"

# --- load: 2,000 requests from 4 concurrent clients, bounded in time
rss() { awk '/VmRSS/ {print $2}' "/proc/$ZKD_PID/status"; }
before=$(in_ns timeout 5 "$PY" tests/lcm_tool.py status "$URL")
rss0=$(rss)
for c in 1 2 3 4; do
    ip netns exec "$NS" timeout 120 "$ZK" send --lcm-url "$URL" "$tmp/req.json" --repeat 500 --id $((c * 1000000)) \
        --timeout 10 > "$tmp/load$c.out" 2>&1 &
    lp[$c]=$!
done
lok=1
for c in 1 2 3 4; do zk_wait_bounded "${lp[$c]}" 150 "load client $c" || lok=0; grep -q "500 responses" "$tmp/load$c.out" || lok=0; done
rss1=$(rss)
after=$(in_ns timeout 5 "$PY" tests/lcm_tool.py status "$URL")
req0=$(echo "$before" | sed 's/.*requests=\([0-9]*\).*/\1/'); req1=$(echo "$after" | sed 's/.*requests=\([0-9]*\).*/\1/')
c0=$(echo "$before" | sed 's/.*cached=\([0-9]*\).*/\1/'); c1=$(echo "$after" | sed 's/.*cached=\([0-9]*\).*/\1/')
[ "$lok" -eq 1 ] && ok "load: 4 clients x 500 requests, every one answered with its own id" || no "load clients: $(cat "$tmp"/load*.out | head -5)"
[ $((req1 - req0)) -eq 2000 ] && [ "$c1" -eq "$c0" ] && ok "load: the daemon answered exactly 2000, none twice" \
    || no "load: requests +$((req1 - req0)), cached +$((c1 - c0))"
[ $((rss1 - rss0)) -lt 1024 ] && ok "load: RSS ${rss0} -> ${rss1} kB (no growth)" || no "load: RSS grew ${rss0} -> ${rss1} kB"

# --- 10,000 undecodable packets with valid requests between them
in_ns timeout 120 "$PY" tests/lcm_tool.py garbage "$URL" 10000
kill -0 "$ZKD_PID" 2>/dev/null && ok "zkd survived the bad packets" || no "zkd died on bad packets"

kill -INT "$LOGGER"; zk_wait_bounded "$LOGGER" 10 "lcm-logger (session) on SIGINT"

# --- zk send exits as zk optimize does, status by status, with the same
# stderr line but for the command's name (SPEC 6.3): 0 converged and budget,
# 1 infeasible and no_finite_loss, 2 a local parse error and a validation
# error answered by zkd. (After the session log: none of this is replayed.)
python3 - "$tmp/req.json" "$tmp" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); d = sys.argv[2]
json.dump(dict(r, max_feval=2000), open(d + "/cls_converged.json", "w"))
json.dump(r, open(d + "/cls_budget.json", "w"))
cable = json.loads(json.dumps(r)); cable["poses"][-1] = [1.6, 0, 1.2, 0, 0, 1, 0]
json.dump(cable, open(d + "/cls_infeasible.json", "w"))
edge = {k: v for k, v in r.items() if k not in ("extaxis_bounds", "joint_state_seed")}
json.dump(dict(edge, start_extaxis=0.5, interpolation_points=0), open(d + "/cls_nofinite.json", "w"))
json.dump(dict(r, group_sizes=[3, 5, 2]), open(d + "/cls_size.json", "w"))
t = dict(r); t["max_fevals"] = t.pop("max_feval")
json.dump(t, open(d + "/cls_parse.json", "w"))
PY
"$ZK" model | sed '/^hash = /d; 0,/^min = .*/s//min = 0.1454740894716009/' |
    "$ZK" model --model - 2> /dev/null > "$tmp/short.model" # an edited number: a new hash line
ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --model "$tmp/short.model" --request-channel ZK_SHORT_REQ \
    --status-channel ZK_SHORT_STATUS > /dev/null 2>> "$tmp/zkd_short.log" &
SHORT_PID=$!
pids+=("$SHORT_PID")
for cls in converged:0 budget:0 infeasible:1 nofinite:1 size:2 parse:2; do
    name=${cls%:*}; want=${cls#*:}; f=$tmp/cls_$name.json; extra=()
    [ "$name" = nofinite ] && extra=(--model "$tmp/short.model")
    "$ZK" optimize "$f" "${extra[@]}" > "$tmp/o.json" 2> "$tmp/o.err"; orc=$?
    if [ "$name" = nofinite ]; then
        send "$f" "${extra[@]}" --channel ZK_SHORT_REQ --reply-channel ZK_SHORT_RESP --timeout 12 --retries 5 \
            > "$tmp/s.json" 2> "$tmp/s.err"
    else
        send "$f" > "$tmp/s.json" 2> "$tmp/s.err"
    fi
    src=$?
    oerr=$(sed 's/^zk optimize: //' "$tmp/o.err"); serr=$(sed 's/^zk send: //' "$tmp/s.err")
    same_out=1
    [ "$name" != parse ] && [ "$(strip "$tmp/s.json")" != "$(strip "$tmp/o.json")" ] && same_out=0
    if [ "$orc" -eq "$want" ] && [ "$src" -eq "$want" ] && [ "$oerr" = "$serr" ] && [ "$same_out" -eq 1 ] &&
       [ "$(wc -l < "$tmp/s.err")" -eq $((want > 0 ? 1 : 0)) ] &&
       { [ "$want" -eq 0 ] || { grep -q '^zk send: .' "$tmp/s.err" && grep -q '^zk optimize: .' "$tmp/o.err"; }; }; then
        ok "status class $name: zk optimize and zk send exit $want${serr:+, stderr '$serr'}"
    else
        no "status class $name: optimize exit $orc '$(cat "$tmp/o.err")', send exit $src '$(cat "$tmp/s.err")', want $want (stdout same: $same_out)"
    fi
done
kill -TERM "$SHORT_PID"; zk_wait_bounded "$SHORT_PID" 10 "zkd (short model) on SIGTERM"

# --- a calibrated model in zkd (joint 2 off by 3 mrad): the nominal start
# pose is refused with what to do, the start given as joints is answered
# as zk optimize --model answers it
"$ZK" model | awk '/^hash = / { next } /^\[joint2\]/ { j = 1 } j && /^dtheta = / { $0 = "dtheta = 0.003"; j = 0 } { print }' |
    "$ZK" model --model - 2> /dev/null > "$tmp/cal.model" # an edited number: a new hash line
ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --model "$tmp/cal.model" --request-channel ZK_CAL_REQ \
    --status-channel ZK_CAL_STATUS > /dev/null 2>> "$tmp/zkd_cal.log" &
CAL_PID=$!
pids+=("$CAL_PID")
calsend() { send "$@" --channel ZK_CAL_REQ --reply-channel ZK_CAL_RESP --timeout 12 --retries 5; }
calsend "$tmp/req.json" > /dev/null 2> "$tmp/cal_nom.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "give the start as joints" "$tmp/cal_nom.err" \
    && ok "calibrated zkd: the nominal start pose is refused, saying to give the start as joints" \
    || no "calibrated zkd, nominal start: rc $rc, $(cat "$tmp/cal_nom.err")"
"$ZK" optimize "$tmp/joints.json" --model "$tmp/cal.model" > "$tmp/cal_opt.json"; orc=$?
calsend "$tmp/joints.json" > "$tmp/cal_send.json"; rc=$?
[ "$orc" -eq 0 ] && [ "$rc" -eq 0 ] && [ "$(strip "$tmp/cal_send.json")" = "$(strip "$tmp/cal_opt.json")" ] \
    && ok "calibrated zkd: the start as joints (poses[0] null) answered as zk optimize --model" \
    || no "calibrated zkd, start as joints: optimize rc $orc, send rc $rc"
kill -TERM "$CAL_PID"; zk_wait_bounded "$CAL_PID" 10 "zkd (calibrated model) on SIGTERM"

# --- zkd's stderr into a pipe whose reader goes away: no SIGPIPE death,
# every request still answered
mkfifo "$tmp/logpipe"
head -n 1 "$tmp/logpipe" > "$tmp/pipe_head.txt" & # the "serving" line, then gone
HEAD=$!
pids+=("$HEAD")
ip netns exec "$NS" "$ZKD" --lcm-url "$URL" --request-channel ZK_PIPE_REQ --status-channel ZK_PIPE_STATUS \
    > /dev/null 2> "$tmp/logpipe" &
PIPE_PID=$!
pids+=("$PIPE_PID")
zk_wait_bounded "$HEAD" 10 "the log pipe's reader"
pok=1
for i in 1 2 3; do
    send "$tmp/req.json" --channel ZK_PIPE_REQ --id $((880 + i)) --timeout 9 --retries 2 > "$tmp/pipe$i.json" || pok=0
done
grep -q "serving ZK_PIPE_REQ" "$tmp/pipe_head.txt" && [ "$pok" -eq 1 ] && kill -0 "$PIPE_PID" 2>/dev/null \
    && ok "log pipe closed by its reader: zkd ignores SIGPIPE, 3 of 3 requests answered" \
    || no "log pipe closed: requests answered $pok, zkd $(kill -0 "$PIPE_PID" 2>/dev/null && echo alive || echo dead)"
kill -TERM "$PIPE_PID"; zk_wait_bounded "$PIPE_PID" 10 "zkd (log pipe) on SIGTERM"; zrc=$?
[ "$zrc" -eq 0 ] && ok "zkd with a dead log pipe: SIGTERM, exit 0" || no "zkd with a dead log pipe: exit $zrc"

# --- SIGTERM during a long request (100000 evaluations, 600 s limit): the
# heartbeat keeps 1 Hz, the answer (best point so far, status budget,
# "stopped by SIGTERM") comes at once, zkd exits 0
in_ns timeout 60 "$PY" tests/lcm_tool.py longstop "$URL" "$ZKD_PID" 3
zk_wait_bounded "$ZKD_PID" 10 "zkd on SIGTERM mid-request"; zrc=$?
[ "$zrc" -eq 0 ] && ok "SIGTERM mid-request: zkd exited 0" || no "SIGTERM mid-request: zkd exit $zrc"
grep -q "message=stopped by SIGTERM" "$tmp/zkd.log" && grep -q "stopping (SIGTERM)" "$tmp/zkd.log" \
    && ok "SIGTERM mid-request: logged" || no "SIGTERM mid-request: log"

# --- kill -9 mid-request and a restart: the client's retry gets its answer
start_zkd "$ZKD" --lcm-url "$URL" || no "zkd did not start"
ip netns exec "$NS" timeout 30 "$ZK" send --lcm-url "$URL" "$tmp/slow.json" --timeout 24 --retries 3 > "$tmp/k9.out" &
sp=$!
sleep 0.3
kill -9 "$ZKD_PID"
start_zkd "$ZKD" --lcm-url "$URL" || no "zkd did not restart"
zk_wait_bounded "$sp" 40 "zk send (kill -9 test)"; src=$?
[ "$src" -eq 0 ] && grep -q 'time limit reached' "$tmp/k9.out" && ok "kill -9 mid-request, restart: the retry was answered" \
    || no "kill -9: client rc $src"

# --- replay: the recorded requests into a fresh zkd give the same answers
kill -TERM "$ZKD_PID"; zk_wait_bounded "$ZKD_PID" 10 "zkd (restarted) on SIGTERM"
start_zkd "$ZKD" --lcm-url "$URL" || no "zkd did not start"
ip netns exec "$NS" "$ZK_LCM_LOGGER" -q -f --lcm-url="$URL" -c 'ZK_OPTIMIZE_RESPONSE' "$tmp/replay.log" > /dev/null 2>&1 &
LOGGER=$!
pids+=("$LOGGER")
sleep 0.3
in_ns timeout 120 "$ZK_LCM_LOGPLAYER" -e 'ZK_OPTIMIZE_REQUEST' -l "$URL" "$tmp/session.log" > /dev/null 2>&1
# the player keeps the recorded pace, which a loaded machine's zkd may
# trail: wait (bounded) until its request counter stops moving
last=-1
for _ in $(seq 30); do
    n=$(in_ns timeout 5 "$PY" tests/lcm_tool.py status "$URL" | sed -n 's/.*requests=\([0-9]*\).*/\1/p')
    [ -n "$n" ] && [ "$n" = "$last" ] && break
    last=${n:--1}
done
kill -INT "$LOGGER"; zk_wait_bounded "$LOGGER" 10 "lcm-logger (replay) on SIGINT"
in_ns timeout 120 "$PY" tests/lcm_tool.py compare "$tmp/session.log" "$tmp/replay.log" "$URL"
kill -TERM "$ZKD_PID"; zk_wait_bounded "$ZKD_PID" 10 "zkd (replay) on SIGTERM"

# --- SIGINT on the real binary: between requests, exit 0 and say so
start_zkd "$ZKD" --lcm-url "$URL" || no "zkd did not start (SIGINT)"
send "$tmp/req.json" --id 4242 > /dev/null
kill -INT "$ZKD_PID"; zk_wait_bounded "$ZKD_PID" 10 "zkd on SIGINT"; rc=$?
[ "$rc" -eq 0 ] && grep -q "stopping (SIGINT)" "$tmp/zkd.log" \
    && ok "SIGINT: zkd stops, exit 0, logged" || no "SIGINT: exit $rc"

[ ! -e "$tmp/fake_ran" ] && ok "Debian's LCM tools by full path: the fakes first on PATH never ran" \
    || no "a PATH lcm tool ran: $(cat "$tmp/fake_ran")"

# --- one run under valgrind (LCM/GLib suppressions only)
start_zkd valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
    --suppressions=tests/valgrind.supp --log-file="$tmp/vg.log" "$ZKD" --lcm-url "$URL" \
    || no "zkd under valgrind did not start"
send "$tmp/req.json" > /dev/null && { send "$tmp/bad.json" > /dev/null 2>&1; [ $? -eq 2 ]; }
in_ns timeout 60 "$PY" tests/lcm_tool.py garbage "$URL" 300 > /dev/null
kill -TERM "$ZKD_PID"; zk_wait_bounded "$ZKD_PID" 60 "zkd under valgrind on SIGTERM"; vrc=$?
[ "$vrc" -eq 0 ] && ok "zkd under valgrind: no errors, no definite leaks" || { no "zkd under valgrind (rc $vrc)"; head -40 "$tmp/vg.log"; }
