#!/usr/bin/env python3
"""Checks of run_gateways.sh (issue 20): a tracker fed by two edge gateways through MQTT
against one trackd replaying the whole capture, and a gateway killed and restarted.

  gateways_check.py equal REFERENCE TRACKER [ENTITY...]   positions (of those entities)
                                                          equal within the tolerance
  gateways_check.py restart TRACKER_OUT TRACKER_ERR GATEWAY AP BROKER_BACK_EPOCH
  gateways_check.py silent SOCKET GATEWAY   the tracker's STATS say GATEWAY is silent now
"""
import json
import math
import re
import socket
import sys

# Tolerance (docs/trackd.md, "Several gateways"): both runs cut the same windows (a real-time
# replay starts at its capture's window phase), so a reading changes window only when its
# time lies within the timing jitter (dispatch, broker delivery, the clock mapping's offset;
# ~1 ms natively, more under an emulator) of a window boundary. Such a reading moves the
# mean of one AP of one window slightly: positions of the windows concerned move by a few
# decimetres at most. Every window must be there; 95 % of them must agree to 0.5 m and in the
# room.
TOL_M = 0.5
SHARE = 0.95


def positions(path, only=None):
    out = {}
    with open(path) as f:
        for line in f:
            o = json.loads(line)
            if o.get("class") == "POSITION" and (not only or o["entity"] in only):
                out[(o["entity"], o["kind"], round(o["t"] * 10))] = o
    return out


def equal(ref_path, trk_path, only):
    ref, trk = positions(ref_path, only), positions(trk_path)
    if not ref:
        sys.exit("FAIL: no positions in the reference run")
    # The tracker's clock is the wall clock, the reference's the capture's: they differ by a
    # whole number of windows. Take the shift that matches the most windows.
    tr = sorted({k[2] for k in ref})[:5]
    tt = sorted({k[2] for k in trk})[:5]
    best = max(((sum((e, k, t + s) in trk for e, k, t in ref), s) for s in {b - a for a in tr for b in tt}),
               default=(0, 0))
    matched, shift = best
    errs, rooms = [], 0
    for (e, k, t), o in ref.items():
        p = trk.get((e, k, t + shift))
        if p is None:
            continue
        errs.append(math.hypot(o["x"] - p["x"], o["y"] - p["y"]))
        rooms += o.get("room") == p.get("room")
    errs.sort()
    within = sum(d <= TOL_M for d in errs)
    what = ", ".join(only) if only else "positions"
    median = errs[len(errs) // 2] if errs else float("nan")
    print("%s: %d reference, %d tracker, %d matched; distance median %.2f m, max %.2f m; %d within %.1f m, "
          "%d in the same room" % (what, len(ref), len(trk), matched, median, errs[-1] if errs else float("nan"),
                                   within, TOL_M, rooms))
    if matched != len(ref) or len(trk) != len(ref):
        sys.exit("FAIL: the tracker's windows are not the reference's")
    if within < SHARE * matched or rooms < SHARE * matched:
        sys.exit("FAIL: positions differ beyond the tolerance")


def restart(out_path, err_path, gw, ap, back):
    """The gateway was silent then heard again; the broker came back at wall time @p back."""
    log = open(err_path).read().splitlines()
    silent = [i for i, l in enumerate(log) if ("gateway %s silent" % gw) in l]
    again = [i for i, l in enumerate(log) if ("gateway %s heard again" % gw) in l]
    lost = [i for i, l in enumerate(log) if "gateways: lost" in l]
    subscribed = [i for i, l in enumerate(log) if "subscribed to" in l]
    if not silent or not again or again[0] < silent[0]:
        sys.exit("FAIL: expected 'gateway %s silent' then 'gateway %s heard again' in the log:\n%s"
                 % (gw, gw, "\n".join(log)))
    if not lost or len(subscribed) < 2 or subscribed[-1] < lost[0]:
        sys.exit("FAIL: expected the broker's loss and a new subscription in the log:\n%s" % "\n".join(log))
    # alice's windows in order: which of them have a reading of the gateway's AP.
    heard, after = [], 0
    with open(out_path) as f:
        for line in f:
            o = json.loads(line)
            if o.get("class") == "MEASUREMENT" and o["entity"] == "alice":
                heard.append(any(a[0] == ap for t in o["tags"] for a in t["aps"]))
                after += o["t"] > back + 1
    s = "".join("x" if h else "." for h in heard)
    print("alice's windows with AP %d: %s; %d windows after the broker came back" % (ap, s, after))
    # (a window without it can follow later: the broker restart, when this tracker is back
    # before that gateway is)
    if not re.search(r"x\.{3,}x{2,}", s):
        sys.exit("FAIL: expected AP %d heard, then a gap of 3 windows or more, then heard again" % ap)
    if after < 3:
        sys.exit("FAIL: alice was not tracked after the broker came back")


def silent(path, gw):
    """STATS over the tracker's socket: the mqtt source lists the gateway, silent now."""
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(5)
    s.connect(path)
    s.sendall(b"STATS\n")
    buf = b""
    while True:
        chunk = s.recv(65536)
        if not chunk:
            sys.exit("FAIL: no STATS reply")
        buf += chunk
        for line in buf.split(b"\n")[:-1]:
            o = json.loads(line)
            if o.get("class") != "STATS":
                continue
            src = [x for x in o["sources"] if "gateways" in x]
            gws = {g["id"]: g for x in src for g in x["gateways"]}
            if gw not in gws or not gws[gw]["silent"] or gws[gw]["silences"] < 1:
                sys.exit("FAIL: STATS do not show %s silent: %s" % (gw, json.dumps(src)))
            print("STATS: %s" % json.dumps(gws[gw]))
            return


if __name__ == "__main__":
    if sys.argv[1] == "equal":
        equal(sys.argv[2], sys.argv[3], sys.argv[4:])
    elif sys.argv[1] == "silent":
        silent(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "restart":
        restart(sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5]), float(sys.argv[6]))
    else:
        sys.exit(__doc__)
