#!/bin/sh
# trackd's per-tag calibration (config `calibration:`, docs/learning.md "Fast calibration"):
# a walk over the test site whose readings are the map 16 dB low (a weak tag) plus +-1 dB
# of deterministic noise.
#  1. mode joint with a state directory: the offset is estimated (logged within 20 windows
#     near +16 dB), the mismatch warning names the cause, the state file is written;
#  2. restart: the offset is restored from the state and used from the first window;
#  3. a corrupt state file: --check-config refuses it naming file:line; a real start logs
#     the same, runs uncalibrated-but-estimating, does not crash, and replaces the file;
#  4. mode none: no correction, but the warning;
#  5. node-to-node: the four nodes beacon with their AP id as the tag address and hear each
#     other at the model's RSS, AP 12 reading 4 dB high: the fit finds +4 dB for AP 12 and
#     0 for the others, and those frames are not taken for tags.
#   run_calib.sh "<emulator>" TRACKD TRACK_SITE SITE.site OUTDIR
set -u
emu=$1 T=$2 S=$3 site=$4 out=$5
rm -rf "$out"
mkdir -p "$out/state"
fail=0 pass=0
check() { # name expected actual
    if [ "$2" = "$3" ]; then pass=$((pass + 1)); else
        fail=$((fail + 1)); printf 'FAIL %s\n  want: %s\n  got:  %s\n' "$1" "$2" "$3"; fi
}
near() { # value target tol -> ok or the value
    awk -v v="$1" -v t="$2" -v e="$3" 'BEGIN { d = v - t; if (d < 0) d = -d; print (v != "" && d <= e) ? "ok" : "[" v "]" }'
}
# shellcheck disable=SC2086
$emu "$S" export "$site" --rss "$out/base.csv" > /dev/null 2>&1
check export 0 $?
# Every cell in export order (row by row), 1 cell per second (72 s); readings = map - 16 dB + noise.
awk -F, 'BEGIN { for (i = 32; i < 127; i++) hx[sprintf("%c", i)] = sprintf("%02x", i); hx["\n"] = "0a" }
function hex(s,   r, i) { r = ""; for (i = 1; i <= length(s); i++) r = r hx[substr(s, i, 1)]; return r }
NR > 1 { k = $2 "," $3; if (!(k in seen)) { seen[k] = 1; cx[n] = $2; cy[n] = $3; n++ } v[k "," $5] = $6 }
END {
    t0 = 1700000000; s = 7
    print "# trk-capture 1"
    print "# command: tests/trackd/run_calib.sh (awk over track-site export --rss)"
    print "# notes: serpentine walk, readings = map - 16 dB + noise"
    print "# source: log adapter=csv"
    printf "%d.000000 log !open\n", t0
    printf "%d.000000 log %s\n", t0, hex("t,ap,tag,rssi\n")
    for (t = 0; t < n; t++)
        for (a = 11; a <= 14; a++) {
            key = cx[t] "," cy[t] "," a
            if (!(key in v)) continue
            s = (s * 1103515245 + 12345) % 2147483648
            line = sprintf("%d.%d,%d,0x1001,%.2f\n", t0 + t, 1 + a - 11, a, v[key] - 16 + (s / 2147483648 - 0.5) * 2)
            printf "%d.%06d log %s\n", t0 + t, 100000 + 10000 * (a - 11), hex(line)
        }
}' "$out/base.csv" > "$out/walk.trkcap"
cfg() { # name mode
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
calibration:
  mode: $2
  state_dir: $out/state
EOC
}
run() { # name
    # shellcheck disable=SC2086
    $emu "$T" -c "$out/$1.yaml" > "$out/$1.jsonl" 2> "$out/$1.log"
}
first_offset() { # log -> the first logged offset and its window count
    sed -n 's/.*calibration: tag 0x1001: offset \([-+][0-9.]*\) dB (+-[0-9.]* dB, \([0-9]*\) windows.*/\1 \2/p' "$1" | head -1
}

