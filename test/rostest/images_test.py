#!/usr/bin/python3
"""Integration tests of slam_node on images (rostest): depth + colour + camera_info of a simulated
bag, paired by stamp, give the map that process_bag gives on the same bag; /diagnostics reports
the frames, and warns, naming the topics, when no input arrives; an image stamped decades away
from the others does not end the node."""
import subprocess
import unittest

import rosbag
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped

from rostest_helpers import (DEPTH_TOPIC, INFO_TOPIC, PKG, BagFeeder,
                             assert_maps_as_process_bag, reset_node, saved_node_map,
                             simulated_bag, wait_for)

SIMULATOR = """simulator:
  layout: one_room
  laps: 1
  frames_per_lap: 60
  width: 320
  height: 240
"""
FRAMES = 20


class ImagesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("images_test")
        cls.tmp, cls.bag = simulated_bag("signature_slam_images_", SIMULATOR, "--seed", "5",
                                         "--frames", str(FRAMES), "--images")
        cls.poses, cls.statuses = [], []
        rospy.Subscriber("/slam_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: cls.statuses.extend(
            s for s in m.status if "slam_node" in s.name))
        cls.feeder = BagFeeder(cls.poses, frame_topic=INFO_TOPIC)
        reset_node()

    def latest_status(self):
        self.assertTrue(wait_for(lambda: self.statuses, 10), "nothing on /diagnostics")
        status = self.statuses[-1]
        return status, {v.key: v.value for v in status.values}

    def test_1_image_bag_gives_the_map_of_process_bag(self):
        self.assertEqual(self.feeder.feed(self.bag), FRAMES)
        summary = assert_maps_as_process_bag(
            self, saved_node_map("slam_node", "rostest_images_map.db"), self.bag,
            "--input", "images")
        self.assertEqual(summary["frames"], FRAMES)
        self.assertEqual(len(self.poses), FRAMES)

    def test_2_diagnostics_report_the_frames(self):
        rospy.sleep(1.5)
        status, values = self.latest_status()
        self.assertEqual(int(values["frames processed"]), len(self.poses))
        self.assertEqual(values["state"], "mapping, tracking")
        self.assertIn("median ms total", values)
        self.assertGreater(int(values["landmarks"]), 0)
        self.assertIn(DEPTH_TOPIC, values["input"])

    def test_3_an_image_stamped_decades_away_does_not_end_the_node(self):
        with rosbag.Bag(self.bag) as bag:
            first = {}
            for topic, msg, _ in bag.read_messages():
                first.setdefault(topic, msg)
        colour = first["/camera/rgb/image_rect_color"]
        colour.header.stamp = rospy.Time(4000000000)  # year 2096, 127 years after the others
        self.feeder.publishers["/camera/rgb/image_rect_color"].publish(colour)
        rospy.sleep(0.5)
        for topic in (DEPTH_TOPIC, INFO_TOPIC):  # a frame to pair with it
            self.feeder.publishers[topic].publish(first[topic])
        rospy.sleep(1.0)
        self.assertEqual(subprocess.run(["rosnode", "ping", "-c", "1", "/slam_node"],
                                        capture_output=True).returncode, 0)

    def test_4_no_input_is_a_warning_naming_the_topics(self):
        # ~ros/input_timeout is 5 s; each topic is named once it has been silent that long.
        def warned():
            status = self.statuses[-1] if self.statuses else None
            return (status is not None and status.level == DiagnosticStatus.WARN and
                    all(topic in status.message for topic in (DEPTH_TOPIC, INFO_TOPIC)))

        self.assertTrue(wait_for(warned, 15), "no warning naming the silent topics: %s"
                        % (self.statuses[-1].message if self.statuses else "no status"))


if __name__ == "__main__":
    rostest.rosrun(PKG, "images_integration", ImagesTest)
