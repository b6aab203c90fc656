#include "ros/slam_node.hpp"

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>
#include <filesystem>

#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/markers.hpp"
#include "signature_slam/ros/ros_params.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

MapStore initial_map(const RosConfig& config) {
  if (config.map_path.empty() || !std::filesystem::exists(config.map_path)) return MapStore();
  MapStore map = MapStore::load(config.map_path);
  ROS_INFO("loaded %zu landmarks from %s", map.size(), config.map_path.c_str());
  return map;
}

}  // namespace

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      ros_config_(load_node_config(pnh)),
      pipeline_config_(load_pipeline_config(RosParamSource(pnh))),
      listener_(tf_),
      driver_(pipeline_config_,
              {ros_config_.map_frame, ros_config_.odom_frame, ros_config_.base_frame},
              initial_map(ros_config_)) {
  landmarks_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("landmarks", 1, true);
  clusters_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("clusters", 1);
  pose_pub_ = pnh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 10);
  path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
  save_srv_ = pnh_.advertiseService("save_map", &SlamNode::save_map, this);
  reset_srv_ = pnh_.advertiseService("reset", &SlamNode::reset, this);
  path_.header.frame_id = ros_config_.map_frame;
  worker_ = std::thread(&SlamNode::work, this);
  subscribe();
}

SlamNode::~SlamNode() {
  {
    const std::lock_guard<std::mutex> lock(slot_mutex_);
    stopping_ = true;
  }
  slot_cv_.notify_all();
  worker_.join();
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  if (!ros_config_.map_path.empty() && driver_.pipeline() != nullptr) {
    try {
      driver_.pipeline()->map().save(ros_config_.map_path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slam_node: error: the map was not saved: %s\n", e.what());
    }
  }
  // Printed directly: after a SIGINT rosconsole may already be shut down.
  std::printf(
      "slam_node: %zu frames received, %zu processed, %zu dropped, %zu skipped; %zu landmarks\n",
      received_, driver_.statistics().frames().size(), dropped_, driver_.skipped(),
      driver_.pipeline() ? driver_.pipeline()->map().size() : 0);
  std::fflush(stdout);
}

void SlamNode::subscribe() {
  if (ros_config_.input == "cloud") {
    cloud_sub_ = nh_.subscribe(ros_config_.cloud_topic, 2, &SlamNode::on_cloud, this);
    return;
  }
  depth_sub_ = nh_.subscribe(ros_config_.depth_topic, 2, &SlamNode::on_depth, this);
  info_sub_ = nh_.subscribe<sensor_msgs::CameraInfo>(
      ros_config_.info_topic, 1, [this](const sensor_msgs::CameraInfoConstPtr& m) { info_ = m; });
  if (!ros_config_.colour_topic.empty()) {
    colour_sub_ = nh_.subscribe<sensor_msgs::Image>(
        ros_config_.colour_topic, 2, [this](const sensor_msgs::ImageConstPtr& m) { colour_ = m; });
  }
}

void SlamNode::on_cloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  try {
    offer({from_message(*msg), msg->data.size()});
  } catch (const std::invalid_argument& e) {
    ROS_WARN_THROTTLE(5.0, "slam_node: cloud on %s ignored: %s", ros_config_.cloud_topic.c_str(),
                      e.what());
  }
}

void SlamNode::on_depth(const sensor_msgs::ImageConstPtr& msg) {
  if (!info_) {
    ROS_WARN_THROTTLE(5.0, "slam_node: no camera_info on %s yet", ros_config_.info_topic.c_str());
    return;
  }
  // Registered images of one frame share a stamp; a colour image from another frame is not used.
  const bool paired =
      colour_ && std::abs((colour_->header.stamp - msg->header.stamp).toSec()) < 0.02;
  try {
    offer({from_images(*msg, paired ? colour_.get() : nullptr, *info_), msg->data.size()});
  } catch (const std::invalid_argument& e) {
    ROS_WARN_THROTTLE(5.0, "slam_node: depth image ignored: %s", e.what());
  }
}

void SlamNode::offer(Pending frame) {
  {
    const std::lock_guard<std::mutex> lock(slot_mutex_);
    ++received_;
    if (slot_) ++dropped_;
    slot_ = std::move(frame);
  }
  slot_cv_.notify_one();
}

