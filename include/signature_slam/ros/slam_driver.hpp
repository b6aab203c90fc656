// What the node and process_bag share: looks up the odometry and the camera extrinsics for each
// cloud in a tf buffer, makes the pipeline at the first frame whose extrinsics are known, runs it,
// and keeps the trajectory, the odometry's dead reckoning and the per-frame statistics. No
// algorithm here.
#pragma once

#include <tf2/buffer_core.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "signature_slam/io/trajectory_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/pipeline/run_statistics.hpp"

namespace signature_slam::ros_glue {

struct FrameNames {
  std::string map = "map";         // name, the fixed frame the pipeline estimates in
  std::string odom = "odom";       // name, the odometry frame
  std::string base = "base_link";  // name, the robot's base
};

/// A change of the tracking state: the robot found in the map, or tracking lost.
struct TrackingEvent {
  StampNs stamp_ns = 0;                                          // ns, the frame's stamp
  bool relocalized = false;                                      // true: found; false: lost
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();  // relocalized: the pose found
  std::string message;                                           // the search's account
};

class SlamDriver {
 public:
  /// A plain config is checked here, once (ConfigError naming the key); a map of another colour
  /// signature is refused here too (Pipeline::check_map), before any frame.
  SlamDriver(const Validated<PipelineConfig>& config, FrameNames names,
             MapStore initial_map = MapStore(), MapMode mode = MapMode::kMapping);

  /// Runs one frame. Returns nullopt, with the reason in `why`, when a transform it needs is
  /// missing at the cloud's stamp (the frame is skipped; nothing changes).
  std::optional<FrameReport> process(const RawCloud& cloud, std::size_t raw_bytes,
                                     const tf2::BufferCore& tf, std::string& why);

  /// Null until the first frame has been processed.
  const Pipeline* pipeline() const { return pipeline_.get(); }
  /// Clears the map, the filter and the trajectory (the next frame starts a new map).
  void reset();

  /// Mapping or localisation only (Pipeline::set_mode), now or from the first frame on.
  void set_mode(MapMode mode);
  /// The pose of the robot now and its covariance in map axes (Pipeline::set_pose); before the
  /// first frame it is the start pose. Throws std::invalid_argument for a bad pose or covariance.
  void set_pose(const Eigen::Isometry3d& T_map_base, const Eigen::Matrix<double, 6, 6>& covariance);

  /// The base's pose in the map frame of each frame that was localised (while relocalising the
  /// pose is unknown and not recorded).
  const Trajectory& trajectory() const { return trajectory_; }
  /// Every relocalisation and loss of tracking, in order.
  const std::vector<TrackingEvent>& events() const { return events_; }
  /// T_odom_base of each processed frame (identity without odometry): dead reckoning.
  const Trajectory& odometry() const { return odometry_; }
  const RunStatistics& statistics() const { return statistics_; }
  std::size_t skipped() const { return skipped_; }

 private:
  void record(const FrameReport& report);

  Validated<PipelineConfig> config_;
  FrameNames names_;
  MapStore initial_map_;
  MapMode mode_;
  std::optional<std::pair<Eigen::Isometry3d, Eigen::Matrix<double, 6, 6>>> start_pose_;
  std::unique_ptr<Pipeline> pipeline_;
  std::vector<TrackingEvent> events_;
  Trajectory trajectory_;
  Trajectory odometry_;
  RunStatistics statistics_;
  std::size_t skipped_ = 0;
};

}  // namespace signature_slam::ros_glue
