#!/bin/sh
# Recording round trip: replaying a capture with --record writes a new capture; replaying
# that recording must give exactly the same output.
#   run_record.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trkd-rec.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
for name in multi garbage; do
  # shellcheck disable=SC2086
  $emu "$trackd" -c "$dir/replay.yaml" --site "$site" --replay "$dir/captures/$name.trkcap" \
      --record "$tmp/$name.rec.trkcap" >"$tmp/a.out" 2>"$tmp/a.err" || { echo "FAIL: first run"; cat "$tmp/a.err"; exit 1; }
  head -n 1 "$tmp/$name.rec.trkcap" | grep -q '^# trk-capture 1$' || { echo "FAIL: $name: recording has no capture header"; exit 1; }
  [ "$(grep -c '^# source: ' "$tmp/$name.rec.trkcap")" = 4 ] || { echo "FAIL: $name: recording does not list 4 sources"; exit 1; }
  # The header says when it was really made (not the virtual clock's 1970) and how.
  created=$(sed -n 's/^# created: //p' "$tmp/$name.rec.trkcap")
  case $created in
    1970-*|"") echo "FAIL: $name: recording created '$created'"; exit 1 ;;
    20[0-9][0-9]-[01][0-9]-[0-3][0-9]T[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z) ;;
    *) echo "FAIL: $name: created '$created' is not an ISO 8601 UTC time"; exit 1 ;;
  esac
  cmdline=$(sed -n 's/^# command: //p' "$tmp/$name.rec.trkcap")
  for want in " -c $dir/replay.yaml" " --replay $dir/captures/$name.trkcap" " --record $tmp/$name.rec.trkcap"; do
    case $cmdline in
      *"$want"*) ;;
      *) echo "FAIL: $name: command line '$cmdline' lacks '$want'"; exit 1 ;;
    esac
  done
  grep -q "^# notes: .*replaying $dir/captures/$name.trkcap (created " "$tmp/$name.rec.trkcap" ||
    { echo "FAIL: $name: notes do not name the replayed capture"; exit 1; }
  # shellcheck disable=SC2086
  $emu "$trackd" -c "$dir/replay.yaml" --site "$site" --replay "$tmp/$name.rec.trkcap" >"$tmp/b.out" 2>"$tmp/b.err" ||
    { echo "FAIL: $name: replaying the recording failed"; cat "$tmp/b.err"; exit 1; }
  if ! cmp -s "$tmp/a.out" "$tmp/b.out"; then
    echo "FAIL: $name: replaying the recording gives another output"; diff "$tmp/a.out" "$tmp/b.out" | head -n 20; exit 1
  fi
  [ -s "$tmp/a.out" ] || { echo "FAIL: $name: no output at all"; exit 1; }
  echo "ok   $name: $(wc -l <"$tmp/a.out") lines, recording $(wc -l <"$tmp/$name.rec.trkcap") lines"
done
