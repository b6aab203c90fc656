#!/usr/bin/python3
"""Integration tests of slam_node (rostest): the node over a bag built from the real
kinect_sequence frames publishes landmarks, broadcasts map -> odom from a timer, gives the same map
as process_bag, survives malformed clouds, and refuses bad parameters and unreadable maps with a
message."""
import json
import os
import subprocess
import unittest

import rosbag
import rospy
import rostest
from sensor_msgs.msg import PointCloud2, PointField
from geometry_msgs.msg import PoseWithCovarianceStamped
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from rostest_helpers import (CLOUD_TOPIC, PKG, BagFeeder, assert_maps_as_process_bag,
                             kinect_bag, reset_node, run, saved_node_map, wait_for)


class SlamNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("node_test")
        cls.tmp, cls.bag = kinect_bag("signature_slam_rostest_")
        cls.poses, cls.markers, cls.map_odom = [], [], []
        rospy.Subscriber("/slam_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        rospy.Subscriber("/slam_node/landmarks", MarkerArray, cls.markers.append)
        rospy.Subscriber("/tf", TFMessage, lambda m: cls.map_odom.extend(
            (rospy.Time.now(), t) for t in m.transforms
            if t.header.frame_id == "map" and t.child_frame_id == "odom"))
        cls.feeder = BagFeeder(cls.poses)
        reset_node()  # a map left by an earlier run was loaded at start

    def test_0_map_to_odom_is_identity_at_the_tf_rate_before_any_frame(self):
        start = len(self.map_odom)
        rospy.sleep(2.0)
        sent = self.map_odom[start:]
        # ~ros/tf_rate is 20 Hz: about 40 in 2 s (a loaded machine may lose a few).
        self.assertGreaterEqual(len(sent), 25, "map -> odom is not broadcast at ~ros/tf_rate")
        ahead = []
        for received, t in sent:
            r = t.transform.rotation
            self.assertEqual((t.transform.translation.x, t.transform.translation.y,
                              t.transform.translation.z, r.x, r.y, r.z, r.w),
                             (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0))
            ahead.append((t.header.stamp - received).to_sec())
        # Stamped now + ~ros/tf_tolerance (0.1 s): ahead of when it arrived, by at most 0.1 s.
        ahead.sort()
        self.assertLessEqual(ahead[-1], 0.1 + 1e-3)
        self.assertGreater(ahead[len(ahead) // 2], 0.0)

    def test_1_kinect_bag_gives_landmarks_and_map_to_odom(self):
        self.feeder.feed(self.bag)
        self.assertEqual(len(self.poses), 3)
        self.assertTrue(wait_for(lambda: self.markers, 10))
        spheres = [m for m in self.markers[-1].markers if m.type == Marker.SPHERE]
        self.assertGreater(len(spheres), 0, "no landmark ellipsoid published")
        self.assertGreater(len(self.map_odom), 0, "no map -> odom transform on /tf")

    def test_2_node_map_equals_process_bag_map(self):
        assert_maps_as_process_bag(self, saved_node_map("slam_node", "rostest_node_map.db"),
                                   self.bag)

    def test_3_malformed_clouds_are_refused_and_the_node_keeps_running(self):
        with rosbag.Bag(self.bag) as bag:
            good = next(m for t, m, _ in bag.read_messages(topics=[CLOUD_TOPIC]))
        short = PointCloud2(header=good.header, height=good.height, width=good.width,
                            fields=good.fields, point_step=good.point_step,
                            row_step=good.row_step, data=good.data[:-7])
        no_xyz = PointCloud2(header=good.header, height=1, width=1,
                             fields=[PointField("rgb", 0, PointField.FLOAT32, 1)],
                             point_step=4, row_step=4, data=bytes(4))
        count = len(self.poses)
        for msg in (short, no_xyz):
            self.feeder.cloud_pub.publish(msg)
            rospy.sleep(1.0)
        self.assertEqual(len(self.poses), count, "a malformed cloud produced a pose")
        self.assertTrue(subprocess.run(["rosnode", "ping", "-c", "1", "/slam_node"],
                                       capture_output=True).returncode == 0)

    def test_4_bad_parameters_and_maps_stop_the_node_with_their_name(self):
        bad_param = run("slam_node", "__name:=bad_param", "_features/leaf:=-1.0", timeout=60)
        self.assertEqual(bad_param.returncode, 1)
        self.assertIn("features/leaf", bad_param.stdout + bad_param.stderr)
        unknown = run("slam_node", "__name:=unknown_param", "_sampler/alhpa:=2.0", timeout=60)
        self.assertEqual(unknown.returncode, 1)
        self.assertIn("sampler/alhpa: unknown parameter", unknown.stdout + unknown.stderr)
        renamed = run("slam_node", "__name:=renamed_param", "_sampler/L:=8", timeout=60)
        self.assertEqual(renamed.returncode, 1)
        self.assertIn("sampler/L: renamed to sampler/particles", renamed.stdout + renamed.stderr)
        garbage = os.path.join(self.tmp, "garbage.db")
        with open(garbage, "w") as f:
            f.write("this is not a map\n" * 100)
        bad_map = run("slam_node", "__name:=bad_map", "_ros/map_path:=" + garbage, timeout=60)
        self.assertEqual(bad_map.returncode, 1)
        self.assertIn(garbage, bad_map.stdout + bad_map.stderr)

    def test_5_process_bag_names_the_topics_of_a_bag_without_the_cloud(self):
        result = run("process_bag", "--bag", self.bag, "--cloud-topic", "/no/such/topic")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("/no/such/topic", result.stderr)
        self.assertIn(CLOUD_TOPIC + " (sensor_msgs/PointCloud2)", result.stderr)

    def test_6_make_bag_mounts_the_optical_frame_on_a_z_up_base(self):
        with rosbag.Bag(self.bag) as bag:
            mounting = next(m for _, m, _ in bag.read_messages(topics=["/tf_static"])).transforms[0]
        self.assertEqual((mounting.header.frame_id, mounting.child_frame_id),
                         ("base_link", "camera_rgb_optical_frame"))
        q = mounting.transform.rotation

        def rotate(v):
            """v rotated by the unit quaternion q (v' = q v q*)."""
            x, y, z, w = q.x, q.y, q.z, q.w
            m = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
            return [sum(m[r][c] * v[c] for c in range(3)) for r in range(3)]

        # REP 103 base (x forward, z up) and optical frame (z forward, x right, y down).
        for optical, base in (((0, 0, 1), (1, 0, 0)), ((1, 0, 0), (0, -1, 0)),
                              ((0, 1, 0), (0, 0, -1))):
            for got, want in zip(rotate(optical), base):
                self.assertAlmostEqual(got, want, places=6)

    def test_7_tools_name_the_option_and_type_of_a_bad_number(self):
        rate = run("make_bag", "--pcd-dir", self.tmp, "--out", "x.bag", "--rate=fast")
        self.assertEqual(rate.returncode, 1)
        self.assertIn("--rate: expected a number, got 'fast'", rate.stderr)
        seed = run("simulate_bag", "--out", os.path.join(self.tmp, "s.bag"), "--seed=-3")
        self.assertEqual(seed.returncode, 1)
        self.assertIn("--seed: expected a non-negative integer, got '-3'", seed.stderr)
        frames = run("simulate_sequence", "--out", self.tmp, "--frames", "2.5")
        self.assertEqual(frames.returncode, 1)
        self.assertIn("--frames: expected an integer, got '2.5'", frames.stderr)
        # --name=value reads as --name value.
        result = run("process_bag", "--bag=" + self.bag, "--input=cloud")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(json.loads(result.stdout.splitlines()[-1])["frames"], 3)


if __name__ == "__main__":
    rostest.rosrun(PKG, "node_integration", SlamNodeTest)
