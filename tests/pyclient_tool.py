#!/usr/bin/env python3
"""tests/pyclient_tool.py - the checks of tools/python/zednik_client.py that
tests/check_pyclient.sh runs (it sets PYTHONPATH to the client and the
generated types, and runs zkd in a private network namespace).

  pyclient_tool.py against URL DIR     each DIR/NAME.json through the client
                                       equals DIR/NAME.out (zk optimize's JSON
                                       of it), elapsed_s aside; key order too
  pyclient_tool.py fielderrors URL DIR each DIR/NAME.bad.json raises ValueError
                                       whose text zk optimize's stderr line
                                       DIR/NAME.err holds; nothing is published
  pyclient_tool.py memq                in-process (memq://): the ids, a retry
                                       with the same id, the timeout split,
                                       replies for other ids ignored
  pyclient_tool.py timeout URL S N     no zkd: Timeout after S s (N retries),
                                       within bounds, N + 1 tries seen

Every check prints PASS: or FAIL: lines; the exit status is 1 on any FAIL.
"""
import glob
import json
import os
import sys
import time

import lcm
import zednik
import zednik_client

failed = False


def check(ok, what):
    global failed
    print(("PASS: " if ok else "FAIL: ") + what)
    failed |= not ok


def strip(d):
    return {k: v for k, v in d.items() if k != "elapsed_s"}


def against(url, folder):
    names = sorted(f[:-5] for f in glob.glob(os.path.join(folder, "*.json")) if not f.endswith(".bad.json"))
    check(len(names) >= 3, "%d requests to compare" % len(names))
    with zednik_client.Client(url=url) as c:
        for n in names:
            req = json.load(open(n + ".json"))
            want = json.loads(open(n + ".out").read())
            got = c.optimize(req, timeout=60)
            check(list(got) == list(want), "%s: the keys of zk optimize's JSON in its order" % os.path.basename(n))
            check(strip(got) == strip(want), "%s: the answer equals zk optimize's (status %s%s)"
                  % (os.path.basename(n), got["status"],
                     "" if strip(got) == strip(want) else "; got %s" % json.dumps(got)[:300]))
            check(json.loads(json.dumps(got)) == got, "%s: the dict is plain JSON" % os.path.basename(n))


class Counter:
    """Counts what is published on a channel (a second LCM instance)."""

    def __init__(self, url, channel):
        self.lc = lcm.LCM(url)
        self.n = 0
        self.ids = []
        self.lc.subscribe(channel, self.on)

    def on(self, ch, data):
        self.n += 1
        self.ids.append(zednik.optimize_request_t.decode(data).request_id)

    def drain(self, secs):
        end = time.monotonic() + secs
        while time.monotonic() < end:
            self.lc.handle_timeout(50)


def fielderrors(url, folder):
    seen = Counter(url, zednik_client.REQUEST_CHANNEL)
    names = sorted(f[:-9] for f in glob.glob(os.path.join(folder, "*.bad.json")))
    check(len(names) >= 5, "%d bad requests" % len(names))
    with zednik_client.Client(url=url) as c:
        for n in names:
            req = json.load(open(n + ".bad.json"))
            zk_line = open(n + ".err").read().strip()
            try:
                c.optimize(req, timeout=2)
                check(False, "%s: no ValueError" % os.path.basename(n))
            except ValueError as e:
                # zk optimize says "zk optimize: MESSAGE" (or the library's
                # words after a wire-level count, see the .err file)
                check(str(e) and str(e) in zk_line, "%s: ValueError '%s' (zk optimize: '%s')"
                      % (os.path.basename(n), e, zk_line))
            except zednik_client.Timeout:
                check(False, "%s: sent and timed out instead of a ValueError" % os.path.basename(n))
    seen.drain(0.5)
    check(seen.n == 0, "nothing published for the bad requests (%d packets)" % seen.n)
    # a request of zk optimize's defaults only goes out (the counter works)
    with zednik_client.Client(url=url) as c:
        try:
            c.optimize({"poses": [None, [1.6, 1.0, 1.8, 0, 1, 0, 0]], "group_sizes": [1]}, timeout=0.3, retries=0)
        except zednik_client.Timeout:
            pass
    seen.drain(0.5)
    check(seen.n == 1, "a good request is published once with retries=0 (%d packets)" % seen.n)


