#!/bin/sh
# A tag's `offset` without a `body` position reaches the tracker (docs/tracker.md,
# "Corrections reach every stage"): replaying the same capture with alice's tag offset by
# 15 dB moves her first (start) position and her track, and --check-config accepts it.
#   run_offset.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-offset.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
cap="$dir/captures/sensniff.trkcap"
ln -s "$dir/captures" "$tmp/captures"   # the config names its replay source relative to itself
sed 's|    tags: \[0x11f4\]|    tags: [{id: 0x11f4, offset: 15}]|' "$dir/replay.yaml" >"$tmp/offset.yaml"
grep -q 'offset: 15' "$tmp/offset.yaml" || { echo "FAIL: could not write the offset config"; exit 1; }
# shellcheck disable=SC2086
$emu "$trackd" -c "$tmp/offset.yaml" --site "$site" --check-config >"$tmp/check.out" 2>&1 ||
  { echo "FAIL: --check-config refused an offset without a body:"; cat "$tmp/check.out"; exit 1; }
for c in "$dir/replay.yaml" "$tmp/offset.yaml"; do
  n=$(basename "$c" .yaml)
  # shellcheck disable=SC2086
  $emu "$trackd" -c "$c" --site "$site" --replay "$cap" >"$tmp/$n.out" 2>"$tmp/$n.err" ||
    { echo "FAIL: trackd -c $c exited non-zero"; cat "$tmp/$n.err"; exit 1; }
  grep '"class":"POSITION","entity":"alice"' "$tmp/$n.out" | grep '"kind":"rt"' |
    sed 's/.*"x":\([-0-9.]*\),"y":\([-0-9.]*\).*/\1 \2/' >"$tmp/$n.xy"
done
[ -s "$tmp/replay.xy" ] && [ -s "$tmp/offset.xy" ] || { echo "FAIL: no RT positions of alice"; exit 1; }
a=$(head -n 1 "$tmp/replay.xy") b=$(head -n 1 "$tmp/offset.xy")
if [ "$a" = "$b" ]; then
  echo "FAIL: the 15 dB offset did not move alice's start position ($a)"; exit 1
fi
if cmp -s "$tmp/replay.xy" "$tmp/offset.xy"; then
  echo "FAIL: the offset changed nothing"; exit 1
fi
echo "ok   alice's start $a -> $b with offset 15 dB ($(wc -l <"$tmp/offset.xy") RT positions)"
