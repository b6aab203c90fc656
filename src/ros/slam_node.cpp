#include "ros/slam_node.hpp"

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <csignal>
#include <cstdio>

#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/markers.hpp"
#include "signature_slam/ros/ros_params.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

constexpr double kWarnPeriodS = 5.0;  // s, throttle of the repeated warnings

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

}  // namespace

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      ros_config_(load_node_config(pnh)),
      pipeline_config_(load_pipeline_config(RosParamSource(pnh))),
      status_(input_topics(), static_cast<std::size_t>(ros_config_.diagnostics_window)),
      keeper_(ros_config_.map_path, ros_config_.autosave_period, ros_config_.save_after_reset),
      listener_(tf_),
      images_(nh),
      timer_spinner_(1, &timer_queue_),
      diagnostics_(nh, pnh, pnh.getNamespace()) {
  std::string map_log;
  MapStore initial = keeper_.load(map_log);
  // A stored map to search: no map -> odom until the robot is found in it.
  map_odom_known_ = initial.size() == 0 || pipeline_config_->pipeline.start == "origin";
  tracking_ = map_odom_known_ ? "tracking" : "relocalizing";
  mode_ = map_mode(ros_config_.mode, "ros/mode");
  keeper_.set_read_only(mode_ == MapMode::kLocalization);
  driver_ = std::make_unique<SlamDriver>(
      pipeline_config_,
      FrameNames{ros_config_.map_frame, ros_config_.odom_frame, ros_config_.base_frame},
      std::move(initial), mode_);
  path_.header.frame_id = ros_config_.map_frame;
  advertise();
  subscribe();
  start_timers();
  log_start(map_log);
  // Last: a constructor that throws (e.g. an image transport that is not installed) must not
  // leave a running thread behind. Input that arrives before it waits in the slot.
  worker_ = std::thread(&SlamNode::work, this);
}

SlamNode::~SlamNode() {
  cloud_sub_.shutdown();
  depth_sub_.shutdown();
  colour_sub_.shutdown();
  info_sub_.shutdown();
  {
    const std::lock_guard<std::mutex> lock(slot_mutex_);
    stopping_ = true;
  }
  slot_cv_.notify_all();
  worker_.join();
  timer_spinner_.stop();
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  const Pipeline* pipeline = driver_->pipeline();
  const NodeStatus::Snapshot s = status_.snapshot();
  // Printed directly: after a SIGINT rosconsole may already be shut down.
  std::printf("slam_node: %s\n",
              keeper_.save_at_exit(pipeline ? &pipeline->map() : nullptr).c_str());
  std::printf(
      "slam_node: %zu frames received, %zu processed, %zu dropped, %zu skipped (%zu transform "
      "failures, %zu errors); %zu landmarks\n",
      s.received, s.processed, s.dropped, s.skipped, s.tf_failures, s.errors,
      pipeline ? pipeline->map().size() : 0);
  std::fflush(stdout);
}

std::vector<std::string> SlamNode::input_topics() const {
  if (ros_config_.input == "cloud") return {nh_.resolveName(ros_config_.cloud_topic)};
  std::vector<std::string> topics{nh_.resolveName(ros_config_.depth_topic),
                                  nh_.resolveName(ros_config_.info_topic)};
  if (!ros_config_.colour_topic.empty())
    topics.push_back(nh_.resolveName(ros_config_.colour_topic));
  return topics;
}

