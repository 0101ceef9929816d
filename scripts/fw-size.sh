#!/usr/bin/env bash
# Prints the Cortex-M4 footprint (text/data/bss) of every static library of a bare-metal build,
# then the tracker-only firmware (examples/cortex-m4: site loader + tracker linked with
# --gc-sections, libm/libgcc included): what a board pays for tracking alone.
set -euo pipefail
dir=${1:-build-cortex-m4}
found=0
for lib in "$dir"/libtrack/libtrack.a "$dir"/firmware-adapters/libtrka.a; do
  [ -f "$lib" ] || continue
  found=1
  arm-none-eabi-size -t "$lib" | awk -v name="$(basename "$lib")" '
    /\(TOTALS\)/ { printf "cortex-m4 %-12s text=%d data=%d bss=%d bytes (arm-none-eabi-gcc -Os -mcpu=cortex-m4)\n", name, $1, $2, $3 }'
done
[ $found = 1 ] || { echo "fw-size: no static libraries in $dir" >&2; exit 1; }
fw="$dir/examples/cortex-m4/trk_tracker_fw.elf"
if [ -f "$fw" ]; then
  arm-none-eabi-size "$fw" | awk 'NR == 2 { printf "cortex-m4 tracker-only text=%d data=%d bss=%d bytes (site loader + tracker linked with --gc-sections, libm and libgcc included; budget 32768)\n", $1, $2, $3 }'
else
  echo "fw-size: $fw missing (tracker-only firmware not linked)" >&2
  exit 1
fi
