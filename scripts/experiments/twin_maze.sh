#!/usr/bin/env bash
# The whole robot emulated, exploring: `botlab twin` in the small maze with the robot's own
# configuration (data/robot/robot.toml) and two changes: [exploration] enabled, and SLAM's
# simulated-world preset (`grid-world = true`: the walls of a simulated world are whole cells; the
# robot's defaults are BotLab's rules for real rooms), until the exploration node says it is done
# and home (or --duration wall seconds), once per seed:
#   scripts/experiments/twin_maze.sh [OUT_DIR] [--seeds "1 2 3"] [--duration 300] [--world W.map]
# Each run writes OUT_DIR/seed_N/{twin.log,map.map,map.png,report.json,programs/}; the summary
# (one line per seed: end, exploration state, distance home, map agreement, SLAM_POSE and
# ODOMETRY rms against the truth, real-time factor, slipped emulation time) goes to
# OUT_DIR/summary.txt. The build is $BOTLAB_BUILD (default build/release).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${BOTLAB_BUILD:-$root/build/release}"
botlab="$build/botlab/apps/botlab"
[[ -x "$botlab" ]] || { echo "$(basename "$0"): $botlab not found: build first or set BOTLAB_BUILD" >&2; exit 1; }
out_dir="$root/out/twin_maze"
seeds="1 2 3"
duration=300
world="$root/data/worlds/mazes/maze_small_3x3_0p5m.map"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --world) world="$2"; shift 2 ;;
    *) out_dir="$1"; shift ;;
  esac
done
mkdir -p "$out_dir"

# The shipped configuration with the exploration program switched on and SLAM's grid-world preset.
config="$out_dir/robot_explore.toml"
awk '/^\[/ { section = $0 }
     section == "[exploration]" && /^enabled = false/ { print "enabled = true"; found++; next }
     section == "[slam]" && /^options = \{ num-particles = 300 \}/ { print "options = { num-particles = 300, grid-world = true }"; found++; next }
     { print } END { if (found != 2) exit 1 }' "$root/data/robot/robot.toml" > "$config" ||
  { echo "$(basename "$0"): data/robot/robot.toml no longer has the [exploration] and [slam] lines this script edits" >&2; exit 1; }

summary="$out_dir/summary.txt"
: > "$summary"
for seed in $seeds; do
  run="$out_dir/seed_$seed"
  rm -rf "$run"
  echo "twin_maze: seed $seed, $(basename "$world"), at most $duration s"
  status=0
  "$botlab" twin --world "$world" --config "$config" --seed "$seed" --duration "$duration" --out "$run" --quiet || status=$?
  if [[ $status -eq 77 ]]; then echo "twin_maze: the emulator is unavailable (see above)"; exit 77; fi
  /usr/bin/python3 - "$run/report.json" "$seed" "$status" >> "$summary" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
states = {0: "initializing", 1: "exploring", 2: "returning home", 3: "completed", 4: "failed"}
m = r.get("map", {}).get("vs_world", {})
print(f"seed {sys.argv[2]} exit {sys.argv[3]}: {r['end_reason']}, exploration "
      f"{states.get(r.get('exploration_state', -1), 'never reported')}, "
      f"{r['wall_time_s']:.1f} s wall, home {r.get('final_distance_to_start_m', float('nan')):.3f} m away, "
      f"driven {r['driven_m']:.2f} m, map agreement {100 * m.get('agreement', 0):.1f}% "
      f"({m.get('known_in_both', 0)} cells), world free known "
      f"{100 * r.get('map', {}).get('world_free_known_fraction', 0):.1f}%, "
      f"SLAM_POSE rms {1000 * r['slam_pose_vs_truth']['rms_position_m']:.1f} mm / "
      f"{r['slam_pose_vs_truth']['rms_heading_rad']:.3f} rad (max {1000 * r['slam_pose_vs_truth']['max_position_m']:.0f} mm), "
      f"ODOMETRY rms {1000 * r['odometry_vs_truth']['rms_position_m']:.0f} mm, "
      f"real-time factor {r['real_time_factor']:.2f} (slipped {r['board_slipped_s']:.1f} s, "
      f"{r['board_slipped_while_moving_s']:.1f} s while moving{'' if r['timing_ok'] else ': timing degraded'}), "
      f"lidar {r['lidar']['scan_rate_hz']:.2f} Hz, SLAM lag p50 {r['slam_lag_ms']['p50']:.0f} ms")
PY
  tail -n 1 "$summary"
done
echo "twin_maze: wrote $summary"
