#!/usr/bin/python3
"""The evaluation of lifelong use: a first session maps the room loop; second sessions
start at 8 phases around the loop, odometry from the identity, 100 s later, against its map
(process_bag --load-map). Per phase: when and how accurately the robot was found, whether a
relocalisation was ever wrong, the ATE of both sessions in the one map frame against the first's
alone, the landmarks after the second session against the first's, and the same session in
localisation mode (map file unchanged, ATE against mapping mode). A session in another room
must never be relocalised. Writes its section of BENCHMARKS.md; with `--seed S` (another room for
both sessions, or `--seed S1,S2,...` several, then a line per room) it prints the tables and leaves
BENCHMARKS.md alone.

Run through `scripts/benchmark --sessions` (which builds first and puts the tools on PATH)."""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchmark as bench  # noqa: E402

BEGIN = "<!-- scripts/benchmark --sessions: begin (generated; do not edit by hand) -->"
END = "<!-- scripts/benchmark --sessions: end -->"

FIRST = {"seed": 11, "simulator": {"layout": "one_room", "laps": 3, "frames_per_lap": 100}}
SECOND = {"layout": "one_room", "laps": 1, "frames_per_lap": 100}
# Another room: the same generator, other objects (seed), driven 20 s.
OTHER = {"seed": 13, "simulator": {"layout": "one_room", "laps": 2, "frames_per_lap": 100}}
PHASES = [k / 8 for k in range(8)]
QUICK = {"width": 160, "height": 120}
FRAME_RATE = 10.0  # Hz, the simulator's default
TARGET_SECONDS = 5.0
WRONG_M = 0.5


SIZE = {}  # --size WxH: the camera resolution of every session
KEEP_BAGS = False  # --keep-bags: each bag is kept after its runs (else made again when needed)


def discard(bag):
    """A bag is deleted once its runs are done (640x480 bags take about 11 MB a frame)."""
    if not KEEP_BAGS and os.path.exists(bag):
        os.remove(bag)


def simulate(name, seed, sim, work, quick, extra=()):
    sim = dict(sim, **(QUICK if quick else SIZE))
    if quick:
        sim["frames_per_lap"] = min(sim["frames_per_lap"], 30)
    config = os.path.join(work, f"{name}.simulator.yaml")
    text = bench.yaml_of({"simulator": sim}) + f"# simulate_bag --seed {seed} {' '.join(extra)}\n"
    if not os.path.exists(config) or open(config).read() != text:
        with open(config, "w") as f:
            f.write(text)
    bag = os.path.join(work, f"{name}.bag")
    if not os.path.exists(bag) or os.path.getmtime(bag) < os.path.getmtime(config) - 1:
        bench.run(["simulate_bag", "--out", bag, "--config", config, "--seed", str(seed)] + list(extra))
    return bag, bag[:-4] + ".groundtruth.txt"


def process(bag, work, tag, extra):
    config = os.path.join(work, f"{tag}.config.yaml")
    with open(os.path.join(bench.ROOT, "config", "default.yaml")) as src, open(config, "w") as f:
        f.write(src.read())
    files = {k: os.path.join(work, f"{tag}.{k}") for k in ("est.txt", "odom.txt", "stats.json")}
    summary = bench.run(["process_bag", "--bag", bag, "--config", config,
                         "--trajectory", files["est.txt"], "--odometry", files["odom.txt"],
                         "--stats", files["stats.json"]] + list(extra), stderr=subprocess.DEVNULL)
    with open(files["stats.json"]) as f:
        frames = json.load(f)
    return summary, files, frames


def landmark_count(db):
    return bench.run(["map_tool", "info", db])["landmarks"]


def export(db):
    return subprocess.run(["map_tool", "export", db, "--format", "csv"], check=True,
                          stdout=subprocess.PIPE, text=True).stdout


def yaw_of(T):
    return math.atan2(T[1, 0], T[0, 0])


def pose_at(poses, stamp):
    best = min(poses, key=lambda p: abs(p[0] - stamp))
    return best[1] if abs(best[0] - stamp) < 1e-3 else None


def concatenate(paths, out):
    with open(out, "w") as f:
        for path in paths:
            f.writelines(line for line in open(path) if line.strip() and not line.startswith("#"))
    return out


