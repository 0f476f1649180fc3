"""BotLab LCM log -> MCAP with Foxglove's well-known schemas, written by Foxglove's own SDK
(foxglove-sdk: chunked, zstd-compressed, indexed). Run by `botlab-log export FILE.log --mcap
OUT.mcap`, which has already read the log with the project's one log reader (damage reported,
damaged events dropped) and hands this program a clean log.

usage: export_mcap.py --lcm-python DIR [--lidar-convention clockwise|counterclockwise]
                      [--report REPORT.json] IN.log OUT.mcap

Topics are the LCM channel names; each message keeps its log time (the LCM event timestamp)
as the MCAP log time, and its utime as the Foxglove timestamp. README.md beside this file gives
the mapping; in short:
  lidar_t            -> foxglove.LaserScan (frame base_link; bearings counter-clockwise, each ray
                        in the nearest of equally spaced bins, empty bins NaN)
  occupancy_grid_t   -> foxglove.Grid (frame map; one int8 field "log_odds")
  pose_xyt_t         -> foxglove.PoseInFrame (ODOMETRY, MBOT_ODOMETRY in frame odom, others in map)
  particles_t        -> foxglove.PosesInFrame (frame map; weights in SLAM_PARTICLES_WEIGHTS)
  robot_path_t       -> foxglove.SceneUpdate with one line strip (frame map)
  /tf                -> foxglove.FrameTransform odom -> base_link (each ODOMETRY, or MBOT_ODOMETRY
                        when that comes first) and
                        map -> odom (each SLAM_POSE, against the odometry at its utime)
  any other known type (BotLab's or the current MBot's) -> JSON with a JSON schema
  unknown fingerprints -> skipped and listed
"""
import argparse
import bisect
import importlib
import json
import math
import os
import sys

import foxglove
import lcm
from foxglove import messages as fm
from foxglove.channels import (FrameTransformChannel, GridChannel, LaserScanChannel, PoseInFrameChannel,
                               PosesInFrameChannel, SceneUpdateChannel)
from foxglove.mcap import MCAPCompression, MCAPWriteOptions

TF_TOPIC = "/tf"
ODOMETRY_CHANNELS = ("ODOMETRY", "MBOT_ODOMETRY")  # BotLab's and the current MBot's (same bytes)


def load_types(lcm_python):
    """Fingerprint (8 bytes) -> (package.name, class) for every generated type in DIR."""
    sys.path.insert(0, lcm_python)
    types = {}
    for package in ("lcmtypes", "mbot_lcm_msgs"):  # BotLab's first: it wins a shared fingerprint
        folder = os.path.join(lcm_python, package)
        if not os.path.isdir(folder):
            raise SystemExit(f"export_mcap: no generated LCM Python bindings in {folder}")
        for file_name in sorted(os.listdir(folder)):
            if not file_name.endswith(".py") or file_name.startswith("_"):
                continue
            name = file_name[:-3]
            cls = getattr(importlib.import_module(f"{package}.{name}"), name)
            types.setdefault(cls._get_packed_fingerprint(), (f"{package}.{name}", cls))
    return types


MAX_STAMP_US = (2**32 - 1) * 1_000_000  # Foxglove's Timestamp: uint32 seconds


class Stamps:
    """Foxglove Timestamps from LCM utimes [us]. A utime outside Foxglove's range (negative, or
    past 2106: real logs have garbage in some) is replaced by the message's log time, and counted
    per topic."""

    def __init__(self):
        self.replaced = {}

    def __call__(self, topic, utime_us, log_time_ns):
        utime_us = int(utime_us)
        if not 0 <= utime_us <= MAX_STAMP_US:
            self.replaced[topic] = self.replaced.get(topic, 0) + 1
            utime_us = log_time_ns // 1000
        return fm.Timestamp(utime_us // 1_000_000, (utime_us % 1_000_000) * 1000)


def yaw_quaternion(theta):
    return fm.Quaternion(x=0.0, y=0.0, z=math.sin(theta / 2.0), w=math.cos(theta / 2.0))


def planar_pose(x, y, theta):
    return fm.Pose(position=fm.Vector3(x=float(x), y=float(y), z=0.0), orientation=yaw_quaternion(float(theta)))


def wrap(angle):
    """Into (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def scan_bearings(thetas, clockwise):
    """The rays' bearings counter-clockwise from +x (Foxglove's convention), unwrapped in
    measurement order so that a whole turn reads as one sweep."""
    if not thetas:
        return []
    bearings = [-thetas[0] if clockwise else thetas[0]]
    for previous, current in zip(thetas, thetas[1:]):
        step = wrap((previous - current) if clockwise else (current - previous))
        bearings.append(bearings[-1] + step)
    return bearings


class BinnedScan:
    def __init__(self, start, end, count, bins, max_error):
        self.start, self.end, self.count, self.bins, self.max_error = start, end, count, bins, max_error


def bin_rays(bearings):
    """Foxglove's LaserScan has equally spaced rays; a real lidar's are not (the Sweep's steps
    vary from 0.025 to 0.038 rad within one turn). Each ray goes to the nearest of equally spaced
    bins as fine as the scan's smallest step (so no two rays share one), capped at 4 bins per ray;
    bins no ray fell into read NaN. Returns the bins (None for a ray that found its bin taken,
    possible only under the cap) and the worst distance of a ray from its bin's bearing [rad]."""
    n = len(bearings)
    if n < 2:
        b = bearings[0] if bearings else 0.0
        return BinnedScan(b, b, n, list(range(n)), 0.0)
    # A sweep may run either way (a Sweep's bearings rise, an RPLidar's fall): bin along it.
    direction = 1.0 if bearings[-1] >= bearings[0] else -1.0
    along = [direction * (b - bearings[0]) for b in bearings]
    span = along[-1]
    steps = [b - a for a, b in zip(along, along[1:]) if b - a > 0]
    if span <= 0 or not steps:  # every ray at one bearing: one bin
        return BinnedScan(bearings[0], bearings[0], 1, [0] + [None] * (n - 1),
                          max(abs(b - bearings[0]) for b in bearings))
    step = max(min(steps), span / (4 * n))
    count = int(round(span / step)) + 1
    step = span / (count - 1)
    bins, taken, max_error = [], set(), 0.0
    for u in along:
        k = min(count - 1, max(0, int(round(u / step))))
        if k in taken:
            bins.append(None)
            continue
        taken.add(k)
        bins.append(k)
        max_error = max(max_error, abs(u - k * step))
    return BinnedScan(bearings[0], bearings[-1], count, bins, max_error)


