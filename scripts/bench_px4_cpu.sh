#!/usr/bin/env bash
# What a simulator costs per simulated second with an unmodified PX4 SITL in
# lockstep, side by side with jMAVSim: the same PX4 build and airframe
# (10016 none_iris), the same scripted ground station (tools/gcs/takeoff_hold.js:
# arm, take off to 2.5 m, hold), no wind. The CPU of each process comes from
# /proc/PID/stat over a wall-clock window that opens 15 sim-seconds after
# takeoff; the real-time factor from PX4's own clock (time_boot_ms). The same
# runs give the altitude PX4 reports during the hold (the fidelity side by side).
# Not a test: a benchmark for docs/performance.md and docs/fidelity.md.
#
# usage: HILSIM_PX4_BUILD=<px4_sitl_default build> [HILSIM_JMAVSIM=<jMAVSim/out/production>] \
#          scripts/bench_px4_cpu.sh [--speeds "1 8 32"] [--window S] [--sims "hilsim jmavsim"] [--model iris]
#          [--repeat N]
# Simulators: hilsim (as users run it: `hilsim run --px4`, which puts PX4 and
# the vehicle's thread on one CPU), hilsim-free (--no-colocate), jmavsim (as
# PX4's docs run it), jmavsim-pinned (jMAVSim and PX4 on one CPU by taskset).
# Writes out/bench/px4_cpu/<sim>_<speed>_<run>.json (one line each) and prints a
# markdown table of the medians over the N runs (default 3), with the range. jMAVSim: build it with `ant create_run_jar copy_res` in a
# PX4/jMAVSim checkout (with its jMAVlib submodule) and give out/production.
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
PX4=${HILSIM_PX4_BUILD:?set HILSIM_PX4_BUILD to a px4_sitl_default build}
JM=${HILSIM_JMAVSIM:-}
B=${HILSIM_BUILD:-$src/build}/apps
speeds="1 8 32" window=20 sims="hilsim jmavsim" model=iris repeat=3
while [ $# -gt 0 ]; do
  case "$1" in
    --speeds) speeds=${2:?}; shift 2 ;;
    --window) window=${2:?}; shift 2 ;;
    --sims) sims=${2:?}; shift 2 ;;
    --model) model=${2:?}; shift 2 ;;
    --repeat) repeat=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "bench_px4_cpu.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$PX4/bin/px4" ] || { echo "bench_px4_cpu.sh: no $PX4/bin/px4" >&2; exit 2; }
case " $sims " in *" jmavsim"*)
  [ -n "$JM" ] && [ -f "$JM/jmavsim_run.jar" ] || { echo "bench_px4_cpu.sh: set HILSIM_JMAVSIM to jMAVSim's out/production (or --sims hilsim)" >&2; exit 2; } ;;
esac
out=$src/out/bench/px4_cpu
mkdir -p "$out"
cleanup() { pkill -KILL -f "$PX4/bin/px4 -d -i 0" 2>/dev/null; pkill -KILL -f jmavsim_run.jar 2>/dev/null; }
trap 'cleanup; rm -rf "$scratch"' EXIT

run_one() {  # sim speed run -> out/bench/px4_cpu/<sim>_<speed>_<run>.json
  local sim=$1 speed=$2 run=$3 spid ppid pin=
  scratch=$(mktemp -d)
  mkdir -p "$scratch/px4"; ln -s "$PX4/etc" "$scratch/px4/etc"
  case "$sim" in *-pinned) pin="taskset -c $(( $(nproc) - 1 ))" ;; esac
  case "$sim" in
  hilsim|hilsim-free)
    # as a user runs it: hilsim starts PX4 itself (--px4) and, in lockstep,
    # puts it on the CPU of the vehicle's thread; hilsim-free: --no-colocate
    cat > "$scratch/s.yaml" <<YAML
