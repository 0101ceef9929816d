#!/usr/bin/env bash
# Runs every test of the project; called by `make test` (after bootstrap) and so by CI.
#   1. Cortex-M4 (arm-none-eabi-gcc -Os): libtrack + firmware-adapters build, sizes printed
#   2. aarch64 and armhf cross builds, their ctest suites run under qemu-user
#   3. native build with ASan + UBSan, ctest
#   4. native build, ctest
#   5. pytest for tools/ (through the real shared libraries of step 4)
# Every stage runs even when an earlier one failed; the exit status is non-zero if any failed.
# The native ctest and pytest come last so their summary lines close the output.
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
build=${1:-build}
jobs=$(nproc 2>/dev/null || echo 2)
failed=()

stage() { printf '\n==== %s ====\n' "$*"; }

# Totals over every runner, for the closing line "tests: N passed, N failed, N skipped".
n_pass=0 n_fail=0 n_skip=0
logdir=$(mktemp -d); trap 'rm -rf "$logdir"' EXIT

run_ctest() {  # build dir (ASAN_OPTIONS and the like come from the caller's environment)
  local dir=$1 log="$logdir/ctest.$RANDOM" rc total failed skipped
  ctest --test-dir "$dir" --output-on-failure --timeout 300 -j"$jobs" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  total=$(sed -n 's/.*tests passed, \([0-9]*\) tests\{0,1\} failed out of \([0-9]*\).*/\2/p' "$log" | tail -n 1)
  failed=$(sed -n 's/.*tests passed, \([0-9]*\) tests\{0,1\} failed out of \([0-9]*\).*/\1/p' "$log" | tail -n 1)
  skipped=$(grep -c '(Skipped)$' "$log" || true)
  if [ -n "$total" ]; then
    n_fail=$((n_fail + failed)) n_skip=$((n_skip + skipped))
    n_pass=$((n_pass + total - failed - skipped))
  elif [ "$rc" -ne 0 ]; then
    n_fail=$((n_fail + 1))  # ctest itself failed (no summary): count the run as one failure
  fi
  return "$rc"
}

configure_build() {  # dir, cmake args...
  local dir=$1; shift
  mkdir -p "$dir"
  cmake -S . -B "$dir" -G Ninja "$@" >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; return 1; }
  cmake --build "$dir" -j"$jobs" 2>&1 | grep -vE '^\[[0-9]+/[0-9]+\] ' ; return "${PIPESTATUS[0]}"
}

stage "Cortex-M4 (arm-none-eabi, -Os): static library footprint"
if configure_build build-cortex-m4 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-cortex-m4.cmake \
     -DCMAKE_BUILD_TYPE=MinSizeRel; then
  bash scripts/fw-size.sh build-cortex-m4 || failed+=("cortex-m4 size")
else
  failed+=("cortex-m4 build")
fi

for arch in aarch64 armhf; do
  stage "$arch cross build, tests under qemu-user"
  if configure_build "build-$arch" -DCMAKE_TOOLCHAIN_FILE="cmake/toolchain-$arch.cmake" \
       -DCMAKE_BUILD_TYPE=RelWithDebInfo; then
    run_ctest "build-$arch" || failed+=("$arch ctest")
  else
    failed+=("$arch build")
  fi
done

stage "native build with AddressSanitizer + UndefinedBehaviorSanitizer"
if configure_build build-asan -DTRK_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug; then
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run_ctest build-asan || failed+=("asan ctest")
else
  failed+=("asan build")
fi

stage "native build and tests"
if configure_build "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo; then
  run_ctest "$build" || failed+=("native ctest")
else
  failed+=("native build")
fi

stage "pytest (tools/, through the native shared libraries)"
TRK_BUILD_DIR="$here/$build" "$here/.venv/bin/python" -m pytest -q tools/tests 2>&1 | tee "$logdir/pytest"
rc=${PIPESTATUS[0]}
[ $rc -ne 0 ] && failed+=("pytest (exit $rc)")
summary=$(tail -n 1 "$logdir/pytest")
count() { printf '%s\n' "$summary" | sed -n "s/.*\b\([0-9][0-9]*\) $1.*/\1/p"; }
p=$(count passed) f=$(count failed) e=$(count error) k=$(count skipped)
n_pass=$((n_pass + ${p:-0})) n_fail=$((n_fail + ${f:-0} + ${e:-0})) n_skip=$((n_skip + ${k:-0}))
[ $rc -ne 0 ] && [ -z "$f$e" ] && n_fail=$((n_fail + 1))

# Stages that failed without any test failing (a build, the Cortex-M4 size) count as failures.
[ ${#failed[@]} -gt 0 ] && [ $n_fail -eq 0 ] && n_fail=${#failed[@]}
if [ ${#failed[@]} -gt 0 ]; then
  printf '\nmake test: FAILED stages: %s\n' "${failed[*]}"
else
  printf '\nmake test: all stages passed (ctest native, ASan+UBSan, aarch64, armhf; pytest)\n'
fi
printf 'tests: %d passed, %d failed, %d skipped\n' "$n_pass" "$n_fail" "$n_skip"
[ ${#failed[@]} -eq 0 ]
