#!/usr/bin/python3
"""The report's figures that come from SLAM and exploration runs (make_figures.sh runs them).

Usage: /usr/bin/python3 scripts/figures/figures.py NAME RUNS_DIR OUT_DIR
  particles-square   RUNS_DIR/square: slam.log's SLAM_PARTICLES (particles.csv) at eight times
                     along the true path, over the SLAM map
  pose-error         RUNS_DIR/square: SLAM_POSE and ODOMETRY against TRUE_POSE over time (the
                     errors CSVs and JSON of `botlab-log rms`)
  obstacle-distances RUNS_DIR/explore: the planner's distance grid of the explored map
                     (`botlab-map distances`), colour bar in metres
  astar-path         RUNS_DIR/explore: the A* paths sent on CONTROLLER_PATH and the driven path
  explored-map       RUNS_DIR/explore: the final SLAM map against the true world
RUNS_DIR/config.json is the configuration make_figures.sh ran (worlds, laps, robot radius).
Writes OUT_DIR/NAME.png and merges what the plot chose (times, path index) into
RUNS_DIR/figures.json for the page. Needs numpy and matplotlib (Debian's python3-numpy,
python3-matplotlib). Every axis has its unit, every plot a legend or colour bar and a title.
"""
import argparse
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402


# ---------------------------------------------------------------- inputs

def table(path):
    """A CSV with a header row as a dict of numpy columns (empty fields read as nan)."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())


class GridMap:
    """A BotLab .map: line 1 `origin_x origin_y width height meters_per_cell`, then `height`
    rows of log-odds, row y = 0 (at origin_y) first."""

    def __init__(self, path):
        lines = pathlib.Path(path).read_text().split("\n")
        head = lines[0].split()
        self.origin = (float(head[0]), float(head[1]))
        self.width, self.height = int(head[2]), int(head[3])
        self.mpc = float(head[4])
        rows = [list(map(int, line.split())) for line in lines[1:1 + self.height]]
        self.cells = np.array(rows, dtype=np.int16)
        if self.cells.shape != (self.height, self.width):
            raise ValueError(f"{path}: expected {self.height} rows of {self.width} values")

    def extent(self):
        x0, y0 = self.origin
        return (x0, x0 + self.width * self.mpc, y0, y0 + self.height * self.mpc)


# Occupied dark, free white, unknown light grey (the colours of botlab-map render, lightened so
# paths on top stay visible).
MAP_COLOURS = ListedColormap(["white", "#d9d9d9", "#404040"])
MAP_LEGEND = [Patch(facecolor="#404040", label="occupied (log-odds > 0)"),
              Patch(facecolor="white", edgecolor="0.6", label="free (log-odds < 0)"),
              Patch(facecolor="#d9d9d9", label="unknown (0)")]


def draw_map(ax, grid, alpha=1.0):
    classes = np.where(grid.cells > 0, 2, np.where(grid.cells < 0, 0, 1))
    ax.imshow(classes, origin="lower", extent=grid.extent(), cmap=MAP_COLOURS, vmin=0, vmax=2,
              interpolation="nearest", alpha=alpha)
    ax.set_xlabel("x [m] (map frame)")
    ax.set_ylabel("y [m] (map frame)")
    ax.set_aspect("equal")


def zoom_to_known(ax, grid, margin):
    """Limits around the map's known cells (log-odds != 0)."""
    ys, xs = np.nonzero(grid.cells)
    if len(xs) == 0:
        return
    x0, y0 = grid.origin
    ax.set_xlim(x0 + xs.min() * grid.mpc - margin, x0 + (xs.max() + 1) * grid.mpc + margin)
    ax.set_ylim(y0 + ys.min() * grid.mpc - margin, y0 + (ys.max() + 1) * grid.mpc + margin)


def zoom_to(ax, xs, ys, margin):
    """Square limits around the points (so a straight path does not make a thin strip)."""
    cx, cy = (np.nanmin(xs) + np.nanmax(xs)) / 2, (np.nanmin(ys) + np.nanmax(ys)) / 2
    half = max(np.nanmax(xs) - np.nanmin(xs), np.nanmax(ys) - np.nanmin(ys)) / 2 + margin
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)


def legend_axes(fig, cell, handles, ncol=3):
    """A legend in its own (invisible) axes, so the layout makes room for it."""
    ax = fig.add_subplot(cell)
    ax.axis("off")
    ax.legend(handles=handles, loc="upper center", fontsize=7, ncol=ncol)


