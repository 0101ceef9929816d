#!/bin/sh
# trackd on two floors: examples/two-floor compiled by track-site, and the stairs walk of
# tests/trackd/floors (trk-sim: along the ground-floor corridor, up the stairs, along the
# first-floor corridor; 10 nodes per floor) replayed with trackd's defaults. The output must
# equal stairs.trkcap.chk (regenerate with scripts/regen-expected.sh, saying why); the
# smoothed path must be on floor 0 and then on floor 1 (one change, through the stairs), and
# every position on the floor of the ground truth at its time.
#   run_floors.sh "<emulator>" TRACKD TRACK_SITE REPO OUTDIR
set -u
emu=$1 T=$2 S=$3 repo=$4 out=$5
mkdir -p "$out"
fail=0 pass=0
check() { # name expected actual
    if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); printf 'FAIL %s\n  want: %s\n  got:  %s\n' "$1" "$2" "$3"; fi
}
dir=$repo/tests/trackd/floors
site=$out/two_floor.site
# shellcheck disable=SC2086
$emu "$S" compile "$repo/examples/two-floor/two_floor.json" -o "$site" > "$out/compile.log" 2>&1
check compile 0 $?
check connectors 2 "$($emu "$S" info "$site" 2>/dev/null | grep -c '^connector ')"
# shellcheck disable=SC2086
(cd "$dir" && $emu "$T" -c stairs.yaml --site "$site" > "$out/stairs.out" 2> "$out/stairs.err")
check rc 0 $?
if diff -u "$dir/stairs.trkcap.chk" "$out/stairs.out" > "$out/stairs.diff"; then
    pass=$((pass + 1))
else
    fail=$((fail + 1)); echo "FAIL stairs.trkcap.chk differs:"; head -40 "$out/stairs.diff"
fi
floors() { grep "\"kind\":\"$1\"" "$out/stairs.out" | sed 's/.*"floor":\([0-9]*\).*/\1/' | uniq | tr '\n' ' '; }
check smoothed-floors "0 1 " "$(floors smoothed)"
check rt-floors "0 1 " "$(floors rt)"
# Each position's floor against the truth row nearest in time (10 rows per second).
wrong=$(awk -F, 'FNR == NR { if (FNR > 1) { k = sprintf("%.1f", $1); f[k] = $5 } next }
    /"class":"POSITION"/ {
        t = $0; sub(/.*"t":/, "", t); sub(/,.*/, "", t)
        fl = $0; sub(/.*"floor":/, "", fl); sub(/,.*/, "", fl)
        k = sprintf("%.1f", t); n++
        if (!(k in f) || f[k] != fl) w++
    }
    END { printf "%d of %d", w + 0, n }' "$dir/stairs.truth.csv" "$out/stairs.out")
check floor-right "0 of 90" "$wrong"
printf 'run_floors: %d passed, %d failed\n' "$pass" "$fail"
[ "$fail" -eq 0 ]
