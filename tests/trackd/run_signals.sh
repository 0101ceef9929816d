#!/bin/sh
# stdin source, SIGUSR1 counters, SIGHUP reload (an invalid file keeps the running configuration, a valid one
# is applied) and SIGTERM (flush, exit 0).
#   run_signals.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$(cd "$4" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-sig.XXXXXX") || exit 1
tpid=
trap '[ -n "$tpid" ] && kill "$tpid" 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; echo "--- stderr"; cat "$tmp/err"; echo "--- stdout"; head -n 5 "$tmp/out"; exit 1; }
# Waits (up to 20 s: qemu on a busy machine is slow) until the pattern is in trackd's stderr.
wait_err() { i=0; while ! grep -q "$1" "$tmp/err"; do i=$((i + 1)); [ $i -gt 200 ] && return 1; sleep 0.1; done; }

# The raw bytes of port ap11 of a capture (sensniff), as a sniffer would send them.
python3 - "$dir/captures/sensniff.trkcap" "$tmp/ap11.bin" <<'EOP'
import sys
out = open(sys.argv[2], "wb")
for line in open(sys.argv[1]):
    if line[0] in "#\n":
        continue
    t, src, payload = line.rstrip("\n").split(" ", 2)
    if src == "ap11" and not payload.startswith("!"):
        out.write(bytes.fromhex(payload))
EOP
cat >"$tmp/a.yaml" <<EOC
sources: [{name: in, type: stdin, adapter: sensniff, ap: 11}]
entities: [{id: alice, tags: [0x11f4]}]
output: {measurements: true}
EOC

# 1. stdin to its end: all frames decoded, trackd ends by itself with status 0.
# shellcheck disable=SC2086
$emu "$trackd" -c "$tmp/a.yaml" --site "$site" <"$tmp/ap11.bin" >"$tmp/out" 2>"$tmp/err" || fail "stdin run: exit $?"
grep -q 'in: 4200 bytes, 200 frames' "$tmp/err" || fail "stdin: not all 200 frames decoded"
grep -q '"class":"MEASUREMENT","entity":"alice".*\[11,-' "$tmp/out" || fail "stdin: no measurement from AP 11"
grep -q '"class":"POSITION","entity":"alice"' "$tmp/out" || fail "stdin: no position"
echo "ok   stdin: $(grep -c POSITION "$tmp/out") positions"

# 2. SIGHUP with an invalid file, then with a valid changed one, then SIGTERM.
cp "$tmp/a.yaml" "$tmp/c.yaml"
# stdin is a FIFO this script holds open, so the source stays open until SIGTERM.
mkfifo "$tmp/fifo"
# shellcheck disable=SC2086
$emu "$trackd" -c "$tmp/c.yaml" --site "$site" <"$tmp/fifo" >"$tmp/out" 2>"$tmp/err" &
tpid=$!
exec 3>"$tmp/fifo"
wait_err "in: stdin opened" || fail "trackd did not start"   # its signal handlers are set by then
echo "sources: [{name: in, type: stdin, adapter: nosuch}]" >"$tmp/c.yaml"
kill -HUP "$tpid"
wait_err "reload failed; keeping the running configuration" || fail "invalid reload not refused"
grep -q "c.yaml:1: key 'sources\[0\].adapter': unknown adapter 'nosuch'" "$tmp/err" || fail "no message for the invalid reload"
kill -0 "$tpid" 2>/dev/null || fail "trackd died on an invalid reload"
cat >"$tmp/c.yaml" <<EOC
sources: [{name: in, type: stdin, adapter: sensniff, ap: 11}]
entities: [{id: alice, tags: [0x11f4]}, {id: bob, tags: [0x2201]}]
EOC
kill -HUP "$tpid"
wait_err "configuration reloaded: 1 sources, 2 entities" || fail "valid reload not applied"
kill -USR1 "$tpid"
wait_err "aggregator: .* frames used" || fail "SIGUSR1 did not log the counters"
kill -TERM "$tpid"
wait "$tpid"; rc=$?; tpid=
exec 3>&-
[ $rc = 0 ] || fail "exit status $rc after SIGTERM"
grep -q "stopping: flushing smoothed positions" "$tmp/err" || fail "SIGTERM not logged"
echo "ok   SIGHUP (invalid kept, valid applied), SIGUSR1 counters, SIGTERM exit 0"

# 3. A CAN port next to a real-speed replay (x20): the CAN port cannot open here (no AF_CAN,
#    or no can interface): one clear line, then silent retries; the replay still runs.
cat >"$tmp/r.yaml" <<EOC
sources:
  - {name: bus, type: can, interface: trkdtest0}
  - {name: r, type: replay, path: $dir/captures/sensniff.trkcap, speed: 20}
entities: [{id: alice, tags: [0x11f4]}]
EOC
# shellcheck disable=SC2086
$emu "$trackd" -c "$tmp/r.yaml" --site "$site" >"$tmp/out" 2>"$tmp/err" &
tpid=$!
sleep 3
kill -TERM "$tpid"
wait "$tpid"; rc=$?; tpid=
[ $rc = 0 ] || fail "CAN + replay: exit status $rc"
grep -q "at 20 x real speed" "$tmp/err" || fail "replay speed not logged"
grep -Eq "bus: trkdtest0: (this kernel has no SocketCAN|no such CAN interface)" "$tmp/err" || fail "no clear CAN message"
[ "$(grep -c 'bus: ' "$tmp/err")" -le 2 ] || fail "CAN retries are not silent"
grep -q '"class":"POSITION","entity":"alice"' "$tmp/out" || fail "real-speed replay gave no position"
echo "ok   CAN unavailable logged once, real-speed replay x20: $(grep -c POSITION "$tmp/out") positions"
