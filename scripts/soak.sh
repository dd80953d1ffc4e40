#!/usr/bin/env bash
# Soak (a bench, not CI; docs/reliability.md): N x500s (default 15) in
# lockstep at real-time pace, each flown by a hilsim-autopilot, two ground
# stations on links that lose 5 % of the frames each way (each scripted GCS
# keeps one vehicle hovering for the whole run), for MINUTES minutes. The
# core's memory (RSS) is sampled every 10 s; at the end the core is stopped
# with SIGTERM and its timing logs compared: L_sim and T_sns over the first
# and the last 5 minutes of the run (a fifth of it when shorter than 25 min).
# More than 30 vehicles run on the sharded executor (two threads).
# Writes out/soak/soak.json and out/soak/soak.png.
#   scripts/soak.sh [MINUTES] [VEHICLES] [BUILD_DIR]      e.g. scripts/soak.sh 60 15
set -uo pipefail
minutes=${1:-10} n=${2:-15}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${3:-$root/build}
out=$root/out/soak
rm -rf "$out" && mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
secs=$((minutes * 60))
# a big fleet shares two threads (the sharded executor) instead of a thread per vehicle
executor=""
[ "$n" -gt 30 ] && executor=", executor: sharded, shards: 2"
cat > "$out/scenario.yaml" <<YAML
scenario: {name: soak, sim_rate_hz: 250, sync: lockstep, speed: 1, seed: 11, duration_s: $((secs + 60))$executor}
environment: {wind: {mean_ned_m_s: [2.0, 1.0, 0.0]}}
vehicles:
  - {name: uav, model: x500, count: $n, formation: {shape: grid, spacing_m: 6}, companion: none,
     link: {kind: px4-sitl, port: 34600, timeout_s: 2.0, route_mavlink: true}}
ground_stations:
  - {endpoint: "udp:127.0.0.1:34550", impair: {loss_pct: 5}}
  - {endpoint: "udp:127.0.0.1:34551", impair: {loss_pct: 5}}
YAML
"$build/apps/hilsim" run "$out/scenario.yaml" --timing-log "$out/t" > "$out/core.txt" 2> "$out/core.log" &
core=$!
pids+=("$core")
for ((i = 0; i < n; i++)); do
  "$build/apps/hilsim-autopilot" -i "$i" --hil "tcp:127.0.0.1:$((34600 + i))" --gcs none --offboard none \
    --params none --quiet 2> "$out/ap$i.log" &
  pids+=("$!")
done
for g in 0 1; do
  node "$root/tools/gcs/takeoff_hold.js" --port "$((34550 + g))" --sysid "$((g + 1))" --settle 5 --hold "$secs" \
    --timeout "$((secs + 120))" > "$out/gcs$g.json" 2> "$out/gcs$g.log" &
  pids+=("$!")
done
echo "t_s,rss_kib" > "$out/rss.csv"
start=$SECONDS
while [ $((SECONDS - start)) -lt "$secs" ]; do
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$core/status" 2>/dev/null) || break
  echo "$((SECONDS - start)),$rss" >> "$out/rss.csv"
  [ $(((SECONDS - start) % 60)) -lt 10 ] && echo "soak: $(((SECONDS - start) / 60)) of $minutes min, core RSS $rss KiB"
  sleep 10
done
kill -TERM "$core"
wait "$core"
echo "core exit: $?"
/usr/bin/python3 - "$out" "$n" <<'PY'
import csv, json, os, sys
import numpy as np
out, n = sys.argv[1], int(sys.argv[2])
rss = np.loadtxt(os.path.join(out, "rss.csv"), delimiter=",", skiprows=1, ndmin=2)
def window_stats(rows, lo, hi):
    t = rows[:, 0]
    sel = rows[(t >= lo) & (t < hi)]
    # a row's t_act_rx is the answer to its sensors; L_sim runs from it to the next row's sensors
    act, sns = sel[:-1, 1], sel[1:, 2]
    lsim = (sns - act)[act > 0] / 1e3  # us
    tsns = np.diff(sel[:, 2]) / 1e3
    return lsim, tsns
first_l, last_l, first_t, last_t, exchanges = [], [], [], [], 0
for i in range(1, n + 1):
    path = os.path.join(out, "t", f"core_uav{i}.csv")
    if not os.path.exists(path): continue
    r = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(1, 2, 5), ndmin=2)  # sim_time_us, t_act_rx, t_sns_tx
    exchanges += len(r)
    end = r[-1, 0] / 1e6
    fifth = min(300.0, end / 5)
    rows = np.column_stack([r[:, 0] / 1e6, r[:, 1], r[:, 2]])
    a, b = window_stats(rows, 10, 10 + fifth)
    c, d = window_stats(rows, end - fifth, end)
    first_l.append(a); first_t.append(b); last_l.append(c); last_t.append(d)
pct = lambda x, q: float(np.percentile(np.concatenate(x), q)) if x else None
res = {
    "window_s": min(300.0, (rss[-1, 0] if len(rss) else 0) / 5),
    "minutes": (rss[-1, 0] / 60) if len(rss) else 0, "vehicles": n, "exchanges": exchanges,
    "rss_kib_first": int(rss[0, 1]) if len(rss) else None, "rss_kib_last": int(rss[-1, 1]) if len(rss) else None,
    "rss_kib_max": int(rss[:, 1].max()) if len(rss) else None,
    "l_sim_us": {"first": {"p50": pct(first_l, 50), "p99": pct(first_l, 99)}, "last": {"p50": pct(last_l, 50), "p99": pct(last_l, 99)}},
    "t_sns_us": {"first": {"p50": pct(first_t, 50), "p1": pct(first_t, 1), "p99": pct(first_t, 99)},
                 "last": {"p50": pct(last_t, 50), "p1": pct(last_t, 1), "p99": pct(last_t, 99)}},
}
for g in (0, 1):
    try: res[f"gcs{g}"] = json.load(open(os.path.join(out, f"gcs{g}.json")))
    except Exception: res[f"gcs{g}"] = None
json.dump(res, open(os.path.join(out, "soak.json"), "w"), indent=1)
print(json.dumps({k: v for k, v in res.items() if not k.startswith("gcs")}))
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(1, 2, figsize=(11, 4))
ax[0].plot(rss[:, 0] / 60, rss[:, 1] / 1024)
ax[0].set_xlabel("minutes"); ax[0].set_ylabel("core RSS (MiB)"); ax[0].set_title(f"memory, {n} vehicles"); ax[0].grid(alpha=.3)
for data, label in ((first_l, "first window"), (last_l, "last window")):
    if data:
        x = np.sort(np.concatenate(data)); ax[1].plot(x, np.linspace(0, 1, len(x)), label=label)
ax[1].set_xscale("log"); ax[1].set_xlabel("L_sim (us)"); ax[1].set_ylabel("fraction"); ax[1].set_title("L_sim, first vs last"); ax[1].legend(); ax[1].grid(alpha=.3)
fig.tight_layout(); fig.savefig(os.path.join(out, "soak.png"), dpi=100)
PY
grep "router endpoints" -A8 "$out/core.txt" | grep -E "impaired|udp" | head -6
