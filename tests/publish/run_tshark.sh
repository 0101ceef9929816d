#!/bin/sh
# tshark reads trackd's pcapng export (link type 283) and must decode the expected fields.
# usage: run_tshark.sh "<emulator or empty>" <work dir> <expected file> PROGRAM [ARGS...]
# PROGRAM ARGS -o <work dir>/export.pcapng must write the export.
# The payload of the FCS check vector ("hi") is not 6LoWPAN, so that dissector is off.
# The generator runs through the emulator (qemu-user in cross builds); tshark runs natively.
set -eu
emu=$1 dir=$2 expected=$3
shift 3
command -v tshark >/dev/null 2>&1 || { echo "SKIP: tshark not installed"; exit 77; }
mkdir -p "$dir"
rm -f "$dir/export.pcapng"
# shellcheck disable=SC2086 # the emulator is a command with arguments
$emu "$@" -o "$dir/export.pcapng"
tshark --disable-protocol 6lowpan -r "$dir/export.pcapng" -T fields -E separator=';' \
  -e frame.interface_id -e frame.time_epoch -e wpan-tap.fcs_type -e wpan-tap.rss \
  -e wpan-tap.ch_num -e wpan-tap.lqi -e wpan-tap.sof_ts -e wpan.frame_type \
  -e wpan.version -e wpan.seq_no -e wpan.dst_pan -e wpan.dst16 -e wpan.src16 -e wpan.src64 \
  -e wpan.fcs -e wpan.fcs_ok -e frame.comment \
  2>"$dir/tshark.err" >"$dir/tshark.out"
if [ -s "$dir/tshark.err" ] && grep -qiv "running as user" "$dir/tshark.err"; then
  echo "tshark complained:"; cat "$dir/tshark.err"; exit 1
fi
# tshark also must not flag malformed packets
if tshark --disable-protocol 6lowpan -r "$dir/export.pcapng" -Y '_ws.malformed || _ws.expert.severity >= warning' \
     2>/dev/null | grep -q .; then
  echo "tshark reports malformed packets or warnings:"
  tshark --disable-protocol 6lowpan -r "$dir/export.pcapng" -V -Y '_ws.malformed || _ws.expert.severity >= warning' 2>/dev/null
  exit 1
fi
if ! diff -u "$expected" "$dir/tshark.out"; then
  echo "tshark fields differ from $expected"; exit 1
fi
echo "tshark decoded $(wc -l <"$dir/tshark.out") packets as expected"
