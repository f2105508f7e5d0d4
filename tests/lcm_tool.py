#!/usr/bin/env python3
"""tests/lcm_tool.py - the LCM test side written against LCM's own Python
bindings (PyPI lcm in build/venv) and the Python types lcm-gen made from
lcmtypes/ (build/lcmgen/python): an implementation we did not write checks
our wire format.

  lcm_tool.py client URL              one request built here, its response checked
  lcm_tool.py joints URL OPT.json     the first cycle with start_from_joints (poses[0]
                                      zeros): the answer equals OPT.json (zk optimize)
  lcm_tool.py obstacles URL REQ.json OPT.json
                                      the first cycle with REQ.json's obstacles, margin and
                                      weights: the answer equals OPT.json (zk optimize of
                                      REQ.json), clearance fields included; 7 weights and
                                      65 obstacles are answered with size, naming the field
  lcm_tool.py garbage URL N           N undecodable packets (random, truncated,
                                      wrong fingerprint) with valid requests between
                                      them; the heartbeat's counter must grow by N
  lcm_tool.py status URL              the next heartbeat as one line of key=value
  lcm_tool.py longstop URL PID SECS   a long request (100000 evaluations, 600 s limit):
                                      heartbeats counted over SECS s while it runs,
                                      then SIGTERM to PID (zkd): the answer's latency,
                                      status budget, "stopped by SIGTERM"
  lcm_tool.py flood URL PID N SIZE SECS [MIB]
                                      while a SECS s request runs, N random packets of
                                      SIZE bytes on the request channel and 20 valid
                                      requests among them: zkd's (PID) VmHWM stays under
                                      MIB MiB (default 64), each valid request is answered
                                      once or counted dropped, one sent after it answered
  lcm_tool.py compare LOG_A LOG_B [URL]
                                      responses in two LCM logs, equal but elapsed_s;
                                      with URL, requests whose answer B lacks (UDP
                                      drops on a loaded machine) are sent again from
                                      LOG_A's requests, at most 5 % of them

Every check prints PASS: or FAIL: lines; the exit status is 1 on any FAIL.
"""
import math
import os
import random
import signal
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "build", "lcmgen", "python"))

import lcm  # noqa: E402
from zednik import optimize_request_t, optimize_response_t, pose_t, status_t  # noqa: E402

S = 0.7071067811865476
WALL = [0, S, S, 0]
PALLET = [0, S, -S, 0]
NOZZLE = [0, 1, 0, 0]
failed = False


def check(ok, what):
    global failed
    print(("PASS: " if ok else "FAIL: ") + what)
    failed |= not ok


def pose(x, y, z, q):
    p = pose_t()
    p.position = [x, y, z]
    p.orientation = list(q)
    return p


def brick_cycle(rid, reply=""):
    """The wall's first cycle (SPEC 8), built field by field."""
    r = optimize_request_t()
    r.request_id = rid
    r.reply_channel = reply
    ps = [pose(2.14, 0, 2.556, [0, S, 0, S]),
          pose(0.7, -1.0, 1.9, PALLET), pose(0.95, -1.15, 1.45, PALLET), pose(1.3, -1.0, 1.9, PALLET),
          pose(2.2, -0.4, 1.35, NOZZLE), pose(2.2, 0.4, 1.35, NOZZLE),
          pose(2.2, -0.4, 1.35, NOZZLE), pose(2.2, 0.4, 1.35, NOZZLE), pose(1.6, 1.0, 1.8, WALL),
          pose(-1.4, 1.65, 0.5, WALL), pose(-1.75, 2.0, 0.3, WALL), pose(-1.75, 1.65, 0.3, WALL)]
    r.n_poses = len(ps)
    r.poses = ps
    r.n_groups = 3
    r.group_sizes = [3, 5, 3]
    r.lin_interpolation = [False, True, True]
    r.n_config = 0
    r.configuration = []
    r.start_extaxis = 0.0
    r.has_seed = True
    r.joint_state_seed = [0.0] * 6
    r.n_weights = 0
    r.criteria_coefficients = [1.0] * 6
    r.has_speeds = False
    r.max_joint_speeds = [1.0] * 7
    r.max_feval = 50
    r.interpolation_points = 5
    r.time_limit_s = 15.0
    r.has_bounds = True
    r.extaxis_bounds = [-1.0, 1.0]
    r.cond_mode = 0
    r.exact_intervals = False
    r.start_from_joints = False
    r.n_obstacles = 0
    r.obstacles = []
    r.clearance_margin = 0.0
    r.time_model = 0
    r.accel_factor = 0.0
    return r


