#!/usr/bin/env bash
# Checks that every tracked C and C++ source is formatted as .clang-format says (Debian 12's
# clang-format 14). Prints each file that is not and exits 1 if there is any.
#   scripts/check_format.sh           check
#   scripts/check_format.sh --fix     reformat those files in place
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang-format >/dev/null || { echo "check_format: clang-format not found (scripts/setup.sh installs it)" >&2; exit 1; }
mapfile -t sources < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
if [[ "${1:-}" == "--fix" ]]; then
  printf '%s\0' "${sources[@]}" | xargs -0 -n 40 -P 2 clang-format -i
  echo "check_format: formatted ${#sources[@]} files"
  exit 0
fi
bad=()
for file in "${sources[@]}"; do
  if ! clang-format --dry-run --Werror "$file" >/dev/null 2>&1; then bad+=("$file"); fi
done
if (( ${#bad[@]} > 0 )); then
  printf 'check_format: not formatted: %s\n' "${bad[@]}" >&2
  echo "check_format: ${#bad[@]} of ${#sources[@]} files differ from .clang-format; run scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "check_format: all ${#sources[@]} C and C++ sources formatted"
