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
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
