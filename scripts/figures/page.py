#!/usr/bin/python3
"""The figures page: OUT_DIR/index.md with every figure of make_figures.sh and the numbers of
each run, read from the runs' JSON reports in OUT_DIR/runs (nothing is typed in by hand).

Usage: /usr/bin/python3 scripts/figures/page.py OUT_DIR [--wall-time-s S]
Reads OUT_DIR/runs/config.json (the configuration make_figures.sh ran), runs/experiments/*.json,
runs/square/{report,slam_rms,odometry_rms}.json, runs/explore/report.json and runs/figures.json
(what the plots chose). Fails, naming the file, when one is missing.
"""
import argparse
import json
import math
import pathlib
import sys

# The page's figures in order: (PNG stem, heading). make_figures.sh's smoke test checks that the
# page references each.
FIGURES = [
    ("calibration", "Motor calibration"),
    ("wheel-steps", "Wheel speed steps: FF vs FF+PD (and FF+PID)"),
    ("odometry-rectangle", "Odometry on a rectangle"),
    ("gyrodometry", "Gyrodometry over bumps"),
    ("body-steps", "Robot-frame velocity steps"),
    ("rtr-square", "The square driven four times, and its velocities"),
    ("particles-square", "Particles along the square"),
    ("pose-error", "SLAM vs odometry: pose error over time"),
    ("obstacle-distances", "A map with its obstacle distances"),
    ("astar-path", "A* paths with the driven path"),
    ("explored-map", "An explored map"),
]


def load(path):
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        sys.exit(f"page.py: {path} not found: run scripts/figures/make_figures.sh")
    except json.JSONDecodeError as e:
        sys.exit(f"page.py: {path}:{e.lineno}: not valid JSON: {e.msg}")


def pct(x, digits=1):
    return f"{100 * x:.{digits}f}%"


def holds(j):
    return f"**claim {'holds' if j['claim_holds'] else 'DOES NOT HOLD'}**: {j['claim']}."


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def calibration(j):
    rows = []
    for sweep_key, sweep_name in [("experiment_sweep", "experiment"), ("firmware_sweep", "firmware default")]:
        s = j[sweep_key]
        for part in ["left_forward", "left_backward", "right_forward", "right_backward"]:
            f = s[part]
            rows.append([sweep_name, part.replace("_", " "), f"{f['fitted_slope']:.4f}", f"{f['true_slope']:.4f}",
                         f"{f['fitted_intercept_mps']:.4f}", f"{f['true_intercept_mps']:.4f}"])
    e, f = j["experiment_sweep"], j["firmware_sweep"]
    return "\n\n".join([
        holds(j),
        f"Worst relative error: experiment sweep {pct(e['worst_error'], 2)} ({e['duty_step']:.3f} duty steps, "
        f"{e['settle_s']:.1f} s settle, {e['measure_s']:.0f} s windows, {e['duration_s']:.0f} s); firmware's "
        f"default sweep {pct(f['worst_error'])} ({f['duty_step']:.2f} steps, {f['settle_s']:.1f} s settle, "
        f"{f['measure_s']:.1f} s windows).",
        table(["sweep", "wheel, direction", "fitted slope", "true slope", "fitted intercept [m/s]",
               "true intercept [m/s]"], rows)])


def wheel_steps(j):
    rows = []
    for name, r in j["runs"].items():
        gains = "none (feedforward only)" if name == "ff-only" else f"kp {r['kp']:g}, ki {r['ki']:g}, kd {r['kd']:.2g}"
        settle = r["worst_settling_time_s"]
        rows.append([name, f"{r['battery_voltage_v']:g}", gains, pct(r["worst_steady_state_error"]),
                     pct(r["worst_overshoot"]), "never" if settle < 0 else f"{settle:.2f}",
                     "yes" if r["meets_claim"] else "no"])
    return "\n\n".join([
        holds(j),
        f"Ensemble mean of {j['repeats']} runs per configuration; calibration at "
        f"{j['calibration_voltage_v']:g} V. Worst over the three steps and both wheels:",
        table(["run", "battery [V]", "feedback gains", "steady-state error", "overshoot", "settling into 2% [s]",
               "2% in 0.5 s"], rows)])


def odometry_rectangle(j, rms):
    r = rms["log-time"]
    return "\n\n".join([
        holds(j),
        f"{j['width_m']:g} m x {j['height_m']:g} m, {j['laps']} laps, RTR on odometry, done at {j['done_s']:.1f} s. "
        f"Odometry against the truth: RMS {1000 * j['rms_odometry_error_m']:.0f} mm, final "
        f"{1000 * j['final_odometry_error_m']:.0f} mm and {math.degrees(j['final_heading_error_rad']):.1f} deg; "
        f"odometry closes within {1000 * j['final_odometry_distance_from_start_m']:.0f} mm, the truth ends "
        f"{1000 * j['final_truth_distance_from_start_m']:.0f} mm from the start. `botlab-log rms` on the log "
        f"(log-time clock): RMS {1000 * r['rms_distance_m']:.0f} mm, heading "
        f"{math.degrees(r['rms_heading_rad']):.1f} deg over {r['compared']} poses."])


