#!/bin/sh
# trackd with learning: on the virtual clock of a fast replay, a walk through the test site's
# west room whose readings are the map plus planted per-AP offsets. Run 1 must learn the
# offsets, switch the trackers to the learned map (log lines with the scores) and write a
# learned site with trackd's provenance (`track-learn info`); the west room's cells must have
# moved toward the planted offsets, the east room (no data) must be untouched. Run 2 demands
# an impossible improvement: validation rejects, nothing is switched or written. Run 3
# (natively only: qemu-user cannot run guest threads) does run 1 on the worker thread. Run 6
# restarts on run 1's learned map (learning.resume) and refuses damaged learned files.
#   run_learn.sh "<emulator>" TRACKD TRACK_SITE TRACK_LEARN SITE.site OUTDIR
set -u
emu=$1 T=$2 S=$3 L=$4 site=$5 out=$6
mkdir -p "$out"
fail=0 pass=0
check() { # name expected actual
    if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); printf 'FAIL %s\n  want: %s\n  got:  %s\n' "$1" "$2" "$3"; fi
}
# shellcheck disable=SC2086
$emu "$S" export "$site" --rss "$out/base.csv" > /dev/null 2>&1
check export 0 $?
# Serpentine over the west room's 36 cells, 1 cell per second, 20 times (720 s); one csv
# reading per AP and second. Planted: AP 11 -4 dB, AP 12 +5 dB, AP 13 -3 dB, AP 14 0 dB.
awk -F, 'BEGIN { for (i = 32; i < 127; i++) hx[sprintf("%c", i)] = sprintf("%02x", i); hx["\n"] = "0a" }
function hex(s,   r, i) { r = ""; for (i = 1; i <= length(s); i++) r = r hx[substr(s, i, 1)]; return r }
NR > 1 && $2 < 6 { v[$2 "," $3 "," $5] = $6 }
END {
    t0 = 1700000000
    print "# trk-capture 1"
    print "# command: tests/trackd/run_learn.sh (awk over track-site export --rss)"
    print "# notes: west-room walk, readings = map + planted offsets 11:-4 12:+5 13:-3 14:0 dB"
    print "# source: log adapter=csv"
    printf "%d.000000 log !open\n", t0
    printf "%d.000000 log %s\n", t0, hex("t,ap,tag,rssi\n")
    n = 0
    for (y = 0; y < 6; y++)
        for (k = 0; k < 6; k++) {
            x = (y % 2 == 0) ? k : 5 - k
            px[n] = sprintf("%.3f", x + 0.5); py[n] = sprintf("%.3f", y + 0.5); n++
        }
    off[11] = -4; off[12] = 5; off[13] = -3; off[14] = 0
    t = 0
    for (loop = 0; loop < 20; loop++)
        for (j = 0; j < n; j++) {
            i = (loop % 2 == 0) ? j : n - 1 - j
            for (a = 11; a <= 14; a++) {
                key = px[i] "," py[i] "," a
                if (!(key in v)) continue
                line = sprintf("%d.%d,%d,0x1001,%.2f\n", t0 + t, 1 + a - 11, a, v[key] + off[a])
                printf "%d.%06d log %s\n", t0 + t, 100000 + 10000 * (a - 11), hex(line)
            }
            t++
        }
}' "$out/base.csv" > "$out/walk.trkcap"
cfg() { # name mode min_gain calibration
    cat > "$out/$1.yaml" <<EOC
sources:
  - {name: replay, type: replay, path: $out/walk.trkcap}
site: $site
entities:
  - {id: walker, tags: [0x1001]}
silence_timeout: 5
output:
  stdout: true
log:
  level: info
# The learner's own calibration (learning.calibration) is what these runs test; the joint
# per-tag calibration (on by default) would absorb the planted offsets' mean first.
calibration:
  mode: none
learning:
  enable: true
  output: $out/$1.site
  every: 360
  mode: $2
  min_measurements: 200
  chunk: 30
  holdback_every: 4
  min_gain: $3
  calibration: $4
EOC
}
run() { # name
    rm -f "$out/$1.site" "$out/$1.site.prev"
    # shellcheck disable=SC2086
    $emu "$T" -c "$out/$1.yaml" > "$out/$1.jsonl" 2> "$out/$1.log"
}
# Mean learned-minus-base difference per room and AP (west: x < 6), from the exported maps.
diffs() { # learned.site
    # shellcheck disable=SC2086
    $emu "$S" export "$1" --rss "$1.csv" > /dev/null 2>&1 || { echo export-failed; return; }
    awk -F, 'FNR == 1 { f++; next } f == 1 { b[$1 "," $5] = $6; next }
        { r = ($2 < 6) ? "west" : "east"; s[r "," $5] += $6 - b[$1 "," $5]; c[r "," $5]++ }
        END { for (k in s) printf "%s,%.2f\n", k, s[k] / c[k] }' "$out/base.csv" "$1.csv" | sort
}
near() { # value target tol -> ok or the value
    awk -v v="$1" -v t="$2" -v e="$3" 'BEGIN { d = v - t; if (d < 0) d = -d; print (d <= e) ? "ok" : v }'
}

