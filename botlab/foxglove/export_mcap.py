"""BotLab LCM log -> MCAP with Foxglove's well-known schemas, written by Foxglove's own SDK
(foxglove-sdk: chunked, zstd-compressed, indexed). Run by `botlab-log export FILE.log --mcap
OUT.mcap`, which has already read the log with the project's one log reader (damage reported,
damaged events dropped) and hands this program a clean log.

usage: export_mcap.py --lcm-python DIR [--lidar-convention clockwise|counterclockwise]
                      [--report REPORT.json] IN.log OUT.mcap

Topics are the LCM channel names; each message keeps its log time (the LCM event timestamp) as
the MCAP log time, and its utime as the Foxglove timestamp. The mapping: lcm_to_foxglove.py.
"""
import argparse
import json
import sys

import foxglove
import lcm
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

from lcm_to_foxglove import LcmToFoxglove, decode_event, load_types


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("mcap")
    parser.add_argument("--lcm-python", required=True, help="folder with lcm-gen's Python bindings")
    parser.add_argument("--lidar-convention", choices=["clockwise", "counterclockwise"], default="clockwise")
    parser.add_argument("--report", help="write the summary as JSON here")
    args = parser.parse_args()

    types = load_types(args.lcm_python)
    # The SDK warns when a second channel takes an existing topic: on purpose here (MBOT_IMU and
    # MBOT_ENCODERS carry both sets' layouts, each its own MCAP channel under the LCM name).
    foxglove.set_log_level("ERROR")
    context = foxglove.Context()
    exporter = LcmToFoxglove(context, args.lidar_convention == "clockwise")
    options = MCAPWriteOptions(compression=MCAPCompression.Zstd, chunk_size=1 << 20)
    writer = foxglove.open_mcap(args.mcap, allow_overwrite=True, context=context, writer_options=options)
    events = 0
    for event in lcm.EventLog(args.log, "r"):
        events += 1
        decode_event(types, exporter, event.channel, event.data, event.timestamp * 1000)
    writer.close()

    report = {"log": args.log, "mcap": args.mcap, "events": events, "topics": exporter.counts,
              "skipped_unknown_channels": exporter.skipped, "undecodable": exporter.undecodable,
              "lidar_convention": args.lidar_convention, "timestamps_replaced_by_log_time": exporter.stamp.replaced,
              "lidar_max_bearing_error_rad": exporter.max_bearing_error, "lidar_rays_merged": exporter.rays_merged}
    for topic, n in sorted(exporter.counts.items()):
        print(f"  {topic:24s} {n:7d}")
    for channel, entry in sorted(exporter.skipped.items()):
        print(f"  skipped {channel}: {entry['events']} events of unknown type 0x{entry['fingerprint']}")
    for topic, n in sorted(exporter.stamp.replaced.items()):
        print(f"  {topic}: {n} utimes outside Foxglove's range, stamped with the log time instead")
    for channel, n in sorted(exporter.undecodable.items()):
        print(f"  skipped {channel}: {n} events that did not decode")
    print(f"exported {sum(exporter.counts.values())} messages on {len(exporter.counts)} topics from {events} events "
          f"to {args.mcap}; lidar rays placed within {exporter.max_bearing_error:.2e} rad of their bearing, "
          f"{exporter.rays_merged} merged")
    if args.report:
        with open(args.report, "w") as f:
            json.dump(report, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
