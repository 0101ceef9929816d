#!/bin/sh
# track-pcap writes the frames of the sniffers that carry them (nrf, sensniff, ti) as heard:
# tshark must show each frame's original version, type, security and PAN ids (listed in
# data/asheard.tshark_expected.txt from the MPDUs of asheard_gen.c), the FCS type as the
# sniffer gave it (ti: its FCS, checked good; nrf and sensniff: none), and packet times on
# the wall clock from --start, not 1970.
#   run_asheard.sh "<emulator or empty>" WORKDIR EXPECTED GEN TRACK-PCAP
set -eu
emu=$1 dir=$2 expected=$3 gen=$4 pcap=$5
command -v tshark >/dev/null 2>&1 || { echo "SKIP: tshark not installed"; exit 77; }
mkdir -p "$dir"
rm -f "$dir"/asheard.* "$dir/asheard.out"
# shellcheck disable=SC2086 # the emulator is a command with arguments
$emu "$gen" "$dir"
for a in nrf sensniff ti; do
  case $a in nrf) in=asheard.nrf.txt ;; *) in=asheard.$a.bin ;; esac
  # shellcheck disable=SC2086
  $emu "$pcap" -a "$a" --start 1700000000 -o "$dir/$a.pcapng" "$dir/$in" 2>"$dir/$a.err" ||
    { echo "FAIL: track-pcap -a $a"; cat "$dir/$a.err"; exit 1; }
  tshark --disable-protocol 6lowpan -r "$dir/$a.pcapng" -T fields -E separator=';' \
    -e frame.time_epoch -e wpan-tap.fcs_type -e wpan.frame_type -e wpan.version \
    -e wpan.security -e wpan.ack_request -e wpan.pan_id_compression -e wpan.dst_pan \
    -e wpan.src_pan -e wpan.dst16 -e wpan.src16 -e wpan.src64 -e wpan.fcs_ok \
    2>"$dir/tshark.err" | sed "s/^/$a;/" >>"$dir/asheard.out"
  if grep -qiv "running as user" "$dir/tshark.err"; then
    echo "tshark complained:"; cat "$dir/tshark.err"; exit 1
  fi
done
if ! diff -u "$expected" "$dir/asheard.out"; then
  echo "FAIL: tshark fields differ from $expected"; exit 1
fi
echo "ok   $(wc -l <"$dir/asheard.out") packets shown as heard"
