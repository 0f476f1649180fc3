"""`botlab-log export FILE.log --mcap OUT.mcap` checked with an independent MCAP reader (the `mcap`
package with its protobuf decoder; the file is written by Foxglove's SDK) against the LCM log,
message by message: counts per topic and schema, log times, values; the file chunked and
indexed so that a time window seeks.

usage: mcap_export_test.py CASE   (CASE: simulator, real-square, current-mbot, damaged)
environment (set by CTest): BOTLAB_LOG, BOTLAB_SIM, BOTLAB_COMPAT, BOTLAB_LCM_PYTHON,
BOTLAB_SOURCE_DIR, BOTLAB_SHARED_DATA (optional). Exit 0 pass, 1 fail, 77 skipped.
"""
import json
import math
import os
import subprocess
import sys

import lcm
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from case_runner import SKIP, check, run_case

sys.path.insert(0, os.environ["BOTLAB_LCM_PYTHON"])
import importlib  # noqa: E402


def lcm_types():
    types = {}
    root = os.environ["BOTLAB_LCM_PYTHON"]
    for package in ("lcmtypes", "mbot_lcm_msgs"):
        for f in sorted(os.listdir(os.path.join(root, package))):
            if f.endswith(".py") and not f.startswith("_"):
                name = f[:-3]
                cls = getattr(importlib.import_module(f"{package}.{name}"), name)
                types.setdefault(cls._get_packed_fingerprint(), (f"{package}.{name}", cls))
    return types


FOXGLOVE_SCHEMA = {"lcmtypes.lidar_t": "foxglove.LaserScan", "lcmtypes.occupancy_grid_t": "foxglove.Grid",
                   "lcmtypes.pose_xyt_t": "foxglove.PoseInFrame",
                   "lcmtypes.odometry_t": "foxglove.PoseInFrame", "lcmtypes.particles_t": "foxglove.PosesInFrame",
                   "lcmtypes.robot_path_t": "foxglove.SceneUpdate"}


