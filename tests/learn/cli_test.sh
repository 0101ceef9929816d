#!/bin/sh
# track-learn end to end on examples/tiny: a measurement log of a walk through the west room
# whose readings are the map plus planted offsets; learning must move the west room's offsets
# toward them (with 3 APs the walk is reconstructed with some position bias, so they are not
# recovered exactly: the exact recovery is test_learn's job), leave the east room alone, write
# a learned site that loads, and record its provenance. Also the exit codes of the errors.
# Usage: cli_test.sh EMULATOR TRACK_LEARN TRACK_SITE EXAMPLES OUTDIR (EMULATOR may be "":
# qemu-user in a cross build; the programs are run as `$EMULATOR program`, unquoted).
set -u
L="$1 $2" S="$1 $3" EX=$4 OUT=$5
mkdir -p "$OUT"
fail=0 pass=0
check() { # name expected actual
    if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); printf 'FAIL %s\n  want: %s\n  got:  %s\n' "$1" "$2" "$3"; fi
}
$S compile "$EX/tiny/tiny.json" -o "$OUT/tiny.site" > /dev/null 2>&1
check compile 0 $?
$S export "$OUT/tiny.site" --rss "$OUT/rss.csv" > /dev/null 2>&1
check export 0 $?
# Serpentine over the west room (x 0.5..4.5, y 0.5..5.5), forth and back, 1 cell per second;
# AP 11 reads 2 dB low and AP 12 3 dB high there.
awk -F, 'NR > 1 && $2 < 5 { v[$2 "," $3 "," $5] = $6 }
END {
    n = 0
    for (y = 0; y < 6; y++)
        for (k = 0; k < 5; k++) {
            x = (y % 2 == 0) ? k : 4 - k
            px[n] = sprintf("%.3f", x + 0.5); py[n] = sprintf("%.3f", y + 0.5); n++
        }
    print "t,ap,tag,rssi"
    t = 0
    for (loop = 0; loop < 12; loop++)
        for (j = 0; j < n; j++) {
            i = (loop % 2 == 0) ? j : n - 1 - j
            for (a = 11; a <= 13; a++) {
                key = px[i] "," py[i] "," a
                if (!(key in v)) continue
                off = (a == 11) ? -2 : (a == 12 ? 3 : 0)
                printf "%.1f,%d,0x1001,%.2f\n", t + 0.1, a, v[key] + off
            }
            t++
        }
}' "$OUT/rss.csv" > "$OUT/walk.csv"
check log-rows 1081 "$(wc -l < "$OUT/walk.csv" | tr -d ' ')"
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/learned.site" --calib none \
    --chunk 30 --offsets > "$OUT/learn.txt" 2> "$OUT/learn.err"
check learn-rc 0 $?
check learn-written "written: $OUT/learned.site" "$(grep '^written' "$OUT/learn.txt")"
check west-ap11 ok "$(awk -F, '$1 == "west" { print ($2 < -1.0 && $2 > -3.0) ? "ok" : $2 }' "$OUT/learn.txt")"
check west-ap12 ok "$(awk -F, '$1 == "west" { print ($3 > 1.5 && $3 < 4.0) ? "ok" : $3 }' "$OUT/learn.txt")"
check validated-better ok "$(awk '/^validation/ { print ($(NF-1) + 0 < $(NF-3) + 0) ? "ok" : $0 }' "$OUT/learn.txt")"
check east-untouched "east,0.00,0.00,0.00" "$(grep '^east' "$OUT/learn.txt")"
$S info "$OUT/learned.site" > /dev/null 2>&1
check learned-loads 0 $?
$L info "$OUT/learned.site" > "$OUT/info.txt" 2>&1
check info-rc 0 $?
check info-tool "tool: track-learn" "$(grep '^tool' "$OUT/info.txt")"
check info-source "source: $OUT/walk.csv" "$(grep '^source' "$OUT/info.txt")"
$L calib --site "$OUT/tiny.site" --log "$OUT/walk.csv" > "$OUT/calib.txt" 2> "$OUT/calib.err"
check calib-rc 0 $?
check calib-header "tag,readings,shift_db,shift_fit_db,linear_a,linear_b_db,linear_fit_db" \
    "$(sed -n 1p "$OUT/calib.txt")"
check calib-tag "0x1001,1080" "$(sed -n 2p "$OUT/calib.txt" | cut -d, -f1,2)"
# The same plan without rooms (an open floor): automatic zones (docs/learning.md). With
# 6 m squares zone 0 is x < 6 (the west room and the first column east of the wall, which
# the walk never visits) and zone 1 the rest: zone 0 learns what the west room learned
# above, zone 1 (no data) stays 0. (5 m squares split the walk at y = 5 into two zones, and
# with 3 APs each half's reconstruction drifts: the small-site failure mode of "Limits".)
# With --zone 0 nothing can be learned, and the message says why.
sed '/"rooms": \[/,/^  \],/d' "$EX/tiny/tiny.json" > "$OUT/open.json"
check open-no-rooms 0 "$(grep -c '"rooms"' "$OUT/open.json")"
$S compile "$OUT/open.json" -o "$OUT/open.site" > /dev/null 2>&1
check open-compile 0 $?
$L learn --site "$OUT/open.site" --log "$OUT/walk.csv" -o "$OUT/open.learned.site" --calib none \
    --chunk 30 --zone 6 --offsets > "$OUT/open.txt" 2> "$OUT/open.err"
