#include "signature_slam/ros/slam_driver.hpp"

#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

std::optional<Eigen::Isometry3d> lookup(const tf2::BufferCore& tf, const std::string& parent,
                                        const std::string& child, StampNs stamp, std::string& why) {
  try {
    return tf2::transformToEigen(tf.lookupTransform(parent, child, to_ros_time(stamp)));
  } catch (const tf2::TransformException& e) {
    why = "no transform " + parent + " -> " + child + ": " + e.what();
    return std::nullopt;
  }
}

}  // namespace

SlamDriver::SlamDriver(const Validated<PipelineConfig>& config, FrameNames names,
                       MapStore initial_map, MapMode mode)
    : config_(config), names_(std::move(names)), initial_map_(std::move(initial_map)), mode_(mode) {
  Pipeline::check_map(initial_map_);
}

void SlamDriver::set_mode(MapMode mode) {
  mode_ = mode;
  if (pipeline_) pipeline_->set_mode(mode);
}

void SlamDriver::set_pose(const Eigen::Isometry3d& T_map_base,
                          const Eigen::Matrix<double, 6, 6>& covariance) {
  if (pipeline_) {
    pipeline_->set_pose(T_map_base, covariance);
    return;
  }
  // Checked now by a throwaway filter, applied when the pipeline is made at the first frame.
  EkfSlam check(config_.section(&PipelineConfig::ekf));
  check.reset_pose(T_map_base, pose_error_covariance(check.pose_model(), T_map_base, covariance));
  start_pose_.emplace(T_map_base, covariance);
}

void SlamDriver::record(const FrameReport& report) {
  if (report.localized) trajectory_.push_back({report.stamp_ns, report.T_map_base});
  if (report.lost) events_.push_back({report.stamp_ns, false, report.T_map_base, "tracking lost"});
  if (report.searched && report.relocalization.found) {
    events_.push_back({report.stamp_ns, true, report.T_map_base, report.relocalization.message});
  }
}

std::optional<FrameReport> SlamDriver::process(const RawCloud& cloud, std::size_t raw_bytes,
                                               const tf2::BufferCore& tf, std::string& why) {
  if (cloud.frame_id.empty()) {
    why = "the cloud has no frame_id";
    ++skipped_;
    return std::nullopt;
  }
  const auto T_base_camera = lookup(tf, names_.base, cloud.frame_id, cloud.stamp_ns, why);
  std::optional<Eigen::Isometry3d> T_odom_base = Eigen::Isometry3d::Identity();
  if (config_->pipeline.use_odometry) {
    T_odom_base = lookup(tf, names_.odom, names_.base, cloud.stamp_ns, why);
  }
  if (!T_base_camera || !T_odom_base) {
    ++skipped_;
    return std::nullopt;
  }
  if (!pipeline_) {
    // Built with identity extrinsics, set just below: with the map checked at construction the
    // constructor cannot throw, so the loaded map is never lost to a bad first transform.
    pipeline_ =
        std::make_unique<Pipeline>(config_, Eigen::Isometry3d::Identity(), std::move(initial_map_));
    pipeline_->set_mode(mode_);
    if (start_pose_) pipeline_->set_pose(start_pose_->first, start_pose_->second);
  }
  pipeline_->set_extrinsics(*T_base_camera);
  FrameReport report = pipeline_->process(cloud, *T_odom_base);
  record(report);
  odometry_.push_back({report.stamp_ns, *T_odom_base});
  statistics_.add(frame_stats(report, pipeline_->map().size(), raw_bytes));
  return report;
}

void SlamDriver::reset() {
  pipeline_.reset();
  initial_map_ = MapStore();
  start_pose_.reset();
  trajectory_.clear();
  odometry_.clear();
  events_.clear();
  statistics_ = RunStatistics();
  skipped_ = 0;
}

}  // namespace signature_slam::ros_glue
