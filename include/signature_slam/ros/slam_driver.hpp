// What the node and process_bag share: looks up the odometry and the camera extrinsics for each
// cloud in a tf buffer, makes the pipeline at the first frame whose extrinsics are known, runs it,
// and keeps the trajectory, the odometry's dead reckoning and the per-frame statistics. No
// algorithm here.
#pragma once

#include <tf2/buffer_core.h>

#include <memory>
#include <optional>
#include <string>

#include "signature_slam/io/trajectory_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/pipeline/run_statistics.hpp"

namespace signature_slam::ros_glue {

struct FrameNames {
  std::string map = "map";         // name, the fixed frame the pipeline estimates in
  std::string odom = "odom";       // name, the odometry frame
  std::string base = "base_link";  // name, the robot's base
};

class SlamDriver {
 public:
  /// A plain config is checked here, once (ConfigError naming the key).
  SlamDriver(const Validated<PipelineConfig>& config, FrameNames names,
             MapStore initial_map = MapStore());

  /// Runs one frame. Returns nullopt, with the reason in `why`, when a transform it needs is
  /// missing at the cloud's stamp (the frame is skipped; nothing changes).
  std::optional<FrameReport> process(const RawCloud& cloud, std::size_t raw_bytes,
                                     const tf2::BufferCore& tf, std::string& why);

  /// Null until the first frame has been processed.
  const Pipeline* pipeline() const { return pipeline_.get(); }
  /// Clears the map, the filter and the trajectory (the next frame starts a new map).
  void reset();

  const Trajectory& trajectory() const { return trajectory_; }
  /// T_odom_base of each processed frame (identity without odometry): dead reckoning.
  const Trajectory& odometry() const { return odometry_; }
  const RunStatistics& statistics() const { return statistics_; }
  const FrameNames& names() const { return names_; }
  std::size_t skipped() const { return skipped_; }

 private:
  Validated<PipelineConfig> config_;
  FrameNames names_;
  MapStore initial_map_;
  std::unique_ptr<Pipeline> pipeline_;
  Trajectory trajectory_;
  Trajectory odometry_;
  RunStatistics statistics_;
  std::size_t skipped_ = 0;
};

}  // namespace signature_slam::ros_glue
