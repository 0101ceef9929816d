#!/usr/bin/env bash
# Build the libFuzzer targets (clang, ASan + UBSan) and run each one for a bounded time on a
# copy of its seed corpus (tests/adapters/corpus/<target>/, for the daemon's readers
# tests/trackd/corpus/<target>/); print executions and crashes per target and a total.
# Exit status 1 when any target found a crash (the inputs are kept in the work dir).
#   FUZZ_SECONDS   seconds per target (default 30)
#   FUZZ_TARGETS   space-separated subset (default: all of fuzz/targets.cmake)
#   FUZZ_BUILD_DIR build directory (default build-fuzz)
#   FUZZ_CC        compiler (default clang-14, else clang)
#   FUZZ_SOURCE_DIR CMake source directory (default: this repository)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
secs=${FUZZ_SECONDS:-30}
cc=${FUZZ_CC:-}
if [ -z "$cc" ]; then
  if command -v clang-14 >/dev/null 2>&1; then cc=clang-14; else cc=clang; fi
fi
targets=${FUZZ_TARGETS:-$(sed -n 's/^set(TRK[AD]_FUZZ_TARGETS \(.*\))$/\1/p' "$root/fuzz/targets.cmake" | tr '\n' ' ')}

cmake -S "${FUZZ_SOURCE_DIR:-$root}" -B "$build" -G Ninja -DCMAKE_C_COMPILER="$cc" -DTRK_FUZZ=ON \
  -DTRK_BUILD_DAEMON=OFF -DTRK_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
build_targets=""
for t in $targets; do build_targets="$build_targets fuzz_$t"; done
# shellcheck disable=SC2086
cmake --build "$build" -j2 --target $build_targets

printf '%-10s %12s %8s %10s %s\n' target executions crashes corpus seconds
failed=0 total=0 total_crashes=0 n=0
for t in $targets; do
  work="$build/fuzz-work/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus"
  seeds="$root/tests/adapters/corpus/$t"
  [ -d "$seeds" ] || seeds="$root/tests/trackd/corpus/$t"
  cp "$seeds/"* "$work/corpus/"
  set +e
  "$build/fuzz/fuzz_$t" -max_total_time="$secs" -print_final_stats=1 \
    -artifact_prefix="$work/crash-" "$work/corpus" >"$work/log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
  crashes=$(find "$work" -maxdepth 1 -name 'crash-*' | wc -l)
  ncorpus=$(find "$work/corpus" -type f | wc -l)
  printf '%-10s %12s %8s %10s %s\n' "$t" "${execs:-?}" "$crashes" "$ncorpus" "$secs"
  total=$((total + ${execs:-0}))
  total_crashes=$((total_crashes + crashes))
  n=$((n + 1))
  if [ "$crashes" -gt 0 ] || [ "$rc" -ne 0 ]; then
    failed=1
    echo "  $t: exit $rc, see $work/log and $work/crash-*" >&2
  fi
done
printf '%-10s %12s %8s %10s %s\n' "total" "$total" "$total_crashes" "$n targets" "$((n * secs))"
exit $failed
