#!/usr/bin/env bash
# Runs the benchmarks of a build directory and prints their tables (numbers only, no pass/fail).
#
#   bash scripts/bench.sh <build dir>
#
# Tracker: bench/tracker/bench_tracker prints us/update and bytes for grid 0.2/0.5/1/2 m x MP
# 10/100/1000 on examples/office (compiled with track-site into <build>/bench/tracker/, cached;
# a synthetic office of the same size if track-site is not built) and writes
# <build>/bench/tracker/tracker_bench.csv (header documented in the file);
# then valgrind --tool=callgrind counts the instructions per update of the default configuration
# (1 m, MP 100, 20 APs heard, the default readings), a number that is stable on a noisy machine.
# Other benchmarks add their own block below.
set -euo pipefail
build=${1:?usage: bench.sh <build dir>}
build=$(cd "$build" && pwd)

# ---- tracker ----
tb="$build/bench/tracker/bench_tracker"
if [ -x "$tb" ]; then
  echo "== tracker =="
  here=$(cd "$(dirname "$0")/.." && pwd)
  ts="$build/daemon/track-site/track-site"
  office="$here/examples/office/office.json"
  site_args=()
  default_site=()
  if [ -x "$ts" ] && [ -f "$office" ]; then
    # The example office compiled at the four grid sizes of seed fig. 2.9 (cached).
    for g in 0.2 0.5 1 2; do
      f="$build/bench/tracker/office-$g.site"
      if [ ! -f "$f" ] || [ "$office" -nt "$f" ] || [ "$ts" -nt "$f" ]; then
        "$ts" compile "$office" -o "$f" --cell "$g" >/dev/null
      fi
      site_args+=(--site "$f")
    done
    default_site=(--site "$build/bench/tracker/office-1.site")
  else
    echo "(track-site not built: benchmarking the synthetic office of the same size instead)"
  fi
  "$tb" "${site_args[@]}" --csv "$build/bench/tracker/tracker_bench.csv"
  echo "csv: $build/bench/tracker/tracker_bench.csv"
  if command -v valgrind >/dev/null 2>&1; then
    out="$build/bench/tracker/callgrind.out"
    log=$("$tb" --default-only "${default_site[@]}" 2>/dev/null)
    updates=$(printf '%s\n' "$log" | sed -n 's/.*: \([0-9][0-9]*\) updates.*/\1/p')
    # Only trk_tracker_update (and what it calls) is counted: site loading and measurement
    # simulation are outside the toggle.
    valgrind --tool=callgrind --toggle-collect=trk_tracker_update --callgrind-out-file="$out" \
      "$tb" --default-only "${default_site[@]}" >/dev/null 2>"$out.log"
    ir=$(callgrind_annotate "$out" 2>/dev/null | sed -n 's/^ *\([0-9,][0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,)
    if [ -n "$ir" ] && [ -n "$updates" ]; then
      echo "callgrind (1 m, MP 100, 20 APs heard, default readings): $ir instructions in $updates updates = $((ir / updates)) instructions/update (incl. the start update)"
      echo "where they go (self cost per function; inlined helpers are listed under their header):"
      callgrind_annotate "$out" 2>/dev/null | sed -n '/file:function/,$p' | sed -n '3,10p'
    else
      echo "callgrind: could not read $out (see $out.log)"
    fi
  else
    echo "callgrind: valgrind not installed (scripts/bootstrap.sh installs it)"
  fi
else
  echo "== tracker == (not built: $tb missing)"
fi

# ---- site compiler: compile time and table bytes for the office at 0.2 / 0.5 / 1 / 2 m ----
run_bench() {  # title, program, args...
  local title=$1 prog=$2; shift 2
  if [ -x "$prog" ]; then
    printf '\n== %s ==\n' "$title"
    "$prog" "$@"
  else
    printf '\n== %s == (not built: %s missing)\n' "$title" "$prog"
  fi
}
run_bench "site compiler (examples/office)" "$build/bench/site/bench_site"
# ---- adapters: frames per second per adapter ----
run_bench "adapters (frames per second)" "$build/bench/adapters/bench_adapters"
# ---- body shadowing: tables 3.1 / 3.2 shape on the synthetic body simulation, 5 seeds ----
run_bench "body compensation (1/2/3 tags, basic vs tracker, with/without compensation)" "$build/bench/body/bench_body" 5
# The cost ratio of the compensation by instructions (stable): 3 tags x 57 APs, per update.
callgrind_ir() {  # toggle function, program, args...: prints the instructions counted
  local fn=$1 out="$build/bench/callgrind.tmp"; shift
  valgrind --tool=callgrind "--toggle-collect=$fn" --callgrind-out-file="$out" "$@" >/dev/null 2>&1 || return 1
  callgrind_annotate "$out" 2>/dev/null | sed -n 's/^ *\([0-9,][0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,
  rm -f "$out"
}
bb="$build/bench/body/bench_body"
if [ -x "$bb" ] && command -v valgrind >/dev/null 2>&1; then
  none=$(callgrind_ir trk_tracker_update "$bb" --cost-only 0 || true)
  if [ -n "$none" ]; then
    echo "callgrind, 3 tags x 57 APs, 176 updates: none $((none / 176)) instructions/update"
    for m in "1 o/u" "2 table" "3 table + geometry" "4 table + fine grid"; do
      ir=$(callgrind_ir trk_tracker_update "$bb" --cost-only "${m%% *}" || true)
      [ -n "$ir" ] && echo "  ${m#* }: $((ir / 176)) instructions/update = $(awk -v a="$ir" -v b="$none" 'BEGIN { printf "%.1f", a / b }') x the no-hook cost"
    done
  fi
fi
# ---- trackd: replay throughput and peak RSS with 100 entities (trkd-gen-capture crowd) ----
# The first run compiles the sites and generates the captures into <build>/bench/trackd/ (cached).
run_bench "trackd replay (100 entities, and 1 h x 3 people x 57 APs; virtual clock; frames/s, simulated hours per wall second, peak RSS)" \
  "$build/bench/trackd/bench_trackd" 3
# ---- trackd end to end at scale: 10 000 people at 1 Hz, 20 APs each, in one process ----
ts1="$build/bench/tracker/office-1.site"
if [ -f "$ts1" ]; then
  run_bench "trackd end to end, 10 000 people (aggregator + trackers + JSON, one thread)" \
    "$build/bench/trackd/bench_trackd_scale" --site "$ts1"
  sc="$build/bench/trackd/bench_trackd_scale"
  if [ -x "$sc" ] && command -v valgrind >/dev/null 2>&1; then
    log=$("$sc" --site "$ts1" --entities 1000 --seconds 5 --quiet 2>&1 >/dev/null)
    upd=$(printf '%s\n' "$log" | sed -n 's/.*steady updates: \([0-9]*\).*/\1/p')
    ir=$(callgrind_ir 'run_steady*' "$sc" --site "$ts1" --entities 1000 --seconds 5 --quiet || true)
    [ -n "$ir" ] && [ -n "$upd" ] && echo "callgrind (1000 people, steady state): $((ir / upd)) instructions per update end to end (frame generation included)"
  fi
fi