def seconds(utime, t0):
    return (np.asarray(utime, dtype=float) - t0) * 1e-6


def wrap(angle):
    return np.angle(np.exp(1j * np.asarray(angle)))


def compose(start, x, y, theta):
    """Poses given in the frame of `start` (x, y, theta), in the frame start is given in."""
    c, s = math.cos(start[2]), math.sin(start[2])
    return start[0] + c * x - s * y, start[1] + s * x + c * y, wrap(start[2] + theta)


def stream_particles(path, times_us):
    """The particle sets of a `botlab-log export` particles_t CSV (one row per particle, rows of
    one message together) first published at or after each of `times_us`, read line by line
    (the file holds every particle of the run). Returns {target_us: dict of columns}."""
    targets = sorted(times_us)
    found = {}
    with open(path) as f:
        names = f.readline().strip().split(",")
        col = {n: i for i, n in enumerate(names)}
        current_utime, rows, target_i = None, [], 0

        def finish():
            nonlocal target_i
            while target_i < len(targets) and current_utime >= targets[target_i]:
                if rows:
                    data = np.array(rows, dtype=float)
                    found[targets[target_i]] = {n: data[:, i] for n, i in col.items()}
                target_i += 1

        for line in f:
            fields = line.rstrip("\n").split(",")
            utime = int(fields[col["utime"]])
            if utime != current_utime:
                if current_utime is not None:
                    finish()
                if target_i >= len(targets):
                    break
                current_utime, rows = utime, []
            if fields[col["index"]] != "":
                rows.append([float(v) for v in fields])
        else:
            if current_utime is not None:
                finish()
    return found


# ---------------------------------------------------------------- figures

def square_run(config):
    laps = config["square_laps"]
    return f"{config['square_side_m']:g} m square x {laps}, RTR on odometry"


