// The slam_node (and the SlamNodelet, which holds one): subscribes to the Kinect's cloud, or to
// depth + colour + camera_info paired by stamp (RgbdSync, through image_transport), hands each
// frame to a worker thread that runs the pipeline, and publishes landmarks, clusters, pose and
// path. A frame that arrives while the worker is busy replaces the waiting one (counted as
// dropped), so a slow frame never blocks the callbacks. map -> odom is broadcast from a timer
// (identity until the first estimate), /diagnostics from another, each on its own thread.
// Nothing the input does ends the node: every callback and the worker catch every exception,
// count it and warn (throttled) with the reason.
//
// Where things go: inputs in subscribe(), services in advertise(), the mode in state().
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/spinner.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ros/map_keeper.hpp"
#include "ros/node_status.hpp"
#include "signature_slam/ros/rgbd_sync.hpp"
#include "signature_slam/ros/ros_config.hpp"
#include "signature_slam/ros/run_node.hpp"
#include "signature_slam/ros/slam_driver.hpp"

namespace signature_slam::ros_glue {

/// Reads the "ros" section from the private parameters of `pnh` after refusing unknown sections
/// (the ROS conventions `~image_transport` and `~diagnostic_period` are known).
RosConfig load_node_config(const ros::NodeHandle& pnh);

class SlamNode {
 public:
  /// Throws ConfigError for a bad parameter and MapFileError for an unreadable map_path.
  SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Stops the worker and saves the map (MapKeeper's rules); prints the run's summary.
  ~SlamNode();
  SlamNode(const SlamNode&) = delete;
  SlamNode& operator=(const SlamNode&) = delete;

 private:
  struct Pending {
    RawCloud cloud;
    std::size_t bytes = 0;
  };

  void subscribe();
  void advertise();
  void start_timers();
  void log_start(const std::string& map_log) const;
  std::vector<std::string> input_topics() const;

  template <class Body>
  void guarded(const std::string& what, Body&& body);
  void on_cloud(const sensor_msgs::PointCloud2ConstPtr& msg);
  void on_images(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::ImageConstPtr& colour,
                 const sensor_msgs::CameraInfoConstPtr& info);
  void offer(Pending frame);

  void work();
  void process(const Pending& frame);
  bool wait_for_transforms(const RawCloud& cloud);
  void publish(const FrameReport& report);
  void autosave();

  void broadcast_map_odom(const ros::TimerEvent&);
  void watch(const ros::WallTimerEvent&);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  std::string state() const;

  bool save_map(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);

  ros::NodeHandle nh_, pnh_;
  RosConfig ros_config_;
  Validated<PipelineConfig> pipeline_config_;
  NodeStatus status_;
  MapKeeper keeper_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  tf2_ros::TransformBroadcaster broadcaster_;

  std::mutex driver_mutex_;  // the worker's frames and the services
  std::unique_ptr<SlamDriver> driver_;
  nav_msgs::Path path_;

  std::mutex estimate_mutex_;  // the worker's estimate and the tf timer
  Eigen::Isometry3d T_map_odom_ = Eigen::Isometry3d::Identity();

  ros::Publisher landmarks_pub_, clusters_pub_, pose_pub_, path_pub_;
  ros::Subscriber cloud_sub_, info_sub_;
  image_transport::ImageTransport images_;
  image_transport::Subscriber depth_sub_, colour_sub_;
  std::unique_ptr<RgbdSync> sync_;
  std::mutex sync_mutex_;  // the image callbacks may run on several threads (nodelet)
  ros::ServiceServer save_srv_, reset_srv_;

  ros::CallbackQueue timer_queue_;  // the timers run apart from the message callbacks
  ros::AsyncSpinner timer_spinner_;
  ros::Timer tf_timer_;
  ros::WallTimer watch_timer_;
  diagnostic_updater::Updater diagnostics_;

  std::mutex slot_mutex_;
  std::condition_variable slot_cv_;
  std::optional<Pending> slot_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace signature_slam::ros_glue
