"""BotLab's LCM messages as Foxglove's well-known schemas: the one mapping that both the MCAP
exporter (export_mcap.py) and the live server (live_server.py) use. README.md beside this file
gives it in a table; in short:
  lidar_t            -> foxglove.LaserScan (frame base_link; bearings counter-clockwise, each ray
                        in the nearest of equally spaced bins, empty bins NaN)
  occupancy_grid_t   -> foxglove.Grid (frame map; one int8 field "log_odds")
  pose_xyt_t         -> foxglove.PoseInFrame (ODOMETRY, MBOT_ODOMETRY in frame odom, others in map)
  particles_t        -> foxglove.PosesInFrame (frame map; weights in SLAM_PARTICLES_WEIGHTS)
  robot_path_t       -> foxglove.SceneUpdate with one line strip (frame map)
  /tf                -> foxglove.FrameTransform odom -> base_link (each ODOMETRY, or MBOT_ODOMETRY
                        when that comes first) and map -> odom (each SLAM_POSE, against the
                        odometry at its utime)
  any other known type (BotLab's or the current MBot's) -> JSON with a JSON schema
  unknown fingerprints -> skipped and counted
"""
import bisect
import importlib
import math
import os
import sys

import foxglove
from foxglove import messages as fm
from foxglove.channels import (FrameTransformChannel, GridChannel, LaserScanChannel, PoseInFrameChannel,
                               PosesInFrameChannel, SceneUpdateChannel)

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


class LcmToFoxglove:
    """Writes decoded LCM messages to Foxglove channels of one SDK context (an MCAP file, a
    WebSocket server, or both: whatever sinks the context has)."""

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

    def advertise(self, topic, type_name, cls=None):
        """Creates the channel that messages of `type_name` on `topic` will use, before the first
        one arrives: a live client then hears a topic's first message too (a channel made on
        its first message is advertised only as that message goes out). `cls`: the LCM class,
        for the JSON schema of types without a Foxglove schema."""
        short = type_name.split(".", 1)[1] if "." in type_name else type_name
        context = self.context
        well_known = {
            "lidar_t": ("LaserScan", lambda: LaserScanChannel(topic, context=context)),
            "occupancy_grid_t": ("Grid", lambda: GridChannel(topic, context=context)),
            "pose_xyt_t": ("PoseInFrame", lambda: PoseInFrameChannel(topic, context=context)),
            "odometry_t": ("PoseInFrame", lambda: PoseInFrameChannel(topic, context=context)),
            "particles_t": ("PosesInFrame", lambda: PosesInFrameChannel(topic, context=context)),
            "robot_path_t": ("SceneUpdate", lambda: SceneUpdateChannel(topic, context=context)),
            "FrameTransform": ("FrameTransform", lambda: FrameTransformChannel(topic, context=context)),
        }
        if type_name.startswith("lcmtypes.") or short == "FrameTransform":
            if short in well_known:
                key, make = well_known[short]
                if (topic, key) not in self.channels:
                    self.channels[(topic, key)] = make()
                return
        if cls is not None and (topic, type_name) not in self.channels:
            sample = plain(cls())
            self.channels[(topic, type_name)] = foxglove.Channel(
                topic, schema=json_schema_of(type_name, sample), message_encoding="json", context=context)

    def event(self, channel, type_name, message, log_time_ns):
        short = type_name.split(".", 1)[1]
        if type_name.startswith("lcmtypes."):
            handler = {"lidar_t": self.laser_scan, "occupancy_grid_t": self.grid, "pose_xyt_t": self.pose,
                       "odometry_t": self.pose, "particles_t": self.particles, "robot_path_t": self.path}.get(short)
            if handler:
                handler(channel, message, log_time_ns)
                return
        self.json(channel, type_name, plain(message), log_time_ns)


def decode_event(types, writer, channel, data, log_time_ns):
    """One LCM message to the writer: decoded by fingerprint, or counted as skipped / undecodable."""
    known = types.get(data[:8])
    if known is None:
        entry = writer.skipped.setdefault(channel, {"fingerprint": data[:8].hex(), "events": 0})
        entry["events"] += 1
        return False
    type_name, cls = known
    try:
        message = cls.decode(data)
    except Exception:  # a fingerprint that matches but bytes that do not decode
        writer.undecodable[channel] = writer.undecodable.get(channel, 0) + 1
        return False
    writer.event(channel, type_name, message, log_time_ns)
    return True
