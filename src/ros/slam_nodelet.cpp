// signature_slam/SlamNodelet: the slam_node's SlamNode loaded into a nodelet manager, so that a
// camera driver's clouds in the same manager reach it without serialisation. Everything but the
// construction is the node's code.
#include <nodelet/nodelet.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "ros/slam_node.hpp"

namespace signature_slam::ros_glue {

class SlamNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    // A bad parameter or an unreadable map is reported and the nodelet stays idle; the
    // manager and the other nodelets in it keep running.
    try {
      node_ = std::make_unique<SlamNode>(getMTNodeHandle(), getMTPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_ERROR("slam_nodelet: error: %s", e.what());
    }
  }

  std::unique_ptr<SlamNode> node_;
};

}  // namespace signature_slam::ros_glue

PLUGINLIB_EXPORT_CLASS(signature_slam::ros_glue::SlamNodelet, nodelet::Nodelet)
