"""botlab-foxglove live, checked with Foxglove's own WebSocket client (@foxglove/ws-protocol in
node, client/ws_client_check.mjs, which first connects misbehaving clients: garbage, a reset in
the middle of a frame). A simulated exploration (`botlab explore` on the small maze) is played
onto LCM (tcpq:// through a hub on 127.0.0.1) with LCM's own lcm-logplayer while the client
watches.

usage: live_server_test.py CASE   (CASE: exploration, goal, bad-input)
environment (set by CTest): BOTLAB_FOXGLOVE, BOTLAB_EXPLORE, BOTLAB_SOURCE_DIR. Exit 0 pass,
1 fail, 77 skipped.
"""
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

from case_runner import SKIP, check, run_case

SOURCE = os.environ.get("BOTLAB_SOURCE_DIR", ".")
CLIENT_DIR = os.path.join(SOURCE, "tests/integration/foxglove/client")
HUB = os.path.join(SOURCE, "tests/pil/harness/twin/hub.mjs")


class Process:
    """A child with its output in a file."""

    def __init__(self, args, out_path, stdin=None):
        self.out_path = out_path
        self.file = open(out_path, "w")
        self.p = subprocess.Popen(args, stdout=self.file, stderr=subprocess.STDOUT, stdin=stdin)

    def output(self):
        with open(self.out_path) as f:
            return f.read()

    def wait_for(self, pattern, timeout_s):
        until = time.monotonic() + timeout_s
        while time.monotonic() < until:
            m = re.search(pattern, self.output())
            if m:
                return m
            if self.p.poll() is not None:
                m = re.search(pattern, self.output())
                return m
            time.sleep(0.05)
        return None

    def stop(self, sig=signal.SIGINT, timeout_s=10):
        if self.p.poll() is None:
            self.p.send_signal(sig)
            try:
                self.p.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()
        self.file.close()
        return self.p.returncode


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def non_loopback_address():
    """An address of this machine that is not loopback, or None."""
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.connect(("10.255.255.255", 1))  # no packet is sent: this only picks a route
            address = s.getsockname()[0]
            return None if address.startswith("127.") else address
    except OSError:
        return None


def explore(out_dir):
    r = subprocess.run([os.environ["BOTLAB_EXPLORE"], "explore", "--world",
                        os.path.join(SOURCE, "data/worlds/mazes/maze_small_3x3_0p5m.map"), "--seed", "1",
                        "--out", out_dir], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout.strip().splitlines()[-3] if r.stdout.strip() else "")
    check(r.returncode == 0, "botlab explore failed:\n" + r.stdout)
    return os.path.join(out_dir, "run.log")


def run_live(out_dir, client_args, player_regexp=None, speed=4):
    log = explore(os.path.join(out_dir, "explore"))
    hub = Process(["node", HUB], os.path.join(out_dir, "hub.out"), stdin=subprocess.PIPE)
    processes = [hub]
    try:
        m = hub.wait_for(r"lcm (tcpq://127\.0\.0\.1:\d+)", 20)
        if not check(m is not None, "the LCM hub did not start: " + hub.output()):
            return None, ""
        url = m.group(1)
        port = free_port()
        server = Process([os.environ["BOTLAB_FOXGLOVE"], "--lcm-url", url, "--port", str(port), "--status-period", "1"],
                         os.path.join(out_dir, "server.out"))
        processes.append(server)
        if not check(server.wait_for(r"serving ws://127\.0\.0\.1:\d+", 30) is not None,
                     "botlab-foxglove did not start: " + server.output()):
            return None, server.output()
        client = Process(["node", "ws_client_check.mjs", f"ws://127.0.0.1:{port}", *client_args],
                         os.path.join(out_dir, "client.out"))
        processes.append(client)
        time.sleep(2.0)  # the misbehaving clients first, then the real one subscribes
        player_args = ["lcm-logplayer", f"--lcm-url={url}", f"--speed={speed}"]
        if player_regexp:
            player_args.append(f"--regexp={player_regexp}")
        player = Process(player_args + [log], os.path.join(out_dir, "player.out"))
        processes.append(player)
        client.p.wait(timeout=120)
        lines = [l for l in client.output().splitlines() if l.startswith("{")]
        result = json.loads(lines[-1]) if lines else None
        check(result is not None, "the client printed no summary: " + client.output())
        player.stop()
        check(server.p.poll() is None, "botlab-foxglove stopped while serving: " + server.output())
        check(server.stop() == 0, "botlab-foxglove did not exit cleanly: " + server.output())
        return result, server.output()
    finally:
        for p in reversed(processes):
            p.stop(signal.SIGTERM)