check open-learn-rc 0 $?
check open-zones-logged ok "$(grep -q 'cells outside any room are learned in [0-9]* automatic zones of 6.0 m' "$OUT/open.err" && echo ok)"
check open-zone0-ap11 ok "$(awk -F, '$1 ~ /^zone:0@0.5;0.5$/ { print ($2 < -1.0 && $2 > -3.0) ? "ok" : $2 }' "$OUT/open.txt")"
check open-zone0-ap12 ok "$(awk -F, '$1 ~ /^zone:0@/ { print ($3 > 1.5 && $3 < 4.0) ? "ok" : $3 }' "$OUT/open.txt")"
check open-zone1-untouched "zone:1@6.5;0.5,0.00,0.00,0.00" "$(grep '^zone:1@' "$OUT/open.txt")"
$L learn --site "$OUT/open.site" --log "$OUT/walk.csv" -o "$OUT/open0.site" --calib none \
    --chunk 30 --zone 0 > /dev/null 2> "$OUT/open0.err"
check open-zone0-rc 2 $?
check open-zone0-why ok "$(grep -q 'nothing learned: .*the site has no rooms and --zone 0: draw rooms or give --zone' "$OUT/open0.err" && echo ok)"
# Node-to-node (docs/learning.md): the three nodes hear each other at the model's RSS
# (track-site rss at the node's position and 2.5 m height), AP 12 3 dB high. `n2n` fits
# +3 dB for AP 12 and 0 for the others and writes a site that loads; `learn` leaves the
# node frames out.
printf 't,ap,tag,rssi\n' > "$OUT/nodes.csv"
for r in 11:2.5:1.0 12:7.5:4.0 13:9.0:5.5; do
    for t in 11:2.5:1.0 12:7.5:4.0 13:9.0:5.5; do
        [ "${r%%:*}" = "${t%%:*}" ] && continue
        xy=${t#*:}
        m=$($S rss "$OUT/tiny.site" --ap "${r%%:*}" "${xy%%:*}" "${xy#*:}" 2.5)
        awk -v r="${r%%:*}" -v t="${t%%:*}" -v m="$m" 'BEGIN { for (s = 0; s < 5; s++)
            printf "%d.5,%d,0x%04x,%.2f\n", s, r, t, m + (r == 12 ? 3 : 0) }' >> "$OUT/nodes.csv"
    done
done
check n2n-rows 31 "$(wc -l < "$OUT/nodes.csv" | tr -d ' ')"
$L n2n --site "$OUT/tiny.site" --log "$OUT/nodes.csv" -o "$OUT/n2n.site" > "$OUT/n2n.txt" 2> "$OUT/n2n.err"
check n2n-rc 0 $?
check n2n-ap12 ok "$(awk -F, '$1 == 12 { d = $3 - 3; if (d < 0) d = -d; print (d < 0.05) ? "ok" : $3 }' "$OUT/n2n.txt")"
check n2n-ap11 ok "$(awk -F, '$1 == 11 { d = $3; if (d < 0) d = -d; print (d < 0.05) ? "ok" : $3 }' "$OUT/n2n.txt")"
$S info "$OUT/n2n.site" > /dev/null 2>&1
check n2n-loads 0 $?
check n2n-tool "tool: track-learn n2n" "$($L info "$OUT/n2n.site" 2>&1 | grep '^tool')"
cat "$OUT/walk.csv" > "$OUT/mixed.csv"
tail -n +2 "$OUT/nodes.csv" >> "$OUT/mixed.csv"
$L calib --site "$OUT/tiny.site" --log "$OUT/mixed.csv" > "$OUT/mixed-all.txt" 2> /dev/null
check learn-keeps-nodes-by-default 5 "$(wc -l < "$OUT/mixed-all.txt" | tr -d ' ')"
$L calib --site "$OUT/tiny.site" --log "$OUT/mixed.csv" --nodes > "$OUT/mixed.txt" 2> "$OUT/mixed.err"
check learn-drops-nodes ok "$(grep -q 'track-learn: 30 node-to-node frames (tag address = a node id) left out' "$OUT/mixed.err" && echo ok)"
check learn-one-tag 2 "$(wc -l < "$OUT/mixed.txt" | tr -d ' ')"
$L n2n --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/n2n0.site" > /dev/null 2>&1
check n2n-nothing 3 $?
# Error paths.
$L info "$OUT/tiny.site" > /dev/null 2>&1
check info-not-learned 1 $?
$L > /dev/null 2>&1
check usage 1 $?
head -20 "$OUT/walk.csv" > "$OUT/short.csv"
$L learn --site "$OUT/tiny.site" --log "$OUT/short.csv" -o "$OUT/none.site" > /dev/null 2>&1
check too-little 3 $?
check not-written 1 "$(test -e "$OUT/none.site"; echo $?)"
$L learn --site "$OUT/missing.site" --log "$OUT/walk.csv" -o "$OUT/none.site" > /dev/null 2>&1
check missing-site 1 $?
# Option values out of range: exit 1, naming the value.
for opt in "--calib cubic" "--window 0" "--combine median" "--packet-gap 0.5" "--iter x" \
           "--zone -1" "--tag zz" "--sensitivity abc"; do
    # shellcheck disable=SC2086
    $L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/none.site" $opt \
        > /dev/null 2> "$OUT/bad.err"
    check "bad-rc $opt" 1 $?
    check "bad-msg $opt" "track-learn: bad value '${opt#* }'" "$(cat "$OUT/bad.err")"
