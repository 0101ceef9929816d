#!/bin/sh
# One config file per error class under tests/trackd/configs/: each bad file's first line is
# "# expect: <text>", and `trackd --check-config` must exit 1 with <text> in its message
# (which names file:line: key). good.yaml ("# expect-ok") must pass.
#   run_config_errors.sh "<emulator>" TRACKD SITE.site TESTDIR
emu=$1 trackd=$2 site=$3 dir=$4
fail=0 n=0
for f in "$dir"/configs/*.yaml; do
  n=$((n + 1))
  name=$(basename "$f")
  first=$(head -n 1 "$f")
  if [ "$first" = "# expect-ok" ]; then
    # shellcheck disable=SC2086
    if out=$($emu "$trackd" --check-config -c "$f" --site "$site" 2>&1); then
      echo "ok   $name: accepted"
    else
      echo "FAIL $name: rejected: $out"; fail=1
    fi
    continue
  fi
  want=${first#\# expect: }
  # shellcheck disable=SC2086
  out=$($emu "$trackd" --check-config -c "$f" 2>&1); rc=$?
  if [ $rc != 1 ]; then
    echo "FAIL $name: exit status $rc, expected 1; output: $out"; fail=1
  elif ! printf '%s' "$out" | grep -qF -- "$want"; then
    echo "FAIL $name: expected \"$want\" in: $out"; fail=1
  else
    echo "ok   $name: $out"
  fi
done
# The shipped example must stay valid (its site path is for a real gateway: override it).
# shellcheck disable=SC2086
if out=$($emu "$trackd" --check-config -c "$dir/../../examples/trackd.yaml" --site "$site" 2>&1); then
  echo "ok   examples/trackd.yaml: accepted"
else
  echo "FAIL examples/trackd.yaml: rejected: $out"; fail=1
fi
# shellcheck disable=SC2086
out=$($emu "$trackd" --check-config -c "$dir/configs/no-such-file.yaml" 2>&1); rc=$?
if [ $rc = 1 ] && printf '%s' "$out" | grep -q "no-such-file.yaml: cannot open"; then
  echo "ok   missing file: $out"
else
  echo "FAIL missing file: status $rc: $out"; fail=1
fi
# Informational options and usage errors.
# shellcheck disable=SC2086
$emu "$trackd" --version | grep -Eq '^trackd [0-9]+\.[0-9]+\.[0-9]+$' || { echo "FAIL --version"; fail=1; }
# shellcheck disable=SC2086
$emu "$trackd" --help | grep -q -- '--check-config' || { echo "FAIL --help"; fail=1; }
# shellcheck disable=SC2086
$emu "$trackd" --help | grep -q -- '--pcap FILE' || { echo "FAIL --help does not list --pcap"; fail=1; }
# shellcheck disable=SC2086
[ "$($emu "$trackd" --list-adapters | grep -cE '^(nrf|sensniff|ti|xbee|xbee2|node|candump|csv) ')" = 8 ] || { echo "FAIL --list-adapters"; fail=1; }
# shellcheck disable=SC2086
$emu "$trackd" --list-ports >/dev/null 2>&1 || { echo "FAIL --list-ports exit status"; fail=1; }
# shellcheck disable=SC2086
$emu "$trackd" --no-such-option >/dev/null 2>&1; rc=$?
[ $rc = 2 ] || { echo "FAIL unknown option: status $rc, expected 2"; fail=1; }
# shellcheck disable=SC2086
$emu "$trackd" --speed slow >/dev/null 2>&1; rc=$?
[ $rc = 2 ] || { echo "FAIL bad --speed: status $rc, expected 2"; fail=1; }
[ $fail = 0 ] && echo "ok   --version, --help, --list-adapters, --list-ports, usage errors"
[ $n -gt 1 ] || { echo "FAIL: no config files"; exit 1; }
exit $fail