def plain(value):
    """A decoded LCM message as JSON-able dicts and lists."""
    if hasattr(value, "__slots__"):
        return {slot: plain(getattr(value, slot)) for slot in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # JSON has no NaN / infinity
    return value


def json_schema_of(type_name, sample):
    """A JSON schema for messages shaped like `sample` (types from the values)."""

    def schema(value):
        if isinstance(value, bool):
            return {"type": "boolean"}
        if isinstance(value, int):
            return {"type": "integer"}
        if isinstance(value, float):
            return {"type": "number"}
        if isinstance(value, str):
            return {"type": "string"}
        if isinstance(value, list):
            return {"type": "array", "items": schema(value[0]) if value else {}}
        if isinstance(value, dict):
            return {"type": "object", "properties": {k: schema(v) for k, v in value.items()}}
        return {}

    s = schema(sample)
    s["title"] = type_name
    return s


class Exporter:
    def __init__(self, context, clockwise):
        self.context = context
        self.clockwise = clockwise
        self.stamp = Stamps()
        self.channels = {}      # (topic, schema) -> channel: a topic may carry two types (MBOT_IMU)
        self.counts = {}        # topic -> messages written
        self.skipped = {}       # channel -> {"fingerprint": hex, "events": n}
        self.undecodable = {}   # channel -> n
        self.max_bearing_error = 0.0  # rad: a ray's bearing against its bin's, worst case
        self.rays_merged = 0          # rays that shared a bin with an earlier one (dropped)
        self.odometry_channel = None       # the first of ODOMETRY / MBOT_ODOMETRY met: the tf's source
        self.odometry_utimes = []          # robot clock [us], sorted as they come
        self.odometry_poses = []

    def write(self, topic, make, message, log_time_ns, schema=None):
        key = (topic, schema or type(message).__name__)
        if key not in self.channels:
            self.channels[key] = make()
        self.channels[key].log(message, log_time=log_time_ns)
        self.counts[topic] = self.counts.get(topic, 0) + 1

    def laser_scan(self, topic, m, log_time_ns):
        n = m.num_ranges
        bearings = scan_bearings(list(m.thetas[:n]), self.clockwise)
        if bearings:  # the sweep moved by whole turns so that it starts in [0, 2 pi)
            turns = math.floor(bearings[0] / (2.0 * math.pi))
            bearings = [b - turns * 2.0 * math.pi for b in bearings]
        binned = bin_rays(bearings)
        ranges = [math.nan] * binned.count
        intensities = [0.0] * binned.count
        for i, k in enumerate(binned.bins):
            if k is None:
                self.rays_merged += 1
                continue
            ranges[k] = float(m.ranges[i])
            intensities[k] = float(m.intensities[i])
        self.max_bearing_error = max(self.max_bearing_error, binned.max_error)
        scan = fm.LaserScan(timestamp=self.stamp(topic, m.utime, log_time_ns), frame_id="base_link",
                            pose=planar_pose(0, 0, 0), start_angle=binned.start, end_angle=binned.end,
                            ranges=ranges, intensities=intensities)
        self.write(topic, lambda: LaserScanChannel(topic, context=self.context), scan, log_time_ns)

    def grid(self, topic, m, log_time_ns):
        cells = bytes((c & 0xFF) for c in m.cells[:m.num_cells])
        g = fm.Grid(timestamp=self.stamp(topic, m.utime, log_time_ns), frame_id="map", pose=planar_pose(m.origin_x, m.origin_y, 0.0),
                    column_count=m.width, cell_size=fm.Vector2(x=float(m.meters_per_cell), y=float(m.meters_per_cell)),
                    row_stride=m.width, cell_stride=1,
                    fields=[fm.PackedElementField(name="log_odds", offset=0, type=fm.PackedElementFieldNumericType.Int8)],
                    data=cells)
        self.write(topic, lambda: GridChannel(topic, context=self.context), g, log_time_ns)

    def pose(self, topic, m, log_time_ns):
        odometry = topic in ODOMETRY_CHANNELS
        if odometry and self.odometry_channel is None:
            self.odometry_channel = topic
        p = fm.PoseInFrame(timestamp=self.stamp(topic, m.utime, log_time_ns), frame_id="odom" if odometry else "map",
                           pose=planar_pose(m.x, m.y, m.theta))
        self.write(topic, lambda: PoseInFrameChannel(topic, context=self.context), p, log_time_ns)
        if topic == self.odometry_channel:
            self.odometry_utimes.append(m.utime)
            self.odometry_poses.append((m.x, m.y, m.theta))
            self.transform("odom", "base_link", m.utime, (m.x, m.y, m.theta), log_time_ns)
        elif topic == "SLAM_POSE":
            # map -> odom = slam pose (map -> base) composed with the inverse of odometry
            # (odom -> base) at the same robot time: the latest odometry at or before it.
            i = bisect.bisect_right(self.odometry_utimes, m.utime) - 1
            ox, oy, ot = self.odometry_poses[i] if i >= 0 else (0.0, 0.0, 0.0)
            t = m.theta - ot
            c, s = math.cos(t), math.sin(t)
            self.transform("map", "odom", m.utime, (m.x - (c * ox - s * oy), m.y - (s * ox + c * oy), t), log_time_ns)

    def transform(self, parent, child, utime, xyt, log_time_ns):
        x, y, theta = xyt
        tf = fm.FrameTransform(timestamp=self.stamp(TF_TOPIC, utime, log_time_ns), parent_frame_id=parent, child_frame_id=child,
                               translation=fm.Vector3(x=float(x), y=float(y), z=0.0), rotation=yaw_quaternion(float(theta)))
        self.write(TF_TOPIC, lambda: FrameTransformChannel(TF_TOPIC, context=self.context), tf, log_time_ns)

    def particles(self, topic, m, log_time_ns):
        poses = [planar_pose(p.pose.x, p.pose.y, p.pose.theta) for p in m.particles[:m.num_particles]]
        self.write(topic, lambda: PosesInFrameChannel(topic, context=self.context),
                   fm.PosesInFrame(timestamp=self.stamp(topic, m.utime, log_time_ns), frame_id="map", poses=poses), log_time_ns)
        weights_topic = topic + "_WEIGHTS"
        weights = {"utime": m.utime, "weights": [p.weight for p in m.particles[:m.num_particles]]}
        self.json(weights_topic, "botlab.particle_weights", weights, log_time_ns)

    def path(self, topic, m, log_time_ns):
        points = [fm.Point3(x=float(p.x), y=float(p.y), z=0.0) for p in m.path[:m.path_length]]
        line = fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineStrip, pose=planar_pose(0, 0, 0), thickness=0.02,
                                scale_invariant=False, points=points, color=fm.Color(r=0.1, g=0.8, b=0.2, a=1.0))
        entity = fm.SceneEntity(timestamp=self.stamp(topic, m.utime, log_time_ns), frame_id="map", id=topic, lines=[line])
        self.write(topic, lambda: SceneUpdateChannel(topic, context=self.context),
                   fm.SceneUpdate(entities=[entity]), log_time_ns)

    def json(self, topic, type_name, value, log_time_ns):
        make = lambda: foxglove.Channel(topic, schema=json_schema_of(type_name, value), message_encoding="json",
                                        context=self.context)
        self.write(topic, make, value, log_time_ns, schema=type_name)

    def event(self, channel, type_name, message, log_time_ns):
        short = type_name.split(".", 1)[1]
        if type_name.startswith("lcmtypes."):
            handler = {"lidar_t": self.laser_scan, "occupancy_grid_t": self.grid, "pose_xyt_t": self.pose,
                       "odometry_t": self.pose, "particles_t": self.particles, "robot_path_t": self.path}.get(short)
            if handler:
                handler(channel, message, log_time_ns)
                return
        self.json(channel, type_name, plain(message), log_time_ns)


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
    exporter = Exporter(context, args.lidar_convention == "clockwise")
    options = MCAPWriteOptions(compression=MCAPCompression.Zstd, chunk_size=1 << 20)
    writer = foxglove.open_mcap(args.mcap, allow_overwrite=True, context=context, writer_options=options)
    events = 0
    for event in lcm.EventLog(args.log, "r"):
        events += 1
        known = types.get(event.data[:8])
        if known is None:
            entry = exporter.skipped.setdefault(event.channel, {"fingerprint": event.data[:8].hex(), "events": 0})
            entry["events"] += 1
            continue
        type_name, cls = known
        try:
            message = cls.decode(event.data)
        except Exception:  # a fingerprint that matches but bytes that do not decode
            exporter.undecodable[event.channel] = exporter.undecodable.get(event.channel, 0) + 1
            continue
        exporter.event(event.channel, type_name, message, event.timestamp * 1000)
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
