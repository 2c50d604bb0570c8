#!/usr/bin/python3
"""scripts/evaluate.py's metrics against hand-computed values, and its tables on made-up reports.

usage: test/scripts/evaluate_test.py   (ctest: haptic_exploration_evaluate_script)
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "evaluate.py")
spec = importlib.util.spec_from_file_location("evaluate", SCRIPT)
evaluate = importlib.util.module_from_spec(spec)
spec.loader.exec_module(evaluate)


def sample(t, explored, sections, path=0.0):
    return {"sim_time_s": t, "explored_area_m2": explored, "section_explored_m2": sections,
            "path_length_m": path}


def report(mode, seed, series, reachable=10.0, reason="finished", first_reachable=4.0):
    return {"mode": mode, "seed": seed, "world": "w", "explored_fraction": series[-1][
        "explored_area_m2"] / reachable, "reachable_area_m2": reachable,
            "sections": [{"name": "a", "reachable_area_m2": first_reachable},
                         {"name": "b", "reachable_area_m2": reachable - first_reachable}],
            "sections_explored": ["a"], "finished_reason": reason,
            "unresolved_obstacle_cells": 3, "sim_time_s": series[-1]["sim_time_s"],
            "path_length_m": series[-1]["path_length_m"], "haptic_samples": 7,
            "real_time_factor": 20.0, "wall_time_s": 5.0, "series": series, "objects": []}


SERIES = [sample(0, 0.0, [0.0, 0.0]), sample(10, 3.0, [3.0, 0.0], 1.0),
          sample(20, 9.0, [3.7, 5.3], 2.5), sample(30, 9.95, [4.0, 5.95], 4.0)]


class Metrics(unittest.TestCase):
    def test_time_to_a_share_of_the_reachable_floor(self):
        # 90 % of 10 m^2 = 9 m^2, first reached at 20 s; 99 % = 9.9 m^2 at 30 s.
        self.assertEqual(evaluate.time_to_fraction(SERIES, "explored_area_m2", 10.0, 0.90), 20)
        self.assertEqual(evaluate.time_to_fraction(SERIES, "explored_area_m2", 10.0, 0.99), 30)
        self.assertIsNone(evaluate.time_to_fraction(SERIES, "explored_area_m2", 10.0, 0.999))
        # The first section (4 m^2): 3.6 m^2 first at 20 s (3.7).
        self.assertEqual(
            evaluate.time_to_fraction(SERIES, "section_explored_m2", 4.0, 0.90, 0), 20)
        self.assertIsNone(evaluate.time_to_fraction(SERIES, "explored_area_m2", 0.0, 0.9))

    def test_a_row_per_run(self):
        row = evaluate.run_row("w", report("proposed", 3, SERIES))
        self.assertEqual((row["t90_s"], row["t99_s"], row["first_section_t90_s"]), (20, 30, 20))
        self.assertEqual((row["sections_explored"], row["sections_total"]), (1, 2))
        self.assertEqual(row["path_length_m"], 4.0)
        self.assertAlmostEqual(row["explored_fraction"], 0.995)

    def test_stats_say_how_many_runs_a_mean_is_over(self):
        fmt = lambda v: f"{v:.1f}"
        self.assertEqual(evaluate.stats([1.0, 2.0, 6.0], fmt), "3.0 [1.0, 6.0]")
        self.assertEqual(evaluate.stats([1.0, None, 3.0], fmt), "2.0 [1.0, 3.0], 2/3 runs")
        self.assertEqual(evaluate.stats([None, None], fmt), "never")


class Tables(unittest.TestCase):
    def test_tabulate_writes_one_row_per_world_and_mode_and_a_csv_row_per_run(self):
        with tempfile.TemporaryDirectory() as out:
            for mode, seed, reason in (("proposed", 1, "finished"),
                                       ("proposed", 2, "finished_unprobeable"),
                                       ("baseline", 1, "finished")):
                d = evaluate.run_dir(out, "w", mode, seed)
                os.makedirs(d)
                with open(os.path.join(d, "report.json"), "w") as f:
                    json.dump(report(mode, seed, SERIES, reason=reason), f)
            done = subprocess.run([sys.executable, SCRIPT, "--tabulate", "--out", out],
                                  capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(os.path.join(out, "evaluation.md")) as f:
                text = f.read()
            self.assertIn("| w | proposed | 2 |", text)
            self.assertIn("finished 1, finished_unprobeable 1", text)
            self.assertIn("| w | baseline | 1 |", text)
            with open(os.path.join(out, "runs.csv")) as f:
                self.assertEqual(len(f.read().strip().splitlines()), 4)  # header + 3 runs

    def test_where_the_unresolved_cells_lie(self):
        r = report("proposed", 1, SERIES)
        r["unresolved_obstacle_cells"] = 20
        r["objects"] = [{"name": "grass", "kind": "stalks", "push_force_N": 2.5,
                         "unresolved_cells": 4, "haptic_cells": 0, "predicted_cells": 9,
                         "traversable_fraction": 1.0},
                        {"name": "rock", "kind": "rigid", "push_force_N": None,
                         "unresolved_cells": 1, "haptic_cells": 0, "predicted_cells": 3,
                         "traversable_fraction": 0.0}]
        r.update({"unresolved_on_walls": 6, "unresolved_elsewhere": 9,
                  "unresolved_outside_sections": 2})
        row = evaluate.run_row("w", r)
        self.assertEqual(row["unresolved_on_objects"], 5)
        # Reports from before the split: empty columns, no table row.
        old = evaluate.run_row("w", report("proposed", 2, SERIES))
        self.assertIsNone(old["unresolved_on_objects"])
        self.assertIsNone(old["unresolved_outside_sections"])
        table = evaluate.unresolved_table([row, old], ["w"])
        # 20 = 5 on objects + 6 on walls + 7 elsewhere inside a section + 2 outside every one.
        self.assertIn("| w | 1 | 20 [20, 20] | 5 [5, 5] | 6 [6, 6] | 7 [7, 7] | 2 [2, 2] |", table)
        self.assertEqual(evaluate.unresolved_table([old], ["w"]), "")

    def test_bad_arguments_are_named(self):
        for args, word in ((["--tabulate", "--out", "x", "--modes", "random"], "--modes"),
                           (["--tabulate", "--out", "x", "--max-sim-time", "w=-1"],
                            "--max-sim-time"),
                           (["--out", "x"], "--mission")):
            done = subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True)
            self.assertEqual(done.returncode, 2, args)
            self.assertIn(word, done.stderr)

    def test_a_claimed_run_is_left_to_its_owner_and_a_stale_claim_reclaimed(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertTrue(evaluate.claim(d))
            self.assertFalse(evaluate.claim(d))  # this process owns it and runs
            with open(os.path.join(d, "claimed_by_pid"), "w") as f:
                f.write("999999999")  # no such process
            self.assertTrue(evaluate.claim(d))


if __name__ == "__main__":
    unittest.main()
