#!/usr/bin/python3
"""rostest (mission_report.test): `roslaunch haptic_exploration escape_mission.launch report_dir:=`
with a short time limit ends on its own and leaves report.json (the mission tool's schema) and the
PNG figures. The launch runs as a child of this test against the harness' master, so the test
sees it end, as a script waiting for it would."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

# The keys haptic_exploration_mission writes (src/evaluation/mission_report.cpp); the ROS report
# has the same schema plus "driver".
TOOL_KEYS = {"world", "mode", "seed", "explored_fraction", "explored_area_m2", "reachable_area_m2",
             "sections_explored", "sections", "haptic_samples", "haptic_cells", "samplings",
             "decisions", "path_length_m", "camera_frames", "bumper_readings", "sim_time_s",
             "wall_time_s",
             "real_time_factor", "finished_reason", "final_predictions", "series"}
FIGURES = ["traversability.png", "color_features.png", "elevation.png", "haptic_force.png",
           "predicted_force.png", "prediction_entropy.png", "information_gain.png",
           "explored_area.png", "prediction_certainty.png", "prediction_traversability.png",
           "entropy_evolution.png"]


class MissionReport(unittest.TestCase):
    def test_launch_ends_and_leaves_the_report(self):
        max_sim_time = float(rospy.get_param("~max_sim_time_s", 60.0))
        budget = float(rospy.get_param("~budget_wall_s", 80.0))
        single_process = rospy.get_param("~single_process", "false")
        out = tempfile.mkdtemp(prefix="he_mission_report_")
        report_dir = os.path.join(out, "proposed")
        launch = os.path.join(rospkg.RosPack().get_path("haptic_exploration"), "launch",
                              "escape_mission.launch")
        cmd = [shutil.which("roslaunch") or "roslaunch", launch, "report_dir:=" + report_dir,
               "max_sim_time_s:=%g" % max_sim_time, "single_process:=" + str(single_process)]
        start = time.time()
        with open(os.path.join(out, "roslaunch.log"), "w") as log:
            child = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
            try:
                rc = child.wait(timeout=budget)
            except subprocess.TimeoutExpired:
                child.terminate()
                child.wait(timeout=30)
                self.fail("the launch did not end on its own within %.0f s wall (log: %s)"
                          % (budget, log.name))
        wall = time.time() - start
        self.assertEqual(rc, 0, "roslaunch exited with %d (log: %s)" % (rc, log.name))

        path = os.path.join(report_dir, "report.json")
        self.assertTrue(os.path.isfile(path), "no %s (log: %s)" % (path, log.name))
        with open(path) as f:
            report = json.load(f)
        self.assertLessEqual(TOOL_KEYS, set(report), TOOL_KEYS - set(report))
        self.assertEqual(report["driver"], "ros")
        self.assertEqual(report["mode"], "proposed")
        self.assertEqual(report["world"], "arena_indoor")
        self.assertEqual(report["finished_reason"], "max_sim_time")
        self.assertAlmostEqual(report["sim_time_s"], max_sim_time, delta=0.5)
        self.assertGreater(report["wall_time_s"], 0.0)
        self.assertLess(report["wall_time_s"], wall)
        # The camera runs at 5 Hz and the bumper at 300 Hz of sim time; the explorer's queues
        # may drop a few under load.
        self.assertGreater(report["camera_frames"], 0.5 * 5 * max_sim_time)
        self.assertGreater(report["bumper_readings"], 0.5 * 300 * max_sim_time)
        # The first look-around maps much of the office (section 1, ~13 m^2 of floor).
        self.assertGreater(report["explored_area_m2"], 3.0)
        self.assertAlmostEqual(report["explored_fraction"],
                               report["explored_area_m2"] / report["reachable_area_m2"], places=6)
        self.assertEqual([s["name"] for s in report["sections"]],
                         ["section_1_office", "section_2_corridor", "section_3_corridor"])
        series = report["series"]
        self.assertGreaterEqual(len(series), 0.8 * max_sim_time)  # one sample per sim second
        times = [s["sim_time_s"] for s in series]
        self.assertEqual(times, sorted(times))
        for key in ("explored_area_m2", "observed_area_m2", "reason", "reflex", "predictions"):
            self.assertIn(key, series[-1])
        for name in FIGURES:
            figure = os.path.join(report_dir, name)
            self.assertTrue(os.path.isfile(figure), figure)
            with open(figure, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", figure)
            self.assertGreater(os.path.getsize(figure), 1000, figure)
        shutil.rmtree(out)


if __name__ == "__main__":
    rospy.init_node("mission_report_probe")
    rostest.rosrun("haptic_exploration", "mission_report", MissionReport, sys.argv)
