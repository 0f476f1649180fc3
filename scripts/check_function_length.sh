#!/usr/bin/env bash
# Checks that no function of the tracked C and C++ sources outside tests/ is longer than 80
# lines (from its signature to its closing brace, as lizard counts a function's "length"; lizard
# from .venv/, installed by scripts/setup.sh from scripts/requirements.txt).
# Functions still waiting to be split are listed in scripts/long_functions.txt ("path name"
# per line, a comment after #): they are printed, not failed; a function over 80 lines that is not listed fails
# the check, and so does a listed one that is no longer over 80 lines (take it off the list).
#   scripts/check_function_length.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
readonly max_lines=80
readonly lizard=.venv/bin/lizard
[[ -x "$lizard" ]] || { echo "check_function_length: $lizard not found (scripts/setup.sh installs it)" >&2; exit 1; }
mapfile -t sources < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' | grep -v '^tests/')
# lizard -w prints "path:line: warning: NAME has N NLOC, ... L length, ..." for each function
# longer than -L lines; -C and -a are set out of reach so that only length is reported.
# lizard exits 1 when it warned.
report=$("$lizard" -l cpp -w -L "$max_lines" -C 1000000 -a 1000000 "${sources[@]}") || [[ $? -eq 1 ]]
found=$(sed -n 's/^\([^:]*\):\([0-9]*\): warning: \(.*\) has .* \([0-9]*\) length.*/\1 \3 \4 \2/p' <<<"$report" | sort)
listed=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' scripts/long_functions.txt | grep -v '^$' | sort -u || true)
status=0
new=0
waiting=0
while read -r path name length line; do
  [[ -z "$path" ]] && continue
  if grep -qxF "$path $name" <<<"$listed"; then
    waiting=$((waiting + 1))
    echo "check_function_length: to split (listed): $path:$line $name, $length lines"
  else
    new=$((new + 1))
    echo "check_function_length: $path:$line: $name is $length lines (over $max_lines)" >&2
    status=1
  fi
done <<<"$found"
while read -r path name; do
  [[ -z "$path" ]] && continue
  if ! grep -q "^$(printf '%s' "$path $name" | sed 's/[][\.*^$/]/\\&/g') " <<<"$found"; then
    echo "check_function_length: $path $name is listed in scripts/long_functions.txt but not over $max_lines lines: take it off" >&2
    status=1
  fi
done <<<"$listed"
if ((status == 0)); then
  echo "check_function_length: no unlisted function over $max_lines lines in ${#sources[@]} files ($waiting listed still to split)"
else
  echo "check_function_length: $new unlisted function(s) over $max_lines lines" >&2
fi
exit "$status"
