#!/usr/bin/env python3
"""The live view's vehicle list as a viewer sees it, for the autopilot tests.

  vehicle_list.py free-port            print a free TCP port on 127.0.0.1 (for --web)
  vehicle_list.py poll PORT            GET /api/state once a second; one JSON
                                       line per poll on stdout (until killed)
  vehicle_list.py check FILE --mode M [--names a,b,...] [--disarmed]
                                       exit 1 unless every named row (default:
                                       every row) showed,
                                       at some poll, the vehicle armed (with
                                       --disarmed: disarmed) in mode M, a 3D
                                       fix and a battery level

The rows' telemetry is what hilsim's router heard the autopilot say about
itself (docs/web.md): for PX4 and ArduPilot SITL, the telemetry link their
launchers add.
"""
import argparse
import json
import socket
import sys
import time
import urllib.request


def poll(port):
    url = "http://127.0.0.1:%d/api/state" % port
    while True:
        try:
            with urllib.request.urlopen(url, timeout=2) as r:
                d = json.load(r)
            rows = [{"name": v["name"], "t": v.get("telemetry")} for v in d["vehicles"]]
            print(json.dumps({"sim_s": d.get("sim_s"), "rows": rows}), flush=True)
        except Exception as e:  # the server may not be up yet, or already gone
            print("poll: %s" % e, file=sys.stderr, flush=True)
        time.sleep(1)


def check(path, mode, names, armed=True):
    state = ("armed" if armed else "disarmed") + " in " + mode
    polls = [json.loads(line) for line in open(path)]
    if not names:
        names = sorted({row["name"] for p in polls for row in p["rows"]})
    if not names:
        print("FAIL: %s: no poll of the vehicle list answered" % path)
        return 1
    seen = {n: set() for n in names}
    for p in polls:
        for row in p["rows"]:
            if row["name"] not in seen:
                continue
            t = row["t"] or {}
            if "armed" in t and bool(t["armed"]) == armed and t.get("mode") == mode:
                seen[row["name"]].add(state)
            if t.get("gps_fix", -1) >= 3:
                seen[row["name"]].add("3D fix")
            if t.get("battery_pct", -1) > 0:
                seen[row["name"]].add("battery")
    want = {state, "3D fix", "battery"}
    for n in names:
        print("vehicle list: %s: %s" % (n, ", ".join(sorted(seen[n])) or "no telemetry"))
    missing = [n for n in names if seen[n] != want]
    if missing:
        print("FAIL: the vehicle list never showed %s %s with a 3D fix and a battery level"
              % (", ".join(missing), state))
        return 1
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("free-port")
    p = sub.add_parser("poll")
    p.add_argument("port", type=int)
    c = sub.add_parser("check")
    c.add_argument("file")
    c.add_argument("--mode", required=True)
    c.add_argument("--names", default="")
    c.add_argument("--disarmed", action="store_true")
    a = ap.parse_args()
    if a.cmd == "free-port":
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        print(s.getsockname()[1])
        return 0
    if a.cmd == "poll":
        poll(a.port)
        return 0
    return check(a.file, a.mode, [n for n in a.names.split(",") if n], armed=not a.disarmed)


if __name__ == "__main__":
    sys.exit(main())