void SlamNode::subscribe() {
  initial_pose_sub_ = nh_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "initialpose", 1, [this](const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
        guarded("/initialpose", [&] { on_initial_pose(msg); });
      });
  if (ros_config_.input == "cloud") {
    cloud_sub_ = nh_.subscribe(ros_config_.cloud_topic, 2, &SlamNode::on_cloud, this);
    return;
  }
  sync_ = std::make_unique<RgbdSync>(!ros_config_.colour_topic.empty(), ros_config_.sync_queue,
                                     ros_config_.sync_slop,
                                     [this](const auto& depth, const auto& colour,
                                            const auto& info) { on_images(depth, colour, info); });
  // `~image_transport` picks the transport (raw, compressed, ...) for both images.
  const image_transport::TransportHints hints("raw", ros::TransportHints(), pnh_);
  const auto image_input = [this, &hints](const std::string& topic, auto add) {
    const std::string name = nh_.resolveName(topic);
    return images_.subscribe(
        topic, ros_config_.sync_queue,
        [this, name, add](const sensor_msgs::ImageConstPtr& msg) {
          status_.message(name);
          guarded("image on " + name, [&] {
            const std::lock_guard<std::mutex> lock(sync_mutex_);
            (sync_.get()->*add)(msg);
          });
        },
        ros::VoidPtr(), hints);
  };
  depth_sub_ = image_input(ros_config_.depth_topic, &RgbdSync::add_depth);
  if (sync_->with_colour())
    colour_sub_ = image_input(ros_config_.colour_topic, &RgbdSync::add_colour);
  const std::string info_name = nh_.resolveName(ros_config_.info_topic);
  info_sub_ = nh_.subscribe<sensor_msgs::CameraInfo>(
      ros_config_.info_topic, static_cast<std::uint32_t>(ros_config_.sync_queue),
      [this, info_name](const sensor_msgs::CameraInfoConstPtr& msg) {
        status_.message(info_name);
        guarded("camera_info on " + info_name, [&] {
          const std::lock_guard<std::mutex> lock(sync_mutex_);
          sync_->add_info(msg);
        });
      });
}

void SlamNode::advertise() {
  landmarks_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("landmarks", 1, true);
  clusters_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("clusters", 1, true);
  pose_pub_ = pnh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 10);
  path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
  save_srv_ = pnh_.advertiseService("save_map", &SlamNode::save_map, this);
  reset_srv_ = pnh_.advertiseService("reset", &SlamNode::reset, this);
  localization_srv_ =
      pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
          "set_mode_localization",
          [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            return set_mode(MapMode::kLocalization, res);
          });
  mapping_srv_ = pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      "set_mode_mapping", [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
        return set_mode(MapMode::kMapping, res);
      });
}

void SlamNode::start_timers() {
  ros::TimerOptions tf_options(
      ros::Duration(1.0 / ros_config_.tf_rate),
      [this](const ros::TimerEvent& event) { broadcast_map_odom(event); }, &timer_queue_);
  tf_timer_ = nh_.createTimer(tf_options);
  ros::WallTimerOptions watch_options(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent& event) { watch(event); },
      &timer_queue_);
  watch_timer_ = nh_.createWallTimer(watch_options);
  diagnostics_.setHardwareID(ros_config_.input + " input");
  diagnostics_.add("slam", this, &SlamNode::diagnose);
  timer_spinner_.start();
}

void SlamNode::log_start(const std::string& map_log) const {
  ROS_INFO("slam_node: input %s: %s; frames %s -> %s -> %s (camera: each frame's frame_id)",
           ros_config_.input.c_str(), join(input_topics()).c_str(), ros_config_.map_frame.c_str(),
           ros_config_.odom_frame.c_str(), ros_config_.base_frame.c_str());
  if (ros_config_.map_path.empty()) {
    ROS_INFO("slam_node: mode %s; no ~ros/map_path: the map is not saved", state().c_str());
  } else {
    ROS_INFO("slam_node: mode %s; map %s (%s); autosave every %g s (0 = off)", state().c_str(),
             ros_config_.map_path.c_str(), map_log.c_str(), ros_config_.autosave_period);
  }
}

// Runs `body`; any exception is counted and warned (throttled) with its reason.
template <class Body>
void SlamNode::guarded(const std::string& what, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    status_.error();
    ROS_WARN_THROTTLE(kWarnPeriodS, "slam_node: %s ignored: %s", what.c_str(), e.what());
  } catch (...) {
    status_.error();
    ROS_WARN_THROTTLE(kWarnPeriodS, "slam_node: %s ignored: unknown exception", what.c_str());
  }
}

void SlamNode::on_cloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  const std::string topic = cloud_sub_.getTopic();
  status_.message(topic);
  guarded("cloud on " + topic, [&] { offer({from_message(*msg), msg->data.size()}); });
}

void SlamNode::on_images(const sensor_msgs::ImageConstPtr& depth,
                         const sensor_msgs::ImageConstPtr& colour,
                         const sensor_msgs::CameraInfoConstPtr& info) {
  const std::size_t bytes = depth->data.size() + (colour ? colour->data.size() : 0);
  offer({from_images(*depth, colour.get(), *info), bytes});
}