def particles_square(runs, fig, opts):
    square = runs / "square"
    truth = table(square / "true_pose.csv")
    slam = table(square / "slam_pose.csv")
    odo = table(square / "odometry.csv")
    report = read_json(square / "report.json")
    grid = GridMap(square / "map.map")
    t0 = truth["utime"][0]
    start = (truth["x"][0], truth["y"][0], truth["theta"][0])
    odo_x, odo_y, _ = compose(start, odo["x"], odo["y"], odo["theta"])
    n_clouds = 8
    # Evenly spaced over the run, after the first second (the filter's first updates).
    targets = np.linspace(t0 + 1e6, slam["utime"][-1], n_clouds).astype(np.int64)
    clouds = stream_particles(square / "particles.csv", targets)
    keys = sorted(clouds)

    grid_spec = fig.add_gridspec(2, 5, width_ratios=[2.2, 1, 1, 1, 1])
    ax = fig.add_subplot(grid_spec[:, 0])
    draw_map(ax, grid)
    ax.plot(truth["x"], truth["y"], "-", color="0.55", lw=2.5, label="true path (TRUE_POSE)")
    ax.plot(slam["x"], slam["y"], "-", color="C0", lw=0.8, label="SLAM_POSE")
    ax.plot(odo_x, odo_y, "--", color="C1", lw=0.8, label="ODOMETRY (from the true start)")
    chosen = []
    for k, key in enumerate(keys):
        c = clouds[key]
        ax.plot(c["x"], c["y"], ".", ms=1, color="C3")
        i = np.searchsorted(truth["utime"], c["utime"][0])
        i = min(i, len(truth["utime"]) - 1)
        ax.annotate(str(k + 1), (truth["x"][i], truth["y"][i]), xytext=(6, 6),
                    textcoords="offset points", fontsize=8, color="C3", weight="bold")
    ax.plot([], [], ".", color="C3", label="particles (numbered: panels 1-8)")
    zoom_to_known(ax, grid, 0.1)
    ax.set_title(f"{report['num_particles']} particles, {report['scans']['processed']} scans", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=2,
              handles=ax.get_legend_handles_labels()[0] + MAP_LEGEND)
    ax.grid(True, alpha=0.3)

    # Zoomed clouds, every panel the same scale, centred on the true pose.
    half_cm = 0.0
    for key in keys:
        c = clouds[key]
        i = min(np.searchsorted(truth["utime"], c["utime"][0]), len(truth["utime"]) - 1)
        half_cm = max(half_cm, 100 * np.max(np.hypot(c["x"] - truth["x"][i], c["y"] - truth["y"][i])))
    half_cm = max(2.0, 1.15 * half_cm)
    max_weight = max(float(np.max(clouds[key]["weight"])) for key in keys)
    scatter = None
    for k, key in enumerate(keys):
        c = clouds[key]
        axz = fig.add_subplot(grid_spec[k // 4, 1 + k % 4])
        i = min(np.searchsorted(truth["utime"], c["utime"][0]), len(truth["utime"]) - 1)
        j = min(np.searchsorted(slam["utime"], c["utime"][0]), len(slam["utime"]) - 1)
        tx, ty, tth = truth["x"][i], truth["y"][i], truth["theta"][i]
        dx, dy = 100 * (c["x"] - tx), 100 * (c["y"] - ty)
        order = np.argsort(c["weight"])
        scatter = axz.scatter(dx[order], dy[order], c=c["weight"][order], s=4, cmap="viridis",
                              vmin=0.0, vmax=max_weight, label="particle (colour: weight)")
        arrow = 0.6 * half_cm
        axz.annotate("", (arrow * math.cos(tth), arrow * math.sin(tth)), (0, 0),
                     arrowprops=dict(arrowstyle="->", color="k", lw=1))
        axz.plot([0], [0], "k+", ms=10, mew=1.5, label="true pose (arrow: heading)")
        axz.plot([100 * (slam["x"][j] - tx)], [100 * (slam["y"][j] - ty)], "x", color="C3", ms=7,
                 mew=1.5, label="SLAM_POSE")
        spread = 100 * math.sqrt(np.var(c["x"]) + np.var(c["y"]))
        heading_spread = math.degrees(np.std(wrap(c["theta"] - np.mean(c["theta"]))))
        t_s = seconds(c["utime"][0], t0)
        axz.set_title(f"{k + 1}: t = {t_s:.1f} s\nspread {spread:.1f} cm, {heading_spread:.1f} deg",
                      fontsize=8)
        axz.set_xlim(-half_cm, half_cm)
        axz.set_ylim(-half_cm, half_cm)
        axz.set_aspect("equal")
        axz.grid(True, alpha=0.3)
        axz.tick_params(labelsize=7)
        if k // 4 == 1:
            axz.set_xlabel("x - true x [cm]", fontsize=8)
        if k % 4 == 0:
            axz.set_ylabel("y - true y [cm]", fontsize=8)
        if k == 0:
            axz.legend(fontsize=6, loc="lower left")
        chosen.append({"panel": k + 1, "t_s": round(t_s, 3), "particles": int(len(c["x"])),
                       "spread_cm": round(spread, 2), "heading_spread_deg": round(heading_spread, 2)})
    if scatter is not None:
        fig.colorbar(scatter, ax=fig.axes[1:], shrink=0.6,
                     label="particle weight (normalised: each set sums to 1)")
    fig.suptitle("Particles along the square: SLAM_PARTICLES at eight times, over the final SLAM map "
                 f"(full SLAM; {square_run(opts.config)}, in {pathlib.Path(opts.config['square_world']).stem})")
    return {"clouds": chosen}


def pose_error(runs, fig, opts):
    square = runs / "square"
    estimates = [("SLAM_POSE", "slam", "C0"), ("ODOMETRY", "odometry", "C1")]
    (ax_pos, ax_pos_slam), (ax_head, ax_head_slam) = fig.subplots(2, 2, sharex=True,
                                                                  width_ratios=[1.6, 1])
    t0 = None
    summary = {}
    for channel, stem, colour in estimates:
        e = table(square / f"{stem}_errors.csv")
        rms = read_json(square / f"{stem}_rms.json")
        clock = [k for k in ("log-time", "lidar-offset", "lag-corrected", "retimed") if k in rms][0]
        r = rms[clock]
        if t0 is None:
            t0 = e["utime"][0]
        t = seconds(e["utime"], t0)
        axes = [ax_pos, ax_head] + ([ax_pos_slam, ax_head_slam] if channel == "SLAM_POSE" else [])
        for ax in axes[0::2]:
            ax.plot(t, 100 * e["error_m"], color=colour, lw=1,
                    label=f"{channel}: RMS {100 * r['rms_distance_m']:.1f} cm, "
                          f"max {100 * r['max_distance_m']:.1f} cm")
        for ax in axes[1::2]:
            ax.plot(t, np.degrees(e["heading_error_rad"]), color=colour, lw=1,
                    label=f"{channel}: RMS {math.degrees(r['rms_heading_rad']):.2f} deg")
        summary[channel] = {"clock": clock, "alignment": rms["alignment"]}
    for ax in (ax_pos, ax_pos_slam):
        ax.set_ylabel("position error [cm]")
    for ax in (ax_head, ax_head_slam):
        ax.set_ylabel("heading error [deg]\n(estimate - truth)")
        ax.set_xlabel("time [s]")
    ax_pos.set_title("distance from the true position", fontsize=9)
    ax_head.set_title("heading error, wrapped to (-180, 180]", fontsize=9)
    ax_pos_slam.set_title("SLAM_POSE alone, to scale", fontsize=9)
    ax_head_slam.set_title("SLAM_POSE alone, to scale", fontsize=9)
    for ax in (ax_pos, ax_head, ax_pos_slam, ax_head_slam):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    s = summary["SLAM_POSE"]
    fig.suptitle(f"SLAM vs odometry: error against TRUE_POSE over time ({square_run(opts.config)})\n"
                 f"botlab-log rms, clock {s['clock']} (each estimate at its utime), truth aligned at "
                 f"the first pose ({s['alignment']})", fontsize=11)
    return summary


def obstacle_distances(runs, fig, opts):
    explore = runs / "explore"
    d = table(explore / "distances.csv")
    w, h = int(d["cell_x"].max()) + 1, int(d["cell_y"].max()) + 1
    dist = d["distance_m"].reshape(h, w)
    odds = d["log_odds"].reshape(h, w)
    mpc = d["x_m"][1] - d["x_m"][0]
    extent = (d["x_m"][0] - mpc / 2, d["x_m"][0] + (w - 0.5) * mpc,
              d["y_m"][0] - mpc / 2, d["y_m"][0] + (h - 0.5) * mpc)
    free = np.where(odds < 0, dist, np.nan)
    grid_spec = fig.add_gridspec(2, 1, height_ratios=[1, 0.07])
    ax = fig.add_subplot(grid_spec[0])
    image = ax.imshow(free, origin="lower", extent=extent, cmap="viridis", interpolation="nearest",
                      vmin=0.0)
    classes = np.where(odds > 0, 1.0, np.where(odds == 0, 0.0, np.nan))
    ax.imshow(classes, origin="lower", extent=extent, interpolation="nearest",
              cmap=ListedColormap(["#bdbdbd", "black"]), vmin=0, vmax=1)
    x = d["x_m"][:w]
    y = d["y_m"][::w]
    contour = ax.contour(x, y, free, levels=[opts.robot_radius], colors="white", linewidths=1.0,
                         linestyles="--")
    fig.colorbar(image, ax=ax, label="distance to the nearest obstacle cell [m]")
    legend_axes(fig, grid_spec[1], [
        Patch(facecolor="black", label="occupied"),
        Patch(facecolor="#bdbdbd", label="unknown (an obstacle to the planner)"),
        plt.Line2D([], [], color="0.3", ls="--", label=f"{opts.robot_radius:g} m, the planner's clearance "
                                                        "radius: A* stays inside the dashed lines")], ncol=2)
    del contour
    ax.set_xlabel("x [m] (map frame)")
    ax.set_ylabel("y [m] (map frame)")
    ax.set_aspect("equal")
    largest = float(np.nanmax(free))
    ax.set_title(f"largest distance {largest:.2f} m; cells with unknown or occupied log-odds "
                 f"(>= 0) are obstacles", fontsize=9)
    fig.suptitle("Obstacle distance grid of the explored map (botlab-map distances)")
    return {"largest_distance_m": round(largest, 4), "free_cells": int(np.sum(odds < 0)),
            "robot_radius_m": opts.robot_radius}


def path_lengths(paths):
    """Per CONTROLLER_PATH message (rows grouped by log timestamp): its rows and length [m]."""
    out = []
    stamps = paths["log_timestamp_us"]
    for stamp in np.unique(stamps):
        rows = np.flatnonzero(stamps == stamp)
        x, y = paths["x"][rows], paths["y"][rows]
        ok = ~np.isnan(x)
        length = float(np.sum(np.hypot(np.diff(x[ok]), np.diff(y[ok])))) if ok.sum() > 1 else 0.0
        out.append({"stamp": stamp, "rows": rows[ok], "length_m": length})
    return out


def astar_path(runs, fig, opts):
    explore = runs / "explore"
    grid = GridMap(explore / "map.map")
    paths = table(explore / "paths.csv")
    truth = table(explore / "true_pose.csv")
    slam = table(explore / "slam_pose.csv")
    messages = path_lengths(paths)
    t0 = truth["log_timestamp_us"][0]
    grid_spec = fig.add_gridspec(2, 2, height_ratios=[1, 0.1])
    ax_all, ax_one = fig.add_subplot(grid_spec[0, 0]), fig.add_subplot(grid_spec[0, 1])
    draw_map(ax_all, grid)
    colours = plt.get_cmap("plasma")
    sent_s = [seconds(m["stamp"], t0) for m in messages]
    t_end = max(seconds(truth["log_timestamp_us"][-1], t0), 1e-9)
    for m, s in zip(messages, sent_s):
        if len(m["rows"]):
            ax_all.plot(paths["x"][m["rows"]], paths["y"][m["rows"]], "-", lw=1.2,
                        color=colours(s / t_end))
    ax_all.plot(truth["x"], truth["y"], "k-", lw=0.5, alpha=0.6, label="driven (TRUE_POSE)")
    ax_all.plot([], [], "-", color=colours(0.5), label="A* paths (CONTROLLER_PATH)")
    ax_all.plot(truth["x"][0], truth["y"][0], "o", color="C2", ms=7, label="start / home")
    zoom_to_known(ax_all, grid, 0.2)
    mappable = plt.cm.ScalarMappable(cmap=colours, norm=plt.Normalize(0, t_end))
    fig.colorbar(mappable, ax=ax_all, shrink=0.8, label="time the path was sent [s]")
    legend_axes(fig, grid_spec[1, 0], ax_all.get_legend_handles_labels()[0] + MAP_LEGEND)
    nonempty = sum(1 for m in messages if len(m["rows"]))
    ax_all.set_title(f"every path of the exploration: {len(messages)} CONTROLLER_PATH messages, "
                     f"{len(messages) - nonempty} of them empty (stop)", fontsize=9)

    # What the robot drove while each path was the current one (from its message to the next).
    ends = [m["stamp"] for m in messages[1:]] + [truth["log_timestamp_us"][-1] + 1]
    for m, end in zip(messages, ends):
        m["during"] = (truth["log_timestamp_us"] >= m["stamp"]) & (truth["log_timestamp_us"] < end)
        m["during_slam"] = (slam["log_timestamp_us"] >= m["stamp"]) & (slam["log_timestamp_us"] < end)
        m["end_error_m"] = float("inf")
        if len(m["rows"]) and m["during"].any():
            last = np.flatnonzero(m["during"])[-1]
            m["end_error_m"] = float(np.hypot(truth["x"][last] - paths["x"][m["rows"][-1]],
                                              truth["y"][last] - paths["y"][m["rows"][-1]]))
    # Of the paths the robot drove to their end (within 5 cm of the goal; exploration drops a path
    # whose frontier was seen on the way), the one with the most waypoints (turns show how the
    # path is followed), then the longest; of all paths when none was.
    done = [k for k, m in enumerate(messages) if m["end_error_m"] < 0.05]
    pool = done if done else range(len(messages))
    k = max(pool, key=lambda i: (len(messages[i]["rows"]), messages[i]["length_m"]))
    m = messages[k]
    during, during_slam = m["during"], m["during_slam"]
    draw_map(ax_one, grid)
    px, py = paths["x"][m["rows"]], paths["y"][m["rows"]]
    ax_one.plot(px, py, "o-", color="C3", lw=1.5, ms=4, label=f"A* path: {len(px)} waypoints")
    ax_one.plot(truth["x"][during], truth["y"][during], "k-", lw=1.2, label="driven (TRUE_POSE)")
    ax_one.plot(slam["x"][during_slam], slam["y"][during_slam], "--", color="C0", lw=1,
                label="SLAM_POSE (what the controller followed)")
    ax_one.plot(px[0], py[0], "s", color="C3", ms=7, label="path start")
    ax_one.plot(px[-1], py[-1], "*", color="C3", ms=12, label="goal")
    zoom_to(ax_one, np.concatenate([px, truth["x"][during]]), np.concatenate([py, truth["y"][during]]),
            0.35)
    driven = float(np.sum(np.hypot(np.diff(truth["x"][during]), np.diff(truth["y"][during]))))
    end_error = m["end_error_m"]
    what = ("the path with the most waypoints driven to its goal" if done
            else "the path with the most waypoints (none was driven to its goal)")
    ax_one.set_title(f"{what}: message {k + 1} of {len(messages)}, sent at {sent_s[k]:.1f} s, "
                     f"{m['length_m']:.2f} m;\ndriven {driven:.2f} m, ending {100 * end_error:.1f} cm "
                     f"from its goal (true pose)", fontsize=9)
    legend_axes(fig, grid_spec[1, 1], ax_one.get_legend_handles_labels()[0])
    for ax in (ax_all, ax_one):
        ax.grid(True, alpha=0.3)
    fig.suptitle("A* paths and the driven path (botlab explore, final SLAM map)")
    return {"paths": len(messages), "nonempty_paths": nonempty, "shown_path": k + 1,
            "shown_path_sent_s": round(sent_s[k], 2), "shown_path_m": round(m["length_m"], 3),
            "shown_path_waypoints": int(len(px)), "driven_m": round(driven, 3),
            "end_error_m": round(end_error, 4), "shown_path_reached_goal": bool(done),
            "paths_driven_to_goal": len(done)}


def explored_map(runs, fig, opts):
    explore = runs / "explore"
    report = read_json(explore / "report.json")
    grid = GridMap(explore / "map.map")
    world = GridMap(opts.world)
    truth = table(explore / "true_pose.csv")
    ax = fig.subplots()
    draw_map(ax, grid)
    x = world.origin[0] + (np.arange(world.width) + 0.5) * world.mpc
    y = world.origin[1] + (np.arange(world.height) + 0.5) * world.mpc
    ax.contour(x, y, (world.cells > 0).astype(float), levels=[0.5], colors="C3", linewidths=0.8)
    ax.plot(truth["x"], truth["y"], "-", color="C2", lw=0.7, label="driven (TRUE_POSE)")
    ax.plot(report["start"][0], report["start"][1], "o", color="C0", ms=7, label="start / home")
    handles = ax.get_legend_handles_labels()[0]
    handles.append(plt.Line2D([], [], color="C3", lw=0.8, label="true walls (outline of the world's wall cells)"))
    ax.legend(handles=handles + MAP_LEGEND, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{report['final_state']} after {report['sim_time_s']:.0f} s simulated: explored "
                 f"{100 * report['explored_fraction']:.1f}% of the reachable free space, map agreement "
                 f"{100 * report['map_agreement']:.1f}% ({100 * report['map_agreement_off_wall_faces']:.1f}% "
                 f"off wall faces)", fontsize=8)
    fig.suptitle(f"Explored map: {pathlib.Path(report['world']).name}, seed {report['seed']}")
    return {}


FIGURES = {
    "particles-square": (particles_square, (15, 6.5)),
    "pose-error": (pose_error, (11, 7)),
    "obstacle-distances": (obstacle_distances, (8.5, 7)),
    "astar-path": (astar_path, (14, 6.5)),
    "explored-map": (explored_map, (10, 7)),
}


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("name", choices=list(FIGURES))
    parser.add_argument("runs", type=pathlib.Path, help="folder holding square/ and explore/")
    parser.add_argument("out", type=pathlib.Path, help="folder for NAME.png")
    opts = parser.parse_args(argv[1:])
    opts.config = read_json(opts.runs / "config.json")
    opts.robot_radius = opts.config["robot_radius_m"]
    root = pathlib.Path(__file__).resolve().parents[2]
    opts.world = root / opts.config["explore_world"]
    plot, size = FIGURES[opts.name]
    fig = plt.figure(figsize=size, layout="constrained")
    chosen = plot(opts.runs, fig, opts)
    opts.out.mkdir(parents=True, exist_ok=True)
    png = opts.out / f"{opts.name}.png"
    fig.savefig(png, dpi=110)
    sidecar = opts.runs / "figures.json"
    merged = read_json(sidecar) if sidecar.exists() else {}
    merged[opts.name] = chosen
    sidecar.write_text(json.dumps(merged, indent=1) + "\n")
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