# 1. joint, empty state directory
cfg joint joint
run joint
check run1-rc 0 $?
set -- $(first_offset "$out/joint.log") "" ""
check run1-offset ok "$(near "$1" 16 1.5)"
check run1-within-20-windows ok "$(test -n "$2" && test "$2" -le 20 && echo ok)"
check run1-warning ok "$(grep -q 'warning: calibration: tag 0x1001: readings are [0-9.]* dB weaker than the radio map over the first 10 windows: the map.s reference level is too high' "$out/joint.log" && echo ok)"
check run1-positions ok "$(test "$(grep -c '"kind":"rt"' "$out/joint.jsonl")" -gt 60 && echo ok)"
check state-header "trk-tagcal 1" "$(head -1 "$out/state/tagcal.state")"
check state-tag ok "$(near "$(awk '$1 == "tag" && $2 == "0x1001" { print $3 }' "$out/state/tagcal.state")" 16 1.0)"
check check-config-ok 0 "$($emu "$T" -c "$out/joint.yaml" --check-config > /dev/null 2>&1; echo $?)"

# 2. restart: restored, and the very first window is corrected with it
cp "$out/state/tagcal.state" "$out/saved.state"
run joint
check run2-rc 0 $?
check run2-restored 1 "$(grep -c 'calibration: 1 tag offsets restored from' "$out/joint.log")"
check run2-no-warning 0 "$(grep -c 'warning: calibration: tag' "$out/joint.log")"
# Restarted, the first position is as good as the last ones of run 1 (the offset is known):
# its cost per update is far below the uncalibrated start's (mode none, run 4).
cp "$out/joint.jsonl" "$out/restored.jsonl"

# 2b. 64-bit tag addresses: two tags that differ only in the high half of their EUI-64 keep
# two offsets through a restart (the state file holds the full address, trka/tag.h's form).
{ sed -n '1,2p' "$out/saved.state"; grep '^tag 0x1001 ' "$out/saved.state"
  printf 'tag 0x00124b0000000007 6.00 0.50 100\ntag 0x00158d0000000007 -4.00 0.50 100\n'; } > "$out/state/tagcal.state"
run joint
check run2b-rc 0 $?
check run2b-restored 1 "$(grep -c 'calibration: 3 tag offsets restored from' "$out/joint.log")"
check run2b-high-a ok "$(near "$(awk '$1 == "tag" && $2 == "0x00124b0000000007" { print $3 }' "$out/state/tagcal.state")" 6 0.01)"
check run2b-high-b ok "$(near "$(awk '$1 == "tag" && $2 == "0x00158d0000000007" { print $3 }' "$out/state/tagcal.state")" -4 0.01)"
cp "$out/saved.state" "$out/state/tagcal.state"

# 3. corrupt state
printf 'trk-tagcal 1\nmap 0x%s\ntag 0x1001 sixteen 0.2 10\n' "$(sed -n 's/^map 0x//p' "$out/saved.state")" > "$out/state/tagcal.state"
msg=$($emu "$T" -c "$out/joint.yaml" --check-config 2>&1 > /dev/null)
check check-config-corrupt-rc ok "$($emu "$T" -c "$out/joint.yaml" --check-config > /dev/null 2>&1 && echo accepted || echo ok)"
check check-config-corrupt-msg ok "$(echo "$msg" | grep -q "state/tagcal.state:3: expected 'tag <id> <offset dB> <spread dB> <windows>'" && echo ok)"
run joint
check run3-rc 0 $?
check run3-refused 1 "$(grep -c "error: calibration: .*state/tagcal.state:3: expected .* starting uncalibrated" "$out/joint.log")"
set -- $(first_offset "$out/joint.log") "" ""
check run3-estimates-again ok "$(near "$1" 16 1.5)"
check run3-replaced ok "$(near "$(awk '$1 == "tag" { print $3 }' "$out/state/tagcal.state")" 16 1.0)"
printf 'garbage\n' > "$out/state/tagcal.state"
check check-config-garbage-msg ok "$($emu "$T" -c "$out/joint.yaml" --check-config 2>&1 | grep -q 'state/tagcal.state:1: not a trackd calibration state' && echo ok)"
printf 'trk-tagcal 1\nmap 0x00000001\n' > "$out/state/tagcal.state"
check check-config-other-map ok "$($emu "$T" -c "$out/joint.yaml" --check-config 2>&1 | grep -q 'state/tagcal.state:2: estimated against another radio map' && echo ok)"
rm -f "$out/state/tagcal.state"