void SlamNode::offer(Pending frame) {
  bool replaced = false;
  {
    const std::lock_guard<std::mutex> lock(slot_mutex_);
    replaced = slot_.has_value();
    slot_ = std::move(frame);
  }
  status_.received(replaced);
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
    guarded("frame", [&] { process(frame); });
  }
}

void SlamNode::process(const Pending& frame) {
  if (!wait_for_transforms(frame.cloud)) return;
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  std::string why;
  std::optional<FrameReport> report;
  try {
    report = driver_->process(frame.cloud, frame.bytes, tf_, why);
  } catch (const std::exception& e) {
    // E.g. a cloud without colour against a map with colour: the frame is skipped after
    // the motion prediction; the node keeps running.
    why = e.what();
  }
  if (!report) {
    status_.skipped();
    ROS_WARN_THROTTLE(kWarnPeriodS, "slam_node: frame skipped: %s", why.c_str());
    return;
  }
  update_estimate(&*report);
  const FrameStats& stats = driver_->statistics().frames().back();
  status_.processed(stats);
  publish(*report);
  autosave();
  const NodeStatus::Snapshot s = status_.snapshot();
  ROS_INFO_THROTTLE(2.0,
                    "slam_node: frame %zu: %zu points, %zu clusters, %zu new, %zu matched, %zu "
                    "absorbed; %zu landmarks, %zu dropped",
                    s.processed, stats.output_points, stats.clusters, stats.new_landmarks,
                    stats.matched, stats.absorbed, stats.landmarks, s.dropped);
}