def case_exploration(out_dir):
    expected = {"LIDAR": "foxglove.LaserScan", "SLAM_MAP": "foxglove.Grid", "SLAM_POSE": "foxglove.PoseInFrame",
                "SLAM_PARTICLES": "foxglove.PosesInFrame", "CONTROLLER_PATH": "foxglove.SceneUpdate",
                "ODOMETRY": "foxglove.PoseInFrame", "TRUE_POSE": "foxglove.PoseInFrame",
                "/tf": "foxglove.FrameTransform", "EXPLORATION_STATUS": "lcmtypes.exploration_status_t",
                "MBOT_IMU": "lcmtypes.mbot_imu_t"}
    result, _ = run_live(out_dir, ["--expect", ",".join(f"{k}={v}" for k, v in expected.items()), "--min", "3",
                                   "--seconds", "40"])
    if result:
        print(json.dumps(result["topics"]))
        check(not result["problems"], f"client: {result['problems']}")
        check(result["server"] == "botlab", "serverInfo names the server")
        status = result.get("exploration_status") or {}
        check(status.get("state") in (0, 1, 2, 3, 4), f"EXPLORATION_STATUS decodes as JSON: {status}")


def case_goal(out_dir):
    # The exploration's own paths are left out of the replay, so that every CONTROLLER_PATH
    # the client sees is goal_planner's answer to the goal it published.
    result, server_out = run_live(out_dir, ["--expect", "SLAM_MAP=foxglove.Grid,SLAM_POSE=foxglove.PoseInFrame",
                                            "--goal", "0.05,0.0", "--seconds", "40"],
                                  player_regexp="^(?!CONTROLLER_PATH$).*$")
    if result:
        check(not result["problems"], f"client: {result['problems']}")
        check(result["paths_after_goal"] >= 1, "a path came back for the goal")
        check(re.search(r"goal_planner: 1 goals, 1 paths", server_out) is not None,
              "goal_planner planned the goal: " + server_out[-800:])
        check(re.search(r"1 goals, 1 client messages ignored", server_out) is not None,
              "the broken goal was ignored, the good one taken: " + server_out[-400:])


def case_bad_input(out_dir):
    port = free_port()
    first = Process([os.environ["BOTLAB_FOXGLOVE"], "--lcm-url", "memq://", "--port", str(port), "--status-period", "0"],
                    os.path.join(out_dir, "first.out"))
    try:
        check(first.wait_for(r"serving ws://127\.0\.0\.1:", 30) is not None, "the first server started")
        second = subprocess.run([os.environ["BOTLAB_FOXGLOVE"], "--lcm-url", "memq://", "--port", str(port)],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
        check(second.returncode == 1, f"a port in use is an error (exit {second.returncode})")
        check(f"cannot listen on 127.0.0.1:{port}" in second.stdout and "in use" in second.stdout,
              "the error names the address and says it is in use: " + second.stdout)
        address = non_loopback_address()
        if address:
            with socket.socket() as s:
                s.settimeout(2)
                refused = s.connect_ex((address, port)) != 0
            check(refused, f"nothing listens on {address}:{port} (only loopback by default)")
        else:
            print("note: this machine has no non-loopback address to try")
        with socket.socket() as s:
            check(s.connect_ex(("127.0.0.1", port)) == 0, "the server listens on loopback")
        bad = subprocess.run([os.environ["BOTLAB_FOXGLOVE"], "--lcm-url", "memq://", "--port", "70000"],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
        check(bad.returncode != 0 and "70000" in bad.stdout, "a port number out of range is an error: " + bad.stdout)
    finally:
        check(first.stop() == 0, "the first server exited cleanly: " + first.output())


def main():
    if shutil.which("node") is None or not os.path.isdir(os.path.join(CLIENT_DIR, "node_modules", "@foxglove")):
        print(f"SKIP: node or {CLIENT_DIR}/node_modules missing: run scripts/setup.sh")
        return SKIP
    if shutil.which("lcm-logplayer") is None:
        print("SKIP: lcm-logplayer (liblcm-bin) missing")
        return SKIP
    os.chdir(CLIENT_DIR)
    return run_case({
        "exploration": case_exploration,
        "goal": case_goal,
        "bad-input": case_bad_input,
    }, "botlab_foxglove")


if __name__ == "__main__":
    sys.exit(main())