def alignment(truth, est):
    """The rigid motion A (4x4) with A truth ~ est by least squares over the positions (Kabsch;
    evaluate_trajectory's se3 alignment): where the map frame sits in the truth's."""
    pairs = [(T[:3, 3], E[:3, 3]) for (t, T) in truth for E in [pose_at(est, t)] if E is not None]
    P = numpy.array([p for p, _ in pairs])
    Q = numpy.array([q for _, q in pairs])
    pc, qc = P.mean(axis=0), Q.mean(axis=0)
    U, _, Vt = numpy.linalg.svd((P - pc).T @ (Q - qc))
    D = numpy.diag([1.0, 1.0, numpy.sign(numpy.linalg.det(Vt.T @ U.T))])
    A = numpy.eye(4)
    A[:3, :3] = Vt.T @ D @ U.T
    A[:3, 3] = qc - A[:3, :3] @ pc
    return A


def pose_error(T_est, T_true):
    d = numpy.linalg.inv(T_true) @ T_est
    return float(numpy.linalg.norm(T_est[:3, 3] - T_true[:3, 3])), abs(math.degrees(yaw_of(d)))


STD = re.compile(r"\(std ([0-9.]+) m, ([0-9.]+) deg\)")


def relocalizations(frames, est, truth, first):
    """Per relocalisation: seconds after the first frame, the pose error (m, deg) against the
    truth in the first session's map frame (its first true pose), the same against the truth
    moved by the first session's alignment (what the map makes of that place), and the std the
    search reported (m, deg)."""
    t0 = frames[0]["stamp"]
    out = []
    for f in frames:
        if not f["relocalized"]:
            continue
        T_est = pose_at(est, f["stamp"])
        T_true = first["T_map_world"] @ pose_at(truth, f["stamp"])
        std = STD.search(f.get("search", ""))
        out.append({"t": f["stamp"] - t0, "truth": pose_error(T_est, T_true),
                    "map": pose_error(T_est, first["T_aligned"] @ T_true),
                    "std": (float(std.group(1)), float(std.group(2))) if std else None})
    return out


def second_session(k, phase, first, work, quick):
    """The second session at `phase` in mapping and in localisation mode."""
    name = f"second_{k}"
    bag, gt = simulate(name, FIRST["seed"], SECOND, work, quick,
                       ["--start-phase", str(phase), "--start-time", "100"])
    row = {"phase": phase}
    truth = bench.read_tum(gt)
    for mode in ("mapping", "localization"):
        tag = f"{name}.{mode}"
        extra = ["--load-map", first["db"], "--mode", mode]
        if mode == "mapping":
            extra += ["--map", os.path.join(work, f"{tag}.db")]
        summary, files, frames = process(bag, work, tag, extra)
        est = bench.read_tum(files["est.txt"]) if os.path.getsize(files["est.txt"]) else []
        found = relocalizations(frames, est, truth, first) if est else []
        both = bench.evaluate(concatenate([first["gt"], gt], os.path.join(work, f"{tag}.gt_both.txt")),
                              concatenate([first["est"], files["est.txt"]],
                                          os.path.join(work, f"{tag}.est_both.txt")))
        row[mode] = {"found": found, "ate_both": both["ate"]["rmse"],
                     "localized_frames": summary["localized_frames"], "frames": summary["frames"]}
        if mode == "mapping":
            row[mode]["landmarks"] = landmark_count(os.path.join(work, f"{tag}.db"))
    discard(bag)
    return row


def other_room(first, work, quick):
    bag, _ = simulate("other_room", OTHER["seed"], OTHER["simulator"], work, quick,
                      ["--start-phase", "0.25", "--start-time", "100"])
    summary, _, frames = process(bag, work, "other_room", ["--load-map", first["db"]])
    discard(bag)
    return {"frames": summary["frames"], "seconds": (frames[-1]["stamp"] - frames[0]["stamp"]),
            "relocalizations": summary["relocalizations"]}


def wrong_count(found):
    """The relocalisations more than WRONG_M from the truth."""
    return sum(1 for x in found if x["truth"][0] > WRONG_M)


def meets(found, error):
    return found["t"] <= TARGET_SECONDS and found[error][0] <= 0.10 and found[error][1] <= 3.0


