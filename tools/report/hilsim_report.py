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
  camera_<vehicle>_<camera>.csv  with cameras, one row per frame:
      frame_id,sim_time_us,width,height,t_step_ns,t_render_start_ns,t_render_end_ns,t_published_ns

Measures (paper section 7.1), all from monotonic clocks:
  L_sim  = t_sns(k+1) - t_cs(k)   at the board (or, with only core logs,
           the core's response time t_sns_tx(k+1) - t_act_rx(k), labelled so)
  T_sns  = t_sns(k+1) - t_sns(k)  sensor inter-arrival time
  step   = t_step_end - t_step_start  compute time of one simulation step
  T_se   = world_ns                  the world's share of an exchange (paper Fig. 21)
  L_impact = contact found -> reaction applied, in sim and wall time (Figs. 22-23)
  L_image  = t_published - t_step    the step whose state a frame shows -> the
             frame in shared memory / on the wire (paper Fig. 20)
  T_image  = t_published(k+1) - t_published(k)   the camera stream's inter-frame
             time (paper Fig. 21's T_se of the image stream)
  Fig. 24 (camera_trend.png): T_image, L_image and L_impact against the image size,
             one point per resolution over all the runs given

Output: a Markdown/text table on stdout (mean, std, p50, p99, max per
vehicle count), summary.csv, and PNG histograms in the output directory.
"""

import argparse
import csv
import math
import os
import sys


def complete_lines(path):
    """The file's lines without a last one cut short: the core streams its logs
    while it runs, so a run that was killed may end mid-line."""
    with open(path, newline="") as f:
        text = f.read()
    if text and not text.endswith("\n"):
        print(f"hilsim report: {path}: the last line is cut short (the run was killed?); left out", file=sys.stderr)
        text = text[: text.rfind("\n") + 1]
    return text.splitlines()


def read_csv(path):
    rows = list(csv.DictReader(complete_lines(path)))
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


def camera_measures(cols):
    """L_image, T_image and render time in microseconds from a camera log."""
    step, pub = cols.get("t_step_ns", []), cols.get("t_published_ns", [])
    r0, r1 = cols.get("t_render_start_ns", []), cols.get("t_render_end_ns", [])
    lat = [(p - s) / 1e3 for s, p in zip(step, pub)]
    render = [(b - a) / 1e3 for a, b in zip(r0, r1)]
    return lat, [d / 1e3 for d in diffs(pub)], render


def analyse_run(run_dir, warmup):
    files = sorted(os.listdir(run_dir))
    core = [f for f in files if f.startswith("core_") and f.endswith(".csv")]
    board = [f for f in files if f.startswith("board_") and f.endswith(".csv")]
    cameras = [f for f in files if f.startswith("camera_") and f.endswith(".csv")]
    if not core and not board:
        raise SystemExit(f"{run_dir}: no core_*.csv or board_*.csv timing logs found")
    out = {"dir": run_dir, "vehicles": max(len(core), len(board)), "L_board": [], "T_board": [],
           "L_core": [], "T_core": [], "step": [], "T_se": [], "L_impact_sim": [], "L_impact_wall": [],
           "cameras": []}
    # camera warm-up: the first frames pay for the renderer's start (shader compilation, buffers)
    cam_warmup = 5
    for f in cameras:
        cols = read_csv(os.path.join(run_dir, f))
        if not cols:
            continue
        lat, t, render = camera_measures(cols)
        out["cameras"].append({"name": f[len("camera_"):-len(".csv")], "size": (cols["width"][0], cols["height"][0]),
                               "L_image": lat[cam_warmup:], "T_image": t[cam_warmup:],
                               "render": render[cam_warmup:]})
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
        data = [(f"{r['vehicles']} vehicle{'s' if r['vehicles'] != 1 else ''}", r[key]) for r in runs if r[key]]
        if data:
            written.append(histograms(plt, data, title, os.path.join(outdir, fname), 120, 0.999))
    written += plot_cameras(runs, outdir, plt)
    return written


def histograms(plt, data, title, path, bins, top):
    """one step histogram (ms) per (label, samples in us), cut at the `top` quantile; returns path"""
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    for label, xs in data:
        ms = sorted(x / 1e3 for x in xs)
        lo, hi = ms[0], ms[max(0, int(top * (len(ms) - 1)))]
        ax.hist(ms, bins=bins, range=(lo, hi if hi > lo else lo + 1e-3), histtype="step", label=label, density=True)
    ax.set_xlabel("ms")
    ax.set_ylabel("density")
    ax.set_title(title)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def by_size(runs, key, single=False):
    """camera samples of one measure, pooled per image size over all runs (single: runs with one camera only)"""
    pooled = {}
    for r in runs:
        if single and len(r["cameras"]) != 1:
            continue
        for cam in r["cameras"]:
            pooled.setdefault(cam["size"], []).extend(cam[key])
    return dict(sorted(pooled.items(), key=lambda kv: kv[0][0] * kv[0][1]))


def plot_cameras(runs, outdir, plt):
    written = []
    for key, title, fname in (("L_image", "L_image: sim step -> frame published (paper Fig. 20)", "limage_camera.png"),
                              ("T_image", "T_image: the image stream's inter-frame time (paper Fig. 21)",
                               "timage_camera.png")):
        # one camera per run: another camera on the same render thread is another experiment
        data = [(f"{w}x{h}", v) for (w, h), v in by_size(runs, key, True).items() if v]
        if data:
            written.append(histograms(plt, data, title, os.path.join(outdir, fname), 100, 0.995))
    # Fig. 24: the trend with the image size; L_impact from the runs with a camera of that size
    # (runs with one camera: the image size is then the only thing that changes)
    lat, tim = by_size(runs, "L_image", True), by_size(runs, "T_image", True)
    if not lat:
        return written
    impact = {}
    for r in runs:
        if len(r["cameras"]) == 1:
            impact.setdefault(r["cameras"][0]["size"], []).extend(r["L_impact_wall"])
    no_camera = [x for r in runs if not r["cameras"] for x in r["L_impact_wall"]]
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    sizes = sorted(lat, key=lambda wh: wh[0] * wh[1])
    xs = [w * h / 1e3 for w, h in sizes]
    for label, series, marker in (("T_image", tim, "o"), ("L_image", lat, "s"), ("L_impact", impact, "^")):
        pts = [(x, summarize(series.get(sz, []))) for x, sz in zip(xs, sizes)]
        pts = [(x, st) for x, st in pts if st]
        if not pts:
            continue
        ax.errorbar([x for x, _ in pts], [st["mean"] / 1e3 for _, st in pts],
                    yerr=[[0 for _ in pts], [(st["p99"] - st["mean"]) / 1e3 for _, st in pts]], marker=marker,
                    capsize=3, label=f"{label} (mean, bar to p99)")
    if no_camera:
        st = summarize(no_camera)
        ax.axhline(st["mean"] / 1e3, ls="--", color="grey", label="L_impact without cameras (mean)")
    ax.set_xlabel("image size (kilopixels)")
    ax.set_ylabel("ms")
    ax.set_title("T_image, L_image and L_impact against the image size (paper Fig. 24)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(outdir, "camera_trend.png")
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
    # runs with the same vehicle count (a camera sweep) are told apart by their directory
    counts = [r["vehicles"] for r in runs]
    for r in runs:
        tag = f" [{os.path.basename(os.path.normpath(r['dir']))}]" if counts.count(r["vehicles"]) > 1 else ""
        for key, label in (("L_board", "L_sim (board)"), ("L_core", "core response"), ("T_board", "T_sns (board)"),
                           ("T_core", "T_sns (core)"), ("step", "step compute"), ("T_se", "T_se (world)"),
                           ("L_impact_sim", "L_impact (sim time)"), ("L_impact_wall", "L_impact (wall)")):
            s = summarize(r[key])
            if s is None:
                continue
            label += tag
            print(f"| {r['vehicles']} | {label} | {fmt(s)} | {s['n']} |")
            rows.append([r["vehicles"], label] + [f"{s[k] / 1e3:.6f}" for k in ("mean", "std", "p50", "p99", "max")]
                        + [s["n"]])
        for cam in r["cameras"]:
            w, h = cam["size"]
            for key, what in (("L_image", "L_image"), ("T_image", "T_image"), ("render", "render")):
                s = summarize(cam[key])
                if s is None:
                    continue
                label = f"{what} {w}x{h} ({cam['name']}){tag}"
                print(f"| {r['vehicles']} | {label} | {fmt(s)} | {s['n']} |")
                rows.append([r["vehicles"], label] +
                            [f"{s[k] / 1e3:.6f}" for k in ("mean", "std", "p50", "p99", "max")] + [s["n"]])
    with open(os.path.join(outdir, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["vehicles", "measure", "mean_ms", "std_ms", "p50_ms", "p99_ms", "max_ms", "samples"])
        w.writerows(rows)
    for p in plot(runs, outdir):
        print(f"figure: {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