class Waiter:
    def __init__(self, lc, channel):
        self.got = {}
        lc.subscribe(channel, self.on)

    def on(self, channel, data):
        m = optimize_response_t.decode(data)
        self.got[m.request_id] = m


def wait_for(lc, cond, seconds):
    end = time.time() + seconds
    while not cond() and time.time() < end:
        lc.handle_timeout(50)
    return cond()


def client(url):
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    rid = 424242
    lc.publish("ZK_OPTIMIZE_REQUEST", brick_cycle(rid).encode())
    ok = wait_for(lc, lambda: rid in w.got, 10)
    check(ok, "python client: a response with our request_id")
    if not ok:
        return
    m = w.got[rid]
    check(m.status in (0, 1) and m.status_name in ("converged", "budget"), "python client: status %d %s" % (m.status, m.status_name))
    check(1 <= m.fevals <= 50, "python client: fevals %d <= 50" % m.fevals)
    check(m.n_groups == 3 and all(lo <= t <= hi for t, lo, hi in zip(m.solutions, m.interval_lo, m.interval_hi)),
          "python client: solutions inside their intervals")
    check(m.n_path == 1 + 3 + 10 + 8 and all(len(q) == 7 for q in m.joint_path), "python client: joint path of 22 points")
    check(list(m.joint_path[0]) == [0.0] * 7, "python client: the path starts at the seed")
    # the labels: start, group 0's 3 poses (a joint move), 5 entry points and
    # 5 poses of group 1, 5 entry points and 3 poses of group 2
    want_g = [-1] + [0] * 3 + [1] * 10 + [2] * 8
    want_p = [0, 1, 2, 3, -1, -2, -3, -4, -5, 4, 5, 6, 7, 8, -1, -2, -3, -4, -5, 9, 10, 11]
    check(list(m.path_group) == want_g and list(m.path_pose) == want_p,
          "python client: the path's labels (group, pose or -entry point)")
    # an invalid request answers with the field on a private reply channel
    bad = brick_cycle(rid + 1, reply="MY_REPLIES")
    bad.group_sizes = [3, 5, 2]
    w2 = Waiter(lc, "MY_REPLIES")
    lc.publish("ZK_OPTIMIZE_REQUEST", bad.encode())
    ok = wait_for(lc, lambda: rid + 1 in w2.got, 10)
    check(ok and w2.got[rid + 1].status < 0 and "group_sizes" in w2.got[rid + 1].status_message,
          "python client: an invalid request gets an error naming the field on reply_channel")


def joints(url, opt_json):
    """The wall's first cycle with its start given as joints
    (start_from_joints; poses[0] zeros, which validation would refuse as a
    pose): the answer must equal zk optimize's of the same request in JSON
    (poses[0] null), number for number."""
    import json
    want = json.load(open(opt_json))
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    rid = 434343
    r = brick_cycle(rid)
    r.poses[0] = pose(0, 0, 0, [0, 0, 0, 0])
    r.start_from_joints = True
    for _ in range(3):  # UDP may drop one
        lc.publish("ZK_OPTIMIZE_REQUEST", r.encode())
        if wait_for(lc, lambda: rid in w.got, 10):
            break
    check(rid in w.got, "start_from_joints: a response with our request_id")
    if rid not in w.got:
        return
    m = w.got[rid]
    same = (m.status_name == want["status"] and m.status_message == want["status_message"] and
            list(m.solutions) == want["solutions"] and m.loss == want["loss"] and
            # no obstacles: five criteria in JSON, the wire's sixth is 0
            list(m.criteria) == want["criteria"] + [0.0] and not m.has_clearance and
            want["clearance"] is None and m.fevals == want["fevals"] and
            [list(q) for q in m.joint_path] == want["joint_path"])
    check(same, "start_from_joints: the answer equals zk optimize's (%s, loss %r)" % (m.status_name, m.loss))
    check(list(m.joint_path[0]) == [0.0] * 7, "start_from_joints: the path starts at the seed")


