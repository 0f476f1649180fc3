#!/usr/bin/python3
"""The table of slam_course_logs.sh runs: one column per run folder, one row per measure of
botlab/slam/README.md, each cell "mean / worst (sd)" over the seeds (worst: the largest error, the
smallest agreement). Writes Markdown on stdout and, with --json FILE, every number.

Usage: slam_course_logs_table.py DIR [DIR ...] [--json FILE]   (DIR = OUT_DIR/LABEL of the script)
"""
import glob
import json
import math
import os
import re
import sys

SECTIONS = [("as logged", "accuracy"),
            ("centre, first pose", "accuracy_truth_at_rotation_centre"),
            ("centre, best fit", "accuracy_truth_at_rotation_centre_best_fit")]
CLOCKS = ["log-time", "lidar-offset", "lag-corrected", "retimed"]


def load(directory, stem):
    """Reports STEM-<seed>.json (sorted by seed) or STEM.json."""
    paths = glob.glob(os.path.join(directory, stem + "-*.json"))
    if paths:
        paths.sort(key=lambda p: int(re.search(r"-(\d+)\.json$", p).group(1)))
    elif os.path.exists(os.path.join(directory, stem + ".json")):
        paths = [os.path.join(directory, stem + ".json")]
    reports = []
    for p in paths:
        with open(p) as f:
            reports.append(json.load(f))
    return reports


def cpu_times(directory, stem):
    """User + system seconds of each seed's run (STEM-<seed>.time: 'user system wall')."""
    paths = glob.glob(os.path.join(directory, stem + "-*.time"))
    paths.sort(key=lambda p: int(re.search(r"-(\d+)\.time$", p).group(1)))
    times = []
    for p in paths:
        with open(p) as f:
            fields = f.read().split()
        times.append(float(fields[0]) + float(fields[1]) if len(fields) >= 2 else None)
    return times


def dig(report, *keys):
    for k in keys:
        if not isinstance(report, dict) or k not in report:
            return None
        report = report[k]
    return report


def stats(values, higher_is_better):
    values = [v for v in values if v is not None]
    if not values:
        return None
    mean = sum(values) / len(values)
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else 0.0
    worst = min(values) if higher_is_better else max(values)
    return {"mean": mean, "worst": worst, "sd": sd, "n": len(values), "min": min(values), "max": max(values)}


def measures(directory):
    """(group, name, higher_is_better, values over seeds) for one run folder."""
    rows = []
    full = load(directory, "square-full")
    loc = load(directory, "square-loc")
    for group, stem, reports in (("square full SLAM", "square-full", full), ("square localization only", "square-loc", loc)):
        for label, section in SECTIONS:
            for clock in CLOCKS:
                rows.append((group, f"{label}, {clock} [m]", False,
                             [dig(r, section, clock, "slam", "rms_distance_m") for r in reports]))
                rows.append((group, f"{label}, {clock} heading [rad]", False,
                             [dig(r, section, clock, "slam", "rms_heading_rad") for r in reports]))
        rows.append((group, "final pose vs rotation centre (retimed) [m]", False,
                     [dig(r, "accuracy_truth_at_rotation_centre", "retimed", "slam", "final_distance_m") for r in reports]))
        rows.append((group, "final pose vs marker as logged (retimed) [m]", False,
                     [dig(r, "accuracy", "retimed", "slam", "final_distance_m") for r in reports]))
        rows.append((group, "scan-to-map residual [m]", False, [dig(r, "scan_to_map_residual", "rms_m") for r in reports]))
        rows.append((group, "scans processed", True, [dig(r, "scans", "processed") for r in reports]))
        rows.append((group, "update p50 [ms] (shared machine)", False, [dig(r, "update_time_ms", "p50") for r in reports]))
        rows.append((group, "wall time [s] (shared machine)", False, [dig(r, "wall_time_s") for r in reports]))
        rows.append((group, "CPU time, whole run [s]", False, cpu_times(directory, stem)))
    rows.append(("square full SLAM", "map vs drive_square as is", True,
                 [dig(r, "map_agreement", "agreement") for r in full]))
    rows.append(("square full SLAM", "map vs drive_square registered", True,
                 [dig(r, "map_agreement", "aligned_agreement") for r in full]))
    for log, stem in (("sweep_convex", "convex"), ("offcenter", "offcenter")):
        mapping = load(directory, f"{stem}-mapping")
        rows.append(("stationary", f"{log} mapping only vs staff map as is", True,
                     [dig(r, "map_agreement", "agreement") for r in mapping]))
        rows.append(("stationary", f"{log} mapping only vs staff map registered", True,
                     [dig(r, "map_agreement", "aligned_agreement") for r in mapping]))
        drift = load(directory, f"{stem}-full")
        rows.append(("stationary", f"{log} full SLAM drift [m]", False, [dig(r, "drift_from_first_pose_m") for r in drift]))
        rows.append(("stationary", f"{log} full SLAM log-time RMS [m]", False,
                     [dig(r, "accuracy", "log-time", "slam", "rms_distance_m") for r in drift]))
    return rows


