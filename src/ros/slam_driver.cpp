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
                       MapStore initial_map)
    : config_(config), names_(std::move(names)), initial_map_(std::move(initial_map)) {}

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
    pipeline_ = std::make_unique<Pipeline>(config_, *T_base_camera, std::move(initial_map_));
  }
  pipeline_->set_extrinsics(*T_base_camera);
  FrameReport report = pipeline_->process(cloud, *T_odom_base);
  trajectory_.push_back({report.stamp_ns, report.T_map_base});
  odometry_.push_back({report.stamp_ns, *T_odom_base});
  statistics_.add(frame_stats(report, pipeline_->map().size(), raw_bytes));
  return report;
}

void SlamDriver::reset() {
  pipeline_.reset();
  initial_map_ = MapStore();
  trajectory_.clear();
  odometry_.clear();
  statistics_ = RunStatistics();
  skipped_ = 0;
}

}  // namespace signature_slam::ros_glue