scenario: {name: cpu, sim_rate_hz: 250, sync: lockstep, speed: $speed, seed: 3, duration_s: 36000}
vehicles:
  - {name: v, model: $model, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
    local free=; [ "$sim" = hilsim-free ] && free=--no-colocate
    "$B/hilsim" run "$scratch/s.yaml" --px4 "$PX4" --px4-out "$scratch/px4" $free > "$scratch/sim.txt" 2> "$scratch/sim.log" &
    spid=$!
    for _ in $(seq 50); do
      ppid=$(sed -n "s/^hilsim: PX4 -i 0 for 'v' (pid \([0-9]*\).*/\1/p" "$scratch/sim.log")
      [ -n "$ppid" ] && break
      sleep 0.2
    done
    ;;
  jmavsim|jmavsim-pinned)
    # jmavsim-pinned: jMAVSim and PX4 on one CPU by hand (taskset), as hilsim does
    HILSIM_JMAVSIM=$JM $pin "$src/scripts/jmavsim_run.sh" "$speed" -XX:GCTimeRatio=20 > "$scratch/sim.log" 2>&1 &
    spid=$!
    sleep 1.5
    (cd "$scratch/px4" && PX4_SIM_SPEED_FACTOR=$speed PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris \
       exec $pin "$PX4/bin/px4" -d -i 0 "$PX4/etc" > px4.log 2>&1) &
    ppid=$!
    ;;
  *) echo "bench_px4_cpu.sh: unknown simulator '$sim' (hilsim, hilsim-free, jmavsim, jmavsim-pinned)" >&2; exit 2 ;;
  esac
  node "$src/tools/gcs/takeoff_hold.js" --settle 15 --hold 30 --timeout 400 \
    --cpu "sim=$spid,px4=${ppid:-0}" --cpu-window "$window" > "$scratch/hold.json" 2> "$scratch/hold.log"
  local rc=$?
  kill -KILL "$ppid" 2>/dev/null; kill -INT "$spid" 2>/dev/null; sleep 0.5; kill -KILL "$spid" 2>/dev/null
  wait "$spid" "$ppid" 2>/dev/null
  if [ $rc -ne 0 ] || [ ! -s "$scratch/hold.json" ]; then
    echo "bench_px4_cpu.sh: $sim at speed $speed failed (rc $rc); logs:" >&2
    for f in "$scratch/hold.log" "$scratch/sim.log" "$scratch/px4/px4.log" "$scratch/px4/v/px4.log"; do echo "== $f"; tail -n 5 "$f"; done >&2
    echo '{}' > "$out/${sim}_${speed}_${run}.json"
  else
    cp "$scratch/hold.json" "$out/${sim}_${speed}_${run}.json"
  fi
  rm -rf "$scratch"
  cleanup
  sleep 1
}

# interleaved (run 1 of every case, then run 2...), so a slow spell of the machine spreads over all
for run in $(seq 1 "$repeat"); do
  for speed in $speeds; do
    for sim in $sims; do
      echo "bench_px4_cpu: run $run/$repeat: $sim, PX4 speed factor $speed ..." >&2
      run_one "$sim" "$speed" "$run"
    done
  done
done

/usr/bin/python3 - "$out" "$speeds" "$sims" "$repeat" <<'PY'
import json, sys, os, statistics
out, speeds, sims, repeat = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), int(sys.argv[4])
def runs(sim, sp):
    rs = []
    for k in range(1, repeat + 1):
        try:
            rs.append(json.load(open(os.path.join(out, f"{sim}_{sp}_{k}.json"))))
        except Exception:
            pass
    return [r for r in rs if r.get("cpu")]
def pick(r, *path):
    for p in path:
        r = (r or {}).get(p)
    return r
def med(rs, *path, fmt="{:.2f}", rng=False):
    xs = [x for x in (pick(r, *path) for r in rs) if x is not None]
    if not xs:
        return "—"
    m = fmt.format(statistics.median(xs))
    return f"{m} ({fmt.format(min(xs))}–{fmt.format(max(xs))})" if rng and len(xs) > 1 else m
print(f"medians of {repeat} runs (range in brackets)\n")
print("| PX4 speed factor |" + "".join(f" {s} RTF | {s} CPU % of a core | {s} CPU % per sim-s | PX4's CPU % per sim-s ({s}) | hold alt mean m ({s}) |" for s in sims))
print("|---|" + "---|---|---|---|---|" * len(sims))
for sp in speeds:
    row = f"| {sp} |"
    for s in sims:
        rs = runs(s, sp)
        row += (f" {med(rs, 'cpu', 'rtf', fmt='{:.2f}')} | {med(rs, 'cpu', 'sim', 'cpu_pct')} |"
                f" {med(rs, 'cpu', 'sim', 'cpu_pct_per_sim_s', fmt='{:.3f}', rng=True)} |"
                f" {med(rs, 'cpu', 'px4', 'cpu_pct_per_sim_s', fmt='{:.3f}')} |"
                f" {med(rs, 'alt_mean_m')} (min {med([{'a': min(pick(r, 'alt_min_m') for r in rs)}] if rs else [], 'a')}, max {med([{'a': max(pick(r, 'alt_max_m') for r in rs)}] if rs else [], 'a')}) |")
    print(row)
if "hilsim" in sims and "jmavsim" in sims:
    print()
    for sp in speeds:
        h = [pick(r, "cpu", "sim", "cpu_pct_per_sim_s") for r in runs("hilsim", sp)]
        j = [pick(r, "cpu", "sim", "cpu_pct_per_sim_s") for r in runs("jmavsim", sp)]
        if h and j:
            print(f"speed {sp}: hilsim spends {statistics.median(h) / statistics.median(j):.2f}x jMAVSim's CPU per simulated second (medians)")
PY
