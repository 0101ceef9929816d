#!/bin/sh
# pty test: a writer process feeds a pseudo-terminal with the bytes of one sensniff port of
# a capture; trackd reads it as a serial port (libserialport refuses ptys, so this also
# exercises the termios fallback). Then the writer closes the pty (an unplug): trackd must
# log the loss once, keep retrying quietly, and on SIGTERM flush and exit 0.
#   run_pty.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-pty.XXXXXX") || exit 1
wpid= tpid=
cleanup() { [ -n "$wpid" ] && kill "$wpid" 2>/dev/null; [ -n "$tpid" ] && kill "$tpid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- trackd stderr"; cat "$tmp/err"; echo "--- trackd stdout"; head -n 20 "$tmp/out"; exit 1; }

python3 "$dir/pty_writer.py" "$dir/captures/sensniff.trkcap" ap11 "$tmp/name" "$tmp/go" 10 "$tmp/done" &
wpid=$!
i=0
while [ ! -f "$tmp/name" ]; do
  i=$((i + 1)); [ $i -gt 100 ] && fail "the writer made no pty"
  sleep 0.1
done
dev=$(cat "$tmp/name")
cat >"$tmp/pty.yaml" <<EOC
sources:
  - name: pty0
    type: serial
    device: $dev
    adapter: sensniff
    ap: 11
entities:
  - id: alice
    tags: [0x11f4]
tracker:
  lag: 2
output:
  measurements: true
EOC
# shellcheck disable=SC2086
$emu "$trackd" -c "$tmp/pty.yaml" --site "$site" >"$tmp/out" 2>"$tmp/err" &
tpid=$!
sleep 1
touch "$tmp/go"
# Wait for the unplug (the writer closes the master and its pty node disappears).
i=0
while [ -e "$dev" ]; do
  i=$((i + 1)); [ $i -gt 200 ] && fail "the pty never went away"
  sleep 0.1
done
# Give trackd time for two (failing, silent) retry rounds, every 2 s.
sleep 5
kill -TERM "$tpid"
wait "$tpid"; rc=$?; tpid=
touch "$tmp/done"
wait "$wpid"; wrc=$?; wpid=
[ $wrc = 0 ] || fail "the writer failed ($wrc)"
[ $rc = 0 ] || fail "trackd exited with $rc after SIGTERM (expected 0)"
grep -q "pty0: $dev opened (termios" "$tmp/err" || fail "no log line saying the termios path was used"
# One 'lost' line for the unplug, none for the failed retries.
[ "$(grep -c 'pty0: lost' "$tmp/err")" = 1 ] || fail "expected exactly one 'lost' log line"
[ "$(grep -c "pty0: $dev opened" "$tmp/err")" = 1 ] || fail "expected exactly one 'opened' log line"
grep -q '"class":"MEASUREMENT","entity":"alice"' "$tmp/out" || fail "no measurement of alice"
grep -q '\[11,-' "$tmp/out" || fail "no RSS from AP 11 in the measurements"
grep -q '"class":"POSITION","entity":"alice".*"kind":"rt"' "$tmp/out" || fail "no real-time position"
grep -q '"class":"POSITION","entity":"alice".*"kind":"smoothed"' "$tmp/out" || fail "no smoothed position (SIGTERM flush)"
frames=$(grep -o 'pty0: [0-9]* bytes, [0-9]* frames' "$tmp/err" | awk '{print $4}')
[ "${frames:-0}" = 200 ] || fail "expected all 200 frames of ap11 to be decoded, got ${frames:-none}"
echo "ok   pty: $(grep -c POSITION "$tmp/out") positions, $frames frames"