def obstacles(url, req_json, opt_json):
    """The wall's first cycle with the obstacles (SPEC 10) of REQ.json: the
    answer equals zk optimize's of REQ.json, clearance fields included;
    seven weights and 65 obstacles are refused with status size, naming
    the field (the 65 by zkd's layout check, before decoding)."""
    import json
    req, want = json.load(open(req_json)), json.load(open(opt_json))
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")

    def ask(r):
        for _ in range(3):  # UDP may drop one
            lc.publish("ZK_OPTIMIZE_REQUEST", r.encode())
            if wait_for(lc, lambda: r.request_id in w.got, 10):
                return w.got[r.request_id]
        return None

    r = brick_cycle(454545)
    r.n_obstacles = len(req["obstacles"])
    r.obstacles = [list(map(float, o)) for o in req["obstacles"]]
    r.clearance_margin = float(req.get("clearance_margin", 0.0))
    cc = req.get("criteria_coefficients", [1.0] * 5)
    r.n_weights = len(cc)
    r.criteria_coefficients = [float(x) for x in cc] + [1.0] * (6 - len(cc))
    m = ask(r)
    check(m is not None, "obstacles: a response with our request_id")
    if m is None:
        return
    at = want["clearance_at"]
    same = (m.status_name == want["status"] and list(m.solutions) == want["solutions"] and
            m.loss == want["loss"] and list(m.criteria) == want["criteria"] and len(want["criteria"]) == 6 and
            m.has_clearance and m.clearance == want["clearance"] and at is not None and
            (m.clearance_point, m.clearance_joint_move, m.clearance_link, m.clearance_obstacle) ==
            (at["point"], at["joint_move"], at["link"], at["obstacle"]) and
            [list(q) for q in m.joint_path] == want["joint_path"])
    check(same, "obstacles: the answer equals zk optimize's (%s, clearance %r at %s %d)"
          % (m.status_name, m.clearance, m.clearance_link, m.clearance_obstacle))
    seven = brick_cycle(454546)
    seven.n_weights = 7
    m = ask(seven)
    check(m is not None and m.status_name == "size" and
          m.status_message.startswith("criteria_coefficients: n_weights 7"),
          "obstacles: 7 weights refused naming criteria_coefficients (%s)" % (m and m.status_message))
    many = brick_cycle(454547)
    many.n_obstacles = 65
    many.obstacles = [r.obstacles[0]] * 65
    m = ask(many)
    check(m is not None and m.status_name == "size" and
          m.status_message == "n_obstacles: 65 obstacles exceed the maximum 64",
          "obstacles: 65 refused by the layout check naming n_obstacles (%s)" % (m and m.status_message))


def long_request(rid):
    """16 groups of 15 poses on long entry lines: far from converging,
    about 0.5 ms per evaluation, so 100000 evaluations run for a minute."""
    r = brick_cycle(rid)
    ps = [pose(2.14, 0, 2.556, [0, S, 0, S])]
    for g in range(16):
        ps += [pose(1.3, -1.0, 1.9, PALLET) if g % 2 == 0 else pose(1.0, 1.65, 0.8, WALL) for _ in range(15)]
    r.n_poses = len(ps)
    r.poses = ps
    r.n_groups = 16
    r.group_sizes = [15] * 16
    r.lin_interpolation = [True] * 16
    r.max_feval = 100000
    r.interpolation_points = 32
    r.time_limit_s = 600.0
    return r


def longstop(url, pid, secs):
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    beats = []
    lc.subscribe("ZK_STATUS", lambda c, d: beats.append(time.time()))
    rid = 5550001
    # twice (UDP may drop one): a second copy waits in zkd's queue, which
    # it leaves unanswered when it stops
    for _ in range(2):
        lc.publish("ZK_OPTIMIZE_REQUEST", long_request(rid).encode())
        wait_for(lc, lambda: False, 0.25)  # the request is under way
    del beats[:]
    wait_for(lc, lambda: rid in w.got, secs)
    n = len(beats)
    check(rid not in w.got, "long request: still running after %.1f s" % (secs + 0.5))
    # 1 Hz: secs +- 1 heartbeats in the window (none before the fix)
    check(secs - 1 <= n <= secs + 1,
          "long request: %d heartbeats in %.1f s while it runs (%.2f Hz)" % (n, secs, n / secs))
    t0 = time.time()
    os.kill(pid, signal.SIGTERM)
    got = wait_for(lc, lambda: rid in w.got, 10)
    dt = time.time() - t0
    check(got and dt < 5, "SIGTERM mid-request: the answer in %.0f ms (bound 5 s)" % (dt * 1e3))
    if got:
        m = w.got[rid]
        check(m.status == 1 and m.status_name == "budget" and m.status_message == "stopped by SIGTERM",
              "SIGTERM mid-request: status %s, message '%s'" % (m.status_name, m.status_message))
        check(m.n_groups == 16 and m.fevals >= 1 and m.n_path > 0 and
              all(lo <= t <= hi for t, lo, hi in zip(m.solutions, m.interval_lo, m.interval_hi)),
              "SIGTERM mid-request: the best point so far (%d evaluations), its path" % m.fevals)


