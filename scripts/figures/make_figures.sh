#!/usr/bin/env bash
# Every figure of the report, from simulator runs made here, as PNG files in one folder with a
# page (index.md) that shows them with the numbers of each run's JSON report.
#
# Usage: scripts/figures/make_figures.sh [OUT_DIR] [--seed N] [--quick]
#   OUT_DIR  default out/figures; the PNGs and index.md go here, the runs into OUT_DIR/runs/
#   --seed   seed of every run (simulator noise, SLAM), default 1
#   --quick  a short configuration for tests: the square once instead of four times, 100 SLAM
#            particles, the small 3x3 maze instead of the 7x7 one (the experiments are unchanged)
# The build is $BOTLAB_BUILD (default build/release: `cmake --preset release && cmake --build
# --preset release`); plots use Debian's /usr/bin/python3 with numpy and matplotlib.
#
# Runs, in OUT_DIR/runs/:
#   experiments/  scripts/experiments/run_all.sh: calibration, wheel steps (FF vs FF+PD), odometry
#                 rectangle, gyrodometry, robot-frame steps, RTR square x 4 (logs, CSV, JSON, plots)
#   square/       botlab-sim: the RTR square in room_boxes (experiment 6's drive, where the lidar
#                 sees walls); slam on its log (SLAM_PARTICLES kept); botlab-log rms of SLAM_POSE
#                 and ODOMETRY against TRUE_POSE with per-estimate error CSVs
#   explore/      botlab explore on a maze; botlab-log export of its paths and poses; botlab-map
#                 distances of its final map
# Exit status: 0 when every figure and the page were written (an experiment whose claim does not
# hold still gets its figure; the page says so), 1 on an error.
set -Eeuo pipefail
current=""  # the command run() is running, for the error message
trap 'echo "make_figures.sh: failed (exit $?): ${current:-$BASH_COMMAND}" >&2' ERR
root="$(cd "$(dirname "$0")/../.." && pwd)"
here="$root/scripts/figures"
build="${BOTLAB_BUILD:-$root/build/release}"
python=/usr/bin/python3
botlab_sim="$build/sim/botlab-sim"
botlab_log="$build/botlab/apps/botlab-log"
botlab_map="$build/botlab/apps/botlab-map"
slam="$build/botlab/apps/slam"
botlab="$build/botlab/apps/botlab"

