#!/bin/sh
# Several gateways through a real mosquitto broker (issue 20, docs/trackd.md "Several gateways"):
# two edge trackd processes each replay half of the ports of captures/multi.trkcap at real speed
# and publish raw reports (a third one replays the first half again: copies of every packet of
# those ports); a tracking trackd subscribes to them (a type: mqtt source). Its positions must
# equal those of one trackd replaying the whole capture (gateways_check.py states the
# tolerance), and it must drop every copy. Two more trackers each take one of 2 shards (by the
# edges' shard topics; by their own filter) and must track their entity as the reference does. At the same time, on other topics, a second tracker follows two gateways of
# which one is killed (SIGKILL) and restarted: the tracker must log it silent, then heard again,
# and the gateway's AP must come back in the measurements; then that site's broker is stopped
# for 3 s and started again: the tracker must log the loss, subscribe again and go on.
#   run_gateways.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$(cd "$4" && pwd)
. "$dir/mqtt_broker.sh"
broker_check
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-gw.XXXXXX") || exit 1
bpid= pids=
trap 'for p in $pids $bpid; do kill "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
broker_start
port1=$port b1=$bpid
mkdir "$tmp/b2"
tmp0=$tmp tmp=$tmp/b2
broker_start # the second site's broker, restarted during the run
tmp=$tmp0 port2=$port
pids="$b1"
cap=$dir/captures/multi.trkcap
# split KEEP [SECONDS]: the capture with only the sources named in KEEP (the first SECONDS).
split() {
  awk -v keep="$1" -v upto="${2:-1e9}" 'BEGIN { n = split(keep, k, " "); for (i = 1; i <= n; i++) K[k[i]] = 1 }
    /^# source: / { if ($3 in K) print; next }
    /^#/ { print; next }
    { if (t0 == "") t0 = $1; if (($2 in K) && $1 - t0 < upto) print }' "$cap"
}
split "ap11 ap12" >"$tmp/a.trkcap"
split "ap13 node14" >"$tmp/b.trkcap"
split "ap13 node14" 10 >"$tmp/b10.trkcap"
# The replay regression's aggregator, entities and tracker (its sources and outputs dropped).
common=$(sed -e '/^sources:/,/^aggregator:/{/^aggregator:/!d;}' -e '/^output:/,$d' "$dir/replay.yaml")
# ... and without its entities, for trackers of one shard.
noent=$(printf '%s\n' "$common" | sed '/^entities:/,/^silence_timeout:/{/^silence_timeout:/!d;}')
# edge NAME CAPTURE PREFIX PORT [RAW_KEYS]: an edge-only gateway (no site, no entities).
edge() {
  cat >"$tmp/$1.yaml" <<EOC
sources: [{name: replay, type: replay, path: $2, speed: real}]
output:
  stdout: false
  mqtt: {host: 127.0.0.1, port: $4, prefix: $3, discovery: false, node_id: $1, backoff_min: 0.1,
         backoff_max: 0.5, raw_reports: {batch: 0.05$5}}
log: {level: info}
EOC
}
# Site 1: the capture's halves on gwa and gwb, and gwa's half once more on gwa2 (every packet
# of ap11 and ap12 reaches the trackers twice); reports split into 2 shards by tag.
edge gwa "$tmp/a.trkcap" site1 "$port1" ", shards: 2"
edge gwa2 "$tmp/a.trkcap" site1 "$port1" ", shards: 2"
edge gwb "$tmp/b.trkcap" site1 "$port1" ", shards: 2"
edge gwc "$tmp/a.trkcap" site2 "$port2"
edge gwd "$tmp/b10.trkcap" site2 "$port2"
cat >"$tmp/ref.yaml" <<EOC
sources: [{name: replay, type: replay, path: $cap}]
$common
output: {stdout: true}
EOC
# tracker NAME PORT SOURCE_KEYS OUTPUT_KEYS ENTITIES_AND_REST
tracker() {
  cat >"$tmp/$1.yaml" <<EOC
sources: [{name: gateways, type: mqtt, host: 127.0.0.1, port: $2, $3}]
$5
output: {stdout: true$4}
log: {level: info}
EOC
}
# Every shard; shard 0 by the edges' topics (carol's tag is in it); shard 1 by its own
# filter over every report (alice's tag). bob's tags are in both shards: not tracked there.
tracker tracker "$port1" "topic: site1/raw/#" "" "$common"
tracker shard0 "$port1" "topic: site1/raw/+/0" "" "entities: [{id: carol, tags: [0x3301]}]
$noent"
tracker shard1 "$port1" "topic: site1/raw/#, shard: {index: 1, count: 2}" "" "entities: [{id: alice, tags: [0x11f4]}]
$noent"
tracker tracker2 "$port2" "topic: site2/raw/#, silent_after: 2, clock: synced" \
  ", measurements: true, socket: {path: $tmp/t2.sock}" "$common"
# shellcheck disable=SC2086 # the emulator is a command with arguments
$emu "$trackd" -c "$tmp/ref.yaml" --site "$site" >"$tmp/ref.out" 2>"$tmp/ref.err" ||
  { echo "FAIL: reference run"; cat "$tmp/ref.err"; exit 1; }
