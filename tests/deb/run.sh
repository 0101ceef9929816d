#!/usr/bin/env bash
# deb_package: build the Debian packages (scripts/deb.sh, CPack) for this build's target,
# check their control fields, unpack them into a scratch root (dpkg -x) and run the
# installed trackd --check-config on the installed /etc/trackd/trackd.yaml (under qemu in
# a cross build); with the live map switched on, the page must be found next to the
# installed program. lintian runs when it is installed; its findings are printed.
#   run.sh <source dir> <work dir> <native|aarch64|armhf> <deb arch> [emulator...]
set -euo pipefail
src=$1 work=$2 arch=$3 debarch=$4; shift 4
emu=("$@")
rm -rf "$work"; mkdir -p "$work"
DEB_BUILD_DIR="$work/build" bash "$src/scripts/deb.sh" "$arch" >"$work/deb.log" 2>&1 ||
  { cat "$work/deb.log"; echo "deb_package: scripts/deb.sh $arch failed"; exit 1; }
fail() { echo "deb_package: $*"; exit 1; }
shopt -s nullglob
debs=("$work"/build/*.deb)
[ ${#debs[@]} -eq 3 ] || fail "expected 3 packages, got: ${debs[*]}"
root=$work/root
for d in "${debs[@]}"; do
  a=$(dpkg-deb -f "$d" Architecture)
  [ "$a" = "$debarch" ] || fail "$d: Architecture $a, expected $debarch"
  dpkg-deb -x "$d" "$root"
  echo "$(basename "$d"): $(dpkg-deb -f "$d" Package Version Architecture Depends | tr '\n' ' ')"
done
deb=$(ls "$work"/build/trackd_*.deb)
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/trackd/trackd.yaml "$work/control/conffiles" || fail "/etc/trackd/trackd.yaml is not a conffile"
for s in postinst prerm postrm; do [ -x "$work/control/$s" ] || fail "no $s maintainer script"; done
grep -q 'adduser --system' "$work/control/postinst" || fail "postinst does not create the trackd user"
grep -q 'deb-systemd-helper enable trackd.service' "$work/control/postinst" || fail "postinst does not enable the unit"
for f in usr/sbin/trackd usr/bin/track-site usr/bin/track-decode usr/bin/track-learn usr/bin/track-pcap \
         usr/lib/systemd/system/trackd.service usr/share/man/man8/trackd.8.gz etc/trackd/trackd.yaml \
         usr/share/trackd/www/index.html usr/share/trackd/www/app.js usr/share/trackd/www/style.css \
         usr/include/trk/tracker.h; do
  [ -e "$root/$f" ] || fail "$f missing from the packages"
done
grep -q '^ExecStart=/usr/sbin/trackd -c /etc/trackd/trackd.yaml' "$root/usr/lib/systemd/system/trackd.service" ||
  fail "the unit does not start /usr/sbin/trackd"
libdir=$(dirname "$(ls "$root"/usr/lib/*/libtrack.so.0)")
run() { LD_LIBRARY_PATH="$libdir" "${emu[@]}" "$root/usr/sbin/trackd" "$@"; }
run --check-config -c "$root/etc/trackd/trackd.yaml"
sed 's/^  enable: false/  enable: true/' "$root/etc/trackd/trackd.yaml" >"$work/web.yaml"
grep -q '^  enable: true' "$work/web.yaml" || fail "the packaged config has no web.enable to switch on"
run --check-config -c "$work/web.yaml" 2>"$work/web.log" || { cat "$work/web.log"; fail "check with web.enable failed"; }
grep -q "web: page files from $root/usr/sbin/../share/trackd/www" "$work/web.log" ||
  { cat "$work/web.log"; fail "the installed trackd did not find the installed page next to itself"; }
if command -v lintian >/dev/null; then
  echo "== lintian (findings are printed, not fatal)"
  lintian --tag-display-limit 0 "${debs[@]}" 2>&1 || true
else
  echo "== lintian not installed: skipped"
fi
echo "deb_package: $debarch packages built, unpacked and the installed trackd checked its installed config"
