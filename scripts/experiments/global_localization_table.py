#!/usr/bin/env python3
"""Issue 17's table from botlab-sim-experiment global-localization runs.

Usage: global_localization_table.py OUT.json RUN_DIR...

Each RUN_DIR is an --out-dir of `botlab-sim-experiment global-localization` (its
global-localization.json). Trials are pooled per world over the runs (e.g. seeds 1-3) and, per
world: trials, false confidences (trials with any scan confident while more than the tolerance
off), confident within the target scans and right from then on (the 20-scan success), confident
at any time within the trial and right from then on (success within the trial's duration),
ambiguous at the end, never confident, disambiguation legs, scans to confident (median / max).
Prints a Markdown table and writes OUT.json.
"""
import json
import statistics
import sys


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 1
    out, runs = sys.argv[1], sys.argv[2:]
    worlds = {}
    for run in runs:
        path = f"{run}/global-localization.json"
        try:
            with open(path) as f:
                j = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            print(f"global_localization_table: skipping {path}: {e}", file=sys.stderr)
            continue
        for t in j["trials"]:
            w = worlds.setdefault(t["world"], {"trials": [], "runs": [], "duration_s": j["settings"]["duration_s"]})
            w["trials"].append(t)
            if run not in w["runs"]:
                w["runs"].append(run)
    rows = {}
    for name, w in worlds.items():
        ts = w["trials"]
        conf = [t["confident_scan"] for t in ts if t["confident_scan"] is not None]
        rows[name] = {
            "runs": w["runs"],
            "duration_s": w["duration_s"],
            "trials": len(ts),
            "false_confidence": sum(t["false_confident_scans"] > 0 for t in ts),
            "success_within_20_scans": sum(t["success"] for t in ts),
            "right_within_duration": sum(t["right_by_end"] for t in ts),
            "ambiguous_at_end": sum(t["ambiguous_at_end"] for t in ts),
            "never_confident": sum(t["confident_scan"] is None for t in ts),
            "trials_with_legs": sum(t["disambiguation_legs"] > 0 for t in ts),
            "legs": sum(t["disambiguation_legs"] for t in ts),
            "collisions": sum(t["collisions"] for t in ts),
            "scans_to_confident_median": statistics.median(conf) if conf else None,
            "scans_to_confident_max": max(conf) if conf else None,
        }
    with open(out, "w") as f:
        json.dump(rows, f, indent=2)
    pct = lambda n, d: f"{n}/{d} ({100.0 * n / d:.1f}%)" if d else "-"
    print("| world | trials | false confidence | success within 20 scans | confident and right within the trial "
          "| ambiguous at the end | trials with disambiguation legs (legs) | scans to confident median / max |")
    print("|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        n = r["trials"]
        med, mx = r["scans_to_confident_median"], r["scans_to_confident_max"]
        scans = "-" if med is None else f"{med:g} / {mx}"
        print(f"| {name} | {n} | {r['false_confidence']} | {pct(r['success_within_20_scans'], n)} | "
              f"{pct(r['right_within_duration'], n)} | {r['ambiguous_at_end']} | {r['trials_with_legs']} ({r['legs']}) | "
              f"{scans} |")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
