#!/bin/sh
# Capture-replay regression (gpsd style): every tests/trackd/captures/*.trkcap is replayed
# through the real trackd binary and its stdout compared with <capture>.chk; the runs listed
# in tests/trackd/variants use replay-<variant>.yaml and <capture>.<variant>.chk.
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
# check NAME CAPTURE CONFIG EXPECTED
check() {
  name=$1 cap=$2 conf=$3 chk=$4
  n=$((n + 1))
  if [ ! -f "$chk" ]; then
    echo "FAIL $name: no expected output $chk (run scripts/regen-expected.sh)"
    fail=1
    return
  fi
  # shellcheck disable=SC2086
  if ! $emu "$trackd" -c "$conf" --site "$site" --replay "$cap" >"$tmp/$name.out" 2>"$tmp/$name.err"; then
    echo "FAIL $name: trackd exited with status $?"; cat "$tmp/$name.err"
    fail=1
    return
  fi
  if ! diff -u "$chk" "$tmp/$name.out" >"$tmp/$name.diff"; then
    echo "FAIL $name: output differs from $chk:"; head -n 40 "$tmp/$name.diff"
    fail=1
    return
  fi
  echo "ok   $name ($(wc -l <"$chk") lines)"
}
for cap in "$dir"/captures/*.trkcap; do
  name=$(basename "$cap" .trkcap)
  [ -n "$only" ] && [ "$only" != "$name" ] && continue
  check "$name" "$cap" "$dir/replay.yaml" "$cap.chk"
done
if [ -f "$dir/variants" ]; then
  while read -r name variant; do
    case $name in ''|'#'*) continue ;; esac
    [ -n "$only" ] && [ "$only" != "$name" ] && continue
    check "$name.$variant" "$dir/captures/$name.trkcap" "$dir/replay-$variant.yaml" "$dir/captures/$name.trkcap.$variant.chk"
  done <"$dir/variants"
fi
if [ "$n" = 0 ]; then
  echo "FAIL: no capture found in $dir/captures"
  exit 1
fi
exit $fail