def gyrodometry(j):
    rows = [[f"{r['threshold_rad']:.3g}", f"{math.degrees(r['plain_bump_error_rad']):.2f}",
             f"{math.degrees(r['gyro_bump_error_rad']):.2f}", f"{r['ratio']:.1f}x", r["gyro_updates"]]
            for r in j["runs"].values()]
    return "\n\n".join([
        holds(j),
        f"Straight at {j['speed_mps']:g} m/s, {len(j['bumps'])} bumps of {1000 * j['bumps'][0]['duration_s']:.0f} ms "
        "where a wheel spins free:",
        table(["threshold [rad/update]", "odometry bump heading error [deg]", "gyrodometry [deg]", "ratio",
               "updates taking the gyro"], rows)])


def body_steps(j):
    rows = []
    for name, r in j["runs"].items():
        unit = "rad/s" if r["turn"] else "m/s"
        rows.append([name, r["gains"], f"{r['command']:.3f} {unit}", f"{r['expected']:.3f}", f"{r['reached']:.3f}",
                     pct(r["error"]), f"{r['rise_time_s']:.2f}"])
    return "\n\n".join([
        holds(j),
        f"Each step held {j['hold_s']:g} s. 'expected' is what the robot can reach (duty and wheel limits, "
        "tyre size); error is reached vs expected.",
        table(["run", "wheel gains", "command", "expected", "reached", "error", "rise time [s]"], rows)])


def rtr_square(j, rms):
    odo, tru = j["on_odometry"], j["on_true_pose"]
    laps = ", ".join(f"{d:.2f}" for d in odo["lap_end_truth_distance_from_start_m"])
    r = rms["log-time"]
    return "\n\n".join([
        holds(j),
        f"{j['side_m']:g} m square, {j['laps']} laps. On odometry: done at {odo['done_s']:.1f} s, odometry ends "
        f"{100 * odo['final_odometry_distance_from_start_m']:.1f} cm from the start, the truth {laps} m from it "
        f"after laps 1-{len(odo['lap_end_truth_distance_from_start_m'])}; dead-reckoning RMS error "
        f"{odo['rms_odometry_error_m']:.3f} m (`botlab-log rms`: {r['rms_distance_m']:.3f} m). The same run on "
        f"TRUE_POSE ends {100 * tru['final_truth_distance_from_start_m']:.1f} cm from the start. "
        f"{odo['collisions'] + tru['collisions']} collisions."])


def particles_square(config, report, chosen):
    u = report["update_time_ms"]
    scans = report["scans"]
    rows = [[c["panel"], f"{c['t_s']:.1f}", c["particles"], f"{c['spread_cm']:.1f}", f"{c['heading_spread_deg']:.2f}"]
            for c in chosen["clouds"]]
    start = ", ".join(f"{v:g}" for v in config["square_start"])
    laps = config["square_laps"]
    return "\n\n".join([
        f"The drive of experiment 6 ({config['square_side_m']:g} m square, {laps} lap{'s' if laps != 1 else ''}, "
        f"RTR on odometry, same seed) in `{config['square_world']}` from ({start}), where the lidar sees walls; "
        f"`slam` (full SLAM, {report['num_particles']} particles, seed {report['seed']}) on its log: "
        f"{scans['processed']} scans in {report['wall_time_s']:.1f} s, update p50 {u['p50']:.2f} ms, "
        f"p99 {u['p99']:.2f} ms. Spread: RMS distance of the particles from their mean.",
        table(["panel", "t [s]", "particles", "position spread [cm]", "heading spread [deg]"], rows)])


def pose_error(slam_rms, odo_rms, chosen):
    rows = []
    for name, rms in [("SLAM_POSE", slam_rms), ("ODOMETRY", odo_rms)]:
        clock = chosen[name]["clock"]
        r = rms[clock]
        rows.append([name, clock, rms["alignment"], r["compared"], f"{100 * r['rms_distance_m']:.1f}",
                     f"{100 * r['max_distance_m']:.1f}", f"{math.degrees(r['rms_heading_rad']):.2f}",
                     f"{100 * r['final_distance_m']:.1f}"])
    return "\n\n".join([
        "`botlab-log rms` on the SLAM run's log (the errors CSVs are in `runs/square/`):",
        table(["estimate", "clock", "truth alignment", "poses", "RMS [cm]", "max [cm]", "RMS heading [deg]",
               "final [cm]"], rows)])


def obstacle_distances(config, chosen):
    return (f"`botlab-map distances` on the explored map of `{config['explore_world']}`: "
            f"{chosen['free_cells']} free cells, the largest distance {chosen['largest_distance_m']:.3f} m; "
            f"the dashed lines are at the planner's {chosen['robot_radius_m']:g} m clearance radius: A* plans "
            "only through cells farther than that from every obstacle, the corridors' middles inside the dashed "
            "lines (unknown cells count as obstacles).")


