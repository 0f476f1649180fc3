#!/usr/bin/python3
"""Plots of the report's experiments, from the CSV and JSON files botlab-sim-experiment writes.

Usage: /usr/bin/python3 scripts/experiments/plot.py NAME OUT_DIR
Reads OUT_DIR/NAME*.csv and OUT_DIR/NAME.json, writes OUT_DIR/NAME.png. Needs numpy and
matplotlib (Debian's python3-numpy, python3-matplotlib; scripts/setup.sh installs them).
Every axis has its unit, every plot a legend and a title.
"""
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def table(out, stem):
    """A CSV written by botlab-sim-experiment as a dict of numpy columns."""
    path = out / f"{stem}.csv"
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def numbers(out, name):
    return json.loads((out / f"{name}.json").read_text())


def calibration(out, fig):
    j = numbers(out, "calibration")
    truth = table(out, "calibration_truth")
    axes = fig.subplots(1, 2, sharey=True)
    for ax, wheel in zip(axes, ["left", "right"]):
        ax.plot(truth["duty"], truth[f"{wheel}_mps"], "k-", lw=1, label="true motor fit")
        for stem, marker, label in [("calibration_experiment_sweep", "o", "experiment sweep"),
                                    ("calibration_firmware_sweep", "x", "firmware's default sweep")]:
            s = table(out, stem)
            ax.plot(s["duty"], s[f"{wheel}_mps"], marker, ms=4, label=label)
        e = j["experiment_sweep"]
        f = e[f"{wheel}_forward"]
        ax.set_title(f"{wheel} wheel: fitted forward slope {f['fitted_slope']:.4f} "
                     f"(true {f['true_slope']:.4f})", fontsize=9)
        ax.set_xlabel("PWM duty [-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("wheel speed [m/s]")
    fig.suptitle("Experiment 1: calibration sweep vs the simulator's true motors "
                 f"(worst error {100 * j['experiment_sweep']['worst_error']:.2f}% experiment, "
                 f"{100 * j['firmware_sweep']['worst_error']:.1f}% firmware default)")


def wheel_steps(out, fig):
    j = numbers(out, "wheel-steps")
    runs = list(j["runs"].keys())
    axes = fig.subplots(len(runs), 1, sharex=True)
    for ax, name in zip(axes, runs):
        s = table(out, f"wheel-steps_{name}")
        r = j["runs"][name]
        ax.plot(s["t_s"], s["command_mps"], "k--", lw=1, label="command")
        ax.plot(s["t_s"], s["left_true_mps"], lw=0.6, alpha=0.5, label="left, one run")
        ax.plot(s["t_s"], s["left_mean_mps"], lw=1.2, label=f"left, mean of {j['repeats']}")
        ax.plot(s["t_s"], s["right_mean_mps"], lw=1.2, label=f"right, mean of {j['repeats']}")
        settle = r["worst_settling_time_s"]
        # ff-only runs with the feedback off: its gains are stored but unused.
        gains = ("no feedback" if name == "ff-only"
                 else f"kp {r['kp']:g}, ki {r['ki']:g}, kd {r['kd']:.2g}")
        ax.set_title(f"{name} ({r['battery_voltage_v']} V; {gains}): steady-state error "
                     f"{100 * r['worst_steady_state_error']:.1f}%, overshoot "
                     f"{100 * r['worst_overshoot']:.1f}%, settling "
                     f"{'never' if settle < 0 else f'{settle:.2f} s'}", fontsize=9)
        ax.set_ylabel("wheel speed [m/s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Experiment 2: wheel speed steps (calibration at 12 V)")


def path_plot(ax, s, title):
    ax.plot(s["true_x_m"], s["true_y_m"], label="ground truth")
    ax.plot(s["odometry_x_m"], s["odometry_y_m"], "--", label="odometry (dead reckoning)")
    ax.plot([0], [0], "ko", label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (start frame)")
    ax.set_ylabel("y [m] (start frame)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)


def odometry_rectangle(out, fig):
    j = numbers(out, "odometry-rectangle")
    s = table(out, "odometry-rectangle")
    ax_path, ax_err = fig.subplots(1, 2)
    path_plot(ax_path, s, f"{j['width_m']} m x {j['height_m']} m rectangle, {j['laps']} laps")
    err = np.hypot(s["odometry_x_m"] - s["true_x_m"], s["odometry_y_m"] - s["true_y_m"])
    heading = np.angle(np.exp(1j * (s["odometry_theta_rad"] - s["true_theta_rad"])))
    ax_err.plot(s["t_s"], 1000 * err, label="position error [mm]")
    ax2 = ax_err.twinx()
    ax2.plot(s["t_s"], np.degrees(heading), "C1", label="heading error [deg]")
    ax_err.set_xlabel("time [s]")
    ax_err.set_ylabel("odometry - truth, position [mm]")
    ax2.set_ylabel("odometry - truth, heading [deg]")
    ax_err.set_title(f"RMS {1000 * j['rms_odometry_error_m']:.0f} mm, final "
                     f"{1000 * j['final_odometry_error_m']:.0f} mm and "
                     f"{math.degrees(j['final_heading_error_rad']):.1f} deg", fontsize=9)
    lines = ax_err.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax_err.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper left")
    ax_err.grid(True, alpha=0.3)
    fig.suptitle("Experiment 3: odometry validation against ground truth")


def gyrodometry(out, fig):
    j = numbers(out, "gyrodometry")
    keys = list(j["runs"].keys())
    axes = fig.subplots(1, len(keys), sharey=True)
    for ax, key in zip(axes, keys):
        r = j["runs"][key]
        s = table(out, f"gyrodometry_{key}")
        ax.plot(s["t_s"], np.degrees(s["true_heading_rad"]), "k-", lw=1.5, label="ground truth")
        ax.plot(s["t_s"], np.degrees(s["odometry_heading_rad"]), label="plain odometry")
        ax.plot(s["t_s"], np.degrees(s["gyrodometry_heading_rad"]), "--", label="gyrodometry")
        for b in j["bumps"]:
            ax.axvspan(b["start_s"], b["start_s"] + b["duration_s"], color="r", alpha=0.3)
        ax.set_title(f"threshold {r['threshold_rad']:g} rad/update: bump heading error "
                     f"{math.degrees(r['plain_bump_error_rad']):.2f} vs "
                     f"{math.degrees(r['gyro_bump_error_rad']):.2f} deg ({r['ratio']:.1f}x)",
                     fontsize=9)
        ax.set_xlabel("time [s] (red: a wheel spins free)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("heading [deg] (start frame)")
    fig.suptitle(f"Experiment 4: gyrodometry vs odometry, straight at {j['speed_mps']} m/s "
                 "over bumps")


def body_steps(out, fig):
    j = numbers(out, "body-steps")
    names = [n for n in j["runs"] if j["runs"][n]["gains"] == "report"]
    v_names = [n for n in names if not j["runs"][n]["turn"]]
    w_names = [n for n in names if j["runs"][n]["turn"]]
    (ax_x, ax_v), (ax_h, ax_w) = fig.subplots(2, 2, sharex=True)
    for n in v_names:
        s = table(out, f"body-steps_{n}")
        r = j["runs"][n]
        line, = ax_x.plot(s["t_s"], s["true_x_m"] - s["true_x_m"][0],
                          label=f"{r['command']:g} m/s: truth")
        ax_x.plot(s["t_s"], s["odometry_x_m"], "--", color=line.get_color(), label="odometry")
        ax_v.plot(s["t_s"], s["true_rate"], color=line.get_color(),
                  label=f"{r['command']:g} m/s: reached {r['reached']:.3f} m/s")
        ax_v.plot(s["t_s"], s["command"], ":", color=line.get_color())
    for n in w_names:
        s = table(out, f"body-steps_{n}")
        r = j["runs"][n]
        line, = ax_h.plot(s["t_s"], s["true_heading_rad"],
                          label=f"{r['command']:.3f} rad/s: truth (wrapped)")
        ax_h.plot(s["t_s"], s["odometry_heading_rad"], "--", color=line.get_color(),
                  label="odometry (wrapped)")
        ax_w.plot(s["t_s"], s["true_rate"], color=line.get_color(),
                  label=f"{r['command']:.3f} rad/s: reached {r['reached']:.3f} rad/s")
        ax_w.plot(s["t_s"], s["command"], ":", color=line.get_color())
    pid = [n for n in j["runs"] if j["runs"][n]["gains"] != "report"]
    for n in pid:
        s = table(out, f"body-steps_{n}")
        ax_w.plot(s["t_s"], s["true_rate"], "k", lw=0.8,
                  label=f"pi/8 with FF+PID: reached {j['runs'][n]['reached']:.3f} rad/s")
    ax_x.set_ylabel("x [m] (start frame)")
    ax_v.set_ylabel("forward speed [m/s] (dotted: command)")
    ax_h.set_ylabel("heading [rad], wrapped to (-pi, pi]")
    ax_w.set_ylabel("turn rate [rad/s] (dotted: command)")
    for ax in (ax_h, ax_w):
        ax.set_xlabel("time [s]")
    for ax, title in [(ax_x, "forward steps: x"), (ax_v, "forward steps: speed"),
                      (ax_h, "turn steps: heading"), (ax_w, "turn steps: rate")]:
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    # Between the pi/2 and pi rad/s plateaus, clear of every line.
    ax_w.legend(fontsize=7, loc="upper right", bbox_to_anchor=(1.0, 0.86))
    fig.suptitle("Experiment 5: robot-frame velocity steps (report's wheel gains)")


def rtr_square(out, fig):
    j = numbers(out, "rtr-square")
    s = table(out, "rtr-square_odometry")
    t = table(out, "rtr-square_true_pose")
    odo = j["on_odometry"]
    ax_path, ax_true, ax_v, ax_w = fig.subplots(2, 2).ravel()
    path_plot(ax_path, s, f"RTR on odometry, {j['laps']} laps: truth ends "
                          f"{odo['final_truth_distance_from_start_m']:.3f} m from the start")
    path_plot(ax_true, t, f"RTR on TRUE_POSE: truth ends "
                          f"{j['on_true_pose']['final_truth_distance_from_start_m']:.3f} m away")
    first_lap_end = odo["lap_end_s"][0] if odo["lap_end_s"] else s["t_s"][-1]
    lap = s["t_s"] <= first_lap_end
    ax_v.plot(s["t_s"][lap], s["command_v_mps"][lap], label="commanded")
    ax_v.plot(s["t_s"][lap], s["measured_v_mps"][lap], lw=0.7, label="measured (encoders)")
    ax_w.plot(s["t_s"][lap], s["command_w_radps"][lap], label="commanded")
    ax_w.plot(s["t_s"][lap], s["measured_w_radps"][lap], lw=0.7, label="measured (encoders)")
    ax_v.set_ylabel("forward velocity [m/s]")
    ax_w.set_ylabel("angular velocity [rad/s]")
    for ax, title in [(ax_v, "first loop: forward velocity"),
                      (ax_w, "first loop: angular velocity")]:
        ax.set_xlabel("time [s]")
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Experiment 6: 1 m square x 4 with the RTR controller, dead reckoning vs truth")


PLOTS = {
    "calibration": (calibration, (12, 5)),
    "wheel-steps": (wheel_steps, (11, 11)),
    "odometry-rectangle": (odometry_rectangle, (12, 5)),
    "gyrodometry": (gyrodometry, (13, 5)),
    "body-steps": (body_steps, (13, 9)),
    "rtr-square": (rtr_square, (12, 10)),
}


def main(argv):
    if len(argv) != 3 or argv[1] not in PLOTS:
        print(f"usage: {argv[0]} {{{','.join(PLOTS)}}} OUT_DIR", file=sys.stderr)
        return 1
    name, out = argv[1], pathlib.Path(argv[2])
    plot, size = PLOTS[name]
    fig = plt.figure(figsize=size, layout="constrained")
    plot(out, fig)
    png = out / f"{name}.png"
    fig.savefig(png, dpi=110)
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
