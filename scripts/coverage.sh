#!/usr/bin/env bash
# Branch coverage of the whole native test suite (gcov through gcovr, Debian's package):
# build with --coverage into build-coverage, run every ctest, print branch (and line)
# coverage per directory (libtrack, firmware-adapters, daemon and their parts) and in total.
#   COVERAGE_BUILD_DIR  build directory (default build-coverage)
#   COVERAGE_TESTS      ctest -R regex (default: all)
#   JOBS                build jobs (default 2)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${COVERAGE_BUILD_DIR:-$root/build-coverage}
jobs=${JOBS:-2}
command -v gcovr >/dev/null || { echo "coverage: gcovr missing (apt-get install gcovr)" >&2; exit 1; }

# -fprofile-update=atomic: the learning worker runs tracker code on a second thread; with
# plain counter updates the two threads' races left negative branch counts that gcovr refuses.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS="--coverage -fprofile-update=atomic -O0" -DCMAKE_EXE_LINKER_FLAGS="--coverage" \
  -DCMAKE_SHARED_LINKER_FLAGS="--coverage" >/dev/null
cmake --build "$build" -j"$jobs"
find "$build" -name '*.gcda' -delete
# Failing tests still count for coverage; their status is reported, and sets the exit status.
# install_consumer builds a downstream project against the installed library, which has no
# --coverage runtime: it cannot link here and measures nothing of ours.
set +e
ctest --test-dir "$build" -j"$jobs" --output-on-failure -E '^install_consumer$' \
  ${COVERAGE_TESTS:+-R "$COVERAGE_TESTS"} >"$build/coverage-ctest.log" 2>&1
rc=$?
set -e
grep -E "tests passed|tests failed" "$build/coverage-ctest.log" || true
# Count the libraries and programs as built, not the copies of a source that a test compiles
# with other macros (node_enc.c with and without its CRC table): gcovr 5.2 cannot merge
# functions that sit on different lines in two compilations of one file.
find "$build/tests" "$build/bench" \( -name '*.gcda' -o -name '*.gcno' \) -delete 2>/dev/null || true
# Only the project's own sources: not the tests, benches, tools or generated files.
gcovr --root "$root" --object-directory "$build" --json-summary "$build/coverage.json" \
  --filter "$root/libtrack/" --filter "$root/firmware-adapters/" --filter "$root/daemon/" \
  --exclude-directories ".*/CMakeFiles/[0-9.]+/CompilerId.*" \
  --exclude-unreachable-branches --exclude-throw-branches >/dev/null
python3 - "$build/coverage.json" <<'EOP'
import json, sys, collections
files = json.load(open(sys.argv[1]))["files"]
groups = collections.OrderedDict()
def add(key, f):
    g = groups.setdefault(key, [0, 0, 0, 0])
    g[0] += f["branch_covered"]; g[1] += f["branch_total"]
    g[2] += f["line_covered"]; g[3] += f["line_total"]
for f in sorted(files, key=lambda f: f["filename"]):
    parts = f["filename"].split("/")
    add(parts[0], f)
    # libtrack/src/tracker, daemon/trackd, firmware-adapters/src: one level of parts.
    depth = 3 if len(parts) > 3 and parts[1] == "src" else 2
    if len(parts) > depth:
        add("/".join(parts[:depth]), f)
    add("total", f)
pct = lambda a, b: 100.0 * a / b if b else 100.0
print("%-32s %10s %8s %10s %8s" % ("directory", "branches", "branch%", "lines", "line%"))
for k in sorted(groups, key=lambda k: (k == "total", k)):
    b, bt, l, lt = groups[k]
    print("%-32s %4d/%-5d %7.1f%% %4d/%-5d %7.1f%%" % (k, b, bt, pct(b, bt), l, lt, pct(l, lt)))
EOP
exit $rc
