#!/usr/bin/env bash
# A run killed with SIGKILL keeps its timing and truth logs (run by ctest):
# the core streams them to disk while it runs, so the files hold every row up
# to the last half second before the kill, and `hilsim report` reads them.
# Then a run that crashes (SIGSEGV) says where, with a backtrace, and keeps
# its logs too.
#   scripts/killed_run_logs_test.sh BUILD_DIR
set -uo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/scenario.yaml" <<'YAML'
scenario: {name: killed-run, sim_rate_hz: 250, sync: simulator-driven, speed: 1, realtime: true}
vehicles:
  - {name: v, model: x500, companion: none, link: {kind: none}}
YAML
"$build/apps/hilsim" run "$work/scenario.yaml" --timing-log "$work/t" --quiet > "$work/core.txt" 2> "$work/core.log" &
core=$!
sleep 4
kill -KILL "$core"
wait "$core" 2>/dev/null
status=0
# 4 s of wall time at speed 1, less start-up and the last half second unwritten: at least 2 s of rows
for f in core_v truth_v; do
  [ -f "$work/t/$f.csv" ] || { echo "no $f.csv after the kill"; exit 1; }
  rows=$(($(wc -l < "$work/t/$f.csv") - 1))
  last=$(tail -1 "$work/t/$f.csv")
  case $f in
    core_v) sim_us=$(cut -d, -f2 <<< "$last") ;;
    truth_v) sim_us=$(cut -d, -f1 <<< "$last") ;;
  esac
  echo "$f.csv after SIGKILL: $rows rows, the last at sim ${sim_us:-?} us"
  if ! [[ "$sim_us" =~ ^[0-9]+$ ]] || [ "$sim_us" -lt 2000000 ]; then
    echo "$f.csv: expected rows up to at least 2 s of sim time"
    status=1
  fi
done
# the report reads what the killed run left (a last line cut short is left out)
if ! "$build/apps/hilsim" report "$work/t" --out "$work/report" > "$work/report.txt" 2>&1; then
  echo "hilsim report failed on the killed run's logs:"
  cat "$work/report.txt"
  status=1
fi
grep -m1 "T_sns" "$work/report.txt" || { echo "the report has no T_sns line"; cat "$work/report.txt"; status=1; }

# a crash: the fatal signal, the thread and a backtrace on stderr, the logs kept
rm -rf "$work/t"
"$build/apps/hilsim" run "$work/scenario.yaml" --timing-log "$work/t" --quiet > "$work/core.txt" 2> "$work/crash.log" &
core=$!
sleep 3
kill -SEGV "$core"
wait "$core"
rc=$?
if [ "$rc" -ne $((128 + 11)) ]; then echo "the crashed run exited $rc, not by SIGSEGV (139)"; status=1; fi
if grep -q "hilsim: fatal signal 11 (SEGV) in thread '.*'; backtrace:" "$work/crash.log" &&
   grep -q "hilsim(.*main" "$work/crash.log"; then
  echo "crash report: $(grep -m1 'fatal signal' "$work/crash.log"), $(grep -c '^/' "$work/crash.log") frames"
else
  echo "no crash report with a backtrace on stderr:"
  cat "$work/crash.log"
  status=1
fi
rows=$(($(wc -l < "$work/t/truth_v.csv" 2>/dev/null || echo 1) - 1))
echo "truth_v.csv after the crash: $rows rows"
[ "$rows" -ge 50 ] || { echo "the crashed run lost its truth log"; status=1; }
exit "$status"