cfg learned blocking 0.02 none
run learned
check run1-rc 0 $?
check run1-switch 1 "$(grep -c 'learning: map 1 live, held-back score' "$out/learned.log")"
check run1-trackers 1 "$(grep -c 'learning: trackers switched to map 1 (held-back score' "$out/learned.log")"
check run1-scores-drop ok "$(sed -n 's/.*trackers switched to map 1 (held-back score \([0-9.]*\) -> \([0-9.]*\) dB^2.*/\1 \2/p' "$out/learned.log" |
    awk '{ print ($2 < $1) ? "ok" : $0 }')"
check run1-written yes "$(test -s "$out/learned.site" && echo yes)"
check run1-positions ok "$(test "$(grep -c '"kind":"smoothed"' "$out/learned.jsonl")" -gt 600 && echo ok)"
# shellcheck disable=SC2086
$emu "$L" info "$out/learned.site" > "$out/learned.info" 2>&1
check info-rc 0 $?
check info-tool "tool: trackd" "$(grep '^tool:' "$out/learned.info")"
check info-base "base: $site" "$(grep '^base:' "$out/learned.info" | sed 's/ (crc.*//')"
check info-crc-known ok "$(grep '^base:' "$out/learned.info" | grep -qv 'crc 0x00000000' && echo ok)"
check info-source ok "$(grep -q '^source: trackd: [0-9]* measurements' "$out/learned.info" && echo ok)"
diffs "$out/learned.site" > "$out/learned.diff"
for p in "west,11 -4" "west,12 5" "west,13 -3" "west,14 0"; do
    set -- $p
    check "learned-$1" ok "$(near "$(grep "^$1," "$out/learned.diff" | cut -d, -f3)" "$2" 1.5)"
done
check east-untouched "east,11,0.00 east,12,0.00 east,13,0.00 east,14,0.00" \
    "$(grep '^east' "$out/learned.diff" | tr '\n' ' ' | sed 's/ $//')"

