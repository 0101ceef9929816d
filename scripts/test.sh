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
    ctest --test-dir "build-$arch" --output-on-failure --timeout 300 -j"$jobs" ||
      failed+=("$arch ctest")
  else
    failed+=("$arch build")
  fi
done

stage "native build with AddressSanitizer + UndefinedBehaviorSanitizer"
if configure_build build-asan -DTRK_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug; then
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure --timeout 300 -j"$jobs" || failed+=("asan ctest")
else
  failed+=("asan build")
fi

stage "native build and tests"
if configure_build "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo; then
  ctest --test-dir "$build" --output-on-failure --timeout 300 -j"$jobs" || failed+=("native ctest")
else
  failed+=("native build")
fi

stage "pytest (tools/, through the native shared libraries)"
TRK_BUILD_DIR="$here/$build" "$here/.venv/bin/python" -m pytest -q tools/tests
rc=$?
[ $rc -ne 0 ] && failed+=("pytest (exit $rc)")

if [ ${#failed[@]} -gt 0 ]; then
  printf '\nmake test: FAILED stages: %s\n' "${failed[*]}"
  exit 1
fi
printf '\nmake test: all stages passed\n'
