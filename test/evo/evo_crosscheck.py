#!/usr/bin/python3
"""evaluate_trajectory against evo on the TUM RGB-D trajectories of the shared data.

For the fr1_xyz RGBDSLAM estimate and the fr2_desk ORB-SLAM estimate against their ground
truth, runs evo_ape / evo_rpe (from the venv that scripts/setup makes) and our tool with the
same settings, and fails unless every statistic (rmse, mean, median, std, min, max) agrees to
1e-4 m and the pair counts are equal. Settings: SE(3) alignment with an RPE step of 1 frame,
Sim(3) with 0.1 m travelled, and SE(3) with 10 frames.

Data: $SIGNATURE_SLAM_DATA, else --default-data (CMake passes the ../shared/data folder).
Usage: evo_crosscheck.py --tool PATH/evaluate_trajectory --venv REPO/build/venv --default-data DIR
"""
import argparse
import io
import json
import os
import subprocess
import sys
import tempfile
import zipfile

import numpy as np

TOLERANCE = 1e-4  # m
LARGEST = [0.0]  # m, the largest difference seen
STATS = ("rmse", "mean", "median", "std", "min", "max")
SEQUENCES = (
    ("fr1_xyz", "freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt"),
    ("fr2_desk", "fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt"),
)
# (our --align, our --delta, our --delta-unit, evo's alignment flags, evo's --delta_unit)
SETTINGS = (
    ("se3", "1", "frames", ["-a"], "f"),
    ("sim3", "0.1", "m", ["-as"], "m"),
    ("se3", "10", "frames", ["-a"], "f"),
)


def run(command):
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"FAILED: {' '.join(command)}\n{done.stdout}{done.stderr}")
    return done.stdout


def evo_stats(command, zip_path):
    """Runs one evo app with --save_results and returns its statistics and error count."""
    run(command + ["--save_results", zip_path, "--no_warnings", "--silent"])
    with zipfile.ZipFile(zip_path) as archive:
        stats = json.loads(archive.read("stats.json"))
        stats["count"] = len(np.load(io.BytesIO(archive.read("error_array.npy"))))
    os.remove(zip_path)
    return stats


def compare(label, ours, evo):
    failures = []
    for key in STATS:
        diff = abs(ours[key] - evo[key])
        LARGEST[0] = max(LARGEST[0], diff)
        if not diff <= TOLERANCE:
            failures.append(f"{label} {key}: ours {ours[key]:.6f} evo {evo[key]:.6f}")
    if ours["count"] != evo["count"]:
        failures.append(f"{label} pairs: ours {ours['count']} evo {evo['count']}")
    print(f"  {label}: rmse ours {ours['rmse']:.6f} evo {evo['rmse']:.6f}, "
          f"max ours {ours['max']:.6f} evo {evo['max']:.6f}, pairs {ours['count']} / {evo['count']}")
    return failures


def check(args, data, sequence, setting, work):
    name, ref_file, est_file = sequence
    align, delta, unit, evo_align, evo_unit = setting
    ref, est = os.path.join(data, ref_file), os.path.join(data, est_file)
    for path in (ref, est):
        if not os.path.isfile(path):
            sys.exit(f"FAILED: test data not found: {path} (set SIGNATURE_SLAM_DATA)")
    output = run([args.tool, "--ref", ref, "--est", est, "--align", align, "--delta", delta,
                  "--delta-unit", unit])
    ours = json.loads(output.strip().splitlines()[-1])
    evo_bin = os.path.join(args.venv, "bin")
    zip_path = os.path.join(work, "result.zip")
    ape = evo_stats([os.path.join(evo_bin, "evo_ape"), "tum", ref, est] + evo_align, zip_path)
    rpe = evo_stats([os.path.join(evo_bin, "evo_rpe"), "tum", ref, est] + evo_align +
                    ["--delta", delta, "--delta_unit", evo_unit], zip_path)
    print(f"{name}, {align}, RPE step {delta} {unit}:")
    return compare("ATE", ours["ate"], ape) + compare("RPE", ours["rpe"], rpe)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", required=True, help="the evaluate_trajectory executable")
    parser.add_argument("--venv", required=True, help="the virtualenv holding evo")
    parser.add_argument("--default-data", required=True, help="data folder without the variable")
    args = parser.parse_args()
    if not os.access(os.path.join(args.venv, "bin", "evo_ape"), os.X_OK):
        sys.exit(f"FAILED: no evo in {args.venv} (scripts/setup installs it there)")
    data = os.environ.get("SIGNATURE_SLAM_DATA") or args.default_data
    data = os.path.join(data, "tum_groundtruth")
    failures = []
    with tempfile.TemporaryDirectory() as work:
        for sequence in SEQUENCES:
            for setting in SETTINGS:
                failures += check(args, data, sequence, setting, work)
    if failures:
        sys.exit("FAILED (tolerance %g m):\n  %s" % (TOLERANCE, "\n  ".join(failures)))
    print(f"all statistics agree with evo to {TOLERANCE:g} m "
          f"(largest difference {LARGEST[0]:.2g} m)")


if __name__ == "__main__":
    main()
