# Sourced first by the experiment scripts (common.sh, slam_radish.sh, slam_course_logs.sh,
# slam_sim_runs.sh, global_localization.sh): strict mode, the places they all use, and their
# command-line parsing.
#   root    the project
#   build   $BOTLAB_BUILD, default build/release
#   shared  $BOTLAB_SHARED_DATA, default ../shared/data (beside the project)
#   python  Debian's interpreter: python3 on PATH may be another one without matplotlib
#           (scripts/setup.sh installs python3-numpy and python3-matplotlib for this one)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${BOTLAB_BUILD:-$root/build/release}"
shared="${BOTLAB_SHARED_DATA:-$root/../shared/data}"
python=/usr/bin/python3

# parse_options ARGS...: the script's command line. Before the call the script declares
#   value_options  associative array: an option taking a value -> the variable it sets
#   flag_options   associative array: a flag -> VARIABLE=VALUE, set when it is given
#   takes_extra    1: `--` ends the options and the rest goes to the array `extra`
#   unknown_status the exit status for an unknown option (default 1)
# and may redefine `usage` (-h / --help prints it, then exits 0; by default the script's header
# comment). Any other word is OUT_DIR (sets out_dir; the last one wins).
parse_options() {
  while [[ $# -gt 0 ]]; do
    if [[ -n "$1" && -v "value_options[$1]" ]]; then
      printf -v "${value_options[$1]}" '%s' "$2"
      shift 2
    elif [[ -n "$1" && -v "flag_options[$1]" ]]; then
      printf -v "${flag_options[$1]%%=*}" '%s' "${flag_options[$1]#*=}"
      shift
    else
      case "$1" in
        --)
          if [[ "${takes_extra:-0}" != 1 ]]; then unknown_option "$1"; fi
          shift
          extra=("$@")
          return 0
          ;;
        -h|--help) usage; exit 0 ;;
        -*) unknown_option "$1" ;;
        *) out_dir="$1"; shift ;;
      esac
    fi
  done
}

usage() { sed -n '2,${/^#/!q;p}' "$0"; }

unknown_option() {
  echo "$(basename "$0"): unknown option $1 (see --help)" >&2
  exit "${unknown_status:-1}"
}