# Run 6: the learned map survives a restart. With calibration.state_dir and no
# learning.output the learned map is <state_dir>/learned.site; learning.resume (on by
# default) starts from it when it was learned from this site: run 1's four west-room
# offsets (mean |offset| about 3 dB) are live before the first window.
mkdir -p "$out/state"; rm -f "$out/state/"*
cp "$out/learned.site" "$out/state/learned.site"
cfg resumed blocking 0.02 none
sed -i "/  output: /d; s|  mode: none|  mode: none\n  state_dir: $out/state|; s|every: 360|every: 100000|" "$out/resumed.yaml"
# shellcheck disable=SC2086
$emu "$T" -c "$out/resumed.yaml" --check-config > /dev/null 2> "$out/resumed.check"
check run6-check-rc 0 $?
# shellcheck disable=SC2086
$emu "$T" -c "$out/resumed.yaml" > "$out/resumed.jsonl" 2> "$out/resumed.log"
check run6-rc 0 $?
check run6-resumed 1 "$(grep -c "learning: resumed the learned map $out/state/learned.site (trackd, " "$out/resumed.log")"
check run6-offsets "4" "$(sed -n 's/.*: \([0-9]*\) (zone, AP) offsets, mean .*/\1/p' "$out/resumed.log")"
check run6-mean ok "$(near "$(sed -n 's/.*mean |offset| \([0-9.]*\) dB$/\1/p' "$out/resumed.log")" 3.1 1.0)"
# learning.resume: false starts from the site's map.
sed 's|  enable: true|  enable: true\n  resume: false|' "$out/resumed.yaml" > "$out/noresume.yaml"
# shellcheck disable=SC2086
$emu "$T" -c "$out/noresume.yaml" > /dev/null 2> "$out/noresume.log"
check run6-noresume 0 "$(grep -c 'learning: resumed' "$out/noresume.log")"
# A damaged learned file (one byte changed: the CRC no longer matches) is refused by
# --check-config naming the file; a start logs it and begins from the site's map.
printf '\377' | dd of="$out/state/learned.site" bs=1 seek=300 conv=notrunc 2> /dev/null
# shellcheck disable=SC2086
$emu "$T" -c "$out/resumed.yaml" --check-config > /dev/null 2> "$out/damaged.check"
check run6-damaged-check-rc 1 $?
check run6-damaged-check-msg 1 "$(grep -c "$out/state/learned.site: damaged learned site file" "$out/damaged.check")"
# shellcheck disable=SC2086
$emu "$T" -c "$out/resumed.yaml" > "$out/damaged.jsonl" 2> "$out/damaged.log"
check run6-damaged-rc 0 $?
check run6-damaged-log 1 "$(grep -c "learned.site: damaged learned site file .*; starting from the site's map" "$out/damaged.log")"
check run6-damaged-tracks ok "$(test "$(grep -c '"kind":"smoothed"' "$out/damaged.jsonl")" -gt 600 && echo ok)"
# A compiled (not learned) site file where the learned map should be.
cp "$site" "$out/state/learned.site"
# shellcheck disable=SC2086
$emu "$T" -c "$out/resumed.yaml" --check-config > /dev/null 2> "$out/plain.check"
check run6-plain-check-rc 1 $?
check run6-plain-check-msg 1 "$(grep -c 'a compiled site file, not a learned one' "$out/plain.check")"

# Run 2: nothing can improve the fit by 99 %; the shift calibration is on and logged.
cfg rejected blocking 0.99 shift
run rejected
check run2-rc 0 $?
check run2-rejected ok "$(grep -q 'learning: candidate rejected, held-back score' "$out/rejected.log" && echo ok)"
check run2-no-switch 0 "$(grep -c 'trackers switched' "$out/rejected.log")"
check run2-not-written no "$(test -e "$out/rejected.site" && echo yes || echo no)"
check run2-calib-logged ok "$(grep -q 'calibration tag 0x1001: rss. = ' "$out/rejected.log" && echo ok)"

# Run 5: the offset guards. The offsets of run 1 average about 3 dB; a 1 dB limit on the
# mean rejects the same candidate although it validates better.
cfg guard blocking 0.02 none
printf '  max_mean_offset: 1.0\n' >> "$out/guard.yaml"
run guard
check run5-rc 0 $?
check run5-guard ok "$(grep -q 'learning: candidate rejected by the offset guard, mean |offset| [0-9.]* dB > 1.00 dB' "$out/guard.log" && echo ok)"
check run5-no-switch 0 "$(grep -c 'trackers switched' "$out/guard.log")"
check run5-not-written no "$(test -e "$out/guard.site" && echo yes || echo no)"
# ... and the largest offset (about 4.2 dB here) against a 2 dB limit.
cfg guardmax blocking 0.02 none
printf '  max_offset: 2.0\n' >> "$out/guardmax.yaml"
run guardmax
check run5-max-rc 0 $?
check run5-max-guard ok "$(grep -q 'learning: candidate rejected by the offset guard, largest |offset| [0-9.]* dB > 2.00 dB' "$out/guardmax.log" && echo ok)"
check run5-max-not-written no "$(test -e "$out/guardmax.site" && echo yes || echo no)"

if [ -z "$emu" ]; then
    cfg thread thread 0.02 none
    run thread
    check run3-rc 0 $?
    check run3-switch 1 "$(grep -c 'learning: trackers switched to map 1' "$out/thread.log")"
    check run3-written yes "$(test -s "$out/thread.site" && echo yes)"
fi
# Run 4: signals while learning. The same walk replayed at 20 x real speed on the wall
# clock, re-learning every 2 s (worker natively, blocking under an emulator); SIGHUP
# after 4.5 s (a running re-learn is finished first, then the new configuration starts its
# own learner), SIGTERM 2.5 s later: trackd must exit 0, log the reload, and never log a
# re-learn start without its outcome. Whether a switch happened by then depends on the
# machine's speed and is not asserted.
mode=thread; [ -n "$emu" ] && mode=blocking
cfg signals $mode 0.02 none
# 20 x real speed with 0.05 s windows keeps one capture second per window.
sed -i "s|path: $out/walk.trkcap}|path: $out/walk.trkcap, speed: 20}|; s|every: 360|every: 2|; s|min_measurements: 200|min_measurements: 50|; s|chunk: 30|chunk: 1|" "$out/signals.yaml"
printf 'aggregator: {window: 0.05, grace: 0.01}\n' >> "$out/signals.yaml"
rm -f "$out/signals.site"
# shellcheck disable=SC2086
$emu "$T" -c "$out/signals.yaml" -l debug > "$out/signals.jsonl" 2> "$out/signals.log" &
tpid=$!
sleep 4.5; kill -HUP $tpid
sleep 2.5; kill -TERM $tpid
wait $tpid
check run4-rc 0 $?
check run4-reloaded 1 "$(grep -c 'configuration reloaded' "$out/signals.log")"
check run4-stopped 1 "$(grep -c 'stopping: flushing smoothed positions' "$out/signals.log")"
check run4-outcomes ok "$(awk '/learning: re-learning from/ { s++ }
    /learning: (map [0-9]+ live|candidate rejected|nothing learned|cannot)/ { o++ }
    END { print (s == o) ? "ok" : s " started, " o " outcomes" }' "$out/signals.log")"
check run4-file-consistent ok "$(if grep -q 'trackers switched' "$out/signals.log"; then
    $emu "$L" info "$out/signals.site" > /dev/null 2>&1 && echo ok; else echo ok; fi)"

printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
