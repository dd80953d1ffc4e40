#!/usr/bin/env python3
"""hilsim report: turn timing logs into the paper's Table 1 and figures.

Each run directory holds CSV files written with --timing-log DIR:
  core_<vehicle>.csv   written by the framework core, one row per sensor message:
      k,sim_time_us,t_act_rx_ns,t_step_start_ns,t_step_end_ns,t_sns_tx_ns,world_ns
      (t_act_rx_ns is 0 when the step was not triggered by an actuator message;
      world_ns, with a world, the time the exchange spent on it)
  impacts_<vehicle>.csv  with a world: one row per collision,
      sim_time_us,obstacle,approach_m_s,l_impact_sim_ns,l_impact_wall_ns
  board_<vehicle>.csv  written by the control software (hilsim-autopilot's probe):
      k,t_sns_ns,t_c_ns,t_cs_ns
      t_sns: sensor message received, t_c: control computed, t_cs: actuator sent

Measures (paper section 7.1), all from monotonic clocks:
  L_sim  = t_sns(k+1) - t_cs(k)   at the board (or, with only core logs,
           the core's response time t_sns_tx(k+1) - t_act_rx(k), labelled so)
  T_sns  = t_sns(k+1) - t_sns(k)  sensor inter-arrival time
  step   = t_step_end - t_step_start  compute time of one simulation step
  T_se   = world_ns                  the world's share of an exchange (paper Fig. 21)
  L_impact = contact found -> reaction applied, in sim and wall time (Figs. 22-23)

Output: a Markdown/text table on stdout (mean, std, p50, p99, max per
vehicle count), summary.csv, and PNG histograms in the output directory.
"""

import argparse
import csv
import math
import os
import sys


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    cols = {k: [] for k in rows[0].keys()}
    for i, r in enumerate(rows):
        for k in cols:
            try:
                cols[k].append(int(r[k]))
            except (TypeError, ValueError):
                raise SystemExit(f"{path}:{i + 2}: column '{k}': expected an integer, got {r[k]!r}")
    return cols


def summarize(xs):
    if not xs:
        return None
    s = sorted(xs)
    n = len(s)
    mean = sum(s) / n
    var = sum((x - mean) ** 2 for x in s) / (n - 1) if n > 1 else 0.0

    def pct(q):
        pos = q * (n - 1)
        lo = int(math.floor(pos))
        hi = min(lo + 1, n - 1)
        return s[lo] * (1 - (pos - lo)) + s[hi] * (pos - lo)

    return {"n": n, "mean": mean, "std": math.sqrt(var), "p50": pct(0.5), "p99": pct(0.99), "max": s[-1], "min": s[0]}


def diffs(xs):
    return [b - a for a, b in zip(xs, xs[1:])]


def read_impacts(path):
    out = []
    with open(path, newline="") as f:
        for i, r in enumerate(csv.DictReader(f)):
            try:
                out.append((int(r["l_impact_sim_ns"]), int(r["l_impact_wall_ns"])))
            except (KeyError, TypeError, ValueError):
                raise SystemExit(f"{path}:{i + 2}: expected l_impact_sim_ns and l_impact_wall_ns integers")
    return out


def core_measures(cols):
    """L (core response), T_sns and step time in microseconds from a core log."""
    act, tx = cols.get("t_act_rx_ns", []), cols.get("t_sns_tx_ns", [])
    lat = [(tx[k + 1] - act[k]) / 1e3 for k in range(len(tx) - 1) if act[k] > 0 and tx[k + 1] >= act[k]]
    step = [(e - s) / 1e3 for s, e in zip(cols.get("t_step_start_ns", []), cols.get("t_step_end_ns", []))]
    return lat, [d / 1e3 for d in diffs(tx)], step


def board_measures(cols):
    sns, cs = cols.get("t_sns_ns", []), cols.get("t_cs_ns", [])
    lat = [(sns[k + 1] - cs[k]) / 1e3 for k in range(len(sns) - 1) if cs[k] > 0 and sns[k + 1] >= cs[k]]
    return lat, [d / 1e3 for d in diffs(sns)]