def plain(value):
    if hasattr(value, "__slots__"):
        return {s: plain(getattr(value, s)) for s in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def angle_diff(a, b):
    return math.remainder(a - b, 2.0 * math.pi)


def stamp_us(t):
    return t.seconds * 1_000_000 + t.nanos // 1000


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print("$ " + " ".join(cmd) + "\n" + r.stdout.rstrip())
    return r


def compare(log_path, mcap_path, report, clockwise=True):
    """Every LCM event against the MCAP file."""
    types = lcm_types()
    expected = {}  # (topic, schema) -> list of (log_time_ns, type_name, message)
    odometry_channel = None
    for e in lcm.EventLog(log_path, "r"):
        known = types.get(e.data[:8])
        if known is None:
            continue
        type_name, cls = known
        message = cls.decode(e.data)
        schema = FOXGLOVE_SCHEMA.get(type_name, type_name)
        expected.setdefault((e.channel, schema), []).append((e.timestamp * 1000, type_name, message))
        if type_name == "lcmtypes.particles_t":
            expected.setdefault((e.channel + "_WEIGHTS", "botlab.particle_weights"), []).append(
                (e.timestamp * 1000, "weights", message))
        if schema == "foxglove.PoseInFrame" and e.channel in ("ODOMETRY", "MBOT_ODOMETRY") and odometry_channel is None:
            odometry_channel = e.channel

    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        check(summary is not None and summary.statistics is not None, "the file has a summary with statistics")
        check(len(summary.chunk_indexes) >= 1, "the file is chunked and has chunk indexes")
        check(all(len(c.message_index_offsets) > 0 for c in summary.chunk_indexes), "every chunk has message indexes")
        got = {}
        tf = []
        protobuf_topics = sorted({c.topic for c in summary.channels.values() if c.message_encoding == "protobuf"})
        for schema, channel, message, decoded in reader.iter_decoded_messages(topics=protobuf_topics, log_time_order=False):
            if channel.message_encoding != "protobuf":
                continue
            if channel.topic == "/tf":
                tf.append((message.log_time, decoded))
                continue
            got.setdefault((channel.topic, schema.name), []).append((message.log_time, decoded))
        # JSON channels: decoded by hand (the protobuf decoder leaves them alone).
        f.seek(0)
        json_reader = make_reader(f)
        for schema, channel, message in json_reader.iter_messages(log_time_order=False):
            if channel.message_encoding == "json":
                got.setdefault((channel.topic, schema.name), []).append((message.log_time, json.loads(message.data)))

    check(set(got) == set(expected), f"topics and schemas: MCAP {sorted(set(got) - set(expected))} extra, "
                                     f"{sorted(set(expected) - set(got))} missing")
    rays = merged = 0
    for key, want in expected.items():
        have = got.get(key, [])
        if not check(len(have) == len(want), f"{key}: {len(have)} messages in MCAP, {len(want)} in the log"):
            continue
        for (t_want, type_name, m), (t_have, d) in zip(want, have):
            check(t_want == t_have, f"{key}: log time {t_have} ns, the log says {t_want}")
            if key[1] == "foxglove.LaserScan":
                n = m.num_ranges
                rays += n
                count = len(d.ranges)
                filled = [k for k in range(count) if not math.isnan(d.ranges[k])]
                merged += n - len(filled)
                step = (d.end_angle - d.start_angle) / (count - 1) if count > 1 else 0.0
                bearing_of = {}
                for k in filled:
                    bearing_of.setdefault(d.ranges[k], []).append(d.start_angle + k * step)
                for i in range(n):
                    b = -m.thetas[i] if clockwise else m.thetas[i]
                    near = [x for x in bearing_of.get(float(m.ranges[i]), []) if abs(angle_diff(x, b)) <= 0.02]
                    if len(filled) == n:
                        check(bool(near), f"{key}: ray {i} (range {m.ranges[i]}, bearing {b:.4f}) not within 0.02 rad")
            elif key[1] == "foxglove.Grid":
                check(d.column_count == m.width and len(d.data) == m.num_cells, f"{key}: grid size")
                check(list(bytes((c & 0xFF) for c in m.cells)) == list(d.data), f"{key}: grid cells differ")
                check(abs(d.pose.position.x - m.origin_x) < 1e-6 and abs(d.cell_size.x - m.meters_per_cell) < 1e-6,
                      f"{key}: grid origin / cell size")
            elif key[1] == "foxglove.PoseInFrame":
                ok = d.pose.position.x == m.x and d.pose.position.y == m.y and abs(angle_diff(yaw_of(d.pose.orientation), m.theta)) < 1e-6
                check(ok, f"{key}: pose ({d.pose.position.x}, {d.pose.position.y}) vs ({m.x}, {m.y}, {m.theta})")
                check(d.frame_id == ("odom" if key[0] in ("ODOMETRY", "MBOT_ODOMETRY") else "map"), f"{key}: frame {d.frame_id}")
                if 0 <= m.utime < (2**32) * 1_000_000:
                    check(stamp_us(d.timestamp) == m.utime, f"{key}: timestamp {stamp_us(d.timestamp)} vs utime {m.utime}")
            elif key[1] == "foxglove.PosesInFrame":
                check(len(d.poses) == m.num_particles, f"{key}: {len(d.poses)} poses, {m.num_particles} particles")
                check(all(p.position.x == q.pose.x and p.position.y == q.pose.y for p, q in zip(d.poses, m.particles)),
                      f"{key}: particle positions")
            elif key[1] == "botlab.particle_weights":
                check(d["weights"] == [p.weight for p in m.particles], f"{key}: weights")
            elif key[1] == "foxglove.SceneUpdate":
                pts = d.entities[0].lines[0].points
                check([(p.x, p.y) for p in pts] == [(w.x, w.y) for w in m.path], f"{key}: path points")
            else:  # JSON
                check(d == plain(m), f"{key}: JSON {str(d)[:200]} vs {str(plain(m))[:200]}")
    if rays:
        check(merged <= 0.002 * rays, f"lidar: {merged} of {rays} rays merged")
        check(merged == report["lidar_rays_merged"], f"lidar: {merged} merged, the report says {report['lidar_rays_merged']}")

    # The transforms: odom -> base_link for each odometry message; map -> odom for each SLAM_POSE,
    # which composed with the odometry at its time gives the SLAM pose.
    n_odometry = len(expected.get((odometry_channel, "foxglove.PoseInFrame"), [])) if odometry_channel else 0
    slam = expected.get(("SLAM_POSE", "foxglove.PoseInFrame"), [])
    check(len(tf) == n_odometry + len(slam), f"/tf: {len(tf)} transforms, {n_odometry} odometry + {len(slam)} SLAM poses")
    if slam and odometry_channel:
        odo = [(m.utime, m) for _, _, m in expected[(odometry_channel, "foxglove.PoseInFrame")]]
        map_odom = [d for _, d in tf if d.parent_frame_id == "map"]
        for (_, _, s), t in list(zip(slam, map_odom))[:: max(1, len(slam) // 10)]:
            before = [m for u, m in odo if u <= s.utime]
            ox, oy, ot = (before[-1].x, before[-1].y, before[-1].theta) if before else (0.0, 0.0, 0.0)
            yaw = yaw_of(t.rotation)
            x = t.translation.x + math.cos(yaw) * ox - math.sin(yaw) * oy
            y = t.translation.y + math.sin(yaw) * ox + math.cos(yaw) * oy
            check(abs(x - s.x) < 1e-4 and abs(y - s.y) < 1e-4 and abs(angle_diff(yaw + ot, s.theta)) < 1e-5,
                  "map -> odom -> odometry does not give the SLAM pose")

    # Seeking: a window in the middle, read through the indexes, holds exactly the messages
    # whose log time falls in it.
    all_times = sorted(t for v in got.values() for t, _ in v) + sorted(t for t, _ in tf)
    all_times.sort()
    if len(all_times) > 10:
        lo, hi = all_times[len(all_times) // 3], all_times[len(all_times) // 2]
        with open(mcap_path, "rb") as f:
            window = sum(1 for _ in make_reader(f).iter_messages(starting_at=lo, ending_before=hi))
        check(window == sum(1 for t in all_times if lo <= t < hi), f"seek window [{lo}, {hi}): {window} messages")
    print(f"compared {sum(len(v) for v in expected.values())} messages on {len(expected)} topic/schema pairs "
          f"and {len(tf)} transforms; lidar {rays} rays, {merged} merged")


def export(log_path, out_dir, *extra):
    mcap_path = os.path.join(out_dir, "out.mcap")
    report_path = os.path.join(out_dir, "report.json")
    r = run([os.environ["BOTLAB_LOG"], "export", log_path, "--mcap", mcap_path, "--report", report_path, *extra])
    if not check(r.returncode == 0, f"botlab-log export exited {r.returncode}"):
        return None, None, r.stdout
    with open(report_path) as f:
        return mcap_path, json.load(f), r.stdout


def simulate(out_dir):
    log = os.path.join(out_dir, "sim.log")
    world = os.path.join(os.environ["BOTLAB_SOURCE_DIR"], "data/worlds/room_boxes_5mx4m_5cm.map")
    r = run([os.environ["BOTLAB_SIM"], "--world", world, "--start", "0,0,0", "--duration", "8", "--seed", "4",
             "--script", "square", "--out", log])
    check(r.returncode == 0, "botlab-sim failed")
    return log


def case_simulator(out_dir):
    log = simulate(out_dir)
    mcap_path, report, _ = export(log, out_dir)
    if mcap_path:
        compare(log, mcap_path, report)


def case_real_square(out_dir):
    shared = os.environ.get("BOTLAB_SHARED_DATA") or os.path.join(os.environ["BOTLAB_SOURCE_DIR"], "..", "shared", "data")
    log = os.path.join(shared, "botlab", "logs", "sweep_drive_square_10mx10m_5cm.log")
    if not os.path.exists(log):
        print(f"SKIP: real BotLab log not found at {log} (set BOTLAB_SHARED_DATA)")
        return SKIP
    mcap_path, report, out = export(log, out_dir)
    if mcap_path:
        compare(log, mcap_path, report)
        check("skipped LCM_SELF_TEST" in out, "the unknown LCM_SELF_TEST channel is listed as skipped")
        check(report["skipped_unknown_channels"].get("LCM_SELF_TEST", {}).get("events") == 1, "skipped in the report")
        check(report["timestamps_replaced_by_log_time"].get("SLAM_MAP", 0) > 0,
              "the logged SLAM_MAP utimes, out of Foxglove's range, are replaced and counted")


def case_current_mbot(out_dir):
    # A log in both sets' messages (mbot_compat --to mbot): both layouts on MBOT_IMU and
    # MBOT_ENCODERS, each its own MCAP channel under the LCM name.
    log = simulate(out_dir)
    both = os.path.join(out_dir, "both.log")
    r = run([os.environ["BOTLAB_COMPAT"], "--log", log, "--to", "mbot", "--out", both])
    check(r.returncode == 0, "mbot_compat failed")
    mcap_path, report, _ = export(both, out_dir)
    if mcap_path:
        compare(both, mcap_path, report)


def case_damaged(out_dir):
    # Bytes of garbage in the middle: reported by the project's reader, the rest exported.
    log = simulate(out_dir)
    damaged = os.path.join(out_dir, "damaged.log")
    with open(log, "rb") as f:
        data = f.read()
    cut = len(data) // 2
    with open(damaged, "wb") as f:
        f.write(data[:cut] + b"\x00garbage\xff" * 7 + data[cut:])
    mcap_path, report, out = export(damaged, out_dir)
    check("corrupt" in out, "the damage is reported")
    if mcap_path:
        check(report["events"] > 0.99 * sum(1 for _ in lcm.EventLog(log, "r")) - 2, "the events around it exported")


def main():
    return run_case({
        "simulator": case_simulator,
        "real-square": case_real_square,
        "current-mbot": case_current_mbot,
        "damaged": case_damaged,
    }, "botlab_mcap", print_limit=20)


if __name__ == "__main__":
    sys.exit(main())
