#!/usr/bin/env bash
# Experiment 3: odometry against ground truth on a 0.30 m x 0.25 m rectangle (RTR on odometry).
# Writes odometry-rectangle.log, odometry-rectangle*.csv, odometry-rectangle.json and odometry-rectangle.png into OUT_DIR (default out/experiments).
# Usage: scripts/experiments/odometry_rectangle.sh [OUT_DIR] [--seed N] [--noise ideal|realistic]
source "$(dirname "$0")/common.sh" "$@"
status=0
run_experiment odometry-rectangle || status=$?
if [[ $status -ne 0 && $status -ne 2 ]]; then exit "$status"; fi
odometry_rms odometry-rectangle
exit "$status"
