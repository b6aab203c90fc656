#!/usr/bin/python3
"""Integration test of signature_slam/SlamNodelet (rostest): loaded into a nodelet manager, it
publishes from the manager's process and gives, over a bag of the real kinect_sequence frames,
the map that process_bag gives."""
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped

from rostest_helpers import (PKG, BagFeeder, assert_maps_as_process_bag, kinect_bag, reset_node,
                             saved_node_map)


class SlamNodeletTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("nodelet_test")
        cls.tmp, cls.bag = kinect_bag("signature_slam_nodelet_")
        cls.poses = []
        rospy.Subscriber("/slam_node/pose", PoseWithCovarianceStamped, cls.poses.append)
        cls.feeder = BagFeeder(cls.poses)
        reset_node()

    def test_nodelet_runs_in_the_manager_and_maps_as_process_bag(self):
        self.assertEqual(self.feeder.feed(self.bag), 3)
        publishers = dict(rosgraph.Master("/nodelet_test").getSystemState()[0])
        self.assertEqual(publishers["/slam_node/pose"], ["/manager"])
        assert_maps_as_process_bag(self, saved_node_map("slam_node", "rostest_nodelet_map.db"),
                                   self.bag)


if __name__ == "__main__":
    rostest.rosrun(PKG, "nodelet_integration", SlamNodeletTest)