out_dir="$root/out/figures"
seed=1
quick=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seed) [[ $# -ge 2 ]] || { echo "make_figures.sh: --seed needs a value" >&2; exit 1; }
            seed="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "make_figures.sh: unknown option $1 (see --help)" >&2; exit 1 ;;
    *) out_dir="$1"; shift ;;
  esac
done
if ! [[ "$seed" =~ ^[0-9]+$ ]]; then
  echo "make_figures.sh: --seed must be a non-negative integer, not '$seed'" >&2
  exit 1
fi
for tool in "$botlab_sim" "$botlab_log" "$botlab_map" "$slam" "$botlab" "$build/sim/botlab-sim-experiment"; do
  if [[ ! -x "$tool" ]]; then
    echo "make_figures.sh: $tool not found: build first (cmake --preset release &&" \
         "cmake --build --preset release) or set BOTLAB_BUILD" >&2
    exit 1
  fi
done
if ! "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
  echo "make_figures.sh: $python has no numpy/matplotlib (apt-get install python3-numpy" \
       "python3-matplotlib, as scripts/setup.sh does)" >&2
  exit 1
fi

# The run configuration (one place; the page reports it).
square_world="$root/data/worlds/room_boxes_5mx4m_5cm.map"
square_start=(-0.5 -0.3 0)     # x y theta [m, m, rad]: a 1 m square clear of the boxes
square_side_m=1
robot_radius_m=0.17            # botlab explore's planning clearance (its default, passed explicitly)
if [[ $quick -eq 1 ]]; then
  square_laps=1; square_duration_s=40; slam_particles=100
  explore_world="$root/data/worlds/mazes/maze_small_3x3_0p5m.map"
else
  square_laps=4; square_duration_s=150; slam_particles=500
  explore_world="$root/data/worlds/mazes/maze_7x7_0p5m.map"
fi

mkdir -p "$out_dir"
out_dir="$(cd "$out_dir" && pwd)"
runs="$out_dir/runs"
rm -rf "$runs"
mkdir -p "$runs/square" "$runs/explore"
commands="$runs/commands.txt"
: > "$commands"
started=$EPOCHREALTIME
export BOTLAB_BUILD="$build"  # for scripts/experiments
# run CMD...: logs the command (with paths relative to the repository) and runs it.
# Returns the command's status (so `run ... || status=$?` sees it); `current` names it for the
# ERR trap until it has succeeded.
run() {
  current="${*//$root\//}"
  echo "$current" >> "$commands"
  "$@" || return $?
  current=""
}

echo "== experiments (scripts/experiments/run_all.sh, seed $seed) -> $runs/experiments"
status=0
run "$root/scripts/experiments/run_all.sh" "$runs/experiments" --seed "$seed" \
  > "$runs/experiments.txt" 2>&1 || status=$?
if [[ $status -ne 0 && $status -ne 2 ]]; then
  cat "$runs/experiments.txt" >&2
  echo "make_figures.sh: the experiments failed (exit $status)" >&2
  exit 1
fi
sed -n '/^== claims/,$p' "$runs/experiments.txt"
for name in calibration wheel-steps odometry-rectangle gyrodometry body-steps rtr-square; do
  cp "$runs/experiments/$name.png" "$out_dir/$name.png"
done

echo "== square: botlab-sim + slam + botlab-log rms -> $runs/square"
sq="$runs/square"
run "$botlab_sim" --world "$square_world" --start "$(IFS=,; echo "${square_start[*]}")" \
  --rtr-square "$square_side_m" --laps "$square_laps" --duration "$square_duration_s" --seed "$seed" \
  --quiet --out "$sq/square.log"
# Per-ray times as the simulator stamps them; the filter starts at the true start pose, so
# SLAM_POSE is in the world frame. The truth is aligned to each estimate's first pose (the
# odometry starts at 0,0,0 in its own frame; for SLAM_POSE that moves nothing).
run "$slam" --log "$sq/square.log" --out "$sq/slam.log" --report "$sq/report.json" \
  --map-out "$sq/map.map" --png "$sq/map.png" --seed "$seed" --num-particles "$slam_particles" \
  --ray-timing logged --grid-world --initial-pose "${square_start[@]}" --truth-align first-pose --quiet \
  > "$sq/slam.txt"
for channel in TRUE_POSE SLAM_POSE ODOMETRY SLAM_PARTICLES; do
  stem=$(echo "$channel" | tr 'A-Z' 'a-z')
  [[ $channel == SLAM_PARTICLES ]] && stem=particles
  run "$botlab_log" export "$sq/slam.log" --channel "$channel" --csv "$sq/$stem.csv" 2>> "$sq/export.txt"
done
# Robot clock (each estimate at its utime; the truth's lag, fitted on heading rates, is 0 s in
# the simulator): the log-time clock would add SLAM's 0.1 s publication delay to its error.
for pair in SLAM_POSE:slam ODOMETRY:odometry; do
  channel=${pair%%:*}; stem=${pair##*:}
  run "$botlab_log" rms "$sq/slam.log" --channel "$channel" --truth TRUE_POSE --clock lag-corrected \
    --align first-pose --errors-csv "$sq/${stem}_errors.csv" --json > "$sq/${stem}_rms.json"
done

echo "== explore: botlab explore + botlab-log export + botlab-map distances -> $runs/explore"
ex="$runs/explore"
explore_status=0
run "$botlab" explore --world "$explore_world" --seed "$seed" --robot-radius "$robot_radius_m" \
  --no-particles --quiet --out "$ex" || explore_status=$?
if [[ $explore_status -ne 0 && $explore_status -ne 2 ]]; then
  echo "make_figures.sh: botlab explore failed (exit $explore_status)" >&2
  exit 1
fi
for pair in CONTROLLER_PATH:paths TRUE_POSE:true_pose SLAM_POSE:slam_pose; do
  run "$botlab_log" export "$ex/run.log" --channel "${pair%%:*}" --csv "$ex/${pair##*:}.csv" 2>> "$ex/export.txt"
done
run "$botlab_map" distances "$ex/map.map" --csv "$ex/distances.csv" --png "$ex/distances.png" \
  --pixels-per-cell 3 > "$ex/distances.txt"

# The configuration, for the plots and the page.
cat > "$runs/config.json" <<JSON
{"seed": $seed, "quick": $([[ $quick -eq 1 ]] && echo true || echo false),
 "square_world": "${square_world#$root/}", "square_start": [${square_start[0]}, ${square_start[1]}, ${square_start[2]}],
 "square_side_m": $square_side_m, "square_laps": $square_laps, "square_duration_s": $square_duration_s,
 "slam_particles": $slam_particles, "explore_world": "${explore_world#$root/}", "robot_radius_m": $robot_radius_m,
 "explore_exit_status": $explore_status, "experiments_exit_status": $status}
JSON

echo "== figures -> $out_dir"
for name in particles-square pose-error obstacle-distances astar-path explored-map; do
  run "$python" "$here/figures.py" "$name" "$runs" "$out_dir"
done
# Every particle of the run is in slam.log; the CSV (80 MB at 500 particles) was only the plot's input.
rm -f "$sq/particles.csv"

elapsed=$(awk -v a="$started" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
"$python" "$here/page.py" "$out_dir" --wall-time-s "$elapsed"
echo "make_figures.sh: done in $elapsed s: $out_dir/index.md"
