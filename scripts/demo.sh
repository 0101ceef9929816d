#!/usr/bin/env bash
# `make demo`: the product end to end on a bundled capture, no hardware needed.
#   1. track-site compiles the example office (90 m x 17 m, 57 ceiling nodes) into a site file
#   2. trackd replays examples/demo/office-demo.trkcap -- three people walking, bob wearing
#      three tags with body-shadow compensation, 20 ceiling nodes on four adapters (sensniff,
#      nRF sniffer text, TI packet sniffer, the project's node protocol) -- and streams the
#      positions (JSON lines) to the terminal
#   3. trk-eval compares them with the simulation's ground truth
#   4. trk-plot draws ground truth vs real-time vs smoothed paths into out/demo.png
# The replay runs on trackd's virtual clock (--speed fast), so positions carry the capture's
# times and can be compared with the ground truth. (At --speed real or a factor, a replay is
# treated like a live source and stamped with the gateway's wall clock.)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
build=${1:-build}
venv=$here/.venv/bin
out=$here/out
mkdir -p "$out"

say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

say "1/4 compile the example office site: track-site compile examples/office/office.json"
"$build/daemon/track-site/track-site" compile examples/office/office.json -o "$out/office.site" |
  grep -E '^(site|cells|aps|radio model|reach|table bytes|build time)'

say "2/4 trackd replays the bundled capture on its virtual clock: positions stream out"
grep -E '^# (notes|entity):' examples/demo/office-demo.trkcap | sed 's/^# /   /'
"$build/daemon/trackd/trackd" -c examples/demo/demo.yaml --site "$out/office.site" \
  --replay examples/demo/office-demo.trkcap --speed fast -l warning |
  tee "$out/demo-positions.jsonl" | grep --line-buffered '"class":"POSITION"'

say "3/4 accuracy against the simulation's ground truth: trk-eval"
TRK_BUILD_DIR="$here/$build" "$venv/trk-eval" --positions "$out/demo-positions.jsonl" \
  --truth examples/demo/office-demo.truth.csv --site "$out/office.site"

say "4/4 plot: trk-plot paths"
TRK_BUILD_DIR="$here/$build" "$venv/trk-plot" paths --site "$out/office.site" \
  --truth examples/demo/office-demo.truth.csv --positions "$out/demo-positions.jsonl" \
  -o "$out/demo.png"
printf '\nPositions: %s\nPlot:      %s\n' "$out/demo-positions.jsonl" "$out/demo.png"
