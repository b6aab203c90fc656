#!/usr/bin/python3
"""The evaluation of the whole system: simulated sequences through process_bag, trajectories
against ground truth with evaluate_trajectory, association, compression and speed; a sweep of the
concentration alpha; PNG plots under docs/benchmark/ and the generated section of BENCHMARKS.md.

Run through scripts/benchmark (which builds first and puts the tools on PATH)."""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import matplotlib
import numpy

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = "<!-- scripts/benchmark: begin (generated; do not edit by hand) -->"
END = "<!-- scripts/benchmark: end -->"

# The sequences: a room loop driven three times and a longer two-room figure-eight.
SEQUENCES = {
    "room_loop": {"seed": 11, "simulator": {"layout": "one_room", "laps": 3, "frames_per_lap": 100}},
    "two_rooms": {"seed": 12, "simulator": {"layout": "two_rooms", "laps": 2, "frames_per_lap": 200}},
}
# Objects the simulator places: boxes + cylinders + spheres per room (include/signature_slam/sim/
# simulator.hpp's defaults, which the sequences above keep), and the rooms of each layout.
OBJECTS_PER_ROOM = 4 + 3 + 3
ROOMS = {"one_room": 1, "two_rooms": 2}
QUICK = {"laps": 2, "frames_per_lap": 12, "width": 160, "height": 120}
ALPHAS = [0.5, 1, 2, 5, 10, 20]


def run(cmd, **kw):
    """Runs a tool; returns its last output line parsed as JSON."""
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True, **kw).stdout
    return json.loads(out.strip().splitlines()[-1])


def yaml_of(sections):
    lines = []
    for section, fields in sections.items():
        lines.append(f"{section}:")
        lines += [f"  {k}: {json.dumps(v)}" for k, v in fields.items()]
    return "\n".join(lines) + "\n"


def simulate(name, spec, work, quick):
    sim = dict(spec["simulator"], **(QUICK if quick else {}))
    config = os.path.join(work, f"{name}.simulator.yaml")
    with open(config, "w") as f:
        f.write(yaml_of({"simulator": sim}))
    bag = os.path.join(work, f"{name}.bag")
    if not os.path.exists(bag) or os.path.getmtime(bag) < os.path.getmtime(config) - 1:
        run(["simulate_bag", "--out", bag, "--config", config, "--seed", str(spec["seed"])])
    return bag, sim


def process(bag, work, tag, overrides):
    """process_bag with config/default.yaml plus `overrides`; returns its summary and files."""
    config = os.path.join(work, f"{tag}.config.yaml")
    with open(os.path.join(ROOT, "config", "default.yaml")) as f:
        base = f.read()
    with open(config, "w") as f:
        f.write(base if not overrides else merge_yaml(base, overrides))
    files = {k: os.path.join(work, f"{tag}.{k}") for k in ("db", "est.txt", "odom.txt", "stats.json")}
    summary = run(["process_bag", "--bag", bag, "--config", config, "--map", files["db"],
                   "--trajectory", files["est.txt"], "--odometry", files["odom.txt"],
                   "--stats", files["stats.json"]], stderr=subprocess.DEVNULL)
    with open(files["stats.json"]) as f:
        frames = json.load(f)
    return summary, files, frames


def merge_yaml(base, overrides):
    """Replaces `key: value` lines of config/default.yaml's sections with the overrides; an
    override whose key is not in the file is an error."""
    out, section, replaced = [], None, set()
    for line in base.splitlines():
        if line and not line.startswith((" ", "#")) and line.rstrip().endswith(":"):
            section = line.rstrip()[:-1]
        key = line.strip().split(":")[0]
        if section in overrides and line.startswith("  ") and key in overrides[section]:
            line = f"  {key}: {json.dumps(overrides[section][key])}"
            replaced.add((section, key))
        out.append(line)
    missing = [f"{s}/{k}" for s in overrides for k in overrides[s] if (s, k) not in replaced]
    if missing:
        raise ValueError(f"overrides not in config/default.yaml: {', '.join(missing)}")
    return "\n".join(out) + "\n"


def evaluate(groundtruth, estimate):
    return run(["evaluate_trajectory", "--ref", groundtruth, "--est", estimate])


