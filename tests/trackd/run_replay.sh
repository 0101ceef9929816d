#!/bin/sh
# Capture-replay regression (gpsd style): every tests/trackd/captures/*.trkcap is replayed
# through the real trackd binary and its stdout compared with <capture>.chk.
# A capture without its .chk FAILS: regenerate deliberately with scripts/regen-expected.sh
# and explain the change in the commit.
#   run_replay.sh "<emulator>" TRACKD SITE.site TESTDIR [capture-name]
#   run_replay.sh "<emulator>" TRACKD SITE.site TESTDIR --self-test-missing
#     checks that a capture without an expected file makes this script fail.
emu=$1 trackd=$2 site=$3 dir=$4 only=$5
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-replay.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
if [ "$only" = "--self-test-missing" ]; then
  mkdir -p "$tmp/t/captures"
  cp "$dir/replay.yaml" "$tmp/t/"
  cp "$dir/captures/sensniff.trkcap" "$tmp/t/captures/"
  if sh "$0" "$emu" "$trackd" "$site" "$tmp/t" >"$tmp/log" 2>&1; then
    echo "FAIL: a capture without its .chk passed"; cat "$tmp/log"; exit 1
  fi
  grep -q "no expected output" "$tmp/log" || { echo "FAIL: no 'no expected output' message"; cat "$tmp/log"; exit 1; }
  echo "ok   a missing expected file fails: $(cat "$tmp/log")"
  exit 0
fi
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
