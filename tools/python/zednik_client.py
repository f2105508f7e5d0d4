"""zednik_client - a planner's Python side of zkd's LCM protocol (SPEC 6, 7).

    import zednik_client
    client = zednik_client.Client()            # LCM's default URL (LCM_DEFAULT_URL)
    resp = client.optimize(request)            # the dict of `zk optimize`'s JSON request
    if resp["status"] in ("converged", "budget"):
        t, path = resp["solutions"], resp["joint_path"]

The request is the dict `zk optimize REQUEST.json` reads (reference 6.2),
the answer the dict of its JSON output, key for key. It behaves as
`zk send`: a fresh request_id per call, the timeout split over the tries,
every try with the same id (zkd answers a repeat from its cache).

- A request the wire cannot carry raises ValueError naming the field
  before anything is sent ("poses[2]: want an array of 7 numbers, got 6"), as zk optimize
  names it; what the library checks (ranges, group sums, quaternions, the
  model) comes back from zkd as an answer with an error status and a
  status_message naming the field, like zk optimize's.
- No answer in time raises zednik_client.Timeout (a TimeoutError); LCM
  that cannot be opened (a bad URL, no multicast route) raises OSError
  "cannot open LCM at 'URL'" from Client().
- Fields left out get zk optimize's defaults; the weights and speeds left
  out are the daemon's model's (n_weights 0, has_speeds false).

Needs LCM's Python bindings (Debian has none: `pip install lcm`) and the
types lcm-gen makes from zednik's lcmtypes/ (the package zednik, shipped
next to this module). One Client is not safe to share between threads.
"""
import math
import os
import time

import lcm
import zednik

__all__ = ["Client", "Timeout", "request_message", "response_dict", "fresh_id"]

REQUEST_CHANNEL = "ZK_OPTIMIZE_REQUEST"
RESPONSE_CHANNEL = "ZK_OPTIMIZE_RESPONSE"
MAX_POSES = 256      # zednik/maxima.h
MAX_GROUPS = 16
MAX_OBSTACLES = 64
MAX_CHANNEL = 63     # LCM's longest channel name
# The criteria counts from the wire's schema (lcmtypes' NCRIT, NCRIT_BASE,
# which the C build asserts equal zednik/criteria.h's ZK_NCRIT and
# ZK_NCRIT_BASE): the weights given are NCRIT_BASE .. NCRIT, and an answer
# without obstacles carries the first NCRIT_BASE criteria.
NCRIT = zednik.optimize_request_t.NCRIT
NCRIT_BASE = zednik.optimize_request_t.NCRIT_BASE
LINKS = ("base", "lower_arm", "elbow", "forearm")   # SPEC 10.1, for clearance_at


class Timeout(TimeoutError):
    """No response with the request's id came within the timeout."""


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _plain(v):
    """numpy arrays and scalars (anything with tolist()) as Python lists and
    numbers, so a planner's arrays go through the same checks."""
    if hasattr(v, "tolist") and not isinstance(v, (list, tuple, str, bytes, dict)):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return [_plain(e) for e in v]
    return v


def _float(v, name):
    try:
        return float(v)
    except OverflowError:
        raise ValueError("%s: out of range" % name) from None


def _numbers(v, name, want):
    """A list of exactly `want` numbers (want a tuple: any of those counts)."""
    wants = want if isinstance(want, tuple) else (want,)
    count = "an array of %s numbers" % " or ".join(map(str, wants))  # json_util.h's wording
    if not isinstance(v, (list, tuple)):
        raise ValueError("%s: want %s" % (name, count))
    if len(v) not in wants:
        raise ValueError("%s: want %s, got %d" % (name, count, len(v)))
    for i, e in enumerate(v):
        if not _is_number(e):
            raise ValueError("%s[%d]: want a number" % (name, i))
    return [_float(e, "%s[%d]" % (name, i)) for i, e in enumerate(v)]


def _array(v, name, most, what):
    if not isinstance(v, (list, tuple)):
        raise ValueError("%s: want an array of at most %d %s" % (name, most, what))
    if len(v) > most:
        raise ValueError("%s: want an array of at most %d %s, got %d" % (name, most, what, len(v)))
    return v


def _int(v, name):
    # JSON integers only (zk optimize refuses 50.0 and true alike)
    if not isinstance(v, int) or isinstance(v, bool):
        raise ValueError("%s: want an integer" % name)
    if v < -1000000000 or v > 1000000000:
        raise ValueError("%s: %d must be within [-1000000000, 1000000000]" % (name, v))
    return v


def _real(v, name):
    if not _is_number(v):
        raise ValueError("%s: want a number" % name)
    return _float(v, name)


def _bool(v, name):
    if not isinstance(v, bool):
        raise ValueError("%s: want true or false" % name)
    return v


def _pose(xyzq):
    p = zednik.pose_t()
    p.position = xyzq[:3]
    p.orientation = xyzq[3:]
    return p


