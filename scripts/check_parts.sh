#!/usr/bin/env bash
# Checks that a build holds every part scripts/expected_parts.txt lists: each library's archive,
# and at least one registered test for each set of labels (a tier, or a tier and a concern).
#   scripts/check_parts.sh [BUILD_DIR]     (default build/release; after the build)
# Prints the parts that are missing and exits 1 if there are any.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"
list="$root/scripts/expected_parts.txt"
[[ -d "$build" ]] || { echo "check_parts: no build folder $build" >&2; exit 1; }
missing=0
checked=0
while read -r kind rest; do
  [[ -z "$kind" || "$kind" == \#* ]] && continue
  checked=$((checked + 1))
  case "$kind" in
    library)
      if [[ -z "$(find "$build" -name "lib$rest.a" -print -quit)" ]]; then
        echo "check_parts: library $rest: no lib$rest.a in $build" >&2
        missing=$((missing + 1))
      fi ;;
    tests)
      args=()
      for label in $rest; do args+=(-L "^$label\$"); done
      count=$(ctest --test-dir "$build" -N "${args[@]}" | sed -n 's/^Total Tests: //p')
      if [[ "${count:-0}" -eq 0 ]]; then
        echo "check_parts: no test carries the labels: $rest" >&2
        missing=$((missing + 1))
      fi ;;
    *)
      echo "check_parts: $list: unknown line kind '$kind'" >&2
      exit 2 ;;
  esac
done < "$list"
if [[ $missing -gt 0 ]]; then
  echo "check_parts: $missing of $checked parts missing from $build" >&2
  exit 1
fi
echo "check_parts: all $checked parts present in $build"
