#!/usr/bin/env bash
# The rplidar_driver's scan rate and latency against the emulated RPLidar, in both scan modes:
#   scripts/experiments/rplidar_latency.sh [OUT_DIR] [--seconds 20]
# For each mode: rplidar_emulator on a pseudo-terminal (truth log of every ray sent),
# rplidar_driver on it writing LCM to a file:// log (event timestamps = publish times), then
# rplidar_latency_report pairs scans with the truth and writes OUT_DIR/MODE.json. The build is
# $BOTLAB_BUILD (default build/release).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${BOTLAB_BUILD:-$root/build/release}"
emulator="$build/sim/rplidar/rplidar_emulator"
driver="$build/botlab/apps/rplidar_driver"
report="$build/botlab/drivers/rplidar/bench/rplidar_latency_report"
for tool in "$emulator" "$driver" "$report"; do
  [[ -x "$tool" ]] || { echo "$(basename "$0"): $tool not found: build first or set BOTLAB_BUILD" >&2; exit 1; }
done
out_dir="$root/out/rplidar_latency"
seconds=20
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    *) out_dir="$1"; shift ;;
  esac
done
mkdir -p "$out_dir"
world="$root/data/worlds/room_boxes_5mx4m_5cm.map"

run_mode() {  # MODE MODEL BAUD
  local mode=$1 model=$2 baud=$3 dev="$out_dir/tty_$1"
  echo "rplidar_latency: $mode ($model, $baud baud), $seconds s"
  "$emulator" --world "$world" --pose 0.3,0.1,0.5 --model "$model" --baud "$baud" --link "$dev" \
    --duration $((seconds + 3)) --truth-log "$out_dir/truth_$mode.log" >/dev/null 2>"$out_dir/emulator_$mode.txt" &
  local pid=$!
  for _ in $(seq 100); do [[ -e "$dev" ]] && break; sleep 0.05; done
  "$driver" --device "$dev" --baud "$baud" --mode "$mode" --duration "$seconds" \
    --lcm-url "file://$out_dir/driver_$mode.log?mode=w" 2>"$out_dir/driver_$mode.txt"
  wait "$pid"
  "$report" --label "$mode" --driver-log "$out_dir/driver_$mode.log" --truth-log "$out_dir/truth_$mode.log" \
    | tee "$out_dir/$mode.json"
  grep "rev/s" "$out_dir/driver_$mode.txt" | tail -1 | cut -c1-160
}

run_mode standard a1 115200
run_mode express a2 256000