def next_status(lc, seconds=3.0):
    box = []
    def on(c, d):
        try:
            box.append(status_t.decode(d))
        except ValueError:  # another fingerprint: no heartbeat of ours
            pass
    sub = lc.subscribe("ZK_STATUS", on)
    wait_for(lc, lambda: box, seconds)
    lc.unsubscribe(sub)
    return box[-1] if box else None


def garbage(url, n):
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    before = next_status(lc)
    check(before is not None, "garbage: a heartbeat before")
    if before is None:
        return
    good = brick_cycle(7).encode()
    rnd = random.Random(1234)
    valid_ok, sent_valid = 0, 0
    for i in range(n):
        kind = i % 3
        if kind == 0:
            pkt = bytes(rnd.getrandbits(8) for _ in range(rnd.randint(0, 300)))
        elif kind == 1:
            pkt = good[:rnd.randint(0, len(good) - 1)]
        else:
            b = bytearray(good)
            b[rnd.randint(0, 7)] ^= 1 << rnd.randint(0, 7)
            pkt = bytes(b)
        lc.publish("ZK_OPTIMIZE_REQUEST", pkt)
        if i % 50 == 49:
            time.sleep(0.01)  # pace: UDP has no flow control; the daemon must see every packet
        if i % 1000 == 999:
            rid = 9000000 + i
            sent_valid += 1
            lc.publish("ZK_OPTIMIZE_REQUEST", brick_cycle(rid).encode())
            if wait_for(lc, lambda: rid in w.got, 10) and w.got[rid].status in (0, 1):
                valid_ok += 1
    check(valid_ok == sent_valid, "garbage: %d of %d valid requests between the packets answered" % (valid_ok, sent_valid))
    time.sleep(0.5)
    after = next_status(lc)
    grew = after.undecodable - before.undecodable if after else -1
    check(grew == n, "garbage: the undecodable counter grew by %d (sent %d)" % (grew, n))


def vm(pid, key):
    """VmRSS or VmHWM of pid in MiB (/proc's kB / 1024)"""
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0
    return -1.0