def reference_rows(directory):
    """The logged estimates (the staff's SLAM_POSE, ODOMETRY) and the retimed truth: seed-free."""
    rows = []
    for group, stem in (("square full SLAM", "square-full"), ("square localization only", "square-loc")):
        reports = load(directory, stem)
        if not reports:
            continue
        r = reports[0]
        for label, section in SECTIONS:
            for clock in CLOCKS:
                cells = []
                for channel in ("SLAM_POSE_INPUT", "ODOMETRY", "TRUTH_RETIMED"):
                    v = dig(r, section, clock, channel, "rms_distance_m")
                    cells.append("-" if v is None else f"{v:.4f}")
                rows.append((group, f"{label}, {clock} [m]", cells))
    return rows


def fmt(s, higher_is_better):
    if s is None:
        return "-"
    if s["n"] == 1:
        return f"{s['mean']:.4f}"
    return f"{s['mean']:.4f} / {s['worst']:.4f} ({s['sd']:.4f})"


def main(argv):
    json_out = None
    if "--json" in argv:
        i = argv.index("--json")
        json_out = argv[i + 1]
        del argv[i:i + 2]
    dirs = argv[1:]
    if not dirs:
        sys.exit(__doc__)
    names = [os.path.basename(os.path.normpath(d)) for d in dirs]
    columns = [measures(d) for d in dirs]
    summary = {"runs": {}, "measures": []}
    for name, d in zip(names, dirs):
        run_txt = os.path.join(d, "run.txt")
        summary["runs"][name] = open(run_txt).read() if os.path.exists(run_txt) else ""
    print("| group | measure | " + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    for i, (group, name, higher, _) in enumerate(columns[0]):
        cells, entry = [], {"group": group, "measure": name, "higher_is_better": higher}
        for run, col in zip(names, columns):
            s = stats(col[i][3], higher)
            entry[run] = s
            cells.append(fmt(s, higher))
        if all(c == "-" for c in cells):
            continue
        summary["measures"].append(entry)
        print(f"| {group} | {name} | " + " | ".join(cells) + " |")
    print()
    print("Logged estimates (same for every run; from " + names[0] + "): staff SLAM_POSE / ODOMETRY / retimed truth")
    print()
    print("| group | measure | staff | odometry | retimed truth |")
    print("|---|---|---|---|---|")
    for group, name, cells in reference_rows(dirs[0]):
        print(f"| {group} | {name} | " + " | ".join(cells) + " |")
    for name, d in zip(names, dirs):
        print(f"\n{name}: " + summary["runs"][name].strip().replace("\n", "; "))
    if json_out:
        with open(json_out, "w") as f:
            json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main(sys.argv)
