#!/usr/bin/python3
"""scripts/benchmark.py's check(): the figures of a run must be finite and plausible (an ATE of
+inf, a null from a non-finite JSON figure or a negative precision fail it) and every plot must be
there; results of a sound run pass."""
import copy
import os
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import benchmark  # noqa: E402


def stats(rmse):
    return {"rmse": rmse, "mean": rmse * 0.9, "max": rmse * 2, "median": rmse, "std": 0.01}


def sound_results():
    summary = {"frames": 24, "skipped_frames": 0, "landmarks": 30, "map_bytes": 12288,
               "bytes_per_landmark": 409.6, "compression_ratio": 950.0,
               "ms": {"features": {"median": 3.0, "p95": 5.0}, "total": {"median": 9.0, "p95": 14.0}},
               "association": {"precision": 0.97, "duplicates": 0.02}}
    run = {"summary": summary, "ate": stats(0.05), "ate_odometry": stats(0.2), "rpe": stats(0.01)}
    return {"room_loop": copy.deepcopy(run), "two_rooms": copy.deepcopy(run),
            "alpha_sweep": [{"alpha": 1, "landmarks": 30, "ate": 0.05}]}


class BenchmarkCheck(unittest.TestCase):
    def setUp(self):
        self.docs = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.docs, True)
        for name in benchmark.SEQUENCES:
            for kind in ("top", "landmarks", "ms", "bytes"):
                with open(os.path.join(self.docs, f"{name}_{kind}.png"), "wb") as f:
                    f.write(b"\x89PNG" + bytes(2000))

    def fails(self, results):
        with self.assertRaises(SystemExit) as caught:
            benchmark.check(results, self.docs, quick=True)
        return str(caught.exception.code)

    def test_sound_results_pass(self):
        benchmark.check(sound_results(), self.docs, quick=True)

    def test_infinite_ate_fails(self):
        r = sound_results()
        r["room_loop"]["ate"]["rmse"] = float("inf")
        self.assertIn("room_loop: ate rmse = inf", self.fails(r))

    def test_null_figure_fails(self):
        r = sound_results()
        r["two_rooms"]["rpe"]["max"] = None
        self.assertIn("two_rooms: rpe max is None, not a number", self.fails(r))

    def test_negative_precision_fails(self):
        r = sound_results()
        r["room_loop"]["summary"]["association"]["precision"] = -0.5
        self.assertIn("association precision = -0.5 is outside [0, 1]", self.fails(r))

    def test_nan_stage_time_and_sweep_ate_fail(self):
        r = sound_results()
        r["room_loop"]["summary"]["ms"]["total"]["median"] = float("nan")
        r["alpha_sweep"][0]["ate"] = 1e9
        message = self.fails(r)
        self.assertIn("ms total median = nan", message)
        self.assertIn("alpha 1: ate = 1000000000.0 is outside", message)

    def test_more_frames_than_simulated_and_no_landmarks_fail(self):
        r = sound_results()
        r["two_rooms"]["summary"]["frames"] = 25
        r["two_rooms"]["summary"]["landmarks"] = 0
        message = self.fails(r)
        self.assertIn("two_rooms: frames = 25 is outside [1, 24]", message)
        self.assertIn("two_rooms: landmarks = 0", message)

    def test_missing_plot_fails(self):
        os.remove(os.path.join(self.docs, "room_loop_ms.png"))
        self.assertIn("room_loop_ms.png was not written", self.fails(sound_results()))


if __name__ == "__main__":
    unittest.main()
