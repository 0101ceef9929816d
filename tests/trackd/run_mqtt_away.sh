#!/bin/sh
# MQTT end to end: trackd replays a capture at 10x real speed into a real mosquitto broker on
# a free loopback port. While it runs alice's retained state is a room; when trackd drops her
# tracker (end of input drops every entity, as the silence timeout does) it must become
# not_home, after the last smoothed position.
#   run_mqtt_away.sh "<emulator>" TRACKD SITE.site TESTDIR
# trackd runs through the emulator (qemu-user in cross builds); mosquitto runs natively.
emu=$1 trackd=$2 site=$3 dir=$4
. "$dir/mqtt_broker.sh"
broker_check
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-mqtt.XXXXXX") || exit 1
bpid=
trap '[ -n "$bpid" ] && kill "$bpid" 2>/dev/null; rm -rf "$tmp"' EXIT
broker_start
cat >"$tmp/trackd.yaml" <<EOC
sources: [{name: replay, type: replay, path: unused.trkcap}]
entities:
  - {id: alice, tags: [0x11f4]}
silence_timeout: 5
tracker: {lag: 4}
output:
  stdout: true
  mqtt: {host: 127.0.0.1, port: $port, discovery: false, backoff_min: 0.1, backoff_max: 0.5}
log: {level: info}
EOC
# Every state message in order, for the check below (retained ones included).
mosquitto_sub -h 127.0.0.1 -p "$port" -t trackd/alice/state -v >"$tmp/states" 2>/dev/null &
spid=$!
sleep 0.5
# shellcheck disable=SC2086 # the emulator is a command with arguments
$emu "$trackd" -c "$tmp/trackd.yaml" --site "$site" --replay "$dir/captures/nrf.trkcap" --speed 10 \
    >"$tmp/out" 2>"$tmp/err" || { echo "FAIL: trackd"; cat "$tmp/err"; kill $spid; exit 1; }
sleep 0.5
kill $spid 2>/dev/null
wait $spid 2>/dev/null
retained=$(mosquitto_sub -h 127.0.0.1 -p "$port" -t trackd/alice/state -C 1 -W 3 2>/dev/null)
grep -q '"class":"POSITION","entity":"alice"' "$tmp/out" || { echo "FAIL: no positions of alice"; exit 1; }
# Room states before (informative: a slow subscriber may miss the first ones).
rooms=$(grep -cv ' not_home$' "$tmp/states")
[ "$(tail -n 1 "$tmp/states")" = "trackd/alice/state not_home" ] ||
  { echo "FAIL: last state is '$(tail -n 1 "$tmp/states")', expected not_home"; cat "$tmp/err"; exit 1; }
[ "$retained" = not_home ] || { echo "FAIL: retained state '$retained', expected not_home"; exit 1; }
echo "ok   alice: $rooms room states, then not_home (retained)"
