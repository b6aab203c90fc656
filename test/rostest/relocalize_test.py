#!/usr/bin/python3
"""Integration test of slam_node's global relocalisation (rostest): a first session of a simulated
room (simulate_bag, seed 11, one lap) mapped offline by process_bag; a node started with that map
(ros/map_path) and fed a second session that starts elsewhere on the loop (--start-phase, odometry
from the identity, 100 s later). Until it has found itself it publishes no pose and no
map -> odom and says it is relocalising; then its map -> odom, composed with the odometry of the
frame, places the base where the ground truth says (in the first session's map frame, whose
origin is the first session's start pose)."""
import math
import os
import subprocess
import unittest

import numpy
import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import PointCloud2
from tf2_msgs.msg import TFMessage

from rostest_helpers import CLOUD_TOPIC, PKG, run, temporary_folder, wait_for

SIMULATOR = """simulator:
  layout: one_room
  laps: 1
  frames_per_lap: 100
"""
SECOND = ["--start-phase", "0.25", "--start-time", "100", "--frames", "60"]


def matrix(t, q):
    x, y, z, w = q.x, q.y, q.z, q.w
    T = numpy.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = [t.x, t.y, t.z]
    return T


def read_tum(path):
    out = {}
    for line in open(path):
        if line.strip() and not line.startswith("#"):
            t, x, y, z, qx, qy, qz, qw = map(float, line.split())
            out[round(t, 3)] = matrix(type("P", (), {"x": x, "y": y, "z": z}),
                                      type("Q", (), {"x": qx, "y": qy, "z": qz, "w": qw}))
    return out


class RelocalizeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("relocalize_test")
        cls.tmp = temporary_folder("signature_slam_relocalize_")
        config = os.path.join(cls.tmp, "simulator.yaml")
        with open(config, "w") as f:
            f.write(SIMULATOR)
        bags = {}
        for name, extra in (("first", []), ("second", SECOND)):
            bags[name] = os.path.join(cls.tmp, name + ".bag")
            made = run("simulate_bag", "--out", bags[name], "--config", config, "--seed", "11",
                       *extra)
            assert made.returncode == 0, made.stderr
        cls.map = os.path.join(cls.tmp, "first.db")
        mapped = run("process_bag", "--bag", bags["first"], "--map", cls.map)
        assert mapped.returncode == 0, mapped.stderr
        cls.second = bags["second"]
        cls.truth_first = read_tum(bags["first"][:-4] + ".groundtruth.txt")
        cls.truth_second = read_tum(bags["second"][:-4] + ".groundtruth.txt")
        cls.poses, cls.clusters, cls.map_odom, cls.states = [], [], [], []
        rospy.Subscriber("/reloc_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        rospy.Subscriber("/reloc_node/clusters", PointCloud2, cls.clusters.append)
        rospy.Subscriber("/tf", TFMessage, lambda m: cls.map_odom.extend(
            t for t in m.transforms if t.header.frame_id == "map" and t.child_frame_id == "odom"))
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.states.extend(
            v.value for s in m.status for v in s.values if v.key == "state"))
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
        cls.node = subprocess.Popen(["rosrun", PKG, "slam_node", "__name:=reloc_node",
                                     "_ros/map_path:=" + cls.map, "_ros/tf_timeout:=2.0"],
                                    env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True)
        assert wait_for(lambda: cls.states, 60), "the node did not start"

    @classmethod
    def tearDownClass(cls):
        cls.node.terminate()
        print(cls.node.communicate(timeout=60)[0][-4000:])

    def feed(self):
        """Publishes the second session cloud by cloud, each after its transforms, the next once
        the node has processed it (its clusters are published for every frame). Returns per
        frame its stamp, its T_odom_base and whether map -> odom had been broadcast before it."""
        cloud_pub = rospy.Publisher(CLOUD_TOPIC, PointCloud2, queue_size=10)
        tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=10, latch=True)
        rospy.sleep(1.0)
        frames, odom = [], None
        with rosbag.Bag(self.second) as bag:
            for topic, msg, _ in bag.read_messages():
                if topic == "/tf_static":
                    static_pub.publish(msg)
                elif topic == "/tf":
                    tf_pub.publish(msg)
                    odom = matrix(msg.transforms[0].transform.translation,
                                  msg.transforms[0].transform.rotation)
                else:
                    count = len(self.clusters)
                    rospy.sleep(0.2)
                    cloud_pub.publish(msg)
                    self.assertTrue(wait_for(lambda: len(self.clusters) > count, 120),
                                    "the node did not process the cloud at %s" % msg.header.stamp)
                    frames.append((msg.header.stamp, odom, len(self.poses), len(self.map_odom)))
        return frames

    def test_relocalises_and_publishes_map_to_odom(self):
        rospy.sleep(1.0)
        self.assertEqual(self.map_odom, [], "map -> odom broadcast before the robot was found")
        self.assertIn("mapping, relocalizing", self.states)
        frames = self.feed()
        self.assertGreater(len(self.poses), 0, "never relocalised")
        found = next(i for i, f in enumerate(frames) if f[2] > 0)
        # No map -> odom until the frame that found the robot.
        self.assertEqual(frames[found - 1][3] if found > 0 else 0, 0)
        rospy.sleep(0.5)
        self.assertGreater(len(self.map_odom), 0)
        self.assertTrue(wait_for(lambda: self.states[-1] == "mapping, tracking", 5))
        # The first session's map frame is its base's true start pose.
        T_map_world = numpy.linalg.inv(self.truth_first[min(self.truth_first)])
        stamp, T_odom_base = frames[-1][0], frames[-1][1]
        last = self.map_odom[-1].transform
        T_map_base = matrix(last.translation, last.rotation) @ T_odom_base
        truth = T_map_world @ self.truth_second[round(stamp.to_sec(), 3)]
        error = numpy.linalg.norm(T_map_base[:3, 3] - truth[:3, 3])
        d = numpy.linalg.inv(truth) @ T_map_base
        yaw = abs(math.degrees(math.atan2(d[1, 0], d[0, 0])))
        print("relocalised at frame %d of %d; at the last frame %.3f m, %.2f deg off"
              % (found, len(frames), error, yaw))
        self.assertLess(error, 0.25)
        self.assertLess(yaw, 3.0)


if __name__ == "__main__":
    rostest.rosrun(PKG, "relocalize_integration", RelocalizeTest)
