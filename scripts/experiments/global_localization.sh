#!/usr/bin/env bash
# Global localization, the numbers of botlab/slam/README.md's "Global localization" section:
#  1. botlab-sim-experiment global-localization: 50 seeded random starts in each of obstacle_slam,
#     convex (from the shared data) and two project mazes, realistic noise, the robot driving;
#     writes global-localization.{json,log} and -trials.csv / -scans.csv into OUT_DIR;
#  2. the real sweep_drive_square log on the staff map drive_square_10mx10m_5cm.map, seeds
#     1..SEEDS (default 20): slam --global-localization, and for comparison slam from the known
#     start (localization only, the default 5 cm spread), both scored by botlab-log rms on the
#     scans from the global run's first confident scan on; writes real-log.json.
# Usage: scripts/experiments/global_localization.sh [OUT_DIR] [--seed N] [--seeds 20] [--trials 50]
#        [--no-sim] (the real log only)
# Needs the shared data (BOTLAB_SHARED_DATA, default ../shared/data) and a build ($BOTLAB_BUILD,
# default build/release).
source "$(dirname "${BASH_SOURCE[0]}")/script_setup.sh"
out_dir="$root/out/experiments/global-localization"
seed=1
seeds=20
trials=50
sim=1
declare -A value_options=([--seed]=seed [--seeds]=seeds [--trials]=trials) flag_options=([--no-sim]=sim=0)
parse_options "$@"
for tool in sim/botlab-sim-experiment botlab/apps/slam botlab/apps/botlab-log; do
  if [[ ! -x "$build/$tool" ]]; then
    echo "$(basename "$0"): $build/$tool not found: build first or set BOTLAB_BUILD" >&2
    exit 1
  fi
done
log="$shared/botlab/logs/sweep_drive_square_10mx10m_5cm.log"
map="$shared/botlab/maps/drive_square_10mx10m_5cm.map"
if [[ ! -f "$log" || ! -f "$map" ]]; then
  echo "$(basename "$0"): $log or $map missing (set BOTLAB_SHARED_DATA)" >&2
  exit 1
fi
mkdir -p "$out_dir"
cd "$root"

status=0
if [[ $sim == 1 ]]; then
  echo "== simulator: $trials random starts per world (seed $seed)"
  BOTLAB_SHARED_DATA="$shared" "$build/sim/botlab-sim-experiment" global-localization --out-dir "$out_dir" \
    --seed "$seed" --trials "$trials" || status=$?
  if [[ $status -ne 0 && $status -ne 2 ]]; then exit "$status"; fi
fi

echo "== real log: sweep_drive_square on the staff map, seeds 1..$seeds"
runs="$out_dir/real-log"
mkdir -p "$runs"
for s in $(seq 1 "$seeds"); do
  for mode in global known; do
    extra=()
    [[ $mode == global ]] && extra=(--global-localization)
    "$build/botlab/apps/slam" --log "$log" --localization-only "$map" "${extra[@]}" --seed "$s" --quiet \
      --no-particles --out "$runs/$mode-$s.log" --report "$runs/$mode-$s.json" > /dev/null
    for clock in log-time retimed; do
      "$build/botlab/apps/botlab-log" rms "$runs/$mode-$s.log" --channel SLAM_POSE --clock "$clock" \
        --errors-csv "$runs/$mode-$s-$clock.csv" > /dev/null
    done
  done
done
"$python" - "$runs" "$seeds" "$out_dir/real-log.json" <<'EOF'
import csv, json, math, statistics, sys
runs, seeds, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def errors(path, from_utime):
    rows = [r for r in csv.DictReader(open(path)) if int(r["utime"]) >= from_utime]
    d = [float(r["error_m"]) for r in rows]
    return math.sqrt(sum(x * x for x in d) / len(d)) if d else float("nan")
per_seed = []
for s in range(1, seeds + 1):
    r = json.load(open(f"{runs}/global-{s}.json"))["localization_confidence"]
    row = {"seed": s, "confident_at_scan": r["confident_at_scan"], "confident_at_s": r["confident_at_s"],
           "events": [e["event"] for e in r["events"]]}
    if r["confident_at_scan"] is not None:
        first = r["events"][0]
        after = r["accuracy_after_confident"]
        row["heading_error_at_confident_rad"] = after["retimed"]["first_heading_rad"]
        row["distance_at_confident_m"] = after["retimed"]["first_distance_m"]
        row["right_mode"] = row["heading_error_at_confident_rad"] < 0.5
        for clock in ("log-time", "retimed"):
            row[f"rms_after_{clock}_m"] = after[clock]["rms_distance_m"]
            row[f"known_start_rms_same_scans_{clock}_m"] = errors(f"{runs}/known-{s}-{clock}.csv", first["utime"])
    per_seed.append(row)
right = [r for r in per_seed if r.get("right_mode")]
summary = {"seeds": seeds, "confident": sum(r["confident_at_scan"] is not None for r in per_seed),
           "right_mode": len(right),
           "scans_to_confident": sorted(r["confident_at_scan"] for r in per_seed if r["confident_at_scan"] is not None)}
for key in ("rms_after_log-time_m", "known_start_rms_same_scans_log-time_m", "rms_after_retimed_m",
            "known_start_rms_same_scans_retimed_m", "distance_at_confident_m"):
    v = [r[key] for r in right]
    if v: summary[key] = {"median": statistics.median(v), "max": max(v)}
json.dump({"summary": summary, "seeds": per_seed}, open(out, "w"), indent=2)
sc = summary["scans_to_confident"]
print(f"confident {summary['confident']}/{seeds}, right mode {len(right)}/{seeds} (the others: the arena turned by pi)")
if sc:
    print(f"scans to confident: median {statistics.median(sc):.0f}, max {max(sc)} (5 Hz scans)")
for clock in ("log-time", "retimed"):
    k = f"rms_after_{clock}_m"
    if k in summary:
        print(f"RMS after confident ({clock}, truth as logged), right-mode seeds: median {summary[k]['median']:.4f} m, "
              f"max {summary[k]['max']:.4f} m; known start on the same scans: median "
              f"{summary['known_start_rms_same_scans_' + clock + '_m']['median']:.4f} m")
print(f"wrote {out}")
EOF
exit "$status"
