#!/bin/sh
# trackd's own pcapng export (--pcap, output.pcap): replaying a capture must write one packet
# per decoded frame (the sum of the sources' frame counters trackd logs), that tshark reads
# without warnings, and whose first packets carry the expected fields.
#   run_pcap.sh "<emulator>" TRACKD SITE.site TESTDIR
# TRKD_REGEN=1 rewrites the expected file (a deliberate command, like run_replay.sh's).
# trackd runs through the emulator (qemu-user in cross builds); tshark runs natively.
# The frames are written as heard; their test payload ("hi") is not 6LoWPAN, so that dissector
# is off (as in tests/publish/run_tshark.sh).
emu=$1 trackd=$2 site=$3 dir=$4
command -v tshark >/dev/null 2>&1 || { echo "SKIP: tshark not installed"; exit 77; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-pcap.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
expected="$dir/captures/multi.pcap.expected"
# shellcheck disable=SC2086 # the emulator is a command with arguments
$emu "$trackd" -c "$dir/replay.yaml" --site "$site" --replay "$dir/captures/multi.trkcap" \
    --pcap "$tmp/multi.pcapng" -l info >"$tmp/out" 2>"$tmp/err" || { echo "FAIL: trackd"; cat "$tmp/err"; exit 1; }
frames=$(sed -n 's/.*: [0-9]* bytes, \([0-9]*\) frames,.*/\1/p' "$tmp/err" | awk '{s += $1} END {print s + 0}')
[ "$frames" -gt 0 ] || { echo "FAIL: no frame counters in the log"; cat "$tmp/err"; exit 1; }
packets=$(tshark --disable-protocol 6lowpan -r "$tmp/multi.pcapng" -T fields -e frame.number 2>/dev/null | wc -l)
[ "$packets" = "$frames" ] || { echo "FAIL: $packets packets in the export, $frames frames decoded"; exit 1; }
if tshark --disable-protocol 6lowpan -r "$tmp/multi.pcapng" -Y '_ws.malformed || _ws.expert.severity >= warning' 2>/dev/null | grep -q .; then
  echo "FAIL: tshark reports malformed packets or warnings"; exit 1
fi
tshark --disable-protocol 6lowpan -r "$tmp/multi.pcapng" -c 40 -T fields -E separator=';' -e frame.time_epoch -e wpan-tap.fcs_type \
  -e wpan-tap.rss -e wpan-tap.ch_num -e wpan-tap.lqi -e wpan.frame_type -e wpan.seq_no -e wpan.dst_pan \
  -e wpan.src16 -e wpan.src64 -e wpan.fcs_ok -e frame.comment 2>/dev/null >"$tmp/fields"
if [ "${TRKD_REGEN:-0}" = 1 ]; then
  cp "$tmp/fields" "$expected"; echo "regenerated $expected"; exit 0
fi
[ -f "$expected" ] || { echo "FAIL: missing $expected (TRKD_REGEN=1 sh $0 ... writes it)"; exit 1; }
diff -u "$expected" "$tmp/fields" || { echo "FAIL: tshark fields differ from $expected"; exit 1; }
echo "ok   multi: $packets packets = $frames decoded frames; first 40 as expected"
