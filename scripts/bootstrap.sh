#!/usr/bin/env bash
# Installs everything the build, the demo and the tests need on Debian 12 (bookworm)
# (chromium: the live map's browser test; lintian: the .deb check of tests/deb),
# then creates the Python venv for tools/ from tools/pyproject.toml.
#
#   scripts/bootstrap.sh            native build + tests + cross/ARM toolchains + venv
#   scripts/bootstrap.sh --native   skip the ARM cross toolchains (faster; `make demo` uses this)
#
# As root it runs apt-get itself; otherwise it prints the exact apt-get line and stops.
# It is idempotent and quiet when nothing is missing, so every Makefile target calls it.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
want_cross=1
[ "${1:-}" = "--native" ] && want_cross=0

native_pkgs=(build-essential cmake ninja-build pkg-config
  libserialport-dev libcmocka-dev libmosquitto-dev mosquitto mosquitto-clients
  libyaml-dev libcjson-dev libmicrohttpd-dev socat valgrind clang clang-format libfuzzer-14-dev libclang-rt-14-dev
  tshark python3-venv gcovr chromium lintian)
cross_arches=(arm64 armhf)
cross_pkgs=(gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf qemu-user
  gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi)
for a in "${cross_arches[@]}"; do
  for p in libc6-dev libcmocka-dev libserialport-dev libmosquitto-dev libyaml-dev libcjson-dev libmicrohttpd-dev; do
    cross_pkgs+=("$p:$a")
  done
done

missing() {  # prints the packages of "$@" that are not installed
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed' || printf '%s\n' "$p"
  done
}

pkgs=("${native_pkgs[@]}")
[ $want_cross = 1 ] && pkgs+=("${cross_pkgs[@]}")
mapfile -t todo < <(missing "${pkgs[@]}")

if [ ${#todo[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "bootstrap: missing Debian packages; run as root:" >&2
    [ $want_cross = 1 ] && echo "  dpkg --add-architecture arm64 && dpkg --add-architecture armhf" >&2
    echo "  apt-get update && apt-get install -y ${todo[*]}" >&2
    exit 1
  fi
  echo "bootstrap: installing ${#todo[@]} Debian packages: ${todo[*]}"
  if [ $want_cross = 1 ]; then
    for a in "${cross_arches[@]}"; do
      dpkg --print-foreign-architectures | grep -qx "$a" || dpkg --add-architecture "$a"
    done
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null
  apt-get install -y -q --no-install-recommends "${todo[@]}" >/tmp/trk-bootstrap-apt.log 2>&1 ||
    { tail -n 30 /tmp/trk-bootstrap-apt.log >&2; echo "bootstrap: apt-get install failed (log: /tmp/trk-bootstrap-apt.log)" >&2; exit 1; }
fi

# Python venv for tools/: dependencies come from tools/pyproject.toml ([project] + [test] extra).
venv="$here/.venv"
stamp="$venv/.trk-stamp"
if [ -f "$here/tools/pyproject.toml" ]; then
  if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
  fi
  if [ ! -f "$stamp" ] || [ "$here/tools/pyproject.toml" -nt "$stamp" ]; then
    echo "bootstrap: installing tools/ into $venv"
    "$venv/bin/python" -m pip install -q --upgrade pip >/dev/null
    "$venv/bin/python" -m pip install -q -e "$here/tools[test]"
    touch "$stamp"
  fi
fi
