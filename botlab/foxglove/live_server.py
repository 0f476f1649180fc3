"""botlab-foxglove: the robot's LCM traffic live in Foxglove (or Lichtblick), through Foxglove's
WebSocket protocol as Foxglove's own SDK serves it, with the channels and schemas of the MCAP
export (lcm_to_foxglove.py). Bound to 127.0.0.1 unless --host says otherwise.

usage: live_server.py --lcm-python DIR [--lcm-url URL] [--host 127.0.0.1] [--port 8765]
                      [--lidar-convention clockwise|counterclockwise] [--goal-topic GOAL]
                      [--goal-channel GOAL_POSE] [--status-period 5] [--planner PATH | --no-planner]

A goal a client publishes (Foxglove's publish panel / 3D panel "publish pose") as JSON on
--goal-topic, either a foxglove.PoseInFrame / geometry_msgs PoseStamped-like object
({"pose": {"position": {"x", "y"}, "orientation": {...}}}) or a point {"x", "y"}, goes onto LCM as a
pose_xyt_t on --goal-channel, where goal_planner (started here on the same LCM unless
--no-planner) turns it into a CONTROLLER_PATH (A* on the current map from the robot's pose, as
botgui's click does). Anything else a client sends is
counted and ignored; a client that sends garbage or disconnects mid-message does not stop the
server (the SDK drops that client).
"""
import argparse
import json
import math
import signal
import subprocess
import sys
import time

import foxglove
import lcm
from foxglove import Capability, ServerListener

from lcm_to_foxglove import TF_TOPIC, LcmToFoxglove, decode_event, load_types

# BotLab's channels and their types (botlab/messages/channels.hpp).
BOTLAB_CHANNELS = [
    ("LIDAR", "lcmtypes.lidar_t"), ("ODOMETRY", "lcmtypes.odometry_t"), ("TRUE_POSE", "lcmtypes.pose_xyt_t"),
    ("SLAM_POSE", "lcmtypes.pose_xyt_t"), ("SLAM_MAP", "lcmtypes.occupancy_grid_t"),
    ("SLAM_PARTICLES", "lcmtypes.particles_t"), ("CONTROLLER_PATH", "lcmtypes.robot_path_t"),
    ("EXPLORATION_STATUS", "lcmtypes.exploration_status_t"), ("MBOT_IMU", "lcmtypes.mbot_imu_t"),
    ("MBOT_ENCODERS", "lcmtypes.mbot_encoder_t"), ("MBOT_MOTOR_COMMAND", "lcmtypes.mbot_motor_command_t"),
    ("MSG_CONFIRM", "lcmtypes.message_received_t"),
]


def goal_from_json(data):
    """(x, y, theta) from a published goal, or None. Accepts {"pose": {...}} (PoseInFrame,
    PoseStamped), a bare pose {"position": ..., "orientation": ...} and a point {"x", "y"}."""
    try:
        message = json.loads(data)
    except (ValueError, UnicodeDecodeError):
        return None
    if not isinstance(message, dict):
        return None
    pose = message.get("pose", message)
    if isinstance(pose, dict) and isinstance(pose.get("pose"), dict):  # PoseWithCovariance shape
        pose = pose["pose"]
    position = pose.get("position", pose) if isinstance(pose, dict) else None
    if not isinstance(position, dict):
        return None
    x, y = position.get("x"), position.get("y")
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in (x, y)):
        return None
    q = pose.get("orientation") if isinstance(pose, dict) else None
    theta = 0.0
    if isinstance(q, dict) and all(isinstance(q.get(k), (int, float)) for k in "xyzw"):
        theta = math.atan2(2.0 * (q["w"] * q["z"] + q["x"] * q["y"]), 1.0 - 2.0 * (q["y"] ** 2 + q["z"] ** 2))
    return float(x), float(y), theta


