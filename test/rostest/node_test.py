#!/usr/bin/python3
"""Integration tests of slam_node (rostest): the node over a bag built from the real
kinect_sequence frames publishes landmarks and map -> odom, gives the same map as process_bag,
survives malformed clouds, and refuses bad parameters and unreadable maps with a message."""
import json
import os
import subprocess
import tempfile
import unittest

import rosbag
import rospy
import rostest
from sensor_msgs.msg import PointCloud2, PointField
from std_srvs.srv import Trigger
from geometry_msgs.msg import PoseWithCovarianceStamped
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from rostest_helpers import CLOUD_TOPIC, PKG, BagFeeder, run, wait_for


def data_dir():
    """SIGNATURE_SLAM_DATA, else ../shared/data beside the repository (the test/ folder is a
    link into it)."""
    if os.environ.get("SIGNATURE_SLAM_DATA"):
        return os.environ["SIGNATURE_SLAM_DATA"]
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
    return os.path.join(os.path.dirname(repo), "shared", "data")


class SlamNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("node_test")
        cls.tmp = tempfile.mkdtemp(prefix="signature_slam_rostest_")
        cls.bag = os.path.join(cls.tmp, "kinect.bag")
        made = run("make_bag", "--pcd-dir", os.path.join(data_dir(), "kinect_sequence"),
                   "--prefix", "frame_", "--out", cls.bag)
        assert made.returncode == 0, made.stderr
        cls.poses, cls.markers, cls.map_odom = [], [], []
        rospy.Subscriber("/slam_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        rospy.Subscriber("/slam_node/landmarks", MarkerArray, cls.markers.append)
        rospy.Subscriber("/tf", TFMessage, lambda m: cls.map_odom.extend(
            t for t in m.transforms if t.header.frame_id == "map" and t.child_frame_id == "odom"))
        cls.feeder = BagFeeder(cls.poses)
        rospy.wait_for_service("/slam_node/reset", timeout=60)
        # A map left by an earlier run was loaded at start: start from an empty one.
        assert rospy.ServiceProxy("/slam_node/reset", Trigger)().success
        rospy.sleep(1.0)

    def test_1_kinect_bag_gives_landmarks_and_map_to_odom(self):
        self.feeder.feed(self.bag)
        self.assertEqual(len(self.poses), 3)
        self.assertTrue(wait_for(lambda: self.markers, 10))
        spheres = [m for m in self.markers[-1].markers if m.type == Marker.SPHERE]
        self.assertGreater(len(spheres), 0, "no landmark ellipsoid published")
        self.assertGreater(len(self.map_odom), 0, "no map -> odom transform on /tf")

    def test_2_node_map_equals_process_bag_map(self):
        saved = rospy.ServiceProxy("/slam_node/save_map", Trigger)()
        self.assertTrue(saved.success, saved.message)
        node_map = os.path.join(os.environ.get("ROS_HOME", "/tmp"), "rostest_node_map.db")
        bag_map = os.path.join(self.tmp, "process_bag.db")
        result = run("process_bag", "--bag", self.bag, "--map", bag_map)
        self.assertEqual(result.returncode, 0, result.stderr)
        exported = []
        for path in (node_map, bag_map):
            out = run("map_tool", "export", path, "--format", "json")
            self.assertEqual(out.returncode, 0, out.stderr)
            exported.append(json.loads(out.stdout))
        self.assertGreater(len(exported[0]["landmarks"]), 0)
        self.assertEqual(exported[0]["landmarks"], exported[1]["landmarks"])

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


if __name__ == "__main__":
    rostest.rosrun(PKG, "node_integration", SlamNodeTest)