def landmarks_per_lap(frames, per_lap):
    return [frames[min(len(frames), (i + 1) * per_lap) - 1]["landmarks"]
            for i in range(len(frames) // per_lap)]


def read_tum(path):
    """Rows of (t, 4x4 pose) of a TUM file."""
    poses = []
    for line in open(path):
        if not line.strip() or line.startswith("#"):
            continue
        t, x, y, z, qx, qy, qz, qw = map(float, line.split())
        T = numpy.eye(4)
        T[:3, :3] = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                     [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                     [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]
        T[:3, 3] = [x, y, z]
        poses.append((t, T))
    return poses


def in_world(poses, T_world_start):
    """Positions of a trajectory that starts at the identity, moved to start at T_world_start."""
    T0_inv = numpy.linalg.inv(poses[0][1])
    return numpy.array([(T_world_start @ T0_inv @ T)[:3, 3] for _, T in poses])


def map_points(db):
    out = subprocess.run(["map_tool", "export", db, "--format", "json"], check=True,
                         stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def plot_sequence(name, files, frames, gt, summary, docs):
    """Four PNGs of one run; returns their paths relative to the repository."""
    paths = {}
    t0 = frames[0]["stamp"]
    times = [f["stamp"] - t0 for f in frames]

    # The map frame is the base's true start pose: every trajectory is drawn from there.
    truth = read_tum(gt)
    start = truth[0][1]
    fig, ax = plt.subplots(figsize=(6, 5))
    for path, label, style in ((gt, "ground truth", "k-"), (files["est.txt"], "EKF", "b-"),
                               (files["odom.txt"], "odometry only", "r--")):
        xyz = in_world(read_tum(path), start)
        ax.plot(xyz[:, 0], xyz[:, 1], style, lw=1, label=label)
    landmarks = map_points(files["db"])["landmarks"]
    means = numpy.array([start[:3, :3] @ l["mean"] + start[:3, 3] for l in landmarks])
    ax.scatter(means[:, 0], means[:, 1], s=12,
               c=[l["display_rgb"] for l in landmarks],
               edgecolors="k", linewidths=0.3, label="landmarks")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{name}: top view from the true start pose")
    ax.legend(fontsize=7)
    paths["top view"] = save(fig, docs, f"{name}_top.png")

    fig, ax = plt.subplots(figsize=(6, 3))
    ax.plot(times, [f["landmarks"] for f in frames])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("landmarks")
    ax.set_title(f"{name}: landmarks in the map")
    paths["landmarks over time"] = save(fig, docs, f"{name}_landmarks.png")

    fig, ax = plt.subplots(figsize=(6, 3))
    for stage in ("features", "sampling", "decision", "ekf", "total"):
        ax.plot(times, [f["ms"][stage] for f in frames], lw=0.8, label=stage)
    ax.axhline(33.3, color="grey", ls=":", label="30 Hz")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ms per frame")
    ax.set_yscale("log")
    ax.legend(fontsize=7, ncol=3)
    ax.set_title(f"{name}: milliseconds per stage")
    paths["ms per stage"] = save(fig, docs, f"{name}_ms.png")

    fig, ax = plt.subplots(figsize=(6, 3))
    per_landmark = summary["bytes_per_landmark"]
    raw = 0
    raw_cum = []
    for f in frames:
        raw += f["raw_bytes"]
        raw_cum.append(raw / 1e6)
    ax.plot(times, [f["landmarks"] * per_landmark / 1e3 for f in frames], label="map (kB)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("map kB")
    ax2 = ax.twinx()
    ax2.plot(times, raw_cum, "r:", label="raw clouds read (MB)")
    ax2.set_ylabel("raw MB", color="r")
    ax.set_title(f"{name}: map size (landmarks x final bytes per landmark)")
    paths["map bytes over time"] = save(fig, docs, f"{name}_bytes.png")
    return paths


def save(fig, docs, name):
    fig.tight_layout()
    fig.savefig(os.path.join(docs, name), dpi=90)
    plt.close(fig)
    return os.path.relpath(os.path.join(docs, name), ROOT)


def sequence_report(name, sim, summary, frames, ate, ate_odom, plots):
    laps = landmarks_per_lap(frames, sim["frames_per_lap"])
    a = summary.get("association", {})
    seen = a.get("objects_seen", 0)
    placed = OBJECTS_PER_ROOM * ROOMS[sim["layout"]]
    ms = summary["ms"]
    ratio = ate["ate"]["rmse"] / ate_odom["ate"]["rmse"] if ate_odom["ate"]["rmse"] > 0 else 0
    rows = [
        ("frames", f"{summary['frames']} ({sim['laps']} laps of {sim['frames_per_lap']}, "
                   f"{sim.get('width', 640)}x{sim.get('height', 480)})", ""),
        ("EKF ATE rmse", f"{ate['ate']['rmse']:.3f} m", ""),
        ("odometry-only ATE rmse", f"{ate_odom['ate']['rmse']:.3f} m", ""),
        ("EKF / odometry ATE", f"{ratio:.2f}", "<= 0.5"),
        ("EKF RPE rmse (1 frame)", f"{ate['rpe']['rmse']:.4f} m", ""),
        ("association precision", f"{a.get('precision', 0):.3f} "
         f"({a.get('correct_matches', 0)} of {a.get('revisit_matches', 0)} revisit matches)", ">= 0.95"),
        ("revisits making a duplicate", f"{a.get('duplicates', 0):.3f} "
         f"({a.get('duplicate_revisits', 0)} of {a.get('revisits', 0)} revisits)", "<= 0.05"),
        ("landmarks after each lap", ", ".join(map(str, laps)), ""),
        ("last lap / first lap", f"{laps[-1] / laps[0]:.2f}" if laps and laps[0] else "-", "<= 1.05"),
        ("objects seen (of placed)", f"{seen} (of {placed})", ""),
        ("landmarks / objects seen", f"{summary['landmarks'] / seen:.2f} ({summary['landmarks']} landmarks, "
         f"{a.get('object_landmarks', 0)} made from objects)" if seen else "-", "<= 1.2"),
        ("map bytes", f"{summary['map_bytes']} ({summary['bytes_per_landmark']:.0f} per landmark)", ""),
        ("raw cloud bytes / map bytes", f"{summary['compression_ratio']:.0f}", ">= 10000"),
        ("median / p95 total ms per frame", f"{ms['total']['median']:.1f} / {ms['total']['p95']:.1f}", "median <= 33"),
        ("median ms: features, sampling, decision, ekf",
         ", ".join(f"{ms[s]['median']:.1f}" for s in ("features", "sampling", "decision", "ekf")), ""),
    ]
    lines = [f"### {name}", "", "| figure | value | target |", "|---|---|---|"]
    lines += [f"| {a_} | {b} | {c} |" for a_, b, c in rows]
    lines += [""] + [f"![{name} {k}]({v})" for k, v in plots.items()] + [""]
    return lines


def sweep_report(rows):
    lines = ["### alpha sweep (room_loop; thesis Figure 16)", "",
             "| alpha | landmarks | map bytes | median total ms | clusters per frame | EKF ATE rmse (m) |",
             "|---|---|---|---|---|---|"]
    for alpha, s, ate in rows:
        lines.append(f"| {alpha} | {s['landmarks']} | {s['map_bytes']} | {s['ms']['total']['median']:.1f} | "
                     f"{s['clusters_per_frame']:.2f} | {ate['ate']['rmse']:.3f} |")
    return lines + [""]


def write_benchmarks(lines, begin=BEGIN, end=END,
                     title="Evaluation on simulated sequences (scripts/benchmark)"):
    """Replaces the generated block between `begin` and `end` in BENCHMARKS.md, or appends it
    under a new section `title`."""
    path = os.path.join(ROOT, "BENCHMARKS.md")
    text = open(path).read()
    block = "\n".join([begin, ""] + lines + [end])
    if begin in text:
        head, rest = text.split(begin, 1)
        text = head + block + rest.split(end, 1)[1]
    else:
        text = text.rstrip() + f"\n\n## {title}\n\n" + block + "\n"
    with open(path, "w") as f:
        f.write(text)


# Plausible ranges of the figures (a figure outside is a broken run, not a slow machine): ATE and
# RPE of a room-sized simulation, milliseconds of a frame, bytes of a landmark.
PLAUSIBLE = {"ate": (0.0, 100.0), "rpe": (0.0, 100.0), "ms": (0.0, 1e6), "share": (0.0, 1.0),
             "bytes_per_landmark": (1.0, 1e5), "compression_ratio": (1.0, 1e12)}


def implausible(what, value, lo, hi):
    """Why `value` is not a finite number in [lo, hi], or None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"{what} is {value!r}, not a number"
    if not math.isfinite(value) or not lo <= value <= hi:
        return f"{what} = {value} is outside [{lo:g}, {hi:g}]"
    return None


def problems_of(name, r, expected_frames):
    """Every implausible figure of one sequence's results."""
    s = r["summary"]
    checks = [(f"{name}: frames", s["frames"], 1, expected_frames),
              (f"{name}: skipped frames", s["skipped_frames"], 0, s["frames"]),
              (f"{name}: landmarks", s["landmarks"], 1, 1e6),
              (f"{name}: map bytes", s["map_bytes"], 1, 1e9)]
    checks += [(f"{name}: {k}", s[k], *PLAUSIBLE[k]) for k in ("bytes_per_landmark", "compression_ratio")]
    for key in ("ate", "ate_odometry", "rpe"):
        kind = "rpe" if key == "rpe" else "ate"
        checks += [(f"{name}: {key} {k}", r[key][k], *PLAUSIBLE[kind]) for k in ("rmse", "mean", "max")]
    for stage, q in s["ms"].items():
        checks += [(f"{name}: ms {stage} {k}", q[k], *PLAUSIBLE["ms"]) for k in ("median", "p95")]
    a = s.get("association")
    if a is not None:
        checks += [(f"{name}: association {k}", a[k], *PLAUSIBLE["share"]) for k in ("precision", "duplicates")]
    return [p for p in (implausible(*c) for c in checks) if p]


def check(results, docs, quick=False):
    """Fails unless every figure is a finite number in its plausible range and every plot was
    written."""
    problems = []
    for name, spec in SEQUENCES.items():
        sim = dict(spec["simulator"], **(QUICK if quick else {}))
        problems += problems_of(name, results[name], sim["laps"] * sim["frames_per_lap"])
        for kind in ("top", "landmarks", "ms", "bytes"):
            png = os.path.join(docs, f"{name}_{kind}.png")
            if not os.path.isfile(png) or os.path.getsize(png) < 1000:
                problems.append(f"{png} was not written")
    for row in results.get("alpha_sweep", []):
        problems += [p for p in (implausible(f"alpha {row['alpha']}: landmarks", row["landmarks"], 1, 1e6),
                                 implausible(f"alpha {row['alpha']}: ate", row["ate"], *PLAUSIBLE["ate"])) if p]
    if problems:
        sys.exit("benchmark: implausible results:\n  " + "\n  ".join(problems))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--work", default=os.path.join(ROOT, "build", "benchmark"),
                        help="folder for bags, maps and trajectories (default build/benchmark)")
    parser.add_argument("--quick", action="store_true",
                        help="tiny sequences, no BENCHMARKS.md update (a smoke test of the script)")
    parser.add_argument("--no-sweep", action="store_true", help="skip the alpha sweep")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    docs = os.path.join(args.work, "plots") if args.quick else os.path.join(ROOT, "docs", "benchmark")
    os.makedirs(docs, exist_ok=True)
    started = time.time()
    lines = [f"Generated by `scripts/benchmark` on {time.strftime('%Y-%m-%d')} "
             f"(load average at start {os.getloadavg()[0]:.1f}); config/default.yaml throughout.", ""]
    results = {}
    for name, spec in SEQUENCES.items():
        bag, sim = simulate(name, spec, args.work, args.quick)
        groundtruth = bag[:-4] + ".groundtruth.txt"
        summary, files, frames = process(bag, args.work, name, None)
        ate = evaluate(groundtruth, files["est.txt"])
        ate_odom = evaluate(groundtruth, files["odom.txt"])
        plots = plot_sequence(name, files, frames, groundtruth, summary, docs)
        lines += sequence_report(name, sim, summary, frames, ate, ate_odom, plots)
        results[name] = {"summary": summary, "ate": ate["ate"], "ate_odometry": ate_odom["ate"],
                         "rpe": ate["rpe"]}
        print(f"benchmark: {name}: EKF ATE {ate['ate']['rmse']:.3f} m, odometry {ate_odom['ate']['rmse']:.3f} m",
              file=sys.stderr)
    if not args.no_sweep:
        bag, _ = simulate("room_loop", SEQUENCES["room_loop"], args.work, args.quick)
        rows = []
        for alpha in ALPHAS:
            summary, files, _ = process(bag, args.work, f"alpha_{alpha}", {"sampler": {"concentration": alpha}})
            rows.append((alpha, summary, evaluate(bag[:-4] + ".groundtruth.txt", files["est.txt"])))
        lines += sweep_report(rows)
        results["alpha_sweep"] = [{"alpha": a, "landmarks": s["landmarks"], "ate": e["ate"]["rmse"]}
                                  for a, s, e in rows]
    check(results, docs, args.quick)
    if not args.quick:
        write_benchmarks(lines)
    results["seconds"] = round(time.time() - started, 1)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