def request_message(request, request_id, reply_channel=""):
    """The zednik.optimize_request_t for a request dict (reference 6.2),
    with zk optimize's defaults; ValueError naming the field when the dict
    is not a request."""
    if not isinstance(request, dict):
        raise ValueError("want an object")
    m = zednik.optimize_request_t()
    m.request_id = request_id
    m.reply_channel = reply_channel or ""
    poses = groups = lin = None
    config = []
    obstacles = []
    # zk_request_defaults(): the daemon's model supplies speeds (and weights)
    m.start_extaxis = 0.0
    m.has_seed, m.joint_state_seed = False, [0.0] * 6
    weights = None
    m.has_speeds, m.max_joint_speeds = False, [0.0] * 7
    m.max_feval, m.interpolation_points, m.time_limit_s = 50, 5, 15.0
    m.has_bounds, m.extaxis_bounds = False, [0.0, 0.0]
    m.cond_mode, m.exact_intervals, m.start_from_joints = 0, False, False
    m.time_model, m.accel_factor = 0, 0.0  # SPEC 13: velocity-only, no factor
    margin = 0.0
    for key, v in request.items():
        v = _plain(v)
        if key == "poses":
            poses = []
            for i, e in enumerate(_array(v, key, MAX_POSES, "poses")):
                name = "poses[%d]" % i
                if e is None:
                    # the start as joints: zkd puts the FK of start_extaxis
                    # and joint_state_seed in its place
                    if i > 0:
                        raise ValueError("%s: want an array of 7 numbers (only poses[0], the start, may be null)" % name)
                    m.start_from_joints = True
                    poses.append(_pose([0.0] * 7))
                    continue
                poses.append(_pose(_numbers(e, name, 7)))
        elif key == "group_sizes":
            groups = [_int(e, "group_sizes[%d]" % i)
                      for i, e in enumerate(_array(v, key, MAX_GROUPS, "groups"))]
        elif key == "lin_interpolation":
            lin = [_bool(e, "lin_interpolation[%d]" % i)
                   for i, e in enumerate(_array(v, key, MAX_GROUPS, "entries"))]
        elif key == "configuration":
            config = []
            for i, e in enumerate(_array(v, key, MAX_POSES, "entries")):
                if not isinstance(e, str) or len(e.encode("utf-8")) != 1:
                    raise ValueError('configuration[%d]: want "U", "D" or "-"' % i)
                config.append(e)
        elif key == "start_extaxis":
            m.start_extaxis = _real(v, key)
        elif key == "joint_state_seed":
            if v is not None:
                m.has_seed, m.joint_state_seed = True, _numbers(v, key, 6)
        elif key == "criteria_coefficients":
            weights = _numbers(v, key, tuple(range(NCRIT_BASE, NCRIT + 1)))
        elif key == "max_joint_speeds":
            m.has_speeds, m.max_joint_speeds = True, _numbers(v, key, 7)
        elif key == "max_feval":
            m.max_feval = _int(v, key)
        elif key == "interpolation_points":
            m.interpolation_points = _int(v, key)
        elif key == "time_limit_s":
            m.time_limit_s = _real(v, key)
        elif key == "extaxis_bounds":
            if v is not None:
                m.has_bounds, m.extaxis_bounds = True, _numbers(v, key, 2)
        elif key == "cond_mode":
            if v not in ("rows", "wrist") or not isinstance(v, str):
                raise ValueError('cond_mode: want "rows" or "wrist"')
            m.cond_mode = 0 if v == "rows" else 1
        elif key == "exact_intervals":
            m.exact_intervals = _bool(v, key)
        elif key == "obstacles":
            obstacles = [_numbers(e, "obstacles[%d]" % i, 10)
                         for i, e in enumerate(_array(v, key, MAX_OBSTACLES, "obstacles"))]
        elif key == "clearance_margin":
            margin = _real(v, key)
        elif key == "time_model":
            if not isinstance(v, str) or v not in ("velocity", "accel"):
                raise ValueError('time_model: want "velocity" or "accel"')
            m.time_model = 0 if v == "velocity" else 1
        elif key == "accel_factor":
            m.accel_factor = _real(v, key)
        else:
            raise ValueError("request: unknown key '%s'" % key)
    if poses is None:
        raise ValueError("poses: missing (want an array of at most %d poses)" % MAX_POSES)
    if groups is None:
        raise ValueError("group_sizes: missing (want an array of at most %d groups)" % MAX_GROUPS)
    if lin is None:
        lin = [True] * len(groups)  # zk optimize's default: every group straight
    # the wire has one lin_interpolation per group: a mismatch cannot travel
    if len(lin) != len(groups):
        raise ValueError("lin_interpolation: %d entries for %d groups" % (len(lin), len(groups)))
    m.n_poses, m.poses = len(poses), poses
    m.n_groups, m.group_sizes, m.lin_interpolation = len(groups), groups, lin
    m.n_config, m.configuration = len(config), config
    m.n_weights = len(weights) if weights else 0
    m.criteria_coefficients = (weights or []) + [1.0] * (NCRIT - len(weights or []))
    m.n_obstacles, m.obstacles, m.clearance_margin = len(obstacles), obstacles, margin
    return m


