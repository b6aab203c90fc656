// slam_node: the pipeline on a live or played-back Kinect (see README "Running the node").
#include <ros/ros.h>

#include "signature_slam/ros/run_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "slam_node");
  return signature_slam::ros_glue::run_slam_node();
}
