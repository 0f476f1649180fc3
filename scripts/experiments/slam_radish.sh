#!/usr/bin/env bash
# The building-scale measures of botlab/slam/README.md: every Radish log in the shared data
# imported with `botlab-log import-carmen` (default seeded 5 % odometry noise) and mapped with
# `slam --log` on its defaults (plus any EXTRA options), seeds 1..SEEDS. Per run OUT_DIR/LABEL/
# gets DATASET_sN.json (the report), .csv (the final trajectory) and .png (map and trajectories);
# the table (RPE d=1 / d=20 and ATE of the online and the optimised trajectory, truth-map
# agreement, wall and CPU time) is printed at the end and written to OUT_DIR/LABEL/table.md.
# Each trajectory is measured on two clocks (botlab/evaluation/pose_clocks.hpp): `log-time` (a
# pose against the truth at the log time it was published) and `lidar-offset` (against the truth
# at its own scan's time). They differ on the Radish imports only in the first scans, whose poses
# are published seconds late while the scan rate is learned (ray timing `auto`).
# With --floor, each dataset also gets a `floor` run: the map drawn from the truth poses
# (`slam --mapping-only --pose-channel TRUE_POSE`), then the same particle filter localizing in it
# (`slam --localization-only`, seeds 1..SEEDS): how closely scans and odometry can follow the
# truth with a perfect map, i.e. how far the "corrected" truth itself is consistent with the scans.
#
# Usage: scripts/experiments/slam_radish.sh OUT_DIR [--label NAME] [--slam PATH] [--seeds N]
#          [--datasets "aces csail freiburg-079"] [--floor] [-- EXTRA SLAM OPTIONS...]
# Needs the shared data (BOTLAB_SHARED_DATA, default ../shared/data) and a build ($BOTLAB_BUILD,
# default build/release). freiburg-079 (4791 scans) takes minutes; the others well under one.
source "$(dirname "${BASH_SOURCE[0]}")/script_setup.sh"
slam="$build/botlab/apps/slam"
botlab_log="$build/botlab/apps/botlab-log"
out_dir=""
label="run"
seeds=1
datasets="aces csail freiburg-079"
extra=()
floor=0
declare -A value_options=([--label]=label [--slam]=slam [--seeds]=seeds [--datasets]=datasets)
declare -A flag_options=([--floor]=floor=1)
takes_extra=1
unknown_status=2
parse_options "$@"
[[ -n "$out_dir" ]] || { echo "slam_radish.sh: OUT_DIR is required (see --help)" >&2; exit 2; }
[[ -d "$shared/radish" ]] || { echo "slam_radish.sh: no Radish data at $shared/radish (set BOTLAB_SHARED_DATA)" >&2; exit 2; }
[[ -x "$slam" && -x "$botlab_log" ]] || { echo "slam_radish.sh: build slam and botlab-log first ($build)" >&2; exit 2; }
run_dir="$out_dir/$label"
import_dir="$out_dir/imports"
mkdir -p "$run_dir" "$import_dir"
for d in $datasets; do
  src="$shared/radish/$d-corrected.log.gz"
  [[ -f "$src" ]] || { echo "slam_radish.sh: $src is missing" >&2; exit 2; }
  log="$import_dir/$d.log"
  [[ -f "$log" ]] || "$botlab_log" import-carmen "$src" -o "$log"
  for ((s = 1; s <= seeds; s++)); do
    base="$run_dir/${d}_s$s"
    echo "== $d seed $s" >&2
    /usr/bin/time -f "%U %S" -o "$base.cpu" "$slam" --log "$log" --seed "$s" --report "$base.json" \
      --trajectory-out "$base.csv" --png "$base.png" "${extra[@]}" > "$base.out"
  done
  if [[ $floor == 1 ]]; then
    truth_map="$run_dir/${d}_truth.map"
    "$slam" --log "$log" --mapping-only --pose-channel TRUE_POSE --map-out "$truth_map" --no-truth-map --quiet > /dev/null
    # The filter starts at the truth's first pose (the map is in the truth's frame).
    "$botlab_log" export "$log" --channel TRUE_POSE --csv "$run_dir/${d}_truth.csv" > /dev/null
    read -r -a first_pose < <(awk -F, 'NR == 2 { print $3, $4, $5 }' "$run_dir/${d}_truth.csv")
    for ((s = 1; s <= seeds; s++)); do
      base="$run_dir/${d}_floor_s$s"
      echo "== $d floor seed $s" >&2
      /usr/bin/time -f "%U %S" -o "$base.cpu" "$slam" --log "$log" --localization-only "$truth_map" --initial-pose "${first_pose[@]}" --seed "$s" \
        --no-truth-map --report "$base.json" > "$base.out"
    done
  fi
done
/usr/bin/python3 - "$run_dir" <<'PY' | tee "$run_dir/table.md"
import glob, json, math, os, sys
run_dir = sys.argv[1]
def rpe(a, d):
    for e in a["relative_pose_error"]:
        if e["d"] == d and e.get("pairs"):
            return f'{e["translation_m"]["mean"]:.3f} m / {math.degrees(e["rotation_rad"]["mean"]):.2f} deg'
    return "-"
print("| run | trajectory | clock | RPE d=1 | RPE d=20 | ATE RMS (best fit) | truth-map agreement | wall / CPU [s] | log span [s] |")
print("|---|---|---|---|---|---|---|---|---|")
for path in sorted(glob.glob(os.path.join(run_dir, "*.json"))):
    r = json.load(open(path))
    name = os.path.basename(path)[:-5]
    cpu = "-"
    if os.path.exists(path[:-5] + ".cpu"):
        u, s = open(path[:-5] + ".cpu").read().split()[:2]
        cpu = f"{float(u) + float(s):.0f}"
    span = r.get("truth_reference", {}).get("span_s")
    agreement = r.get("accuracy", {}).get("map_agreement_with_truth_map", {})
    agreement = f'{agreement["agreement"]:.3f}' if isinstance(agreement, dict) and "agreement" in agreement else "-"
    for key in ("slam", "slam_optimized"):
        for clock in ("log-time", "lidar-offset"):
            a = r.get("accuracy", {}).get(clock, {}).get(key)
            if not a:
                continue
            ate = a["absolute_trajectory_error_best_fit"]["position_m"]
            print(f'| {name} | {key} | {clock} | {rpe(a, 1)} | {rpe(a, 20)} | {ate["rms"]:.3f} m (max {ate["max"]:.2f}) | '
                  f'{agreement} | {r["wall_time_s"]:.0f} / {cpu} | {span if span else "-"} |')
PY
