#!/usr/bin/env bash
# The C tree's formatting (.clang-format at the top of the repository).
#   bash scripts/format.sh          rewrite every tracked .c/.h file in place
#   bash scripts/format.sh --check  list the files clang-format would change; exit 1 if any
# The style is pinned to Debian 12's clang-format 14 (other majors format some constructs
# differently); scripts/bootstrap.sh installs it.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=${CLANG_FORMAT:-clang-format}
if ! command -v "$fmt" >/dev/null; then
  echo "format.sh: $fmt not found (scripts/bootstrap.sh installs clang-format)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.c' '*.h' 2>/dev/null || find libtrack firmware-adapters daemon tests bench fuzz examples -name '*.[ch]')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do
    "$fmt" --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if [ "${#bad[@]}" -gt 0 ]; then
    printf 'format.sh: %d of %d files differ from .clang-format (run bash scripts/format.sh):\n' "${#bad[@]}" "${#files[@]}" >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
  fi
  echo "format.sh: ${#files[@]} files formatted as .clang-format says ($("$fmt" --version | head -n 1))"
else
  "$fmt" --style=file -i "${files[@]}"
fi
