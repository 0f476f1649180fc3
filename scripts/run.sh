#!/usr/bin/env bash
# The run command (README): set up a fresh Debian 12 machine, build, and run the most complete
# job the project has, on built-in defaults and the project's own data:
#  1. `botlab explore` on a shipped maze: simulator + SLAM + frontier exploration + motion
#     control on simulated time, until the maze is mapped and the robot is home
#     (out/explore/: run.log, map.map, map.png, report.json);
#  2. a simulated drive in a shipped room, its log inspected and exported, and offline SLAM on it
#     (out/demo/).
# Results go to out/ (override with OUT=DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release
cmake --build --preset release

bin=build/release
root=${OUT:-out}

maze=data/worlds/mazes/maze_7x7_0p5m.map
echo "== explore: $maze (seed 1)"
"$bin/botlab/apps/botlab" explore --world "$maze" --seed 1 --out "$root/explore"
"$bin/botlab/apps/botlab-log" info "$root/explore/run.log" | tee "$root/explore/log_info.txt"

out=$root/demo
world=data/worlds/room_boxes_5mx4m_5cm.map
mkdir -p "$out"

echo "== world: $world"
"$bin/botlab/apps/botlab-map" info "$world"
"$bin/botlab/apps/botlab-map" render "$world" --png "$out/world.png" --pixels-per-cell 4

echo "== simulate: a 1 m square in the world, 40 s, seed 1"
"$bin/sim/botlab-sim" --world "$world" --start 0,0,0 --duration 40 --seed 1 \
  --script square --out "$out/sim_square.log"

echo "== inspect the log"
"$bin/botlab/apps/botlab-log" info "$out/sim_square.log" | tee "$out/log_info.txt"
"$bin/botlab/apps/botlab-log" info --json "$out/sim_square.log" > "$out/log_info.json"
for channel in TRUE_POSE ODOMETRY MBOT_ENCODERS MBOT_IMU; do
  "$bin/botlab/apps/botlab-log" export "$out/sim_square.log" --channel "$channel" \
    --csv "$out/$(echo "$channel" | tr 'A-Z' 'a-z').csv"
done

echo "== SLAM on the simulated log (full SLAM from an empty map, 500 particles, seed 1, grid-world preset)"
"$bin/botlab/apps/slam" --log "$out/sim_square.log" --seed 1 --grid-world --out "$out/slam.log" \
  --map-out "$out/slam_map.map" --png "$out/slam_map.png" --report "$out/slam_report.json"
"$bin/botlab/apps/botlab-map" compare "$out/slam_map.map" "$world" | tee "$out/slam_map_vs_world.txt"

echo "== results in $root:"
ls -1 "$root/explore" "$out"
