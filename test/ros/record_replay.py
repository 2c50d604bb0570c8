#!/usr/bin/env python3
"""Record and replay: a short simulated mission is recorded (escape_mission.launch record:=,
with a report), its bag is played through replay.launch (with a report, no ground truth), and
the replayed map must cover the live run's observed floor within 5 %. Each launch gets its own
ROS master on a free port, so the test runs beside other rostests.

Usage (ctest runs it in the catkin environment): record_replay.py [--sim-time S] [--keep DIR]
"""

import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile

TOLERANCE = 0.05


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def roslaunch(args, log_path, timeout_s):
    """Runs `roslaunch -p <free port> haptic_exploration <args>` to its end; returns its code."""
    port = free_port()
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
    env["ROS_HOSTNAME"] = "127.0.0.1"
    cmd = ["roslaunch", "-p", str(port), "haptic_exploration"] + args
    print("record_replay:", " ".join(cmd), flush=True)
    with open(log_path, "w") as log:
        try:
            return subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                  timeout=timeout_s).returncode
        except subprocess.TimeoutExpired:
            return None


def last_observed_m2(report):
    if "observed_area_m2" not in report:
        raise AssertionError("report.json has no observed_area_m2")
    return report["observed_area_m2"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sim-time", type=float, default=30.0,
                        help="seconds of simulated mission to record (default 30)")
    parser.add_argument("--keep", help="keep the bag, reports and logs in this folder")
    args = parser.parse_args()

    work = args.keep or tempfile.mkdtemp(prefix="he_record_replay_")
    os.makedirs(work, exist_ok=True)
    bag = os.path.join(work, "mission.bag")
    live_dir = os.path.join(work, "live")
    replay_dir = os.path.join(work, "replay")
    ok = False
    try:
        code = roslaunch(["escape_mission.launch", "camera_input:=depth", f"record:={bag}",
                          f"report_dir:={live_dir}", f"max_sim_time_s:={args.sim_time}"],
                         os.path.join(work, "live.log"), timeout_s=600)
        if code is None or not os.path.exists(os.path.join(live_dir, "report.json")):
            print(f"record_replay: FAIL: the live mission left no report (exit {code}); "
                  f"see {work}/live.log", file=sys.stderr)
            return 1
        if not os.path.exists(bag):
            print(f"record_replay: FAIL: no bag {bag} (rosbag record did not close it)",
                  file=sys.stderr)
            return 1
        code = roslaunch(["replay.launch", f"bag:={bag}", "camera_input:=depth",
                          f"report_dir:={replay_dir}"],
                         os.path.join(work, "replay.log"), timeout_s=600)
        replay_json = os.path.join(replay_dir, "report.json")
        if code is None or not os.path.exists(replay_json):
            print(f"record_replay: FAIL: the replay left no report (exit {code}); "
                  f"see {work}/replay.log", file=sys.stderr)
            return 1
        with open(os.path.join(live_dir, "report.json")) as f:
            live = json.load(f)
        with open(replay_json) as f:
            replay = json.load(f)
        live_m2 = last_observed_m2(live)
        replay_m2 = last_observed_m2(replay)
        print(f"record_replay: live observed {live_m2:.2f} m^2 in {live['sim_time_s']:.1f} s, "
              f"replay {replay_m2:.2f} m^2 in {replay['sim_time_s']:.1f} s, "
              f"{replay['camera_frames']} of live's {live['camera_frames']} camera frames")
        failures = []
        if live_m2 <= 1.0:
            failures.append(f"the live run observed only {live_m2:.2f} m^2")
        if abs(replay_m2 - live_m2) > TOLERANCE * live_m2:
            failures.append(f"replayed map {replay_m2:.2f} m^2 is not within "
                            f"{100 * TOLERANCE:.0f} % of the live map's {live_m2:.2f} m^2")
        if replay.get("ground_truth") is not False:
            failures.append("the replay's report claims ground truth")
        if replay.get("explored_fraction") is not None:
            failures.append("the replay's report has an explored fraction without ground truth")
        if replay.get("decisions", 0) != 0:
            failures.append(f"the passive replay made {replay['decisions']} decisions")
        for f in failures:
            print("record_replay: FAIL:", f, file=sys.stderr)
        ok = not failures
        return 0 if ok else 1
    finally:
        if not args.keep and ok:
            shutil.rmtree(work, ignore_errors=True)
        elif not ok:
            print(f"record_replay: kept {work} for inspection", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
