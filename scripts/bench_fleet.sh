#!/usr/bin/env bash
# Whole-run fleet figures with `hilsim run` (not the engine bench), for
# docs/performance.md:
#   growth   engine-only vehicles (link: none, simulator-driven, sharded on
#            2 threads, real time) at 1, 10, 100, 1000 vehicles and 250 Hz,
#            and 100 vehicles at 250, 500, 1000 Hz: CPU per simulated second,
#            start-up time, memory; a PNG of CPU against vehicle count and
#            against sim rate with the ideal linear lines
#   autopilots  N reference autopilots (hilsim-autopilot, lockstep at speed 1,
#            sharded core): real-time factor, CPU of the core and of the
#            autopilots per vehicle
# Not a test (it measures timing); the long command.
#
# usage: scripts/bench_fleet.sh [--seconds S] [--autopilots N] [--only growth|autopilots]
# (--seconds: sim seconds per run, default 20; the autopilot run takes 3x that, so
# the autopilots' start-up -- they connect one after another -- weighs little)
# Writes out/bench/fleet/{growth.csv,growth.png,autopilots.txt} and prints markdown tables.
set -uo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
B=${HILSIM_BUILD:-$src/build}/apps
seconds=20 autopilots=100 only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=${2:?}; shift 2 ;;
    --autopilots) autopilots=${2:?}; shift 2 ;;
    --only) only=${2:?}; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "bench_fleet.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for p in hilsim hilsim-autopilot; do
  [ -x "$B/$p" ] || { echo "bench_fleet.sh: no $B/$p (build first)" >&2; exit 2; }
done
out=$src/out/bench/fleet
mkdir -p "$out"
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT

# "start-up 0.64 s ..., CPU 24.79 s in the run = 82.4 % of a core, 0.826 ms per vehicle per simulated second;
#  peak memory 865 MiB (886 KiB / vehicle)" -> fields
resources() {
  sed -n 's/.*start-up \([0-9.]*\) s.*CPU \([0-9.]*\) s in the run = \([0-9.]*\) % of a core, \([0-9.]*\) ms per vehicle.*peak memory \([0-9.]*\) MiB (\([0-9.]*\) KiB.*/\1 \2 \3 \4 \5 \6/p' "$1"
}
speed_of() {  # the first vehicle's real-time factor ("speed x" column)
  awk '/^  vehicle /{getline; print $6; exit}' "$1"
}

if [ -z "$only" ] || [ "$only" = growth ]; then
  echo "vehicles,rate_hz,wall_s,startup_s,cpu_s,cpu_pct,ms_per_vehicle_sim_s,rss_mib,kib_per_vehicle,rtf" > "$out/growth.csv"
  for c in "1 250" "10 250" "100 250" "1000 250" "100 500" "100 1000"; do
    set -- $c
    n=$1 rate=$2
    echo "bench_fleet: $n engine-only vehicles at $rate Hz, $seconds s ..." >&2
    cat > "$tmp/g.yaml" <<YAML
scenario: {name: growth, sim_rate_hz: $rate, sync: simulator-driven, executor: sharded, shards: 2, seed: 1, duration_s: $seconds}
vehicles:
  - {name: e, model: x500, count: $n, formation: {shape: grid, spacing_m: 3, columns: 40}, companion: none, link: {kind: none}}
ground_stations: []
YAML
    "$B/hilsim" run "$tmp/g.yaml" > "$tmp/g.txt" 2> "$tmp/g.log"
    r=$(resources "$tmp/g.txt")
    [ -n "$r" ] || { echo "bench_fleet: no resources line for $n vehicles at $rate Hz" >&2; tail -5 "$tmp/g.log" >&2; continue; }
    set -- $r
    wall=$(sed -n "s/.*vehicle(s), .* thread(s) + ground station, \([0-9.]*\) s wall/\1/p" "$tmp/g.txt")
    echo "$n,$rate,$wall,$1,$2,$3,$4,$5,$6,$(speed_of "$tmp/g.txt")" >> "$out/growth.csv"
  done
  /usr/bin/python3 - "$out" <<'PY'
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "growth.csv"))))
print("| vehicles | sim rate Hz | real-time factor | CPU % of a core | CPU per simulated second (s) | ms per vehicle per sim s | start-up s | peak memory MiB (KiB / vehicle) |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['vehicles']} | {r['rate_hz']} | {r['rtf']} | {r['cpu_pct']} | {float(r['cpu_pct']) / 100 / float(r['rtf'] or 1):.3f} |"
          f" {r['ms_per_vehicle_sim_s']} | {r['startup_s']} | {r['rss_mib']} ({r['kib_per_vehicle']}) |")
