#!/usr/bin/python3
"""The slam_node never dies of its input and never loses the session's map (rostest; each test
starts its own node with rosrun and reads what it printed): SIGTERM saves the map, the worker
autosaves it, temporaries of a killed save are removed at start, ~reset followed by a shutdown
keeps the earlier session's file, a missing transform is warned with tf's reason, a silent topic
is named, the start names the topics, frames and map, and tf_timeout 1e10 is refused."""
import copy
import json
import os
import signal
import subprocess
import unittest

import rosbag
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import PointCloud2
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage

from rostest_helpers import CLOUD_TOPIC, PKG, kinect_bag, run, wait_for


class Node:
    """A slam_node of its own name and cloud topic, its output collected in a file."""

    def __init__(self, tmp, name, *params):
        self.name = name
        self.topic = "/%s/points" % name
        self.log_path = os.path.join(tmp, name + ".log")
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
        with open(self.log_path, "w") as log:
            self.process = subprocess.Popen(
                ["rosrun", PKG, "slam_node", "__name:=" + name, "_ros/cloud_topic:=" + self.topic,
                 "_ros/tf_timeout:=2.0"] + list(params),
                stdout=log, stderr=subprocess.STDOUT, env=env)
        self.poses = []
        rospy.Subscriber("/%s/pose" % name, PoseWithCovarianceStamped, self.poses.append)
        self.cloud_pub = rospy.Publisher(self.topic, PointCloud2, queue_size=10)

    def log(self):
        with open(self.log_path) as f:
            return f.read()

    def wait_ready(self):
        rospy.wait_for_service("/%s/reset" % self.name, timeout=60)
        assert wait_for(lambda: self.cloud_pub.get_num_connections() > 0, 30), self.log()

    def call(self, service):
        return rospy.ServiceProxy("/%s/%s" % (self.name, service), Trigger)()

    def stop(self, sig):
        self.process.send_signal(sig)
        self.process.wait(timeout=60)
        return self.process.returncode


class RobustnessTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("robustness_test")
        cls.tmp, cls.bag = kinect_bag("signature_slam_robust_")
        with rosbag.Bag(cls.bag) as bag:
            cls.messages = list(bag.read_messages())
        cls.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        cls.static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=10, latch=True)
        rospy.sleep(1.0)

    def feed(self, node, frames, first=0):
        """The bag's clouds first .. first + frames - 1 (with the transforms) to `node`, one at a
        time."""
        index, sent = -1, 0
        for topic, msg, _ in self.messages:
            if topic == "/tf_static":
                self.static_pub.publish(msg)
            elif topic == "/tf":
                self.tf_pub.publish(msg)
            elif topic == CLOUD_TOPIC:
                index += 1
                if index < first or sent >= frames:
                    continue
                count = len(node.poses)
                rospy.sleep(0.3)
                node.cloud_pub.publish(msg)
                self.assertTrue(wait_for(lambda: len(node.poses) > count, 120), node.log())
                sent += 1

    def landmarks(self, path):
        out = run("map_tool", "info", path)
        self.assertEqual(out.returncode, 0, out.stderr)
        return json.loads(out.stdout.splitlines()[-1])["landmarks"]

    def test_sigterm_saves_the_map(self):
        path = os.path.join(self.tmp, "sigterm.db")
        node = Node(self.tmp, "sigterm", "_ros/map_path:=" + path, "_ros/autosave_period:=0")
        node.wait_ready()
        self.feed(node, 2)
        self.assertFalse(os.path.exists(path))
        self.assertEqual(node.stop(signal.SIGTERM), 0, node.log())
        self.assertGreater(self.landmarks(path), 0)
        self.assertIn("landmarks saved to " + path, node.log())

    def test_the_worker_autosaves_and_a_killed_save_leaves_nothing_behind(self):
        path = os.path.join(self.tmp, "autosave.db")
        # A save killed half-way leaves <file>.tmp.<pid>.<n>; pid 2^22 + 1 is above pid_max.
        stale = path + ".tmp.4194305.0"
        with open(stale, "w") as f:
            f.write("half a map")
        node = Node(self.tmp, "autosave", "_ros/map_path:=" + path, "_ros/autosave_period:=1.0")
        node.wait_ready()
        self.assertFalse(os.path.exists(stale), node.log())
        self.assertIn("removed " + stale, node.log())
        self.feed(node, 1)
        rospy.sleep(1.5)
        self.feed(node, 1, first=1)  # a frame after the period has passed saves
        self.assertTrue(wait_for(lambda: os.path.exists(path), 10), node.log())
        self.assertIn("autosave: ", node.log())
        self.assertGreater(self.landmarks(path), 0)
        # A SIGKILL now (no exit save) still leaves the autosaved map.
        node.stop(signal.SIGKILL)
        self.assertGreater(self.landmarks(path), 0)

    def test_reset_then_shutdown_keeps_the_earlier_sessions_map(self):
        path = os.path.join(self.tmp, "earlier.db")
        first = Node(self.tmp, "first", "_ros/map_path:=" + path)
        first.wait_ready()
        self.feed(first, 3)
        self.assertEqual(first.stop(signal.SIGINT), 0, first.log())
        before = self.landmarks(path)
        with open(path, "rb") as f:
            saved = f.read()
        second = Node(self.tmp, "second", "_ros/map_path:=" + path)
        second.wait_ready()
        self.assertIn("loaded %d landmarks from %s" % (before, path), second.log())
        self.assertTrue(second.call("reset").success)
        self.feed(second, 1)
        self.assertEqual(second.stop(signal.SIGINT), 0, second.log())
        with open(path, "rb") as f:
            self.assertEqual(f.read(), saved, "the earlier session's map was replaced")
        self.assertIn(path + " kept as it was", second.log())
        # With ~ros/save_after_reset the user asks for the new session to replace it.
        third = Node(self.tmp, "third", "_ros/map_path:=" + path, "_ros/save_after_reset:=true")
        third.wait_ready()
        self.assertTrue(third.call("reset").success)
        self.feed(third, 1)
        self.assertEqual(third.stop(signal.SIGINT), 0, third.log())
        self.assertNotEqual(open(path, "rb").read(), saved)

    def test_start_names_topics_frames_map_and_warns_of_silence(self):
        path = os.path.join(self.tmp, "quiet.db")
        node = Node(self.tmp, "quiet", "_ros/map_path:=" + path, "_ros/input_timeout:=2.0")
        node.wait_ready()
        log = node.log()
        self.assertIn("/quiet/points", log)
        self.assertIn("map -> odom -> base_link", log)
        self.assertIn(path, log)
        self.assertTrue(wait_for(lambda: "nothing received on /quiet/points" in node.log(), 10),
                        node.log())
        node.stop(signal.SIGINT)

    def test_a_missing_transform_is_warned_with_tf_reason(self):
        node = Node(self.tmp, "notf")
        node.wait_ready()
        cloud = copy.deepcopy(next(m for t, m, _ in self.messages if t == CLOUD_TOPIC))
        cloud.header.frame_id = "no_such_frame"
        node.cloud_pub.publish(cloud)
        self.assertTrue(wait_for(lambda: "skipped: no transform" in node.log(), 15), node.log())
        self.assertIn("no_such_frame", node.log())
        self.assertEqual(node.stop(signal.SIGINT), 0)
        self.assertIn("1 skipped (1 transform failures", node.log())

    def test_a_tf_timeout_beyond_the_tf_buffer_is_refused(self):
        out = run("slam_node", "__name:=long_wait", "_ros/tf_timeout:=1e10", timeout=60)
        self.assertEqual(out.returncode, 1)
        self.assertIn("ros/tf_timeout: must be in [0, 10] s", out.stdout + out.stderr)


if __name__ == "__main__":
    rostest.rosrun(PKG, "robustness_integration", RobustnessTest)
