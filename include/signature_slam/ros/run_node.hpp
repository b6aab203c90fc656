// The slam_node's entry point, for the node's main() (the node's class stays private).
#pragma once

namespace signature_slam::ros_glue {

/// Runs the node until shutdown (after ros::init); returns the process exit code (1 after a bad
/// parameter or an unreadable map, reported with its name).
int run_slam_node();

}  // namespace signature_slam::ros_glue