def flood(url, pid, n, size, secs, mib=64.0):
    # this client's own socket gets every multicast packet too, the flood
    # included: the receive buffer zkd gets (4 MiB), or on a loaded machine
    # the long request's answer is lost behind the client's own flood
    lc = lcm.LCM(url if "recv_buf_size" in url else
                 url + ("&" if "?" in url else "?") + "recv_buf_size=4194304")
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    # the heartbeat gives the counters; without one (another zkd's
    # fingerprint) the flood still runs, so its memory is measured all the same
    before = next_status(lc)
    check(before is not None, "flood: a heartbeat before")
    hwm0 = vm(pid, "VmHWM")
    slow = long_request(8800001)
    slow.time_limit_s = secs
    lc.publish("ZK_OPTIMIZE_REQUEST", slow.encode())
    wait_for(lc, lambda: False, 0.3)  # the long request is under way
    rnd = random.Random(99)
    blob = bytes(rnd.getrandbits(8) for _ in range(size))
    valid = [8800100 + k for k in range(20)]
    t0 = time.time()
    for i in range(n):
        # a different packet each time, cheaply: the random block rotated
        k = (i * 7919) % size
        lc.publish("ZK_OPTIMIZE_REQUEST", blob[k:] + blob[:k])
        if i % (max(1, n // 20)) == 0 and valid:
            lc.publish("ZK_OPTIMIZE_REQUEST", brick_cycle(valid.pop(0)).encode())
        lc.handle_timeout(0)
        time.sleep(0.006)  # pace: the kernel's receive buffer holds about one 1 MiB message
    dt = time.time() - t0
    sent_valid = [8800100 + k for k in range(20 - len(valid))]
    ok = wait_for(lc, lambda: 8800001 in w.got and all(r in w.got for r in sent_valid), secs + 30)
    after = next_status(lc)
    answered = sum(1 for r in sent_valid if r in w.got)
    dropped = after.dropped - before.dropped if after and before else -1
    check(8800001 in w.got, "flood: the long request answered")
    # UDP may lose a valid request in the flood (the kernel's buffer), but
    # zkd itself answers or counts every one it got
    check(answered + dropped <= len(sent_valid) and answered >= len(sent_valid) // 2,
          "flood: %d of %d valid requests among the packets answered, %d counted dropped" %
          (answered, len(sent_valid), dropped))
    rid = 8800999
    lc.publish("ZK_OPTIMIZE_REQUEST", brick_cycle(rid).encode())
    check(wait_for(lc, lambda: rid in w.got, 10) and w.got[rid].status in (0, 1),
          "flood: a valid request sent after it is answered")
    hwm1 = vm(pid, "VmHWM")
    grew = after.undecodable - before.undecodable if after and before else -1
    check(0 < hwm1 < mib, "flood: %d packets of %d bytes in %.1f s (%d reached zkd, undecodable): VmHWM %.1f MiB "
          "before, %.1f MiB after (bound %.0f MiB)" % (n, size, dt, grew, hwm0, hwm1, mib))
    print("flood-figure: packets=%d size=%d undecodable=%d hwm_before_mib=%.1f hwm_after_mib=%.1f seconds=%d"
          % (n, size, grew, hwm0, hwm1, int(math.ceil(time.time() - t0))))


def status(url):
    lc = lcm.LCM(url)
    s = next_status(lc)
    if s is None:
        print("FAIL: no heartbeat")
        sys.exit(1)
    print("requests=%d errors=%d undecodable=%d cached=%d dropped=%d last_latency_s=%g p99_latency_s=%g model=%s hash=%s uptime_s=%g"
          " version=%s" % (s.requests, s.errors, s.undecodable, s.cached, s.dropped, s.last_latency_s, s.p99_latency_s,
                           s.model_name, s.model_hash, s.uptime_s, s.version))


def responses(path):
    """request_id -> encoded response (elapsed_s zeroed). Runs ended by the
    time limit or a signal depend on the wall clock, not on the request: left out."""
    out = {}
    for ev in lcm.EventLog(path, "r"):
        if ev.channel == "ZK_OPTIMIZE_RESPONSE":
            m = optimize_response_t.decode(ev.data)
            if "time limit" in m.status_message or "stopped by" in m.status_message:
                continue
            m.elapsed_s = 0.0
            out[m.request_id] = m.encode()
    return out


def resend(url, log, ids):
    """The requests of log with these ids, published again (the player
    does not retry); their answers, as responses() has them."""
    raw = {}
    for ev in lcm.EventLog(log, "r"):
        if ev.channel == "ZK_OPTIMIZE_REQUEST":
            try:
                m = optimize_request_t.decode(ev.data)
            except Exception:  # the garbage packets
                continue
            if m.request_id in ids:
                raw[m.request_id] = ev.data
    lc = lcm.LCM(url)
    w = Waiter(lc, "ZK_OPTIMIZE_RESPONSE")
    out = {}
    for rid, data in raw.items():
        for _ in range(5):  # a loaded machine drops UDP packets now and then
            lc.publish("ZK_OPTIMIZE_REQUEST", data)
            if wait_for(lc, lambda: rid in w.got, 5):
                m = w.got[rid]
                m.elapsed_s = 0.0
                out[rid] = m.encode()
                break
    return out


def compare(a, b, url=None):
    ra, rb = responses(a), responses(b)
    check(len(ra) > 0, "replay: %d responses recorded" % len(ra))
    missing = set(ra) - set(rb)
    again = ""
    if url and missing and len(missing) <= max(1, len(ra) // 20):
        rb.update(resend(url, a, missing))
        again = ", %d of them sent again after a UDP drop" % len(missing)
    check(set(ra) <= set(rb), "replay: every recorded request answered again (%d of %d%s%s)"
          % (len(set(ra) & set(rb)), len(ra), again,
             "; missing ids %s" % sorted(set(ra) - set(rb))[:10] if set(ra) - set(rb) else ""))
    same = sum(1 for k in ra if rb.get(k) == ra[k])
    check(same == len(ra), "replay: %d of %d responses identical but elapsed_s" % (same, len(ra)))


if __name__ == "__main__":
    cmd = sys.argv[1] if len(sys.argv) > 1 else ""
    if cmd == "client":
        client(sys.argv[2])
    elif cmd == "joints":
        joints(sys.argv[2], sys.argv[3])
    elif cmd == "obstacles":
        obstacles(sys.argv[2], sys.argv[3], sys.argv[4])
    elif cmd == "garbage":
        garbage(sys.argv[2], int(sys.argv[3]))
    elif cmd == "status":
        status(sys.argv[2])
    elif cmd == "longstop":
        longstop(sys.argv[2], int(sys.argv[3]), float(sys.argv[4]))
    elif cmd == "flood":
        flood(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]),
              float(sys.argv[7]) if len(sys.argv) > 7 else 64.0)
    elif cmd == "compare":
        compare(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else None)
    else:
        print(__doc__)
        sys.exit(2)
    sys.exit(1 if failed else 0)
