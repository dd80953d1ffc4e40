#!/usr/bin/env bash
# PX4 SITL side by side on hilsim and jMAVSim (docs/fidelity.md): for each
# speed factor, N runs of scripts/px4_takeoff_hold.sh on each simulator
# (interleaved), then a markdown table of the medians: the altitude PX4
# reports over the 90 s hold (min / mean / max), home moves after takeoff,
# the hover thrust PX4's estimator learned, the estimator's innovations
# (RMS) and test ratios, from PX4's own log.
#
# usage: HILSIM_PX4_BUILD=<build> HILSIM_JMAVSIM=<jMAVSim>/out/production \
#          scripts/px4_fidelity.sh [--speeds "1 8 32"] [--repeat N] [--sims "hilsim jmavsim"] [--only "SIM:SPEED ..."] [--table]
# per run: out/bench/px4_hold/<sim>_<speed>_<run>.jsonl (the two lines of px4_takeoff_hold.sh) and .ulg (PX4's log)
# --only: run just these cases (the table still covers --speeds x --sims); --table: run nothing, tabulate
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
speeds="1 8 32" repeat=3 sims="hilsim jmavsim" only="" table_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --speeds) speeds=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --sims) sims=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --table) table_only=1; shift ;;
    *) echo "px4_fidelity.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
out=$src/out/bench/px4_hold
mkdir -p "$out"
[ "$table_only" = 1 ] && repeat_runs=0 || repeat_runs=$repeat
for run in $(seq 1 "$repeat_runs"); do
  for speed in $speeds; do
    for sim in $sims; do
      [ -n "$only" ] && case " $only " in *" $sim:$speed "*) ;; *) continue ;; esac
      echo "px4_fidelity: run $run/$repeat: $sim at PX4 speed factor $speed ..." >&2
      HOLD_SIM=$sim HOLD_ULOG="$out/${sim}_${speed}_${run}.ulg" "$src/scripts/px4_takeoff_hold.sh" "$speed" > "$out/${sim}_${speed}_${run}.jsonl" 2> "$out/${sim}_${speed}_${run}.log"
    done
  done
done
/usr/bin/python3 - "$out" "$speeds" "$sims" "$repeat" <<'PY'
import json, os, statistics, sys
out, speeds, sims, repeat = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), int(sys.argv[4])
def load(sim, sp):
    rs = []
    for k in range(1, repeat + 1):
        try:
            lines = [json.loads(l) for l in open(os.path.join(out, f"{sim}_{sp}_{k}.jsonl")) if l.strip()]
        except Exception:
            continue
        if len(lines) == 2 and lines[0].get("samples"):
            rs.append(lines)
    return rs
def med(xs, fmt):
    xs = [x for x in xs if x is not None]
    return fmt.format(statistics.median(xs)) if xs else "—"
print(f"medians of up to {repeat} runs; altitude min and max are the extremes over the runs\n")
print("| simulator | speed | runs | altitude min / mean / max (m) | home moves in flight | hover thrust | GPS vpos innov RMS (m) | baro innov RMS (m) | GPS vvel innov RMS (m/s) | GPS hpos innov RMS N/E (m) | hgt / vel / pos test ratio |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for sp in speeds:
    for s in sims:
        rs = load(s, sp)
        if not rs:
            print(f"| {s} | {sp} | 0 | — | — | — | — | — | — | — | — |")
            continue
        h, u = [r[0] for r in rs], [r[1] for r in rs]
        inn = lambda key: [x["innovations"].get(key, {}) and x["innovations"][key]["rms"] for x in u]
        ratio = lambda key: [x["test_ratio_median"].get(key) for x in u]
        moves = [len(x["home_moves_in_flight"]) for x in u]
        print(f"| {s} | {sp} | {len(rs)} | {min(x['alt_min_m'] for x in h):.2f} / {med([x['alt_mean_m'] for x in h], '{:.3f}')} / {max(x['alt_max_m'] for x in h):.2f} |"
              f" {min(moves)}–{max(moves)} | {med([x['hover_thrust'] for x in u], '{:.3f}')} |"
              f" {med(inn('gps_vpos_m'), '{:.3f}')} | {med(inn('baro_vpos_m'), '{:.3f}')} | {med(inn('gps_vvel_m_s'), '{:.3f}')} |"
              f" {med(inn('gps_hpos_n_m'), '{:.3f}')} / {med(inn('gps_hpos_e_m'), '{:.3f}')} |"
              f" {med(ratio('hgt_test_ratio'), '{:.3f}')} / {med(ratio('vel_test_ratio'), '{:.3f}')} / {med(ratio('pos_test_ratio'), '{:.3f}')} |")
PY