// Waits up to ~ros/tf_timeout (wall clock) for the frame's transforms, polling so that a
// shutdown is not held up; a missing transform is counted and warned with tf's reason.
bool SlamNode::wait_for_transforms(const RawCloud& cloud) {
  const ros::Time stamp = to_ros_time(cloud.stamp_ns);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(ros_config_.tf_timeout);
  std::string why;
  for (;;) {
    why.clear();
    const bool extrinsics = !cloud.frame_id.empty() &&
                            tf_.canTransform(ros_config_.base_frame, cloud.frame_id, stamp, &why);
    const bool odometry =
        !pipeline_config_->pipeline.use_odometry ||
        tf_.canTransform(ros_config_.odom_frame, ros_config_.base_frame, stamp, &why);
    if (extrinsics && odometry) return true;
    bool stopping = false;
    {
      const std::lock_guard<std::mutex> lock(slot_mutex_);
      stopping = stopping_;
    }
    if (stopping || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (cloud.frame_id.empty()) why = "the frame has no frame_id";
  status_.tf_failure();
  status_.skipped();
  std::string needed = ros_config_.base_frame + " -> " + cloud.frame_id;
  if (pipeline_config_->pipeline.use_odometry)
    needed += " and " + ros_config_.odom_frame + " -> " + ros_config_.base_frame;
  ROS_WARN_THROTTLE(kWarnPeriodS,
                    "slam_node: frame at %.6f s skipped: no transform %s within %g s: %s",
                    stamp.toSec(), needed.c_str(), ros_config_.tf_timeout, why.c_str());
  return false;
}

void SlamNode::publish(const FrameReport& report) {
  const Pipeline& pipeline = *driver_->pipeline();
  const ros::Time stamp = to_ros_time(report.stamp_ns);
  report_tracking(report);
  landmarks_pub_.publish(landmark_markers(pipeline.map().all(), ros_config_.map_frame, stamp));
  if (!report.localized) {
    // Relocalising: the pose in the map is unknown; the clusters are placed by odometry.
    clusters_pub_.publish(cluster_points(report, ros_config_.odom_frame, stamp));
    return;
  }
  clusters_pub_.publish(cluster_points(report, ros_config_.map_frame, stamp));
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
}

void SlamNode::autosave() {
  try {
    if (const auto done = keeper_.autosave(driver_->pipeline()->map())) {
      ROS_INFO("slam_node: %s", done->c_str());
    }
  } catch (const std::exception& e) {
    status_.error();
    ROS_WARN_THROTTLE(kWarnPeriodS, "slam_node: autosave failed: %s", e.what());
  }
}

// map -> odom stamped now + tolerance, so that a lookup at any recent stamp finds it.
void SlamNode::broadcast_map_odom(const ros::TimerEvent&) {
  guarded("map -> odom broadcast", [&] {
    const ros::Time now = ros::Time::now();
    if (now.isZero()) return;  // simulated time that has not started
    geometry_msgs::TransformStamped map_odom;
    {
      const std::lock_guard<std::mutex> lock(estimate_mutex_);
      if (!map_odom_known_) return;  // not found in the stored map yet
      map_odom = tf2::eigenToTransform(T_map_odom_);
    }
    map_odom.header.stamp = now + ros::Duration(ros_config_.tf_tolerance);
    map_odom.header.frame_id = ros_config_.map_frame;
    map_odom.child_frame_id = ros_config_.odom_frame;
    broadcaster_.sendTransform(map_odom);
  });
}

void SlamNode::watch(const ros::WallTimerEvent&) {
  guarded("status check", [&] {
    const auto silent = status_.silent(ros_config_.input_timeout);
    if (!silent.empty()) {
      std::vector<std::string> topics;
      for (const auto& [topic, quiet] : silent)
        topics.push_back(topic + " for " + std::to_string(static_cast<long>(quiet)) + " s");
      ROS_WARN_THROTTLE(
          ros_config_.input_timeout,
          "slam_node: nothing received on %s: is the camera running? Remap the topics or set "
          "~ros/%s",
          join(topics).c_str(),
          ros_config_.input == "cloud" ? "cloud_topic" : "depth_topic, colour_topic, info_topic");
    }
    diagnostics_.update();
  });
}

std::string SlamNode::state() const {
  const std::lock_guard<std::mutex> lock(estimate_mutex_);
  return std::string(mode_ == MapMode::kMapping ? "mapping" : "localization") + ", " + tracking_;
}

void SlamNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& out) {
  const NodeStatus::Snapshot s = status_.snapshot();
  const auto silent = status_.silent(ros_config_.input_timeout);
  if (!silent.empty()) {
    std::vector<std::string> topics;
    for (const auto& entry : silent) topics.push_back(entry.first);
    out.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "no input for %.0f s on %s",
                 silent.front().second, join(topics).c_str());
  } else {
    out.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s, %zu landmarks", state().c_str(),
                 s.landmarks);
  }
  out.add("state", state());
  {
    const std::lock_guard<std::mutex> lock(estimate_mutex_);
    if (!search_.empty()) out.add("relocalization", search_);
  }
  out.add("input", ros_config_.input + ": " + join(input_topics()));
  out.addf("input rate (Hz)", "%.2f", s.input_hz);
  out.addf("processing rate (Hz)", "%.2f", s.processing_hz);
  out.add("frames received", s.received);
  out.add("frames processed", s.processed);
  out.add("frames dropped", s.dropped);
  out.add("frames skipped", s.skipped);
  out.add("transform failures", s.tf_failures);
  out.add("errors", s.errors);
  out.add("landmarks", s.landmarks);
  for (const auto& [stage, ms] : s.stage_median_ms) {
    out.addf("median ms " + stage, "%.2f", ms);
  }
  if (!ros_config_.map_path.empty()) {
    out.add("map", ros_config_.map_path);
    out.addf("seconds since the last save (or the start)", "%.0f", keeper_.since_last_save());
  }
}

bool SlamNode::save_map(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  if (driver_->pipeline() == nullptr) {
    res.message = "no frame processed yet: nothing to save";
    return true;
  }
  try {
    res.message = keeper_.save_requested(driver_->pipeline()->map());
    res.success = true;
  } catch (const std::exception& e) {
    res.message = e.what();
  }
  return true;
}

bool SlamNode::reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::lock_guard<std::mutex> lock(driver_mutex_);
  driver_->reset();
  keeper_.on_reset();
  status_.reset_frames();
  update_estimate(nullptr);
  path_.poses.clear();
  path_pub_.publish(path_);
  landmarks_pub_.publish(landmark_markers({}, ros_config_.map_frame, ros::Time::now()));
  res.success = true;
  res.message = "map, filter and path cleared";
  return true;
}

int run_slam_node() {
  // roscpp shuts down on SIGINT; SIGTERM (docker stop, systemd) does the same, so that the
  // map is saved either way.
  std::signal(SIGTERM, [](int) { ros::requestShutdown(); });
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