def memq():
    c = zednik_client.Client(url="memq://")
    lc = c._lcm  # memq:// delivers within one LCM instance: zkd's side is played here
    tries = []
    answer_on = [2]  # the tries answered (None: every one)

    def zkd(ch, data):
        m = zednik.optimize_request_t.decode(data)
        tries.append((time.monotonic(), m.request_id))
        if answer_on is None or len(tries) in answer_on:
            r = zednik.optimize_response_t()
            # first a reply for another id (another client's): ignored
            r.request_id = m.request_id + 1
            r.status_name = "converged"
            lc.publish("ZK_OPTIMIZE_RESPONSE", r.encode())
            r.request_id = m.request_id
            r.status_name, r.minimization_status, r.fevals = "converged", True, 7
            r.n_groups, r.solutions, r.interval_lo, r.interval_hi = 1, [0.25], [-1.0], [1.0]
            lc.publish("ZK_OPTIMIZE_RESPONSE", r.encode())

    lc.subscribe("ZK_OPTIMIZE_REQUEST", zkd)
    req = {"poses": [[2.14, 0, 2.556, 0, 0.7071, 0, 0.7071], [0.7, -1.0, 1.9, 0, 0.7071, -0.7071, 0]],
           "group_sizes": [1]}
    t0 = time.monotonic()
    got = c.optimize(req, timeout=1.5, retries=2)
    check(len(tries) == 2 and tries[0][1] == tries[1][1], "the retry resends the same request_id (%s)" % tries)
    gap = tries[1][0] - tries[0][0] if len(tries) == 2 else 0
    check(0.45 <= gap <= 0.8, "the second try after timeout / (retries + 1) = 0.5 s (%.3f s)" % gap)
    check(got["fevals"] == 7 and got["solutions"] == [0.25] and got["intervals"] == [[-1.0, 1.0]],
          "the answer with the request's id is returned, another id's ignored (%s)" % got)
    check(time.monotonic() - t0 < 1.2, "returned on the answer, not at the timeout")
    now_us = time.time_ns() // 1000
    rid = tries[0][1]
    check(rid % 1024 == os.getpid() % 1024 and abs(rid // 1024 - now_us) < 5e6,
          "a fresh id is zk send's: microseconds * 1024 + pid (%d)" % rid)
    tries.clear()
    answer_on = None
    c.optimize(req)
    c.optimize(req)
    check(len(tries) == 2 and tries[1][1] > tries[0][1], "two calls, two increasing ids (%s)" % tries)
    class Array:  # what numpy arrays and scalars offer: tolist()
        def __init__(self, v):
            self.v = v

        def tolist(self):
            return self.v
    arr = {"poses": Array([Array(p) for p in req["poses"]]), "group_sizes": Array([Array(1)])}
    check(zednik_client.request_message(arr, 1).encode() == zednik_client.request_message(req, 1).encode(),
          "arrays with tolist() (numpy) encode as the lists")
    tries.clear()
    got = c.optimize(req, request_id=42)
    check(tries and tries[0][1] == 42, "request_id=42 is sent as given")
    for bad, what in ((lambda: c.optimize(req, timeout=0), "timeout"),
                      (lambda: c.optimize(req, retries=-1), "retries"),
                      (lambda: zednik_client.Client(url="memq://", reply_channel="x" * 64), "reply_channel")):
        try:
            bad()
            check(False, "%s: refused" % what)
        except ValueError as e:
            check(str(e).startswith(what + ":"), "%s: ValueError names it ('%s')" % (what, e))
    try:
        zednik_client.Client(url="bogus://nowhere")
        check(False, "a bad URL is refused")
    except OSError as e:
        check(str(e) == "cannot open LCM at 'bogus://nowhere'", "a bad URL: OSError '%s'" % e)
    c.close()
    # a reply_channel: the request carries it, the answer is awaited there
    c = zednik_client.Client(url="memq://", reply_channel="PLANNER_7")
    lc = c._lcm
    seen = []

    def zkd7(ch, data):
        m = zednik.optimize_request_t.decode(data)
        seen.append(m.reply_channel)
        r = zednik.optimize_response_t()
        r.request_id, r.status_name = m.request_id, "budget"
        lc.publish(m.reply_channel, r.encode())

    lc.subscribe("ZK_OPTIMIZE_REQUEST", zkd7)
    got = c.optimize(req, timeout=2)
    check(seen == ["PLANNER_7"] and got["status"] == "budget", "reply_channel travels and is listened on")
    c.close()


def timeout(url, secs, retries):
    seen = Counter(url, zednik_client.REQUEST_CHANNEL)
    req = {"poses": [[2.14, 0, 2.556, 0, 0.7071, 0, 0.7071], [0.7, -1.0, 1.9, 0, 0.7071, -0.7071, 0]],
           "group_sizes": [1]}
    with zednik_client.Client(url=url) as c:
        t0 = time.monotonic()
        try:
            c.optimize(req, timeout=secs, retries=retries)
            check(False, "no zkd: Timeout raised")
        except zednik_client.Timeout as e:
            dt = time.monotonic() - t0
            check(secs <= dt <= secs + 1.0, "no zkd: Timeout after %.3f s (timeout %g s)" % (dt, secs))
            check(isinstance(e, TimeoutError) and ("within %g s (%d tries)" % (secs, retries + 1)) in str(e),
                  "the Timeout says what: '%s'" % e)
    seen.drain(0.3)
    check(seen.n == retries + 1 and len(set(seen.ids)) == 1,
          "%d tries with one id went out (%d packets, ids %s)" % (retries + 1, seen.n, sorted(set(seen.ids))))


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "against":
        against(sys.argv[2], sys.argv[3])
    elif cmd == "fielderrors":
        fielderrors(sys.argv[2], sys.argv[3])
    elif cmd == "memq":
        memq()
    elif cmd == "timeout":
        timeout(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]))
    else:
        sys.exit("usage: see the docstring")
    sys.exit(1 if failed else 0)
