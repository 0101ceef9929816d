#!/bin/sh
# track-site end to end: compile the tiny site, info, export, and the messages for a
# corrupted, truncated and foreign file. Usage: cli_test.sh TRACK_SITE EXAMPLES DATA OUTDIR
set -u
TS=$1 EX=$2 DATA=$3 OUT=$4
mkdir -p "$OUT"
# In a cross build the binary runs under qemu-user: TRK_TEST_EMULATOR is set by ctest.
T() { ${TRK_TEST_EMULATOR:-} "$TS" "$@"; }
fail=0 pass=0
check() { # name expected actual
    if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); printf 'FAIL %s\n  want: %s\n  got:  %s\n' "$1" "$2" "$3"; fi
}
T compile "$EX/tiny/tiny.json" -o "$OUT/tiny.site" > "$OUT/compile.txt" 2>&1
check compile-rc 0 $?
check compile-cells "cells        58 (cell 1.00 m)" "$(grep '^cells' "$OUT/compile.txt")"
T info "$OUT/tiny.site" > "$OUT/info.txt" 2>&1
check info-rc 0 $?
check info-aps "aps          3" "$(grep '^aps' "$OUT/info.txt")"
check info-radio ok "$(grep -q '^radio        tx 0.00 dBm, pl0 40.05 dB at 1.00 m, gamma 2.00: reference level -40.05 dBm' "$OUT/info.txt" && echo ok)"
check info-ap11 "ap 11        (2.50, 1.00, 2.50) floor 0: ref -40.05 dBm, gamma 2.00, offset +0.00 dB, reads -40.05 dBm at 1 m" \
    "$(grep '^ap 11 ' "$OUT/info.txt")"
T export "$OUT/tiny.site" --cells "$OUT/cells.csv" --rss "$OUT/rss.csv" --ap 12
check export-rc 0 $?
check export-cells 59 "$(wc -l < "$OUT/cells.csv" | tr -d ' ')"
check export-rss 59 "$(wc -l < "$OUT/rss.csv" | tr -d ' ')"
# 0.5 m grid from the command line
T compile "$EX/tiny/tiny.json" -o "$OUT/tiny05.site" --cell 0.5 > "$OUT/c05.txt" 2>&1
check cell05 "cells        232 (cell 0.50 m)" "$(grep '^cells' "$OUT/c05.txt")"
# corrupted: flip one payload byte
cp "$OUT/tiny.site" "$OUT/bad.site"
printf 'Z' | dd of="$OUT/bad.site" bs=1 seek=600 conv=notrunc 2>/dev/null
check corrupt "track-site: $OUT/bad.site: checksum mismatch (file corrupted)" \
    "$(T info "$OUT/bad.site" 2>&1)"
head -c 100 "$OUT/tiny.site" > "$OUT/short.site"
check truncated "track-site: $OUT/short.site: truncated (100 bytes)" "$(T info "$OUT/short.site" 2>&1)"
check foreign "track-site: $EX/tiny/tiny.json: not a valid compiled site file (bad magic or inconsistent sections)" \
    "$(T info "$EX/tiny/tiny.json" 2>&1)"
check badjson "track-site: $DATA/bad_material.json:9: key 'walls[3].material': unknown material 'brik'" \
    "$(T compile "$DATA/bad_material.json" -o "$OUT/x.site" 2>&1)"
# Usage errors exit 2 with the usage on stderr; -h prints it on stdout and exits 0.
for args in "compile $EX/tiny/tiny.json" "compile $EX/tiny/tiny.json -o $OUT/x.site --bogus" \
            "info" "info $OUT/tiny.site extra" "export $OUT/tiny.site" "rss $OUT/tiny.site" \
            "bogus" ""; do
    # shellcheck disable=SC2086
    T $args > "$OUT/u.out" 2> "$OUT/u.err"
    check "usage-rc '$args'" 2 $?
    check "usage-text '$args'" usage: "$(head -n 1 "$OUT/u.err")"
done
T -h > "$OUT/h.out" 2>&1
check help-rc 0 $?
check help-text usage: "$(head -n 1 "$OUT/h.out")"
check model-unknown "track-site: unknown model 'nonsense'" \
    "$(T compile "$EX/tiny/tiny.json" -o "$OUT/x.site" --model nonsense 2>&1)"
check model-survey "track-site: $EX/tiny/tiny.json: model 'survey' needs a 'survey' section" \
    "$(T compile "$EX/tiny/tiny.json" -o "$OUT/x.site" --model survey 2>&1)"
check unwritable "track-site: $OUT/no/dir/x.site: cannot write: No such file or directory" \
    "$(T compile "$EX/tiny/tiny.json" -o "$OUT/no/dir/x.site" 2>&1)"
