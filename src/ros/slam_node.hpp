// The slam_node: subscribes to the Kinect's cloud (or depth + colour images), hands each frame to
// a worker thread that runs the pipeline, and publishes landmarks, clusters, pose, path and the
// map -> odom transform. A frame that arrives while the worker is busy replaces the waiting one
// (the replaced frame is counted as dropped), so a slow frame never blocks the callbacks.
#pragma once

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "signature_slam/ros/ros_config.hpp"
#include "signature_slam/ros/run_node.hpp"
#include "signature_slam/ros/slam_driver.hpp"

namespace signature_slam::ros_glue {

/// Reads the "ros" section from the private parameters of `pnh` after refusing unknown sections.
RosConfig load_node_config(const ros::NodeHandle& pnh);

class SlamNode {
 public:
  /// Throws ConfigError for a bad parameter and MapFileError for an unreadable map_path.
  SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~SlamNode();
  SlamNode(const SlamNode&) = delete;
  SlamNode& operator=(const SlamNode&) = delete;

 private:
  struct Pending {
    RawCloud cloud;
    std::size_t bytes = 0;
  };

  void subscribe();
  void on_cloud(const sensor_msgs::PointCloud2ConstPtr& msg);
  void on_depth(const sensor_msgs::ImageConstPtr& msg);
  void offer(Pending frame);
  void work();
  bool wait_for_transforms(const RawCloud& cloud);
  void publish(const FrameReport& report);
  bool save_map(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);

  ros::NodeHandle nh_, pnh_;
  RosConfig ros_config_;
  Validated<PipelineConfig> pipeline_config_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::mutex driver_mutex_;  // the worker's frames and the services
  SlamDriver driver_;
  ros::Publisher landmarks_pub_, clusters_pub_, pose_pub_, path_pub_;
  ros::Subscriber cloud_sub_, depth_sub_, colour_sub_, info_sub_;
  ros::ServiceServer save_srv_, reset_srv_;
  nav_msgs::Path path_;
  sensor_msgs::ImageConstPtr colour_;     // latest colour image (images input)
  sensor_msgs::CameraInfoConstPtr info_;  // latest camera_info (images input)

  std::mutex slot_mutex_;
  std::condition_variable slot_cv_;
  std::optional<Pending> slot_;
  bool stopping_ = false;
  std::size_t received_ = 0;
  std::size_t dropped_ = 0;
  std::thread worker_;
};

}  // namespace signature_slam::ros_glue
