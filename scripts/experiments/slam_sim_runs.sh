#!/usr/bin/env bash
# The "Simulated runs" table of botlab/slam/README.md for one slam binary and one set of options:
# obstacle_slam, realistic noise, the loop of tests/integration/slam/obstacle_slam_loop.txt,
# DURATION s (default 120), seeds 1..SEEDS (default 5); slam with BotLab's settings and with the
# grid-world settings (--boundary-margin auto --likelihood-field faces --rot-var-per-trans2 0.01);
# prints the RMS position error on the lag-corrected clock (the robot clock in a simulated log)
# per seed, and writes each report into OUT_DIR/LABEL/. The simulated logs are made once, with
# this build's botlab-sim, into OUT_DIR/logs/ and reused by later calls.
#
# Usage: scripts/experiments/slam_sim_runs.sh OUT_DIR [--label NAME] [--slam PATH] [--seeds N]
#          [--duration S] [-- EXTRA SLAM OPTIONS...]
# Needs the shared data (BOTLAB_SHARED_DATA, default ../shared/data) and a build ($BOTLAB_BUILD,
# default build/release) for botlab-sim and, unless --slam is given, slam.
source "$(dirname "${BASH_SOURCE[0]}")/script_setup.sh"
slam="$build/botlab/apps/slam"
botlab_sim="$build/sim/botlab-sim"
out_dir=""
label="run"
seeds=5
duration=120
extra=()
declare -A value_options=([--label]=label [--slam]=slam [--seeds]=seeds [--duration]=duration) flag_options=()
takes_extra=1
parse_options "$@"
if [[ -z "$out_dir" ]]; then
  echo "$(basename "$0"): give an output folder (see --help)" >&2
  exit 1
fi
for tool in "$slam" "$botlab_sim"; do
  if [[ ! -x "$tool" ]]; then
    echo "$(basename "$0"): $tool not found: build first, set BOTLAB_BUILD or give --slam" >&2
    exit 1
  fi
done
world="$shared/botlab/maps/obstacle_slam_10mx10m_5cm.map"
if [[ ! -f "$world" ]]; then
  echo "$(basename "$0"): $world missing (set BOTLAB_SHARED_DATA)" >&2
  exit 1
fi
mkdir -p "$out_dir/logs" "$out_dir/$label"
dir="$out_dir/$label"
echo "slam: $slam; extra options: ${extra[*]:-(none)}; seeds 1..$seeds, $duration s" > "$dir/run.txt"

for ((s = 1; s <= seeds; ++s)); do
  log="$out_dir/logs/obst_${duration}s_$s.log"
  if [[ ! -f "$log" ]]; then
    "$botlab_sim" --world "$world" --start 0,0,0 --duration "$duration" \
      --rtr-waypoints "$root/tests/integration/slam/obstacle_slam_loop.txt" --rtr-pose true --seed "$s" --quiet \
      --out "$log.partial"
    mv "$log.partial" "$log"
  fi
  for settings in botlab grid-world; do
    args=()
    [[ $settings == grid-world ]] && args=(--boundary-margin auto --likelihood-field faces --rot-var-per-trans2 0.01)
    "$slam" --log "$log" ${args[@]+"${args[@]}"} ${extra[@]+"${extra[@]}"} --quiet \
      --report "$dir/$settings-$s.json" > "$dir/$settings-$s.txt" 2>&1 ||
      { echo "$(basename "$0"): slam failed (see $dir/$settings-$s.txt)" >&2; exit 1; }
  done
done

"$python" - "$dir" "$seeds" <<'EOF'
import json, sys
d, seeds = sys.argv[1], int(sys.argv[2])
print(open(d + "/run.txt").read().strip())
print("| settings | " + " | ".join(f"seed {s}" for s in range(1, seeds + 1)) + " | mean |")
print("|---|" + "---|" * (seeds + 1))
for settings in ("botlab", "grid-world"):
    cells = []
    for s in range(1, seeds + 1):
        r = json.load(open(f"{d}/{settings}-{s}.json"))
        e = r["accuracy"]["lag-corrected"]["slam"]
        cells.append((e["rms_distance_m"], e["rms_heading_rad"]))
    mean = sum(c[0] for c in cells) / len(cells)
    print(f"| {settings} | " + " | ".join(f"{m:.4f} ({h:.3f})" for m, h in cells) + f" | {mean:.4f} |")
EOF
