#!/bin/sh
# Capture-replay regression (gpsd style): every tests/trackd/captures/*.trkcap is replayed
# through the real trackd binary and its stdout compared with <capture>.chk.
# A capture without its .chk FAILS: regenerate deliberately with scripts/regen-expected.sh
# and explain the change in the commit.
#   run_replay.sh "<emulator>" TRACKD SITE.site TESTDIR [capture-name]
emu=$1 trackd=$2 site=$3 dir=$4 only=$5
tmp=${TMPDIR:-/tmp}/trkd-replay.$$
mkdir -p "$tmp" || exit 1
trap 'rm -rf "$tmp"' EXIT
fail=0 n=0
for cap in "$dir"/captures/*.trkcap; do
  name=$(basename "$cap" .trkcap)
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  n=$((n + 1))
  if [ ! -f "$cap.chk" ]; then
    echo "FAIL $name: no expected output $cap.chk (run scripts/regen-expected.sh)"
    fail=1
    continue
  fi
  # shellcheck disable=SC2086
  if ! $emu "$trackd" -c "$dir/replay.yaml" --site "$site" --replay "$cap" >"$tmp/$name.out" 2>"$tmp/$name.err"; then
    echo "FAIL $name: trackd exited with status $?"; cat "$tmp/$name.err"
    fail=1
    continue
  fi
  if ! diff -u "$cap.chk" "$tmp/$name.out" >"$tmp/$name.diff"; then
    echo "FAIL $name: output differs from $cap.chk:"; head -n 40 "$tmp/$name.diff"
    fail=1
    continue
  fi
  echo "ok   $name ($(wc -l <"$cap.chk") lines)"
done
if [ "$n" = 0 ]; then
  echo "FAIL: no capture found in $dir/captures"
  exit 1
fi
exit $fail