done
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/none.site" --iter 0 \
    > /dev/null 2> "$OUT/bad.err"
check iter0 "track-learn: learning settings out of range (docs/learning.md)" "$(cat "$OUT/bad.err")"
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/none.site" extra > /dev/null 2>&1
check extra-arg 1 $?
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" > /dev/null 2>&1
check no-output 1 $?
$L learn --site "$OUT/tiny.site" --log "$OUT/nolog.csv" -o "$OUT/none.site" > /dev/null 2> "$OUT/bad.err"
check missing-log "track-learn: $OUT/nolog.csv: No such file or directory" "$(cat "$OUT/bad.err")"
$L learn -h > "$OUT/h.txt" 2>&1
check help-rc 0 $?
check help-text ok "$(grep -q '^usage: track-learn learn' "$OUT/h.txt" && echo ok)"
$L --help > /dev/null 2>&1
check help-top 0 $?
# The site given as JSON is compiled by the tool; a JSON with an error names file and key.
$L learn --site "$EX/tiny/tiny.json" --log "$OUT/walk.csv" -o "$OUT/json.site" --calib none \
    --chunk 30 > "$OUT/json.txt" 2> /dev/null
check json-site "written: $OUT/json.site" "$(grep '^written' "$OUT/json.txt")"
printf '{"format": "trk-site", "version": 7}\n' > "$OUT/bad.json"
$L learn --site "$OUT/bad.json" --log "$OUT/walk.csv" -o "$OUT/none.site" > /dev/null 2> "$OUT/bad.err"
check json-bad "track-learn: $OUT/bad.json:1: key 'version': unsupported version 7 (this build reads 1)" \
    "$(cat "$OUT/bad.err")"
# Per-packet combining, another window, and a tag filter (the one tag of the walk is kept).
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/mpp.site" --chunk 30 \
    --calib shift --window 2 --combine max_per_packet --packet-gap 0.01 --tag 0x1001 \
    --tag 0x2002 > "$OUT/mpp.txt" 2> "$OUT/mpp.err"
check mpp-rc 0 $?
check mpp-combine "combine: max_per_packet: 0 receiver copies merged" "$(grep '^combine' "$OUT/mpp.txt")"
check mpp-calib ok "$(grep -q '^track-learn: calibration tag 0x1001: ' "$OUT/mpp.err" && echo ok)"
$L learn --site "$OUT/tiny.site" --log "$OUT/walk.csv" -o "$OUT/none.site" --tag 0x2002 \
    > /dev/null 2>&1
check tag-filter-empty 3 $?
# Captures as input (the recorded trackd test captures on the trackd test site): every
# source of a multi-source capture is decoded; max_per_packet merges the receiver copies.
CAP="$EX/../tests/trackd/captures"
$S compile "$EX/../tests/trackd/site.json" -o "$OUT/trackd.site" > /dev/null 2>&1
check trackd-site 0 $?
$L calib --site "$OUT/trackd.site" --capture "$CAP/multi.trkcap" > "$OUT/cap.txt" 2> "$OUT/cap.err"
check cap-data "data: 7319 frames (0 bad packets, 0 without AP), 151 measurements of 6 tags" \
    "$(grep '^data' "$OUT/cap.err")"
check cap-tags 7 "$(wc -l < "$OUT/cap.txt" | tr -d ' ')"
$L calib --site "$OUT/trackd.site" --capture "$CAP/multi.trkcap" --combine max_per_packet \
    > /dev/null 2> "$OUT/cap.err"
check cap-merged "combine: max_per_packet: 1500 receiver copies merged" "$(grep '^combine' "$OUT/cap.err")"
check cap-merged-data "data: 5819 frames (0 bad packets, 0 without AP), 151 measurements of 6 tags" \
    "$(grep '^data' "$OUT/cap.err")"
printf 'not a capture\n' > "$OUT/nc.trkcap"
$L calib --site "$OUT/trackd.site" --capture "$OUT/nc.trkcap" > /dev/null 2> "$OUT/cap.err"
check cap-foreign-rc 1 $?
check cap-foreign "track-learn: $OUT/nc.trkcap:1: not a capture file (first line must be '# trk-capture 1')" \
    "$(cat "$OUT/cap.err")"
printf '%d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