# 4. mode none: warned, not corrected, nothing saved
cfg none none
run none
check run4-rc 0 $?
check run4-warning ok "$(grep -q 'readings are [0-9.]* dB weaker .*no correction is applied (calibration.mode: joint corrects it on line)' "$out/none.log" && echo ok)"
check run4-no-offset-log 0 "$(grep -c 'calibration: tag 0x1001: offset' "$out/none.log")"
check run4-no-state no "$(test -e "$out/state/tagcal.state" && echo yes || echo no)"
# The calibrated runs explain the readings better: mean cost per update of the RT output.
cost() { sed -n 's/.*"kind":"rt".*"cost":\([0-9.eE+-]*\).*/\1/p' "$1" | awk '{ s += $1; n++ } END { if (n) printf "%.3f", s / n }'; }
check cost-calibrated-lower ok "$(awk -v a="$(cost "$out/restored.jsonl")" -v b="$(cost "$out/none.jsonl")" 'BEGIN { print (a != "" && b != "" && a < b) ? "ok" : a " vs " b }')"
# 5. node-to-node
nodes="11:1.5:1.5 12:4.5:4.5 13:7.5:1.5 14:10.5:4.5"
: > "$out/n2n.rows"
for rx in $nodes; do
    r=${rx%%:*}
    for tx in $nodes; do
        t=${tx%%:*}
        [ "$r" = "$t" ] && continue
        xy=${tx#*:}
        # shellcheck disable=SC2086
        m=$($emu "$S" rss "$site" --ap "$r" "${xy%%:*}" "${xy#*:}" 2.5)
        echo "$r $t $m" >> "$out/n2n.rows"
    done
done
check n2n-model-rows 12 "$(wc -l < "$out/n2n.rows" | tr -d ' ')"
awk 'BEGIN { for (i = 32; i < 127; i++) hx[sprintf("%c", i)] = sprintf("%02x", i); hx["\n"] = "0a" }
function hex(s,   r, i) { r = ""; for (i = 1; i <= length(s); i++) r = r hx[substr(s, i, 1)]; return r }
{ r[NR] = $1; t[NR] = $2; m[NR] = $3 + ($1 == 12 ? 4 : 0); n = NR }
END {
    t0 = 1700000000
    print "# trk-capture 1"
    print "# command: tests/trackd/run_calib.sh (node-to-node)"
    print "# source: log adapter=csv"
    printf "%d.000000 log !open\n", t0
    printf "%d.000000 log %s\n", t0, hex("t,ap,tag,rssi\n")
    for (s = 0; s < 30; s++)
        for (k = 1; k <= n; k++)
            printf "%d.%06d log %s\n", t0 + s, 1000 * k, hex(sprintf("%d.%03d,%d,0x%04x,%.2f\n", t0 + s, k, r[k], t[k], m[k]))
}' "$out/n2n.rows" > "$out/n2n.trkcap"
sed -e "s|$out/walk.trkcap|$out/n2n.trkcap|" -e 's/^  level: info/  level: debug/' "$out/joint.yaml" > "$out/n2n.yaml"
printf '  node_reports: true\n  node_fit_every: 10\n' >> "$out/n2n.yaml"
rm -f "$out/state/tagcal.state"
run n2n
check run5-rc 0 $?
check run5-fitted ok "$(grep -q 'node-to-node: map corrected for 4 of 4 APs and [0-9]* (room, AP) pairs seen through the nodes in them, from [0-9]* readings' "$out/n2n.log" && echo ok)"
check run5-ap12 ok "$(near "$(sed -n 's/.*node-to-node: AP 12: \([-+][0-9.]*\) dB.*/\1/p' "$out/n2n.log" | tail -1)" 4 0.2)"
check run5-ap11 ok "$(near "$(sed -n 's/.*node-to-node: AP 11: \([-+][0-9.]*\) dB.*/\1/p' "$out/n2n.log" | tail -1)" 0 0.2)"
check run5-no-tags 0 "$(grep -c '"class":"POSITION"' "$out/n2n.jsonl")"
check run5-not-unknown 0 "$(grep -c 'frames of tags no entity wears' "$out/n2n.log")"
# 5b. node-to-node together with learning: the correction becomes the learner's base (the
# live map is the corrected base plus the learned offsets), so a later switch keeps it.
sed 's|^calibration:|learning: {enable: true, mode: blocking, every: 5}\ncalibration:|' "$out/n2n.yaml" > "$out/n2nlearn.yaml"
rm -f "$out/state/tagcal.state" "$out/state/learned.site"
run n2nlearn
check run5b-rc 0 $?
check run5b-fitted ok "$(grep -q 'node-to-node: map corrected for 4 of 4 APs' "$out/n2nlearn.log" && echo ok)"
check run5b-rebased ok "$(grep -q "learning: the node-to-node correction is the learner's base now (map [0-9]*" "$out/n2nlearn.log" && echo ok)"
echo "run_calib: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
