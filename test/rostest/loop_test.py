#!/usr/bin/python3
"""Integration test of slam_node (rostest) on a simulated room whose loop is driven twice
(simulate_bag, seed 11, 320x240, 100 frames a lap): the landmark count stays bounded, the second
pass adding at most 10 % new landmarks to those of the first."""
import json
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped

from rostest_helpers import PKG, BagFeeder, reset_node, run, saved_node_map, simulated_bag

FRAMES_PER_LAP = 100
SIMULATOR = """simulator:
  layout: one_room
  laps: 2
  frames_per_lap: %d
  width: 320
  height: 240
""" % FRAMES_PER_LAP


class LoopTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("loop_test")
        cls.tmp, cls.bag = simulated_bag("signature_slam_loop_", SIMULATOR, "--seed", "11")
        cls.poses = []
        rospy.Subscriber("/slam_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        cls.feeder = BagFeeder(cls.poses)
        reset_node()

    def landmarks(self):
        """The node's map, saved through ~save_map and read back with map_tool."""
        out = run("map_tool", "export", saved_node_map("slam_node", "rostest_loop_map.db"),
                  "--format", "json")
        self.assertEqual(out.returncode, 0, out.stderr)
        return len(json.loads(out.stdout)["landmarks"])

    def test_second_pass_adds_at_most_ten_percent(self):
        after_lap = []

        def at_lap_end(index):
            if (index + 1) % FRAMES_PER_LAP == 0:
                after_lap.append(self.landmarks())

        self.assertEqual(self.feeder.feed(self.bag, at_lap_end), 2 * FRAMES_PER_LAP)
        first, second = after_lap
        print("landmarks after each lap: %d, %d" % (first, second))
        self.assertGreaterEqual(first, 5, "the first lap mapped almost nothing")
        self.assertLessEqual(second - first, 0.1 * first,
                             "the second pass added %d landmarks to %d" % (second - first, first))


if __name__ == "__main__":
    rostest.rosrun(PKG, "loop_integration", LoopTest)
