#!/usr/bin/env python3
"""Writes the case study's mission as a QGroundControl plan file.

  landing_plan.py OUT.plan [--origin LAT,LON,ALT] [--start N,E] [--waypoint N,E]
                  [--approach N,E,H] [--pad N,E] [--end land|loiter]

Items: takeoff to H at the start, a waypoint, the approach point (N, E from
the pad, H above it; a 2 s hold), then a precision land there (MAV_CMD_NAV_LAND
with param2 = 2, "required": the autopilot's own precision landing on the
companion's LANDING_TARGET) or a loiter (the companion takes over with offboard
setpoints). Positions are metres north/east of the scenario's origin, turned
into WGS-84 latitude/longitude with the local radii of curvature.
"""
import argparse
import json
import math


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--origin", default="47.397742,8.545594,488.0")
    ap.add_argument("--start", default="-2,-6")
    ap.add_argument("--waypoint", default="6,-6")
    ap.add_argument("--approach", default="2,6,12")
    ap.add_argument("--pad", default="0,0")
    ap.add_argument("--end", choices=["land", "loiter"], default="land")
    a = ap.parse_args()
    lat0, lon0, alt0 = (float(x) for x in a.origin.split(","))
    sn, se = (float(x) for x in a.start.split(","))
    wn, we = (float(x) for x in a.waypoint.split(","))
    an, ae, ah = (float(x) for x in a.approach.split(","))
    pn, pe = (float(x) for x in a.pad.split(","))

    f = 1 / 298.257223563
    e2 = f * (2 - f)
    phi = math.radians(lat0)
    s = math.sin(phi)
    meridian = 6378137.0 * (1 - e2) / (1 - e2 * s * s) ** 1.5
    normal = 6378137.0 / math.sqrt(1 - e2 * s * s)

    def ll(n, e):
        return (round(lat0 + math.degrees(n / meridian), 7),
                round(lon0 + math.degrees(e / (normal * math.cos(phi))), 7))

    def item(cmd, n, e, alt, p1=0, p2=0, p3=0, p4=None):
        lat, lon = ll(n, e)
        return {"type": "SimpleItem", "autoContinue": True, "command": cmd, "doJumpId": 0, "frame": 3,
                "params": [p1, p2, p3, p4, lat, lon, alt]}

    approach = (pn + an, pe + ae)
    items = [item(22, sn, se, ah), item(16, wn, we, ah, 0, 0.5), item(16, *approach, ah, 2, 0.5)]
    items.append(item(21, *approach, 0, 0, 2) if a.end == "land" else item(17, *approach, ah))
    for k, it in enumerate(items):
        it["doJumpId"] = k + 1
    plan = {"fileType": "Plan", "version": 1, "groundStation": "hilsim",
            "geoFence": {"circles": [], "polygons": [], "version": 2},
            "rallyPoints": {"points": [], "version": 2},
            "mission": {"version": 2, "firmwareType": 12, "vehicleType": 2, "cruiseSpeed": 5, "hoverSpeed": 3,
                        "plannedHomePosition": [*ll(sn, se), alt0], "items": items}}
    with open(a.out, "w") as fh:
        fh.write(json.dumps(plan, indent=2) + "\n")


if __name__ == "__main__":
    main()
