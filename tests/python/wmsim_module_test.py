"""`import wmsim`: runs and sweeps from Python give the command line's numbers."""
import csv
import os
import subprocess
import tempfile
import unittest

import numpy as np

import wmsim

WMSIM = os.environ["WMSIM_EXE"]
SOURCE = os.environ["WMSIM_SOURCE_DIR"]


def cli_summary(args):
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([WMSIM] + args + ["--out", os.path.join(d, "out")], check=True, capture_output=True)
        path = os.path.join(d, "out", "summary.csv")
        with open(path) as f:
            return list(csv.DictReader(f))


class Module(unittest.TestCase):
    def test_run_matches_the_command_line(self):
        r = wmsim.run(variant="T", network="medium", seed=3, duration=5, overrides={"robots.max_speed": 1.5})
        rows = cli_summary(["run", "--variant", "T", "--network", "medium", "--seed", "3", "--duration", "5",
                            "--set", "robots.max_speed=1.5", "--record", "summary"])
        self.assertEqual(list(r["summary"]["quantity"]), [row["quantity"] for row in rows])
        for i, row in enumerate(rows):
            self.assertEqual(int(row["n"]), int(r["summary"]["n"][i]))
            self.assertAlmostEqual(float(row["median"]), float(r["summary"]["median"][i]), places=6)
        ball = r["samples"]["ball.position"]
        self.assertEqual(ball.dtype, np.float32)
        self.assertEqual(len(ball), int(r["summary"]["n"][4]))
        self.assertIn("max_speed: 1.5", r["scenario"])

    def test_threads_change_no_number(self):
        match = os.path.join(SOURCE, "scenarios", "match.yaml")
        one = wmsim.run(scenario=match, network="bad", duration=3)
        two = wmsim.run(scenario=match, network="bad", duration=3, threads=2)
        self.assertEqual(list(one["summary"]["median"]), list(two["summary"]["median"]))
        for key, samples in one["samples"].items():
            self.assertTrue(np.array_equal(samples, two["samples"][key]), key)
        with self.assertRaises(ValueError):
            wmsim.run(duration=1, threads=0)

    def test_a_match_gives_the_opponents_statistics_and_samples(self):
        match = os.path.join(SOURCE, "scenarios", "match.yaml")
        r = wmsim.run(scenario=match, duration=4)
        rows = cli_summary(["run", match, "--duration", "4", "--record", "summary"])
        self.assertEqual(list(r["summary"]["quantity"]), [row["quantity"] for row in rows])
        kinds = list(r["summary"]["target_kind"])
        self.assertEqual(kinds.count("opponents"), 7)
        gospa = r["samples"]["opponents.gospa"]
        self.assertEqual(len(gospa), 3 * 133)  # three robots, every period after the first
        i = [q for q in r["summary"]["quantity"]].index("gospa")
        self.assertAlmostEqual(float(np.median(gospa)), float(r["summary"]["median"][i]), places=5)
        # The thesis world has none.
        self.assertNotIn("opponents.gospa", wmsim.run(duration=2)["samples"])

    def test_sweep_pools_seeds_as_the_command_line_does(self):
        s = wmsim.sweep(variants=["T", "P"], networks=["good"], seeds=2, duration=4)
        rows = cli_summary(["sweep", "--variants", "T,P", "--networks", "good", "--seeds", "2", "--duration", "4",
                            "--jobs", "1", "--record", "samples"])  # the module keeps every sample: exact pooling
        self.assertEqual(list(s["summary"]["variant"]), [row["variant"] for row in rows])  # P before T
        for i, row in enumerate(rows):
            self.assertAlmostEqual(float(row["median"]), float(s["summary"]["median"][i]), places=6)
        self.assertEqual(len(s["samples"][("P", "good")]["self.pose"]), int(s["summary"]["n"][0]))

    def test_a_grid_sweep_matches_the_command_lines(self):
        s = wmsim.sweep(variants=["T"], networks=["bad"], seeds=2, duration=3,
                        grid={"network.bad.latency_mean": [0.3, 0.6]})
        rows = cli_summary(["sweep", "--variants", "T", "--networks", "bad", "--seeds", "2", "--duration", "3",
                            "--grid", "network.bad.latency_mean=0.3,0.6", "--jobs", "1", "--record", "samples"])
        self.assertEqual(list(s["summary"]["network.bad.latency_mean"]),
                         [row["network.bad.latency_mean"] for row in rows])
        for i, row in enumerate(rows):
            self.assertAlmostEqual(float(row["median"]), float(s["summary"]["median"][i]), places=6)
        ball = s["samples"][("T", "bad", "0.6")]["ball.position"]
        self.assertEqual(len(ball), int(rows[6 + 4]["n"]))  # the second cell's ball position row

    def test_a_one_at_a_time_sweep_matches_the_command_lines(self):
        vary = {"estimators.ball_pf.particles": [50, 200], "estimators.history.max_count": [4]}
        s = wmsim.sweep(variants=["S"], networks=["good"], seeds=2, duration=3, vary=vary)
        rows = cli_summary(["sweep", "--variants", "S", "--networks", "good", "--seeds", "2", "--duration", "3",
                            "--vary", "estimators.ball_pf.particles=50,200", "--vary", "estimators.history.max_count=4",
                            "--jobs", "1", "--record", "samples"])
        # The baseline (100 and 16, the scenario's) and one cell per other value, as summary.csv.
        self.assertEqual(len(rows), 4 * 6)
        self.assertEqual(list(s["summary"]["estimators.ball_pf.particles"]),
                         [row["estimators.ball_pf.particles"] for row in rows])
        self.assertEqual(list(s["summary"]["estimators.history.max_count"]),
                         [row["estimators.history.max_count"] for row in rows])
        for i, row in enumerate(rows):
            self.assertAlmostEqual(float(row["median"]), float(s["summary"]["median"][i]), places=6)
        self.assertIn(("S", "good", "100", "4"), s["samples"])
        with self.assertRaises(ValueError):
            wmsim.sweep(variants=["S"], networks=["good"], seeds=1, duration=1, vary=vary,
                        grid={"duration": [1, 2]})

    def test_plugins_and_bad_input(self):
        self.assertEqual(wmsim.PLUGIN_INTERFACE_VERSION, 1)
        r = wmsim.run(variant="PyEKF", plugins=[os.path.join(SOURCE, "examples/python/landmark_ekf.py")], duration=3)
        self.assertGreater(int(r["summary"]["n"][4]), 0)
        self.assertIn("PyEKF", wmsim.variants())
        with self.assertRaises(ValueError) as e:
            wmsim.run(variant="ZZ")
        self.assertIn("'ZZ' is not allowed", str(e.exception))

    def test_a_space_filling_design_is_planned_as_the_command_line_plans_it(self):
        s = wmsim.sweep(variants=["O"], networks=["good"], seeds=1, duration=1, design="lhs:3",
                        ranges={"sensors.vision.range": (2, 6), "estimators.ball_pf.particles": (50, 400)})
        ranges = [float(x) for x in s["summary"]["sensors.vision.range"]]
        counts = [float(x) for x in s["summary"]["estimators.ball_pf.particles"]]
        self.assertEqual(len(set(ranges)), 3)  # one point per stratum of [2, 6]
        self.assertEqual(sorted(int((x - 2) / (4 / 3)) for x in set(ranges)), [0, 1, 2])
        self.assertTrue(all(c == int(c) for c in counts))  # a particle count: whole numbers
        with self.assertRaises(ValueError) as e:
            wmsim.sweep(variants=["O"], networks=["good"], seeds=1, duration=1, design="lhs:3",
                        ranges={"sensors.vision.range": (6, 2)})
        self.assertIn("ranges sensors.vision.range=6:2: 6 is not below 2", str(e.exception))
        self.assertNotIn("--", str(e.exception))

    def test_a_sweep_is_planned_as_the_command_line_plans_it(self):
        # The one planner (sim/sweep_plan.hpp): a reserved axis, an axis given a fixed value too, two
        # values equal as numbers and a bad value are refused before anything runs, named as here.
        cases = [
            (dict(grid={"seed": [1, 2]}), "grid seed=1,2: seed is an axis of every sweep; give it with seeds"),
            (dict(grid={"duration": [1, 2]}, duration=2), "duration is an axis of the sweep too"),
            (dict(overrides={"sensors.vision.range": 3}, grid={"sensors.vision.range": [3, 4]}),
             "overrides sensors.vision.range=3: sensors.vision.range is an axis of the sweep too"),
            (dict(grid={"sensors.vision.range": [3, 3.0]}), "the value 3.0 equals another as a number"),
            (dict(grid={"estimators.ball_pf.particles": [10**9]}), "1000000000 is out of range"),
            (dict(grid={"sensors.vision.range": [3, 3]}), "grid sensors.vision.range: the value 3 is listed twice"),
        ]
        with self.assertRaises(ValueError) as e:
            wmsim.sweep(variants=["O", "O"], networks=["good"], seeds=1, duration=1)
        self.assertIn("variants: 'O' listed twice", str(e.exception))
        self.assertNotIn("--", str(e.exception))
        for kw, message in cases:
            with self.subTest(kw=kw):
                with self.assertRaises(ValueError) as e:
                    wmsim.sweep(variants=["O"], networks=["good"], seeds=1, duration=1, **kw) if "duration" not in kw \
                        else wmsim.sweep(variants=["O"], networks=["good"], seeds=1, **kw)
                self.assertIn(message, str(e.exception))
                self.assertNotIn("--", str(e.exception))  # the command line's option names are not Python's

    def test_a_failing_plugin_raises_plugin_error_and_the_interpreter_lives_on(self):
        faults = os.path.join(SOURCE, "tests/sim/plugins/python_faults.py")
        cases = {
            "ForgottenReturn": "report: its answer: got None",
            "NeverReturns": "on_sensor_frame: did not return within the budget of 1 s",
            "ExitsZero": "ended the run's process (exit status 0) in report of variant ExitsZero",
        }
        for variant, expect in cases.items():
            with self.subTest(variant=variant):
                with self.assertRaises(wmsim.PluginError) as e:
                    wmsim.run(variant=variant, plugins=[faults], duration=2, plugin_budget=1)
                self.assertIn(expect, str(e.exception))
        # Still here, and still running models.
        r = wmsim.run(variant="Base", plugins=[faults], duration=1)
        self.assertGreater(int(r["summary"]["n"][0]), 0)
        with self.assertRaises(ValueError):
            wmsim.run(variant="Base", plugins=[faults], duration=1, plugin_budget=0)
        # A sweep goes on past a failing plugin, pools the runs that finished and lists the failures.
        s = wmsim.sweep(variants=["Base", "ExitsZero"], networks=["good"], seeds=2, duration=2, plugins=[faults],
                        plugin_budget=1)
        self.assertEqual(sorted(s["failures"]), ["ExitsZero-good-1", "ExitsZero-good-2"])
        self.assertIn("ended the run's process (exit status 0)", s["failures"]["ExitsZero-good-1"])
        self.assertEqual(set(s["summary"]["variant"]), {"Base"})
        self.assertEqual(len(s["samples"][("Base", "good")]["self.pose"]), int(s["summary"]["n"][0]))


if __name__ == "__main__":
    unittest.main()
