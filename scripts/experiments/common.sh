# Sourced by each experiment driver: finds the build and the tools, parses
#   NAME.sh [OUT_DIR] [--seed N] [--noise ideal|realistic]
# and defines run_experiment NAME, which runs botlab-sim-experiment, checks its log with
# botlab-log, and plots with Debian's matplotlib. The build is $BOTLAB_BUILD (default
# build/release: `cmake --preset release && cmake --build --preset release`).
source "$(dirname "${BASH_SOURCE[0]}")/script_setup.sh"
sim_experiment="$build/sim/botlab-sim-experiment"
botlab_sim="$build/sim/botlab-sim"
botlab_log="$build/botlab/apps/botlab-log"

for tool in "$sim_experiment" "$botlab_sim" "$botlab_log"; do
  if [[ ! -x "$tool" ]]; then
    echo "$(basename "$0"): $tool not found: build first (cmake --preset release &&" \
         "cmake --build --preset release) or set BOTLAB_BUILD" >&2
    exit 1
  fi
done

out_dir="$root/out/experiments"
seed=1
noise=realistic
declare -A value_options=([--seed]=seed [--noise]=noise) flag_options=()
usage() { echo "usage: $(basename "$0") [OUT_DIR] [--seed N] [--noise ideal|realistic]"; }
parse_options "$@"
mkdir -p "$out_dir"

# run_experiment NAME: the experiment's log, CSV and JSON, then botlab-log info on the log (every
# channel must be recognised) and the plot NAME.png. Returns 2 when the run's claims do not hold.
run_experiment() {
  local name="$1" status=0
  echo "== $name (seed $seed, noise $noise) -> $out_dir"
  "$sim_experiment" "$name" --out-dir "$out_dir" --seed "$seed" --noise "$noise" || status=$?
  if [[ $status -ne 0 && $status -ne 2 ]]; then return "$status"; fi
  "$botlab_log" info "$out_dir/$name.log" > "$out_dir/$name.log_info.txt"
  if grep -qi "unknown" "$out_dir/$name.log_info.txt"; then
    echo "$(basename "$0"): $name.log has channels botlab-log does not recognise" >&2
    cat "$out_dir/$name.log_info.txt" >&2
    return 1
  fi
  "$python" "$root/scripts/experiments/plot.py" "$name" "$out_dir"
  return "$status"
}

# odometry_rms NAME: the same odometry-vs-truth comparison straight from NAME.log, by botlab-log,
# into NAME.rms.json.
odometry_rms() {
  local name="$1"
  "$botlab_log" rms "$out_dir/$name.log" --channel ODOMETRY --truth TRUE_POSE --clock log-time \
    --json > "$out_dir/$name.rms.json"
  echo "botlab-log rms (ODOMETRY vs TRUE_POSE): $out_dir/$name.rms.json"
}