void SlamNode::work() {
  for (;;) {
    Pending frame;
    {
      std::unique_lock<std::mutex> lock(slot_mutex_);
      slot_cv_.wait(lock, [this] { return stopping_ || slot_.has_value(); });
      if (stopping_) return;
      frame = std::move(*slot_);
      slot_.reset();
    }
    if (!wait_for_transforms(frame.cloud)) continue;
    const std::lock_guard<std::mutex> lock(driver_mutex_);
    std::string why;
    std::optional<FrameReport> report;
    try {
      report = driver_.process(frame.cloud, frame.bytes, tf_, why);
    } catch (const std::exception& e) {
      // E.g. a cloud without colour against a map with colour: the frame is skipped after
      // the motion prediction; the node keeps running.
      why = e.what();
    }
    if (!report) {
      ROS_WARN_THROTTLE(5.0, "slam_node: frame skipped: %s", why.c_str());
      continue;
    }
    publish(*report);
    const FrameStats& stats = driver_.statistics().frames().back();
    ROS_INFO_THROTTLE(2.0,
                      "slam_node: frame %zu: %zu points, %zu clusters, %zu new, %zu matched, %zu "
                      "absorbed; %zu landmarks, %zu dropped",
                      driver_.statistics().frames().size(), stats.output_points, stats.clusters,
                      stats.new_landmarks, stats.matched, stats.absorbed, stats.landmarks,
                      dropped_);
  }
}

bool SlamNode::wait_for_transforms(const RawCloud& cloud) {
  const ros::Time stamp = to_ros_time(cloud.stamp_ns);
  const ros::Duration timeout(ros_config_.tf_timeout);
  std::string why;
  const bool extrinsics =
      tf_.canTransform(ros_config_.base_frame, cloud.frame_id, stamp, timeout, &why);
  const bool odometry =
      !pipeline_config_->pipeline.use_odometry ||
      tf_.canTransform(ros_config_.odom_frame, ros_config_.base_frame, stamp, timeout, &why);
  return extrinsics && odometry;
}

void SlamNode::publish(const FrameReport& report) {
  const Pipeline& pipeline = *driver_.pipeline();
  const ros::Time stamp = to_ros_time(report.stamp_ns);
  geometry_msgs::TransformStamped map_odom = tf2::eigenToTransform(pipeline.T_map_odom());
  map_odom.header.stamp = stamp;
  map_odom.header.frame_id = ros_config_.map_frame;
  map_odom.child_frame_id = ros_config_.odom_frame;
  broadcaster_.sendTransform(map_odom);

  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header.stamp = stamp;
  pose.header.frame_id = ros_config_.map_frame;
  pose.pose.pose = tf2::toMsg(report.T_map_base);
  const Eigen::Matrix<double, 6, 6> covariance = pose_covariance_map_axes(pipeline.filter());
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(pose.pose.covariance.data()) =
      covariance;
  pose_pub_.publish(pose);

  geometry_msgs::PoseStamped step;
  step.header = pose.header;
  step.pose = pose.pose.pose;
  path_.header.stamp = stamp;
  path_.poses.push_back(step);
  if (path_.poses.size() > static_cast<std::size_t>(ros_config_.path_max_poses)) {
    path_.poses.erase(path_.poses.begin());
  }
  path_pub_.publish(path_);
  clusters_pub_.publish(cluster_points(report, ros_config_.map_frame, stamp));
  landmarks_pub_.publish(landmark_markers(pipeline.map().all(), ros_config_.map_frame, stamp));
}

bool SlamNode::save_map(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  if (ros_config_.map_path.empty()) {
    res.message = "parameter ~ros/map_path is not set";
  } else if (driver_.pipeline() == nullptr) {
    res.message = "no frame processed yet: nothing to save";
  } else {
    try {
      driver_.pipeline()->map().save(ros_config_.map_path);
      res.success = true;
      res.message = std::to_string(driver_.pipeline()->map().size()) + " landmarks saved to " +
                    ros_config_.map_path;
    } catch (const std::exception& e) {
      res.message = e.what();
    }
  }
  return true;
}

bool SlamNode::reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  driver_.reset();
  path_.poses.clear();
  path_pub_.publish(path_);
  landmarks_pub_.publish(landmark_markers({}, ros_config_.map_frame, ros::Time::now()));
  res.success = true;
  res.message = "map, filter and path cleared";
  return true;
}

int run_slam_node() {
  try {
    SlamNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    // Printed directly: rosconsole may not be set up when the constructor throws.
    std::fprintf(stderr, "slam_node: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace signature_slam::ros_glue
