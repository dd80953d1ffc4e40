#!/usr/bin/env python3
"""The case study's result (paper §6, Figs. 14-15) from a run's logs.

  truth_<vehicle>.csv   the framework core's truth track (hilsim run --timing-log DIR)
  companion.csv         hilsim-companion --log: one row per processed frame

Prints the landing error north/east (cm) from the pad centre where the
vehicle touched down (and where it came to rest), the descent
time from the approach height to touchdown, the detection rate during the
descent, L_image (render to companion) and the companion's processing time;
writes result.json and the figures (PNG): fig15_landing_error.png (N/E error
against time during the descent), path_top.png (the flight path over the
pad), descent.png (height and the companion's pad estimate). Exit status 1
when the landing misses --max-error-cm or the descent takes longer than
--max-descent-s, 2 for unusable input.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys


def read_csv(path):
    # the core streams its truth track while it runs: a killed run may end mid-line
    with open(path, newline="") as f:
        text = f.read()
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
    return list(csv.DictReader(text.splitlines()))


def fail(msg):
    print(f"case_study: {msg}", file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--timing", required=True, help="the --timing-log directory")
    ap.add_argument("--vehicle", default=None, help="vehicle name (default: the only truth_*.csv)")
    ap.add_argument("--companion", help="hilsim-companion --log CSV")
    ap.add_argument("--out", required=True)
    ap.add_argument("--pad", default="0,0", help="pad centre north,east in the scenario's NED frame (m)")
    ap.add_argument("--approach-height", type=float, default=12.0, help="height the descent starts from (m)")
    ap.add_argument("--approach", default="2,6", help="the approach point north,east of the pad (m)")
    ap.add_argument("--max-error-cm", type=float, default=5.0)
    ap.add_argument("--max-descent-s", type=float, default=25.0)
    ap.add_argument("--label", default="")
    a = ap.parse_args()

    if a.vehicle:
        truth_path = os.path.join(a.timing, f"truth_{a.vehicle}.csv")
    else:
        found = sorted(glob.glob(os.path.join(a.timing, "truth_*.csv")))
        if len(found) != 1:
            fail(f"{a.timing}: expected one truth_*.csv, found {len(found)} (give --vehicle)")
        truth_path = found[0]
    if not os.path.exists(truth_path):
        fail(f"{truth_path}: no truth track (run hilsim with --timing-log)")
    rows = read_csv(truth_path)
    if len(rows) < 10:
        fail(f"{truth_path}: only {len(rows)} samples")
    pad_n, pad_e = (float(x) for x in a.pad.split(","))
    t = [int(r["sim_time_us"]) * 1e-6 for r in rows]
    n = [float(r["north_m"]) for r in rows]
    e = [float(r["east_m"]) for r in rows]
    h = [-float(r["down_m"]) for r in rows]
    ground = [r["on_ground"] == "1" for r in rows]

    # takeoff: first time above 1 m; touchdown: first ground contact after it
    takeoff = next((k for k in range(len(t)) if h[k] > 1.0), None)
    if takeoff is None:
        fail("the vehicle never took off")
    touchdown = next((k for k in range(takeoff, len(t)) if ground[k]), None)
    result = {"label": a.label, "truth": truth_path}
    arrive = takeoff  # first time at the approach point (figures start there)
    ok = True
    if touchdown is None:
        result.update(landed=False)
        ok = False
        k_end = len(t) - 1
        start = arrive = takeoff
    else:
        k_end = len(t) - 1  # at rest where it landed (after disarm)
        start = max((k for k in range(takeoff, touchdown) if h[k] >= a.approach_height - 0.5), default=takeoff)
        # judged where it touched down: after that the autopilot no longer
        # steers, and the slide on the ground is the contact model's
        err_n, err_e = n[touchdown] - pad_n, e[touchdown] - pad_e
        err = math.hypot(err_n, err_e)
        descent_s = t[touchdown] - t[start]
        an, ae = (float(x) for x in a.approach.split(","))
        arrive = next((k for k in range(takeoff, touchdown)
                       if math.hypot(n[k] - pad_n - an, e[k] - pad_e - ae) < 0.5), start)
        result.update(landed=True, error_north_cm=round(100 * err_n, 1), error_east_cm=round(100 * err_e, 1),
                      error_cm=round(100 * err, 1),
                      at_rest_error_cm=round(100 * math.hypot(n[k_end] - pad_n, e[k_end] - pad_e), 1),
                      descent_s=round(descent_s, 2), descent_start_s=round(t[start], 2), touchdown_s=round(t[touchdown], 2),
                      from_approach_point_s=round(t[touchdown] - t[arrive], 2), approach_point_s=round(t[arrive], 2))
        ok = err * 100 <= a.max_error_cm and descent_s <= a.max_descent_s

    comp = read_csv(a.companion) if a.companion and os.path.exists(a.companion) else []
    if comp:
        t0, t1 = t[start], t[touchdown] if touchdown is not None else t[-1]
        during = [r for r in comp if t0 <= float(r["sim_time_s"]) <= t1]
        det = [r for r in during if r["found"] == "1"]
        ms = [float(r["detect_ms"]) for r in comp]
        li = [float(r["l_image_ms"]) for r in comp]
        result.update(frames_processed=len(comp), frames_in_descent=len(during),
                      detection_rate=round(len(det) / len(during), 3) if during else None,
                      detect_ms_mean=round(sum(ms) / len(ms), 3), detect_ms_max=round(max(ms), 3),
                      l_image_ms_mean=round(sum(li) / len(li), 2), l_image_ms_max=round(max(li), 2))
        if len(during) >= 2:
            span = float(during[-1]["sim_time_s"]) - float(during[0]["sim_time_s"])
            result["processing_rate_hz"] = round((len(during) - 1) / span, 2) if span > 0 else None
    result["ok"] = ok
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "result.json"), "w") as f:
        json.dump(result, f, indent=2)

    # figures
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None
    if plt is not None:
        k1 = touchdown if touchdown is not None else len(t) - 1
        k0 = arrive
        ts = [t[k] - t[k0] for k in range(k0, k1 + 1)]
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for axis, scale, unit in ((ax, 1.0, "m"), (ax2, 100.0, "cm")):
            axis.plot(ts, [scale * (n[k] - pad_n) for k in range(k0, k1 + 1)], label="north error")
            axis.plot(ts, [scale * (e[k] - pad_e) for k in range(k0, k1 + 1)], label="east error")
            axis.axhline(0, color="k", lw=0.5)
            axis.axvline(t[start] - t[k0], color="g", ls="--", lw=0.8, label="descent begins")
            axis.set_ylabel(f"error from the pad centre ({unit})")
            axis.grid(alpha=0.3)
        ax2.set_ylim(-15, 15)
        ax2.set_xlabel("time since the approach point (s)")
        ax.set_title("Landing error, approach point to touchdown (paper Fig. 15)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "fig15_landing_error.png"), dpi=120)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(6, 6))
        for r, c in ((1.0, "k"), (0.8, "w"), (0.6, "k"), (0.4, "w"), (0.2, "k")):
            ax.add_patch(plt.Circle((pad_e, pad_n), r, color=c, ec="k", lw=0.3))
        ax.plot(e[takeoff:], n[takeoff:], "C0", lw=1.2, label="flight path (truth)")
        ax.plot(e[0], n[0], "g^", label="start")
        ax.plot(e[-1], n[-1], "r+", ms=14, mew=2, label="landed")
        if comp:
            pe = [float(r["pad_e_m"]) for r in comp if r["found"] == "1" and r["pad_e_m"] != "nan"]
            pn = [float(r["pad_n_m"]) for r in comp if r["found"] == "1" and r["pad_n_m"] != "nan"]
            # the companion's estimates are in the autopilot's local frame, whose origin is home (the start)
            ax.plot([x + e[0] for x in pe], [y + n[0] for y in pn], ".", color="C1", ms=2,
                    label="pad as the companion saw it")
        inset = ax.inset_axes([0.62, 0.62, 0.36, 0.36])
        for r, c in ((0.4, "w"), (0.2, "k")):
            inset.add_patch(plt.Circle((pad_e, pad_n), r, color=c, ec="k", lw=0.3))
        inset.plot(e[takeoff:], n[takeoff:], "C0", lw=1.0)
        inset.plot(e[-1], n[-1], "r+", ms=12, mew=2)
        inset.set_xlim(pad_e - 0.25, pad_e + 0.25)
        inset.set_ylim(pad_n - 0.25, pad_n + 0.25)
        inset.set_aspect("equal")
        inset.set_title("±25 cm", fontsize=8)
        inset.tick_params(labelsize=6)
        ax.set_aspect("equal")
        ax.set_xlabel("east (m)")
        ax.set_ylabel("north (m)")
        ax.set_title("Flight path over the pad (top view)")
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "path_top.png"), dpi=120)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t, h, label="height (truth)")
        ax.axvline(t[start], color="g", ls="--", lw=0.8, label="descent begins")
        if touchdown is not None:
            ax.axvline(t[touchdown], color="r", ls="--", lw=0.8, label="touchdown")
        ax.set_xlabel("sim time (s)")
        ax.set_ylabel("height (m)")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "height.png"), dpi=120)
        plt.close(fig)

    print("== case study result (paper §6: about 5 cm N, 7 cm E in about 25 s) ==")
    if result.get("landed"):
        print(f"landing error at touchdown: {result['error_north_cm']:+.1f} cm N, {result['error_east_cm']:+.1f} cm E "
              f"({result['error_cm']:.1f} cm; target <= {a.max_error_cm:g} cm); at rest {result['at_rest_error_cm']:.1f} cm")
        print(f"descent: {result['descent_s']:.1f} s from {a.approach_height:g} m to touchdown "
              f"(target <= {a.max_descent_s:g} s); {result['from_approach_point_s']:.1f} s from the approach point")
    else:
        print("the vehicle did not land")
    if comp:
        dr = result.get("detection_rate")
        print(f"detection rate in the descent: {100 * dr:.1f} % of {result['frames_in_descent']} frames"
              if dr is not None else "no frames during the descent")
        print(f"companion: {result['detect_ms_mean']:.2f} ms per frame (max {result['detect_ms_max']:.2f}), "
              f"L_image {result['l_image_ms_mean']:.2f} ms mean (max {result['l_image_ms_max']:.2f})"
              + (f", {result['processing_rate_hz']:.1f} frames/s processed" if result.get("processing_rate_hz") else ""))
    print(f"figures: {a.out}/fig15_landing_error.png, path_top.png, height.png; frames: {a.out}/frames/")
    print("demo: OK" if ok else "demo: FAILED — outside the targets")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
