#!/bin/sh
# Raw reports through a real broker (issue 20, docs/trackd.md "Several gateways"): a mosquitto on
# a free loopback port, a tracking trackd (a type: mqtt source, every tag tracked as an unknown
# tag, no site: MQTT, decoding, filters and aggregation, no trackers), and bench_rawrep
# publishing N people's reports at real time; prints the CPU share of the tracker and of the
# broker while it publishes, and the tracker's counters (every report must arrive, none late).
#   bench_rawrep_live.sh BUILD_DIR [bench_rawrep options, e.g. --seconds 20]
W=$(cd "$1" && pwd) || exit 1
shift
[ -x /usr/sbin/mosquitto ] || { echo "bench_rawrep_live: /usr/sbin/mosquitto missing"; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-rawbench.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
chmod 755 "$tmp"
cd "$tmp" || exit 1
T=$W/daemon/trackd/trackd
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\nmax_queued_messages 100000\n' "$port" > mosqb.conf
chmod 644 mosqb.conf
/usr/sbin/mosquitto -c mosqb.conf > brokerb.log 2>&1 & BP=$!
sleep 0.5
cat > trk_bench.yaml <<EOC
sources: [{name: gateways, type: mqtt, host: 127.0.0.1, port: $port, topic: trackd/raw/#}]
unknown_tags: {track: true, max: 10000}
memory_max: 4096
output: {stdout: false}
log: {level: info}
EOC
$T -c trk_bench.yaml 2> trk_bench.err & TP=$!
sleep 1
hz=$(getconf CLK_TCK)
cpu() { awk '{print $14+$15}' /proc/$1/stat; }
c0=$(cpu $TP); b0=$(cpu $BP); w0=$(date +%s.%N)
$W/bench/trackd/bench_rawrep --publish $port "$@" > pub.out
c1=$(cpu $TP); b1=$(cpu $BP); w1=$(date +%s.%N)
kill -TERM $TP; wait $TP; kill $BP
cat pub.out
awk -v c=$((c1-c0)) -v b=$((b1-b0)) -v hz="$hz" -v w0="$w0" -v w1="$w1" 'BEGIN { printf "live: tracker %.2f CPU s, broker %.2f CPU s over %.1f s: tracker %.1f %%, broker %.1f %% of one core\n", c/hz, b/hz, w1-w0, 100*c/hz/(w1-w0), 100*b/hz/(w1-w0) }'
grep -E "gateways: [0-9]+ messages|aggregator" trk_bench.err | sed 's/^trackd: info: /live: /'
