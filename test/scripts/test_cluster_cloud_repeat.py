#!/usr/bin/python3
"""cluster_cloud --repeat: the outputs of N runs are the first run's and equal a single run's (the
same seed each time), the medians and the first run's times are both reported, and N outside
1..1000 is refused by name. Runs on one mOSD scene of the shared data."""
import argparse
import json
import os
import subprocess
import sys
import unittest

ARGS = None


def run(*extra):
    scene = os.path.join(ARGS.data, "mosd", "learn5.pcd")
    done = subprocess.run([ARGS.tool, "--pcd", scene, "--evaluate", *extra],
                          capture_output=True, text=True, check=False)
    return done


class Repeat(unittest.TestCase):
    def test_outputs_are_a_single_runs_and_times_are_medians(self):
        once = json.loads(run().stdout.splitlines()[-1])
        thrice = json.loads(run("--repeat", "3").stdout.splitlines()[-1])
        for key in ("clusters", "points", "segments", "ari", "homogeneity", "log_posterior"):
            self.assertEqual(once[key], thrice[key], key)
        for times in (thrice["ms"], thrice["ms_first"]):
            self.assertEqual(set(times), {"features", "segmentation", "sampling", "total"})
            self.assertTrue(all(v > 0 for v in times.values()), times)

    def test_a_count_out_of_range_is_refused_by_name(self):
        for bad in ("0", "1001", "two"):
            done = run("--repeat", bad)
            self.assertNotEqual(done.returncode, 0, bad)
            self.assertIn("--repeat", done.stderr, bad)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--tool", required=True)
    parser.add_argument("--default-data", required=True)
    ARGS, rest = parser.parse_known_args()
    ARGS.data = os.environ.get("SIGNATURE_SLAM_DATA", ARGS.default_data)
    unittest.main(argv=[sys.argv[0], *rest])