def cps(r):  # CPU seconds per simulated second
    return float(r["cpu_pct"]) / 100.0 / float(r["rtf"] or 1)
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
byn = sorted([r for r in rows if r["rate_hz"] == "250"], key=lambda r: int(r["vehicles"]))
if byn:
    ns = [int(r["vehicles"]) for r in byn]
    ys = [cps(r) for r in byn]
    a.loglog(ns, ys, "o-", label="measured (hilsim run)")
    per = ys[-1] / ns[-1]  # the largest fleet's cost per vehicle
    a.loglog(ns, [per * n for n in ns], "--", color="grey", label=f"linear: {1e3 * per:.2f} ms per vehicle per sim s")
    a.axhline(2.0, color="red", lw=0.8, ls=":", label="2 cores")
    a.set_xlabel("vehicles (engine only, 250 Hz)")
    a.set_ylabel("CPU seconds per simulated second")
    a.legend(fontsize=8)
    a.grid(True, which="both", alpha=0.3)
byr = sorted([r for r in rows if r["vehicles"] == "100"], key=lambda r: int(r["rate_hz"]))
if byr:
    hz = [int(r["rate_hz"]) for r in byr]
    ys = [cps(r) for r in byr]
    b.plot(hz, ys, "o-", label="measured, 100 vehicles")
    b.plot(hz, [ys[0] * h / hz[0] for h in hz], "--", color="grey", label="linear in the rate")
    b.set_xlabel("sim rate (Hz)")
    b.set_ylabel("CPU seconds per simulated second")
    b.legend(fontsize=8)
    b.grid(True, alpha=0.3)
fig.suptitle("hilsim: what a fleet costs (2-core VM, `scripts/bench_fleet.sh`)")
fig.tight_layout()
fig.savefig(os.path.join(out, "growth.png"), dpi=110)
print(f"\nfigure: {os.path.join(out, 'growth.png')}")
PY
fi

if [ -z "$only" ] || [ "$only" = autopilots ]; then
  n=$autopilots
  echo "bench_fleet: $n reference autopilots, lockstep at speed 1, $((seconds * 3)) s ..." >&2
  cat > "$tmp/a.yaml" <<YAML
scenario: {name: autopilots, sim_rate_hz: 250, sync: lockstep, speed: 1, executor: sharded, shards: 2, seed: 2, duration_s: $((seconds * 3))}
vehicles:
  - {name: uav, model: x500, count: $n, formation: {shape: grid, spacing_m: 3, columns: 10}, companion: none, link: {kind: px4-sitl}}
ground_stations: []
YAML
  "$B/hilsim" run "$tmp/a.yaml" > "$tmp/a.txt" 2> "$tmp/a.log" &
  core=$!
  pids+=("$core")
  sleep 1
  aps=()
  for ((i = 0; i < n; i++)); do
    "$B/hilsim-autopilot" -i "$i" --gcs none --offboard none --params none 2> "$tmp/ap$i.log" &
    aps+=("$!")
    pids+=("$!")
  done
  # the autopilots' CPU: sampled just before the core ends (they outlive it)
  ticks0=0
  for p in "${aps[@]}"; do ticks0=$((ticks0 + $(awk '{print $14 + $15}' /proc/$p/stat 2>/dev/null || echo 0))); done
  t0=$(date +%s.%N)
  wait "$core"
  t1=$(date +%s.%N)
  ticks1=0
  for p in "${aps[@]}"; do ticks1=$((ticks1 + $(awk '{print $14 + $15}' /proc/$p/stat 2>/dev/null || echo 0))); done
  { for p in "${aps[@]}"; do kill -KILL "$p"; done; wait "${aps[@]}"; } 2>/dev/null
  r=$(resources "$tmp/a.txt")
  rtf=$(speed_of "$tmp/a.txt")
  stalls=$(awk '/^  vehicle /{f=1; next} f && NF >= 7 && $1 ~ /^uav/ {s += $7} END {print s + 0}' "$tmp/a.txt")
  {
    echo "| autopilots | real-time factor | core CPU % of a core | core ms per vehicle per sim s | autopilots' CPU % of a core (all) | autopilot ms per vehicle per sim s | stalls | start-up s |"
    echo "|---|---|---|---|---|---|---|---|"
    /usr/bin/python3 - "$n" "$rtf" "$ticks0" "$ticks1" "$t0" "$t1" "$stalls" $r <<'PY'
import sys
n, rtf, k0, k1, t0, t1, stalls = int(sys.argv[1]), float(sys.argv[2] or 0), int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6]), sys.argv[7]
startup, cpu_s, cpu_pct, ms_per = sys.argv[8], float(sys.argv[9]), sys.argv[10], sys.argv[11]
ap_cpu = (k1 - k0) / 100.0
wall = t1 - t0
sim = wall * rtf
print(f"| {n} | {rtf:.2f} | {cpu_pct} | {ms_per} | {100 * ap_cpu / wall:.1f} | {1e3 * ap_cpu / (n * sim) if sim else 0:.3f} | {stalls} | {startup} |")
PY
  } | tee "$out/autopilots.txt"
fi
