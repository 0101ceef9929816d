#!/usr/bin/env bash
# make eval: the seed's ch. 2 / ch. 3 studies on examples/office (trktools.study, trk-study)
# and the real-data part on examples/flat_ble (trktools.realeval: docs/eval/real.md).
#
#   bash scripts/eval.sh [<build dir>] [trk-study options...]
#
# Builds what the study runs (libtrack.so, libtrka.so, track-site, trackd, track-learn,
# bench_body) in <build dir> (default $BUILD or build), then writes docs/eval/*.md tables and docs/eval/*.png figures, each
# naming the exact command that produced it. 5-9 minutes on 2 cores (316 and 523 s measured;
# TRK_JOBS worker processes, default 2). `--quick` runs the few-second version used by the
# tests (it writes <build dir>/study/quick/, not docs/eval).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then build=$1; shift; fi
case "$build" in /*) ;; *) build="$here/$build" ;; esac
py="$here/.venv/bin/python"
[ -x "$py" ] || bash "$here/scripts/bootstrap.sh" --native
[ -f "$build/CMakeCache.txt" ] || cmake -S "$here" -B "$build" -G Ninja >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target track-site trk_shared bench_body trackd track-learn trka_shared >/dev/null
cd "$here"
export TRK_BUILD_DIR="$build" TRK_STUDY_VIA="make eval = bash scripts/eval.sh"
exec "$py" -m trktools.study --jobs "${TRK_JOBS:-2}" "$@"
