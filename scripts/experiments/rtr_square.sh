#!/usr/bin/env bash
# Experiment 6: the RTR controller drives a 1 m square four times on odometry.
# Writes rtr-square.log, rtr-square*.csv, rtr-square.json and rtr-square.png into OUT_DIR (default out/experiments).
# Usage: scripts/experiments/rtr_square.sh [OUT_DIR] [--seed N] [--noise ideal|realistic]
source "$(dirname "$0")/common.sh" "$@"
status=0
run_experiment rtr-square || status=$?
if [[ $status -ne 0 && $status -ne 2 ]]; then exit "$status"; fi
odometry_rms rtr-square
# The experiment's odometry run is exactly this botlab-sim command: same log, byte for byte.
"$botlab_sim" --world "$root/data/worlds/open_arena_12mx12m_5cm.map" --rtr-square 1 --laps 4 \
  --duration 150 --seed "$seed" --noise "$noise" --quiet --out "$out_dir/rtr-square.botlab-sim.log"
if cmp -s "$out_dir/rtr-square.log" "$out_dir/rtr-square.botlab-sim.log"; then
  echo "botlab-sim --rtr-square 1 --laps 4 wrote the same log"
else
  echo "rtr_square.sh: botlab-sim wrote a different log from the experiment's" >&2
  exit 1
fi
exit "$status"