class Listener(ServerListener):
    def __init__(self, goal_topic, publish_goal):
        self.goal_topic = goal_topic
        self.publish_goal = publish_goal
        self.client_channels = {}  # (client id, client channel id) -> topic
        self.goals = 0
        self.ignored = 0

    def on_client_advertise(self, client, channel):
        self.client_channels[(client.id, channel.id)] = channel.topic

    def on_client_unadvertise(self, client, client_channel_id):
        self.client_channels.pop((client.id, client_channel_id), None)

    def on_message_data(self, client, client_channel_id, data):
        topic = self.client_channels.get((client.id, client_channel_id))
        goal = goal_from_json(data) if topic == self.goal_topic else None
        if goal is None:
            self.ignored += 1
            return
        self.goals += 1
        self.publish_goal(*goal)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lcm-python", required=True, help="folder with lcm-gen's Python bindings")
    parser.add_argument("--lcm-url", default="", help="LCM URL (default: LCM's own default)")
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on (default: loopback only)")
    parser.add_argument("--port", type=int, default=8765)
    parser.add_argument("--lidar-convention", choices=["clockwise", "counterclockwise"], default="clockwise")
    parser.add_argument("--goal-topic", default="GOAL", help="client topic whose messages are goals")
    parser.add_argument("--goal-channel", default="GOAL_POSE", help="LCM channel the goals go to (pose_xyt_t)")
    parser.add_argument("--status-period", type=float, default=5.0, help="seconds between status lines (0: none)")
    parser.add_argument("--planner", help="goal_planner program to start on the same LCM (botlab-foxglove passes the build's)")
    parser.add_argument("--no-planner", action="store_true", help="do not start the goal planner (run your own)")
    args = parser.parse_args()
    if not 0 <= args.port <= 65535:
        parser.error(f"--port {args.port} is not a port number")

    types = load_types(args.lcm_python)
    from lcmtypes.pose_xyt_t import pose_xyt_t  # generated bindings, on the path after load_types

    try:
        lc = lcm.LCM(args.lcm_url) if args.lcm_url else lcm.LCM()
    except Exception as e:
        print(f"botlab-foxglove: error: cannot open LCM at '{args.lcm_url}': {e}", file=sys.stderr)
        return 1

    def publish_goal(x, y, theta):
        goal = pose_xyt_t()
        goal.utime = time.time_ns() // 1000
        goal.x, goal.y, goal.theta = x, y, theta
        lc.publish(args.goal_channel, goal.encode())
        print(f"botlab-foxglove: goal ({x:.3f}, {y:.3f}, {theta:.3f}) -> {args.goal_channel}", flush=True)

    foxglove.set_log_level("ERROR")
    context = foxglove.Context()
    listener = Listener(args.goal_topic, publish_goal)
    try:
        server = foxglove.start_server(name="botlab", host=args.host, port=args.port, context=context,
                                       capabilities=[Capability.ClientPublish], supported_encodings=["json"],
                                       server_listener=listener)
    except Exception as e:  # the port in use, an address that is not ours
        print(f"botlab-foxglove: error: cannot listen on {args.host}:{args.port}: {e}", file=sys.stderr)
        return 1
    print(f"botlab-foxglove: serving ws://{args.host}:{server.port} (LCM {args.lcm_url or 'default'}); "
          f"goals on client topic {args.goal_topic} -> LCM {args.goal_channel}", flush=True)

    planner = None
    if args.planner and not args.no_planner:
        command = [args.planner, "--goal-channel", args.goal_channel] + (["--lcm-url", args.lcm_url] if args.lcm_url else [])
        try:
            planner = subprocess.Popen(command)
        except OSError as e:
            print(f"botlab-foxglove: error: cannot start the goal planner {args.planner}: {e}", file=sys.stderr)
            server.stop()
            return 1

    writer = LcmToFoxglove(context, args.lidar_convention == "clockwise")
    # BotLab's channels advertised from the start (each with the schema its BotLab type maps to),
    # so that a client connected early hears every message, the first included.
    by_name = {name: cls for name, cls in types.values()}
    for channel, type_name in BOTLAB_CHANNELS:
        writer.advertise(channel, type_name, by_name.get(type_name))
    writer.advertise(TF_TOPIC, "FrameTransform")
    received = [0]

    def on_lcm(channel, data):
        received[0] += 1
        decode_event(types, writer, channel, data, time.time_ns())

    lc.subscribe(".*", on_lcm)
    stop = [False]

    def on_signal(signum, frame):
        stop[0] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    start = time.monotonic()
    next_status = start + args.status_period
    failed = False
    errors_in_a_row = 0
    while not stop[0]:
        try:
            lc.handle_timeout(200)
            errors_in_a_row = 0
        except OSError as e:  # a signal interrupting the wait (its handler runs next), or LCM failing
            errors_in_a_row += 1
            if errors_in_a_row >= 5:
                print(f"botlab-foxglove: error: LCM failed: {e}", file=sys.stderr)
                failed = True
                break
            continue
        if planner is not None and planner.poll() is not None:
            print(f"botlab-foxglove: error: the goal planner exited ({planner.returncode})", file=sys.stderr)
            planner = None
            failed = True
            break
        now = time.monotonic()
        if args.status_period > 0 and now >= next_status:
            next_status = now + args.status_period
            print(f"botlab-foxglove {now - start:.1f} s | lcm {received[0]} | topics {len(writer.counts)} | "
                  f"goals {listener.goals} | ignored from clients {listener.ignored}", flush=True)
    server.stop()
    if planner is not None:
        planner.send_signal(signal.SIGINT)
        try:
            planner.wait(timeout=5)
        except subprocess.TimeoutExpired:
            planner.kill()
            planner.wait()
    for topic, n in sorted(writer.counts.items()):
        print(f"  {topic:24s} {n:7d}")
    for channel, entry in sorted(writer.skipped.items()):
        print(f"  skipped {channel}: {entry['events']} messages of unknown type 0x{entry['fingerprint']}")
    print(f"botlab-foxglove: {received[0]} LCM messages, {sum(writer.counts.values())} sent as Foxglove messages, "
          f"{listener.goals} goals, {listener.ignored} client messages ignored", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