def report(first, rows, other, load):
    A = first["T_aligned"]
    lines = [f"Generated by `scripts/benchmark --sessions` on {time.strftime('%Y-%m-%d')} (load average "
             f"at start {load:.1f}); config/default.yaml throughout. First session: the room_loop "
             f"(seed {FIRST['seed']}, 3 laps of 100 frames), {first['landmarks']} landmarks, EKF ATE "
             f"{first['ate']:.3f} m; its alignment to the truth (map frame against its first true pose) "
             f"is {numpy.linalg.norm(A[:3, 3]):.3f} m, {abs(math.degrees(yaw_of(A))):.2f} deg. Second "
             "sessions: one lap of 100 frames from each phase, odometry from the identity, 100 s later, "
             "with `--load-map`. Pose error at the frame of the relocalisation against the truth in the "
             "first session's map frame (its first true pose), and against the truth moved by that "
             "alignment (where the map puts the place: the first session's own drift left out).", "",
             "| phase | found after (s) | pose error (m, deg) | against the aligned truth (m, deg) | "
             "reported std (m, deg) | relocalisations | wrong (> 0.5 m) | ATE both / first alone | "
             "landmarks / first's | localisation: ATE both / mapping's |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    in_time = {"truth": 0, "map": 0}
    wrong = 0
    for r in rows:
        m, loc = r["mapping"], r["localization"]
        found = m["found"]
        bad = wrong_count(found)
        wrong += bad
        if found:
            x = found[0]
            for error in in_time:
                in_time[error] += meets(x, error)
            std = f"{x['std'][0]:.3f}, {x['std'][1]:.2f}" if x["std"] else "-"
            lines.append(f"| {r['phase']:.3f} | {x['t']:.1f} | {x['truth'][0]:.3f}, {x['truth'][1]:.2f} | "
                         f"{x['map'][0]:.3f}, {x['map'][1]:.2f} | {std} | ")
        else:
            lines.append(f"| {r['phase']:.3f} | never | - | - | - | ")
        lines[-1] += (f"{len(found)} | {bad} | {m['ate_both'] / first['ate']:.2f} | "
                      f"{m['landmarks'] / first['landmarks']:.2f} | {loc['ate_both'] / m['ate_both']:.2f} |")
    lines += ["", f"Relocalised within {TARGET_SECONDS:.0f} s with error <= 0.10 m and <= 3 deg: "
              f"{in_time['truth']} of {len(rows)} against the truth, {in_time['map']} of {len(rows)} "
              f"against the aligned truth (target >= 7 of 8); wrong relocalisations: {wrong} (target 0). "
              f"Another room (seed {OTHER['seed']}, {other['seconds']:.0f} s against this map): "
              f"{other['relocalizations']} relocalisations (target 0). Localisation mode left the map file's "
              f"export {'unchanged' if first['unchanged'] else 'CHANGED'} after {len(rows)} runs.", ""]
    return lines


def write_benchmarks(lines):
    bench.write_benchmarks(lines, BEGIN, END, "Lifelong use: relocalisation, localisation mode, "
                                              "sessions (scripts/benchmark --sessions)")


def evaluate_room(args, work, load):
    """The first session, the second sessions and the other room for the room FIRST["seed"]."""
    os.makedirs(work, exist_ok=True)
    db = os.path.join(work, "first.db")
    files = {"est.txt": os.path.join(work, "first.est.txt")}
    gt = os.path.join(work, "first.groundtruth.txt")
    if not (args.keep_first and all(os.path.exists(p) for p in (db, files["est.txt"], gt))):
        bag, _ = simulate("first", FIRST["seed"], FIRST["simulator"], work, args.quick)
        _, files, _ = process(bag, work, "first", ["--map", db])
        discard(bag)
    truth = bench.read_tum(gt)
    first = {"db": db, "gt": gt, "est": files["est.txt"], "landmarks": landmark_count(db),
             "ate": bench.evaluate(gt, files["est.txt"])["ate"]["rmse"],
             # The first session's map frame is its base's first true pose.
             "T_map_world": numpy.linalg.inv(truth[0][1])}
    first["T_aligned"] = alignment([(t, first["T_map_world"] @ T) for t, T in truth],
                                   bench.read_tum(files["est.txt"]))
    before = export(db)
    rows = []
    for k, phase in enumerate(PHASES[::4] if args.quick else PHASES[:args.phases]):
        rows.append(second_session(k, phase, first, work, args.quick))
        m = rows[-1]["mapping"]
        print(f"benchmark: seed {FIRST['seed']} phase {phase:.3f}: found {m['found'][:1]}, "
              f"ATE both {m['ate_both']:.3f} m", file=sys.stderr, flush=True)
    first["unchanged"] = export(db) == before
    other = other_room(first, work, args.quick)
    return first, rows, other, report(first, rows, other, load)


def span(values, digits):
    return f"{min(values):.{digits}f}-{max(values):.{digits}f}" if values else "-"


def summary(rooms):
    """One line per room (seed, first, rows, other): the targets over its phases."""
    lines = ["| room (seed) | first session: landmarks, EKF ATE (m) | within 5 s, 0.10 m, 3 deg: "
             "aligned truth / truth | found after (s) | largest error against the aligned truth "
             "(m, deg) | wrong | ATE both / first | landmarks / first's | localisation / mapping | "
             "other room: relocalisations in 20 s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for seed, first, rows, other in rooms:
        m = [r["mapping"] for r in rows]
        found = [x["found"][0] for x in m if x["found"]]
        never = len(rows) - len(found)
        after = span([x["t"] for x in found], 1) + (f", {never} never" if never else "")
        lines.append(
            f"| {seed} | {first['landmarks']}, {first['ate']:.3f} | "
            f"**{sum(meets(x, 'map') for x in found)}** / {sum(meets(x, 'truth') for x in found)} "
            f"of {len(rows)} | {after} | "
            f"{max((x['map'][0] for x in found), default=0):.3f}, "
            f"{max((x['map'][1] for x in found), default=0):.2f} | "
            f"{sum(wrong_count(x['found']) for x in m)} | "
            f"{span([x['ate_both'] / first['ate'] for x in m], 2)} | "
            f"{span([x['landmarks'] / first['landmarks'] for x in m], 2)} | "
            f"{span([r['localization']['ate_both'] / r['mapping']['ate_both'] for r in rows], 2)} | "
            f"{other['relocalizations']} (seed {OTHER['seed']}) |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--work", default=os.path.join(bench.ROOT, "build", "benchmark_sessions"))
    parser.add_argument("--quick", action="store_true",
                        help="tiny sequences, two phases, no BENCHMARKS.md update (smoke test)")
    parser.add_argument("--keep-first", action="store_true",
                        help="reuse the first session's map and trajectory from an earlier run")
    parser.add_argument("--phases", type=int, default=len(PHASES), help="run the first N phases only")
    parser.add_argument("--size", help="camera resolution WxH (default: the simulator's 640x480)")
    parser.add_argument("--keep-bags", action="store_true",
                        help="keep the simulated bags (about 14 GB at 640x480) for another run")
    parser.add_argument("--seed", default=str(FIRST["seed"]),
                        help="the room of both sessions (the simulator's seed), or several "
                             "separated by commas (each in WORK/seed_S, then a line per room); "
                             "BENCHMARKS.md is updated only for the default room and other room")
    parser.add_argument("--other-seed", type=int, default=OTHER["seed"],
                        help="the other room, whose session must never be relocalised")
    args = parser.parse_args()
    try:
        seeds = [int(x) for x in args.seed.split(",")]
    except ValueError:
        parser.error(f"--seed: not a seed or a list of seeds: {args.seed}")
    if args.other_seed in seeds:
        parser.error("--other-seed must name another room than --seed")
    defaults = (seeds, args.other_seed) == ([FIRST["seed"]], OTHER["seed"])
    OTHER["seed"] = args.other_seed
    global KEEP_BAGS
    KEEP_BAGS = args.keep_bags
    if args.size:
        width, height = map(int, args.size.split("x"))
        SIZE.update(width=width, height=height)
    load = os.getloadavg()[0]
    started = time.time()
    rooms = []
    for seed in seeds:
        FIRST["seed"] = seed
        work = args.work if len(seeds) == 1 else os.path.join(args.work, f"seed_{seed}")
        first, rows, other, lines = evaluate_room(args, work, load)
        print("\n".join(lines))
        rooms.append((seed, first, rows, other))
    if len(seeds) > 1:
        print("\n".join(summary(rooms)))
    if not all(first["unchanged"] for _, first, _, _ in rooms):
        sys.exit("benchmark: localisation mode changed the map file")
    if not args.quick and defaults:
        write_benchmarks(lines)
    print(f"benchmark: sessions took {time.time() - started:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