def astar_path(report, chosen):
    e = report["explorer"]
    return "\n\n".join([
        f"{chosen['nonempty_paths']} A* paths sent on CONTROLLER_PATH ({chosen['paths']} messages with the "
        f"empty 'stop' paths), {e['planning_failures']} planning failures, {e['replans_blocked']} replans "
        f"because the path ahead became blocked, {report['collisions']} collisions, "
        f"{report['driven_m']:.1f} m driven.",
        f"{chosen['paths_driven_to_goal']} paths were driven to within 5 cm of their goal (the others were "
        "replaced on the way, e.g. when their frontier had been seen). Right: message "
        f"{chosen['shown_path']}, the one with the most waypoints "
        f"{'of those' if chosen['shown_path_reached_goal'] else 'of all'} ({chosen['shown_path_waypoints']} "
        f"waypoints, {chosen['shown_path_m']:.2f} m, sent at {chosen['shown_path_sent_s']:.1f} s); the robot "
        f"drove {chosen['driven_m']:.2f} m while it was current and ended {100 * chosen['end_error_m']:.1f} cm "
        "from its goal (true pose; the path is in the SLAM map frame)."])


def explored_map(config, report):
    t = report["targets"]
    checks = ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in t.items())
    states = ", ".join(f"{s['state']} {s['time_s']:.1f} s" for s in report["states"])
    return "\n\n".join([
        f"`botlab explore` on `{config['explore_world']}` (seed {report['seed']}): **{report['final_state']}**"
        f"{': ' + report['failure_reason'] if report['failure_reason'] else ''} after {report['sim_time_s']:.1f} s "
        f"simulated in {report['wall_time_s']:.1f} s wall ({report['speedup']:.0f}x real time).",
        table(["explored", "map agreement", "off wall faces", "home (truth)", "home (SLAM's estimate)",
               "final SLAM error", "collisions", "paths followed"],
              [[pct(report["explored_fraction"]), pct(report["map_agreement"]),
                pct(report["map_agreement_off_wall_faces"]), f"{100 * report['final_distance_to_home_m']:.1f} cm",
                f"{100 * report['final_estimated_distance_to_home_m']:.1f} cm",
                f"{100 * report['final_slam_error_m']:.1f} cm", report["collisions"], report["paths_followed"]]]),
        f"States: {states}. Targets: {checks}."])


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out", type=pathlib.Path, help="make_figures.sh's OUT_DIR")
    parser.add_argument("--wall-time-s", type=float, help="how long make_figures.sh took [s]")
    opts = parser.parse_args(argv[1:])
    out = opts.out
    runs = out / "runs"
    config = load(runs / "config.json")
    chosen = load(runs / "figures.json")
    ex = {n: load(runs / "experiments" / f"{n}.json") for n, _ in FIGURES[:6]}
    sq = {n: load(runs / "square" / f"{n}.json") for n in ["report", "slam_rms", "odometry_rms"]}
    explore = load(runs / "explore" / "report.json")
    text = {
        "calibration": calibration(ex["calibration"]),
        "wheel-steps": wheel_steps(ex["wheel-steps"]),
        "odometry-rectangle": odometry_rectangle(ex["odometry-rectangle"],
                                                 load(runs / "experiments" / "odometry-rectangle.rms.json")),
        "gyrodometry": gyrodometry(ex["gyrodometry"]),
        "body-steps": body_steps(ex["body-steps"]),
        "rtr-square": rtr_square(ex["rtr-square"], load(runs / "experiments" / "rtr-square.rms.json")),
        "particles-square": particles_square(config, sq["report"], chosen["particles-square"]),
        "pose-error": pose_error(sq["slam_rms"], sq["odometry_rms"], chosen["pose-error"]),
        "obstacle-distances": obstacle_distances(config, chosen["obstacle-distances"]),
        "astar-path": astar_path(explore, chosen["astar-path"]),
        "explored-map": explored_map(config, explore),
    }
    commands = (runs / "commands.txt").read_text().strip()
    quick = " **Quick configuration** (`--quick`): shorter runs than the report's." if config["quick"] else ""
    parts = [
        "# BotLab report figures",
        f"Made by `scripts/figures/make_figures.sh` (seed {config['seed']})"
        + (f" in {opts.wall_time_s:.0f} s of wall time" if opts.wall_time_s is not None else "")
        + f", from simulator runs it made; every number below is read from the runs' JSON reports in "
        f"`runs/`.{quick}",
    ]
    for i, (stem, heading) in enumerate(FIGURES, 1):
        parts += [f"## {i}. {heading}", f"![{heading}]({stem}.png)", text[stem]]
    parts += ["## Commands", "What ran, in order (paths relative to the repository):",
              "```\n" + commands + "\n```"]
    (out / "index.md").write_text("\n\n".join(parts) + "\n")
    print(f"page: {out / 'index.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
