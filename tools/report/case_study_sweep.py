#!/usr/bin/env python3
"""The case study's processing-rate sweep (scripts/case_study_sweep.sh): each
run's result.json (tools/report/case_study.py) and the companion's command
line turned into sweep.csv and sweep.png — landing error and descent time
against the frames per second the companion actually processed."""
import argparse
import csv
import json
import os


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("runs", nargs="+", help="demo.sh --out directories")
    a = ap.parse_args()
    rows = []
    for d in a.runs:
        path = os.path.join(d, "result.json")
        if not os.path.exists(path):
            print(f"sweep: {d}: no result.json (the run failed early), left out")
            continue
        with open(path) as f:
            r = json.load(f)
        rows.append({"run": os.path.basename(d), "rate_hz": r.get("processing_rate_hz"),
                     "landed": r.get("landed"), "error_cm": r.get("error_cm"),
                     "at_rest_error_cm": r.get("at_rest_error_cm"), "descent_s": r.get("descent_s"),
                     "detect_ms": r.get("detect_ms_mean")})
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["run"])
        w.writeheader()
        w.writerows(rows)
    print(f"{'run':<14} {'frames/s':>9} {'error cm':>9} {'descent s':>10}")
    for r in rows:
        print(f"{r['run']:<14} {r['rate_hz'] or 0:9.2f} {r['error_cm'] if r['landed'] else float('nan'):9.1f} "
              f"{r['descent_s'] if r['landed'] else float('nan'):10.1f}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return 0
    good = [r for r in rows if r["rate_hz"]]
    if not good:
        return 0
    fig, ax = plt.subplots(figsize=(7, 4.5))
    series = sorted({r["run"].split("_")[0] for r in good})
    for k, name in enumerate(series):
        pts = sorted((r for r in good if r["run"].split("_")[0] == name), key=lambda r: r["rate_hz"])
        landed = [r for r in pts if r["landed"]]
        ax.loglog([r["rate_hz"] for r in landed], [max(r["error_cm"], 0.1) for r in landed], "o-", color=f"C{k}",
                  label=f"frames paired at {name}")
        for r in pts:
            if not r["landed"]:
                ax.plot(r["rate_hz"], 300, "x", color=f"C{k}", ms=10, mew=2)
                ax.annotate("no landing", (r["rate_hz"], 300), fontsize=7, textcoords="offset points", xytext=(4, -10))
    ax.axhline(5, color="r", ls="--", lw=0.8, label="target 5 cm")
    ax.set_xlabel("frames processed per second by the (capped) companion")
    ax.set_ylabel("landing error at touchdown (cm)")
    ax.set_title("Vision rate vs landing (paper §6.2: the board too slow)")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_ylim(0.5, 500)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "sweep.png"), dpi=120)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