def _num(v):
    # zk optimize writes non-finite numbers as null
    return v if math.isfinite(v) else None


def response_dict(msg):
    """zk optimize's JSON output for a zednik.optimize_response_t, as a dict
    (the same keys in the same order; NaN and infinities as None)."""
    error_without_path = msg.status < 0 and msg.n_path == 0
    r = {
        "minimization_status": bool(msg.minimization_status),
        "status": msg.status_name,
        "status_message": msg.status_message,
        "solutions": [] if error_without_path else [_num(t) for t in msg.solutions[:msg.n_groups]],
        "loss": _num(msg.loss),
        "criteria": [_num(c) for c in msg.criteria[:NCRIT if msg.has_clearance else NCRIT_BASE]],
        "fevals": msg.fevals,
        "elapsed_s": _num(msg.elapsed_s),
        "intervals": [[_num(lo), _num(hi)] for lo, hi in
                      zip(msg.interval_lo[:msg.n_groups], msg.interval_hi[:msg.n_groups])],
        "infeasible": msg.infeasible,
        "joint_path": [[_num(q) for q in row] for row in msg.joint_path[:msg.n_path]],
        "path_labels": [["start" if g < 0 else "entry" if i < 0 else "pose", g, abs(i)]
                        for g, i in zip(msg.path_group[:msg.n_path], msg.path_pose[:msg.n_path])],
    }
    on = bool(msg.has_clearance)
    r["clearance"] = _num(msg.clearance) if on else None
    # null also when no configuration was checked (no link named)
    r["clearance_at"] = {"point": msg.clearance_point, "joint_move": msg.clearance_joint_move,
                         "link": msg.clearance_link, "obstacle": msg.clearance_obstacle} \
        if on and msg.clearance_link else None
    return r


_last_id = 0


def fresh_id():
    """zk send's fresh request_id: microseconds since the epoch with the
    pid in the low 10 bits; strictly increasing within a process."""
    global _last_id
    rid = (time.time_ns() // 1000) * 1024 + (os.getpid() & 1023)
    _last_id = max(rid, _last_id + 1024)
    return _last_id


class Client:
    """One LCM connection to a zkd. url None: LCM's default (LCM_DEFAULT_URL);
    channel: the requests'; reply_channel: the request's reply_channel
    (None or "": the daemon's response channel, ZK_OPTIMIZE_RESPONSE)."""

    def __init__(self, url=None, channel=REQUEST_CHANNEL, reply_channel=None):
        for name, ch in (("channel", channel), ("reply_channel", reply_channel or "")):
            if not isinstance(ch, str):
                raise ValueError("%s: not a string" % name)
            if len(ch.encode("utf-8")) > MAX_CHANNEL:
                raise ValueError("%s: longer than LCM's %d characters" % (name, MAX_CHANNEL))
        if not channel:
            raise ValueError("channel: empty")
        self.url = url
        self.channel = channel
        self.reply_channel = reply_channel or ""
        try:
            self._lcm = lcm.LCM(url) if url else lcm.LCM()
        except RuntimeError:
            # as zk send says it (LCM prints why on stderr, e.g. no multicast route)
            raise OSError("cannot open LCM at '%s'" % (url or "(default)")) from None
        self._want = None
        self._got = None
        self._sub = self._lcm.subscribe(self.reply_channel or RESPONSE_CHANNEL, self._on_response)
        self._sub.set_queue_capacity(10000)

    def _on_response(self, channel, data):
        try:
            m = zednik.optimize_response_t.decode(data)
        except Exception:  # not a response (another type, truncated): not ours
            return
        if m.request_id == self._want and self._got is None:
            self._got = m

    def optimize(self, request, timeout=20.0, retries=2, request_id=None):
        """Sends the request dict, returns the answer dict (zk optimize's
        JSON output). timeout: seconds in all, split over retries + 1 tries
        with the same id; request_id None: a fresh one. ValueError for a
        request that cannot be sent, Timeout when no answer comes."""
        if not _is_number(timeout) or not timeout > 0:
            raise ValueError("timeout: want a number of seconds > 0")
        if not isinstance(retries, int) or isinstance(retries, bool) or retries < 0:
            raise ValueError("retries: want an integer >= 0")
        rid = fresh_id() if request_id is None else request_id
        if not isinstance(rid, int) or isinstance(rid, bool) or not -2**63 <= rid < 2**63:
            raise ValueError("request_id: not a 64-bit integer")
        data = request_message(request, rid, self.reply_channel).encode()
        self._want, self._got = rid, None
        for _ in range(retries + 1):
            self._lcm.publish(self.channel, data)
            end = time.monotonic() + timeout / (retries + 1)
            while self._got is None:
                left = end - time.monotonic()
                if left <= 0:
                    break
                self._lcm.handle_timeout(int(left * 1e3) + 1)
            if self._got is not None:
                return response_dict(self._got)
        raise Timeout("no response for request_id %d within %g s (%d tries)" % (rid, timeout, retries + 1))

    def close(self):
        if self._lcm is not None:
            self._lcm.unsubscribe(self._sub)
            self._lcm = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
