#!/usr/bin/python3
"""The picture at the end of scripts/demo: a top view of the run (the landmarks of the saved map
in their display colours, the path the node estimated and the simulator's true path).

  demo_picture.py grab OUT.txt       the node's latched ~path as a TUM file (needs the roscore)
  demo_picture.py draw --map DB --estimate EST.txt --truth GT.txt --out PNG
"""
import argparse
import json
import os
import subprocess
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark import in_world, plt, read_tum  # noqa: E402


def grab(out, topic="/slam_node/path"):
    import rospy
    from nav_msgs.msg import Path
    rospy.init_node("demo_picture", anonymous=True, disable_signals=True)
    path = rospy.wait_for_message(topic, Path, timeout=30)
    with open(out, "w") as f:
        for step in path.poses:
            p, q = step.pose.position, step.pose.orientation
            f.write("%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n" % (
                step.header.stamp.to_sec(), p.x, p.y, p.z, q.x, q.y, q.z, q.w))
    return len(path.poses)


def draw(map_path, estimate, truth, out):
    """The map frame is the base's pose at the first frame: the estimate and the landmarks are
    drawn from the true start pose, as scripts/benchmark draws its runs."""
    gt = read_tum(truth)
    est = read_tum(estimate)
    start = gt[0][1]
    exported = subprocess.run(["rosrun", "signature_slam", "map_tool", "export", map_path,
                               "--format", "json"], check=True, capture_output=True, text=True)
    landmarks = json.loads(exported.stdout)["landmarks"]
    fig, ax = plt.subplots(figsize=(7, 6))
    true_xyz = in_world(gt, start)
    est_xyz = in_world(est, start)
    ax.plot(true_xyz[:, 0], true_xyz[:, 1], "k-", lw=1, label="true path")
    ax.plot(est_xyz[:, 0], est_xyz[:, 1], "b-", lw=1, label="estimated path (slam_node)")
    if landmarks:
        means = numpy.array([start[:3, :3] @ l["mean"] + start[:3, 3] for l in landmarks])
        ax.scatter(means[:, 0], means[:, 1], s=30, c=[l["display_rgb"] for l in landmarks],
                   edgecolors="k", linewidths=0.4, label="landmarks (%d)" % len(landmarks))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("demo: top view (%d frames)" % len(est))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    grab_cmd = commands.add_parser("grab")
    grab_cmd.add_argument("out")
    draw_cmd = commands.add_parser("draw")
    for name in ("--map", "--estimate", "--truth", "--out"):
        draw_cmd.add_argument(name, required=True)
    args = parser.parse_args()
    if args.command == "grab":
        print("%d poses" % grab(args.out))
    else:
        draw(args.map, args.estimate, args.truth, args.out)


if __name__ == "__main__":
    main()
