// slam_node: the pipeline on a live or played-back Kinect (see README "Running the node").
#include "signature_slam/ros/slam_node.hpp"

#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "slam_node");
  return signature_slam::ros_glue::run_slam_node();
}
