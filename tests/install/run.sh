#!/usr/bin/env bash
# install_consumer: cmake --install into a DESTDIR, then link a consumer three ways.
set -euo pipefail
bin=$1 src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
stage=$work/stage prefix=/usr/local

DESTDIR=$stage cmake --install "$bin" --prefix "$prefix" >"$work/install.log"
root=$stage$prefix
for f in include/trk/status.h include/trka/frame.h lib/libtrack.a lib/libtrka.a \
         lib/pkgconfig/libtrack.pc lib/pkgconfig/libtrka.pc lib/cmake/libtrack/libtrackConfig.cmake \
         sbin/trackd bin/track-site bin/track-decode lib/systemd/system/trackd.service \
         share/man/man8/trackd.8.gz share/doc/trackd/examples/trackd.yaml \
         share/trackd/www/index.html share/trackd/www/app.js etc/trackd/trackd.yaml; do
  [ -e "$root/$f" ] || { echo "install_consumer: missing $root/$f after cmake --install"; exit 1; }
done
ls "$root"/lib/libtrack.so.* >/dev/null || { echo "install_consumer: no shared libtrack installed"; exit 1; }

# 1. find_package() against the staged prefix
cmake -S "$src/examples/consumer" -B "$work/pkg" -G Ninja -DTRK_CONSUME=package \
  -DCMAKE_PREFIX_PATH="$root" >/dev/null
cmake --build "$work/pkg" >/dev/null
"$work/pkg/trk_consumer"

# 2. pkg-config (prefix rewritten to the staging root)
pc() { PKG_CONFIG_PATH="$root/lib/pkgconfig" pkg-config "$@" libtrack; }  # no prefix override: the .pc is relocatable
cc -std=c99 "$src/examples/consumer/main.c" -o "$work/pc" $(pc --cflags) $(pc --libs)
LD_LIBRARY_PATH="$root/lib" "$work/pc"

# 3. add_subdirectory() of the source tree
cmake -S "$src/examples/consumer" -B "$work/sub" -G Ninja -DTRK_CONSUME=subdir \
  -DTRK_SOURCE_DIR="$src" >/dev/null
cmake --build "$work/sub" >/dev/null
"$work/sub/trk_consumer"
echo "install_consumer: find_package, pkg-config and add_subdirectory consumers all built and ran"