tpids=
for t in tracker shard0 shard1 tracker2; do
  $emu "$trackd" -c "$tmp/$t.yaml" --site "$site" >"$tmp/$t.out" 2>"$tmp/$t.err" &
  tpids="$tpids $!"
done
pids="$pids $tpids"
i=0
until grep -q subscribed "$tmp/tracker.err" && grep -q subscribed "$tmp/shard0.err" &&
      grep -q subscribed "$tmp/shard1.err" && grep -q subscribed "$tmp/tracker2.err"; do
  i=$((i + 1))
  [ $i -lt 100 ] || { echo "FAIL: the trackers did not subscribe"; cat "$tmp"/tracker*.err "$tmp"/shard*.err; exit 1; }
  sleep 0.1
done
# Not a valid message: logged (naming the field) and counted, nothing else changes.
mosquitto_pub -h 127.0.0.1 -p "$port1" -t site1/raw/bogus -m 'R1 gwx 1700000000000000' ||
  { echo "FAIL: mosquitto_pub"; exit 1; }
for g in gwa gwa2 gwb gwc gwd; do
  $emu "$trackd" -c "$tmp/$g.yaml" >"$tmp/$g.out" 2>"$tmp/$g.err" &
  eval "p_$g=\$!"
  pids="$pids $!"
done
# gwd dies 6 s into its replay and comes back 5 s later, replaying its ports again.
sleep 6
kill -KILL "$p_gwd"
wait "$p_gwd" 2>/dev/null
sleep 4
python3 "$dir/gateways_check.py" silent "$tmp/t2.sock" gwd || exit 1
sleep 1
$emu "$trackd" -c "$tmp/gwd.yaml" >"$tmp/gwd2.out" 2>"$tmp/gwd2.err" &
p_gwd2=$!
pids="$pids $p_gwd2"
# The second broker goes away for 3 s: its tracker and gateways reconnect.
sleep 3
kill "$bpid"
wait "$bpid" 2>/dev/null
sleep 3
tmp0=$tmp tmp=$tmp/b2
broker_start "$port2"
tmp=$tmp0
back=$(date +%s)
fail=0
for p in "$p_gwa" "$p_gwa2" "$p_gwb" "$p_gwc" "$p_gwd2"; do
  wait "$p" || { echo "FAIL: an edge trackd exited with an error"; cat "$tmp"/gw*.err; fail=1; }
done
sleep 1 # the last messages and the last windows' grace
# shellcheck disable=SC2086
kill -TERM $tpids
for p in $tpids; do
  wait "$p" || { echo "FAIL: a tracker's exit status"; fail=1; }
done
[ $fail = 0 ] || { cat "$tmp"/tracker*.err "$tmp"/shard*.err; exit 1; }
python3 "$dir/gateways_check.py" equal "$tmp/ref.out" "$tmp/tracker.out" ||
  { grep -E 'gateway|aggregator' "$tmp/tracker.err"; exit 1; }
grep -E 'gateways: [0-9]+ messages' "$tmp/tracker.err" | sed 's/^trackd: info: /tracker: /'
grep -q "bad raw report on site1/raw/bogus: line 1, byte 23: field 'sent': missing" "$tmp/tracker.err" ||
  { echo "FAIL: the bad message was not reported"; grep bad "$tmp/tracker.err"; exit 1; }
grep -q "gateways: [0-9]* messages ([0-9]* bytes, 1 bad)" "$tmp/tracker.err" ||
  { echo "FAIL: the bad message was not counted"; exit 1; }
echo "ok   a bad message is reported (field 'sent' missing) and counted"
# Every report of gwa2 is a copy of one of gwa (or the other way round): all are dropped.
sent=$(sed -n 's/.*raw reports: \([0-9]*\) reports.*/\1/p' "$tmp/gwa2.err")
copies=$(sed -n 's/.* \([0-9]*\) copies via another gateway.*/\1/p' "$tmp/tracker.err")
[ -n "$sent" ] && [ "$sent" -gt 0 ] && [ "$copies" = "$sent" ] ||
  { echo "FAIL: $copies copies dropped, expected the $sent reports gwa2 sent"; exit 1; }
echo "ok   $copies copies via another gateway dropped: as many as gwa2 sent"
python3 "$dir/gateways_check.py" equal "$tmp/ref.out" "$tmp/shard0.out" carol || exit 1
python3 "$dir/gateways_check.py" equal "$tmp/ref.out" "$tmp/shard1.out" alice || exit 1
other=$(sed -n 's/.* \([0-9]*\) of other shards.*/\1/p' "$tmp/shard1.err")
[ "$other" -gt 0 ] || { echo "FAIL: shard 1 dropped no report of shard 0"; exit 1; }
for t in shard0 shard1; do
  grep -E 'gateways: [0-9]+ messages' "$tmp/$t.err" | sed "s/^trackd: info: /$t: /"
done
python3 "$dir/gateways_check.py" restart "$tmp/tracker2.out" "$tmp/tracker2.err" gwd 13 "$back" || exit 1
grep -E 'gateway gwd (silent|heard again)|gateways: lost|subscribed' "$tmp/tracker2.err" | sed 's/^trackd: [a-z]*: /tracker2: /'
echo "ok   two edge gateways through mosquitto track as one trackd; a killed gateway is silent, then heard again;"
echo "     a broker restart is survived"
