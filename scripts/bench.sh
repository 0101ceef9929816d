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
# (1 m, MP 100, 10 APs), a number that is stable on a noisy machine.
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
      echo "callgrind (1 m, MP 100, 10 APs): $ir instructions in $updates updates = $((ir / updates)) instructions/update (incl. the start update)"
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
# ---- trackd: replay throughput and peak RSS with 100 entities (trkd-gen-capture crowd) ----
# The first run compiles the sites and generates the captures into <build>/bench/trackd/ (cached).
run_bench "trackd replay (100 entities, virtual clock; frames/s, simulated hours per wall second, peak RSS)" \
  "$build/bench/trackd/bench_trackd" 3
