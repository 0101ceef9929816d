#!/usr/bin/env bash
# `make deb`: Debian packages with CPack (cmake/TrkPackage.cmake): trackd, libtrack0,
# libtrack-dev, for the build machine and, with the toolchain files of cmake/, arm64 / armhf.
#   scripts/deb.sh                  native packages in build-deb/
#   scripts/deb.sh aarch64 armhf    cross-built packages in build-deb-aarch64/, build-deb-armhf/
#   scripts/deb.sh native aarch64   both
# Each build is configured for prefix /usr without tests and benchmarks (packaging only).
# The packages land in the build directory; their control fields are printed.
# DEB_BUILD_DIR=dir (one architecture only) builds there instead (the ctest deb_package).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
jobs=$(nproc 2>/dev/null || echo 2)
[ $# -eq 0 ] && set -- native
[ -n "${DEB_BUILD_DIR:-}" ] && [ $# -gt 1 ] && { echo "deb.sh: DEB_BUILD_DIR takes one architecture" >&2; exit 2; }
# The Maintainer field: TRK_DEB_MAINTAINER, else Debian's DEBFULLNAME / DEBEMAIL (as dch reads
# them), else the git identity of this checkout; only without any of them the CMake default.
maint=${TRK_DEB_MAINTAINER:-}
if [ -z "$maint" ] && [ -n "${DEBEMAIL:-}" ]; then
  maint="${DEBFULLNAME:-$(git config user.name 2>/dev/null || echo trackd)} <$DEBEMAIL>"
fi
if [ -z "$maint" ] && git config user.email >/dev/null 2>&1; then
  maint="$(git config user.name 2>/dev/null || echo trackd) <$(git config user.email)>"
fi
maint_opt=()
if [ -n "$maint" ]; then
  maint_opt=(-DTRK_DEB_MAINTAINER="$maint")
else
  echo "deb.sh: warning: no maintainer (set TRK_DEB_MAINTAINER, or DEBFULLNAME and DEBEMAIL);" \
       "the packages name cmake/TrkPackage.cmake's default" >&2
fi
for arch in "$@"; do
  case $arch in
    native) dir=${DEB_BUILD_DIR:-build-deb}; tc=() ;;
    aarch64|armhf) dir=${DEB_BUILD_DIR:-build-deb-$arch}; tc=(-DCMAKE_TOOLCHAIN_FILE="$here/cmake/toolchain-$arch.cmake") ;;
    *) echo "deb.sh: unknown architecture '$arch' (native, aarch64, armhf)" >&2; exit 2 ;;
  esac
  echo "== $arch: configure and build $dir"
  mkdir -p "$dir"
  cmake -S . -B "$dir" -G Ninja "${tc[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX=/usr \
    -DTRK_BUILD_TESTS=OFF -DTRK_BUILD_BENCH=OFF "${maint_opt[@]}" >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; exit 1; }
  cmake --build "$dir" -j"$jobs" | grep -vE '^\[[0-9]+/[0-9]+\] ' || true
  [ "${PIPESTATUS[0]}" -eq 0 ] || exit 1
  (cd "$dir" && rm -f ./*.deb && cpack -G DEB >cpack.log 2>&1) || { cat "$dir/cpack.log"; exit 1; }
  for deb in "$dir"/*.deb; do
    printf '%s: %s\n' "$deb" "$(dpkg-deb -f "$deb" Package Version Architecture Maintainer | tr '\n' ' ')"
  done
done
