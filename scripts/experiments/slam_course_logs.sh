#!/usr/bin/env bash
# The course-log measures of botlab/slam/README.md, for one slam binary and one set of options:
#  - sweep_drive_square, full SLAM, seeds 1..SEEDS (default 10), PARTICLES (default 500): the
#    report's accuracy on every clock and truth variant, the final pose, the map against
#    maps/drive_square_10mx10m_5cm.map as is and registered (slam --compare-map), the scan-to-map
#    residual, update times;
#  - sweep_drive_square, localization only on maps/drive_square_10mx10m_5cm.map, the same seeds;
#  - the stationary logs: mapping only against the staff maps (convex_10mx10m_5cm,
#    convex_10mx10m_5cm_offcenter; as is and registered, and botlab-map compare as a cross-check),
#    and full SLAM's drift (offcenter with --truth-align first-pose), the same seeds.
# Every run's JSON report lands in OUT_DIR/LABEL/; slam_course_logs_table.py turns one or more
# such folders into the comparison table.
#
# Usage: scripts/experiments/slam_course_logs.sh OUT_DIR [--label NAME] [--slam PATH]
#          [--seeds N] [--particles N] [-- EXTRA SLAM OPTIONS...]
#   e.g. ... out/regress --label old --slam ../regress-old/build/release/botlab/apps/slam
#        ... out/regress --label new-defaults
#        ... out/regress --label new-off -- --scan-matching false --map-growth false --ray-timing spread
#        /usr/bin/python3 scripts/experiments/slam_course_logs_table.py out/regress/{old,new-defaults,new-off}
# Needs the shared data (BOTLAB_SHARED_DATA, default ../shared/data) and a build ($BOTLAB_BUILD,
# default build/release) for botlab-map and, unless --slam is given, slam.
source "$(dirname "${BASH_SOURCE[0]}")/script_setup.sh"
slam="$build/botlab/apps/slam"
botlab_map="$build/botlab/apps/botlab-map"
out_dir=""
label="run"
seeds=10
particles=500
extra=()
declare -A value_options=([--label]=label [--slam]=slam [--seeds]=seeds [--particles]=particles) flag_options=()
takes_extra=1
parse_options "$@"
if [[ -z "$out_dir" ]]; then
  echo "$(basename "$0"): give an output folder (see --help)" >&2
  exit 1
fi
for tool in "$slam" "$botlab_map"; do
  if [[ ! -x "$tool" ]]; then
    echo "$(basename "$0"): $tool not found: build first, set BOTLAB_BUILD or give --slam" >&2
    exit 1
  fi
done
logs="$shared/botlab/logs"
maps="$shared/botlab/maps"
square="$logs/sweep_drive_square_10mx10m_5cm.log"
convex="$logs/sweep_convex_10mx10m_5cm.log"
offcenter="$logs/mapping_convex_10mx10m_5cm_offcenter.log"
for f in "$square" "$convex" "$offcenter" "$maps/drive_square_10mx10m_5cm.map" "$maps/convex_10mx10m_5cm.map" \
         "$maps/convex_10mx10m_5cm_offcenter.map"; do
  if [[ ! -f "$f" ]]; then
    echo "$(basename "$0"): $f missing (set BOTLAB_SHARED_DATA)" >&2
    exit 1
  fi
done
dir="$out_dir/$label"
mkdir -p "$dir"
slam="$(cd "$(dirname "$slam")" && pwd)/$(basename "$slam")"
# What was run, for the table's caption.
{
  echo "slam: $slam"
  echo "extra options: ${extra[*]:-(none)}"
  echo "seeds: 1..$seeds, particles: $particles"
  echo "date: $(date -u +%FT%TZ)"
} > "$dir/run.txt"

# run NAME ARGS...: slam with the extra options, its report as NAME.json, its output as NAME.txt.
run() {
  local name="$1"; shift
  # CPU time (user, system) and wall time [s] in NAME.time: the report's update times are wall
  # times, which a shared machine inflates.
  local TIMEFORMAT='%U %S %R'
  if ! { time "$slam" "$@" ${extra[@]+"${extra[@]}"} --quiet --report "$dir/$name.json" > "$dir/$name.txt" 2>&1; } \
       2> "$dir/$name.time"; then
    echo "$(basename "$0"): slam failed on $name (see $dir/$name.txt):" >&2
    tail -5 "$dir/$name.txt" >&2
    exit 1
  fi
}

echo "== $label: $slam ${extra[*]:-}"
for ((s = 1; s <= seeds; ++s)); do
  echo "  seed $s/$seeds: square full SLAM, square localization, stationary full SLAM"
  run "square-full-$s" --log "$square" --seed "$s" --num-particles "$particles" \
    --compare-map "$maps/drive_square_10mx10m_5cm.map" --map-out "$dir/square-full-$s.map"
  run "square-loc-$s" --log "$square" --seed "$s" --num-particles "$particles" \
    --localization-only "$maps/drive_square_10mx10m_5cm.map"
  run "convex-full-$s" --log "$convex" --seed "$s" --num-particles "$particles"
  run "offcenter-full-$s" --log "$offcenter" --seed "$s" --num-particles "$particles" --truth-align first-pose
done
echo "  stationary mapping only"
run convex-mapping --log "$convex" --mapping-only --compare-map "$maps/convex_10mx10m_5cm.map" \
  --map-out "$dir/convex-mapping.map"
run offcenter-mapping --log "$offcenter" --mapping-only --compare-map "$maps/convex_10mx10m_5cm_offcenter.map" \
  --map-out "$dir/offcenter-mapping.map"
# botlab-map compare: the same unregistered agreement by the map tool (a cross-check of the report).
"$botlab_map" compare "$dir/convex-mapping.map" "$maps/convex_10mx10m_5cm.map" > "$dir/convex-mapping.compare.txt"
"$botlab_map" compare "$dir/offcenter-mapping.map" "$maps/convex_10mx10m_5cm_offcenter.map" > "$dir/offcenter-mapping.compare.txt"
"$botlab_map" compare "$dir/square-full-1.map" "$maps/drive_square_10mx10m_5cm.map" > "$dir/square-full-1.compare.txt"
echo "  -> $dir"
