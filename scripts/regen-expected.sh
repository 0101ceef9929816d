#!/bin/sh
# Regenerates the expected outputs of the trackd replay regression tests
# (tests/trackd/captures/*.trkcap.chk, and *.trkcap.<variant>.chk for the runs listed in
# tests/trackd/variants) from the current trackd. This is deliberate: review
# the diff (git diff tests/trackd/captures) and say in the commit message why it changed.
#   scripts/regen-expected.sh [BUILD_DIR] [--captures]
# --captures also rewrites the captures themselves with trkd-gen-capture (only needed when
# the generator or the test site changed).
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
[ "$1" = "--captures" ] && build=$here/build
build=$(cd "$build" && pwd)
regen_caps=0
for a in "$@"; do [ "$a" = "--captures" ] && regen_caps=1; done
cmake --build "$build" --target trackd trkd-gen-capture track-site >/dev/null
site=$build/tests/trackd/trackd-test.site
"$build/daemon/track-site/track-site" compile "$here/tests/trackd/site.json" -o "$site" >/dev/null
dir=$here/tests/trackd
if [ $regen_caps = 1 ]; then
  for s in sensniff nrf ti node candump multi garbage; do
    "$build/tests/trackd/trkd-gen-capture" "$site" "$s" "$dir/captures/$s.trkcap"
    echo "wrote $dir/captures/$s.trkcap"
  done
fi
for cap in "$dir"/captures/*.trkcap; do
  "$build/daemon/trackd/trackd" -c "$dir/replay.yaml" --site "$site" --replay "$cap" >"$cap.chk"
  echo "wrote $cap.chk ($(wc -l <"$cap.chk") lines)"
done
# Variant runs (tests/trackd/variants: "<capture name> <variant>").
grep -v '^#' "$dir/variants" | while read -r name variant; do
  [ -n "$name" ] || continue
  out=$dir/captures/$name.trkcap.$variant.chk
  "$build/daemon/trackd/trackd" -c "$dir/replay-$variant.yaml" --site "$site" --replay "$dir/captures/$name.trkcap" >"$out"
  echo "wrote $out ($(wc -l <"$out") lines)"
done
# Two floors (tests/trackd/run_floors.sh): examples/two-floor and its stairs walk.
two=$build/tests/trackd/two_floor.site
"$build/daemon/track-site/track-site" compile "$here/examples/two-floor/two_floor.json" -o "$two" >/dev/null
(cd "$dir/floors" && "$build/daemon/trackd/trackd" -c stairs.yaml --site "$two" >stairs.trkcap.chk)
echo "wrote $dir/floors/stairs.trkcap.chk ($(wc -l <"$dir/floors/stairs.trkcap.chk") lines)"