def analyse_run(run_dir, warmup):
    files = sorted(os.listdir(run_dir))
    core = [f for f in files if f.startswith("core_") and f.endswith(".csv")]
    board = [f for f in files if f.startswith("board_") and f.endswith(".csv")]
    if not core and not board:
        raise SystemExit(f"{run_dir}: no core_*.csv or board_*.csv timing logs found")
    out = {"dir": run_dir, "vehicles": max(len(core), len(board)), "L_board": [], "T_board": [],
           "L_core": [], "T_core": [], "step": [], "T_se": [], "L_impact_sim": [], "L_impact_wall": []}
    for f in core:
        cols = read_csv(os.path.join(run_dir, f))
        lat, t, step = core_measures(cols)
        out["L_core"] += lat[warmup:]
        out["T_core"] += t[warmup:]
        out["step"] += step[warmup:]
        out["T_se"] += [w / 1e3 for w in cols.get("world_ns", [])[warmup:] if w > 0]
    for f in files:
        if f.startswith("impacts_") and f.endswith(".csv"):
            for sim_ns, wall_ns in read_impacts(os.path.join(run_dir, f)):
                if sim_ns > 0:
                    out["L_impact_sim"].append(sim_ns / 1e3)
                    out["L_impact_wall"].append(wall_ns / 1e3)
    for f in board:
        lat, t = board_measures(read_csv(os.path.join(run_dir, f)))
        out["L_board"] += lat[warmup:]
        out["T_board"] += t[warmup:]
    return out


def fmt(s, unit="ms", scale=1e-3):
    if s is None:
        return "    —"
    return " | ".join(f"{s[k] * scale:.4f}" for k in ("mean", "std", "p50", "p99", "max"))


def plot(runs, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("report: matplotlib not available, no figures written", file=sys.stderr)
        return []
    written = []
    for key, title, fname in (("L_board", "L_sim at the board (paper Figs. 17-18)", "latency_board.png"),
                              ("L_core", "core response: actuator in -> sensor out", "latency_core.png"),
                              ("T_board", "T_sns at the board", "tsns_board.png"),
                              ("T_core", "T_sns at the core", "tsns_core.png"),
                              ("T_se", "T_se: the world's share of an exchange (paper Fig. 21)", "tse_world.png"),
                              ("L_impact_wall", "L_impact: contact found -> reaction applied, wall time "
                               "(paper Figs. 22-23)", "limpact_world.png")):
        data = [(r["vehicles"], r[key]) for r in runs if r[key]]
        if not data:
            continue
        fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
        for n, xs in data:
            ms = [x / 1e3 for x in xs]
            lo, hi = sorted(ms)[0], sorted(ms)[max(0, int(0.999 * (len(ms) - 1)))]
            ax.hist(ms, bins=120, range=(lo, hi if hi > lo else lo + 1e-3), histtype="step",
                    label=f"{n} vehicle{'s' if n != 1 else ''}", density=True)
        ax.set_xlabel("ms")
        ax.set_ylabel("density")
        ax.set_title(title)
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        path = os.path.join(outdir, fname)
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(prog="hilsim report", description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+", help="run directories written with --timing-log")
    ap.add_argument("--out", help="where to write summary.csv and PNG figures (default: the first DIR)")
    ap.add_argument("--warmup", type=int, default=50, help="samples to skip per vehicle (default 50)")
    args = ap.parse_args(argv)
    for d in args.dirs:
        if not os.path.isdir(d):
            raise SystemExit(f"report: {d}: not a directory")
    runs = sorted((analyse_run(d, args.warmup) for d in args.dirs), key=lambda r: r["vehicles"])
    outdir = args.out or args.dirs[0]
    os.makedirs(outdir, exist_ok=True)

    print("Table 1 — latency as a function of the number of vehicles (ms)")
    print("| vehicles | measure | mean | std | p50 | p99 | max | samples |")
    print("|---|---|---|---|---|---|---|---|")
    rows = []
    for r in runs:
        for key, label in (("L_board", "L_sim (board)"), ("L_core", "core response"), ("T_board", "T_sns (board)"),
                           ("T_core", "T_sns (core)"), ("step", "step compute"), ("T_se", "T_se (world)"),
                           ("L_impact_sim", "L_impact (sim time)"), ("L_impact_wall", "L_impact (wall)")):
            s = summarize(r[key])
            if s is None:
                continue
            print(f"| {r['vehicles']} | {label} | {fmt(s)} | {s['n']} |")
            rows.append([r["vehicles"], label] + [f"{s[k] / 1e3:.6f}" for k in ("mean", "std", "p50", "p99", "max")]
                        + [s["n"]])
    with open(os.path.join(outdir, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["vehicles", "measure", "mean_ms", "std_ms", "p50_ms", "p99_ms", "max_ms", "samples"])
        w.writerows(rows)
    for p in plot(runs, outdir):
        print(f"figure: {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
