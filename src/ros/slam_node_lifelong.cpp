// The slam_node's lifelong-use interface: /initialpose (geometry_msgs/PoseWithCovarianceStamped,
// as amcl and rviz's "2D Pose Estimate" publish it), the services ~set_mode_localization and
// ~set_mode_mapping, and what the node says while it searches for itself in a stored map.
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "ros/slam_node.hpp"

namespace signature_slam::ros_glue {

// A pose in another frame than the map is moved through tf (refused with a warning without a
// transform); its covariance turns with the frame.
void SlamNode::on_initial_pose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
  Eigen::Isometry3d T_frame_base;
  tf2::fromMsg(msg->pose.pose, T_frame_base);
  Eigen::Matrix<double, 6, 6> covariance =
      Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(msg->pose.covariance.data());
  const std::string& frame = msg->header.frame_id;
  Eigen::Isometry3d T_map_frame = Eigen::Isometry3d::Identity();
  if (!frame.empty() && frame != ros_config_.map_frame) {
    try {
      T_map_frame = tf2::transformToEigen(tf_.lookupTransform(
          ros_config_.map_frame, frame, msg->header.stamp, ros::Duration(ros_config_.tf_timeout)));
    } catch (const tf2::TransformException& e) {
      ROS_WARN("slam_node: /initialpose in frame '%s' ignored: no transform to %s: %s",
               frame.c_str(), ros_config_.map_frame.c_str(), e.what());
      return;
    }
    Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
    R.topLeftCorner<3, 3>() = R.bottomRightCorner<3, 3>() = T_map_frame.linear();
    covariance = R * covariance * R.transpose();
  }
  const Eigen::Isometry3d T_map_base = T_map_frame * T_frame_base;
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  try {
    driver_->set_pose(T_map_base, covariance);
  } catch (const std::invalid_argument& e) {
    ROS_WARN("slam_node: /initialpose ignored: %s", e.what());
    return;
  }
  ROS_INFO("slam_node: pose set from /initialpose: x %.2f y %.2f (m) in %s",
           T_map_base.translation().x(), T_map_base.translation().y(),
           ros_config_.map_frame.c_str());
  if (driver_->pipeline() != nullptr) {
    const std::lock_guard<std::mutex> estimate(estimate_mutex_);
    T_map_odom_ = driver_->pipeline()->T_map_odom();
    map_odom_known_ = true;
    tracking_ = "tracking";
  }
}

bool SlamNode::set_mode(MapMode mode, std_srvs::Trigger::Response& res) {
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  if (mode == MapMode::kLocalization) {
    const Pipeline* pipeline = driver_->pipeline();
    ROS_INFO("slam_node: before localisation mode: %s",
             keeper_.enter_read_only(pipeline ? &pipeline->map() : nullptr).c_str());
  } else {
    keeper_.set_read_only(false);
  }
  driver_->set_mode(mode);
  {
    const std::lock_guard<std::mutex> estimate(estimate_mutex_);
    mode_ = mode;
  }
  res.success = true;
  res.message = mode == MapMode::kLocalization
                    ? "localization mode: landmarks are matched, the map is neither changed nor "
                      "written"
                    : "mapping mode";
  ROS_INFO("slam_node: %s", res.message.c_str());
  return true;
}

// The estimate the tf timer broadcasts and the diagnostics report: after a frame (`report`), or
// cleared by ~reset (nullptr: a new map, at its origin).
void SlamNode::update_estimate(const FrameReport* report) {
  const std::lock_guard<std::mutex> estimate(estimate_mutex_);
  if (report == nullptr) {
    T_map_odom_ = Eigen::Isometry3d::Identity();
    map_odom_known_ = true;
    tracking_ = "tracking";
    search_.clear();
    return;
  }
  if (report->searched) search_ = report->relocalization.message;
  tracking_ = report->localized ? "tracking" : "relocalizing";
  // While relocalising, the last map -> odom known is kept (or none is published).
  if (!report->localized) return;
  T_map_odom_ = driver_->pipeline()->T_map_odom();
  map_odom_known_ = true;
}

// Says what the search found (or why nothing yet) and when the robot was found or lost.
void SlamNode::report_tracking(const FrameReport& report) {
  if (report.lost) ROS_WARN("slam_node: tracking lost: searching the map again");
  if (!report.searched) return;
  if (report.relocalization.found) {
    ROS_INFO("slam_node: relocalised at x %.2f y %.2f (m): %s", report.T_map_base.translation().x(),
             report.T_map_base.translation().y(), report.relocalization.message.c_str());
  } else {
    ROS_INFO_THROTTLE(2.0, "slam_node: relocalising: %s", report.relocalization.message.c_str());
  }
}

}  // namespace signature_slam::ros_glue