check missing "track-site: $OUT/nope.site: cannot open: No such file or directory" \
    "$(T info "$OUT/nope.site" 2>&1)"
cp "$OUT/tiny.site" "$OUT/v2.site"
printf '\002' | dd of="$OUT/v2.site" bs=1 seek=8 conv=notrunc 2>/dev/null
check version "track-site: $OUT/v2.site: unsupported site file version 2.0 (this build reads 1.x)" \
    "$(T info "$OUT/v2.site" 2>&1)"
# export to stdout, one AP; bad AP ids and unwritable outputs
check export-stdout "0,0.500,0.500,0,12,-65.95" "$(T export "$OUT/tiny.site" --rss - --ap 12 | sed -n 2p)"
check export-cells-stdout "0,0.500,0.500,0,0,west,6," "$(T export "$OUT/tiny.site" --cells - | sed -n 2p)"
check export-ap "track-site: unknown AP id '99'" "$(T export "$OUT/tiny.site" --cells "$OUT/c.csv" --ap 99 2>&1)"
check export-unwritable "track-site: $OUT/no/c.csv: No such file or directory" \
    "$(T export "$OUT/tiny.site" --cells "$OUT/no/c.csv" 2>&1)"
check export-rss-unwritable "track-site: $OUT/no/r.csv: No such file or directory" \
    "$(T export "$OUT/tiny.site" --rss "$OUT/no/r.csv" 2>&1)"
# rss: the model at a point (AP 11 at (2.5, 1, 2.5); 1.80 m and 2.50 m away: 40.05 + 20 log10 d)
check rss-point "-45.17" "$(T rss "$OUT/tiny.site" --ap 11 1 1)"
check rss-point-z "-48.01" "$(T rss "$OUT/tiny.site" --ap 11 1 1 0.5)"
check rss-ap "track-site: unknown AP id '99'" "$(T rss "$OUT/tiny.site" --ap 99 1 1 2>&1)"
# a survey-model site: info shows each AP's fit
T compile "$DATA/survey_site.json" -o "$OUT/survey.site" > /dev/null 2>&1
check survey-compile-rc 0 $?
check survey-fit ok "$(T info "$OUT/survey.site" | grep -q '^ap 1 .*; survey fit over 60 points, rmse' && echo ok)"
# Two floors joined by stairs: info names the slab and the connector, export selects a floor
# (by index or name) and names the connector of each transit cell; a connector end off the
# walkable cells and an unknown floor are errors.
cat > "$OUT/two.json" <<'EOJ'
{"format": "trk-site", "version": 1,
 "floors": [{"name": "g"}, {"name": "up", "slab": 12.5}],
 "rooms": [{"name": "a", "polygon": [[0,0],[4,0],[4,3],[0,3]]},
           {"name": "b", "floor": "up", "polygon": [[0,0],[4,0],[4,3],[0,3]]}],
 "aps": [{"id": 1, "x": 1, "y": 1}, {"id": 2, "x": 3, "y": 2, "floor": 1}],
 "connectors": [{"name": "st", "from": {"floor": 0, "at": [0.5, 0.5]}, "to": {"floor": "up", "at": [3.5, 2.5]}}]}
EOJ
T compile "$OUT/two.json" -o "$OUT/two.site" > "$OUT/two.txt" 2>&1
check two-compile-rc 0 $?
check two-slab "floor 1      'up' z 3.50 m, grid 4 x 3 at (0.00, 0.00): 12 cells, 1 rooms, 1 APs, slab below 12.5 dB" \
    "$(T info "$OUT/two.site" | grep '^floor 1')"
check two-connector "connector    st (stairs): 'g' (0.50, 0.50) cell 0 -> 'up' (3.50, 2.50) cell 23, 11.8 s = 12 updates (11 transit cells)" \
    "$(T info "$OUT/two.site" | grep '^connector')"
check two-floor-name "12,0.500,0.500,1,1,b,6," "$(T export "$OUT/two.site" --cells - --floor up | sed -n 2p)"
check two-transit 11 "$(T export "$OUT/two.site" --cells - | grep -c ',st$')"
check two-rss-floor "12,0.500,0.500,1,2,-49.83" "$(T export "$OUT/two.site" --rss - --floor 1 --ap 2 | sed -n 2p)"
check two-floor-unknown "track-site: --floor attic: no such floor (0..1 or a floor name)" \
    "$(T export "$OUT/two.site" --cells - --floor attic 2>&1)"
sed 's/"at": \[3.5, 2.5\]/"at": [9.5, 9.5]/' "$OUT/two.json" > "$OUT/offgrid.json"
check two-bad-connector "track-site: $OUT/offgrid.json: connector 'st': an end is not on a walkable cell of its floor" \
    "$(T compile "$OUT/offgrid.json" -o "$OUT/offgrid.site" 2>&1)"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
