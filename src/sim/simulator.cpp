// The simulated sequence: ground-truth poses along the loop, drifting odometry and the
// Kinect's clouds, frame by frame.
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

Scene build_scene(const Validated<SimulatorConfig>& cfg, const LoopPath& path, Rng& rng) {
  Scene scene = build_rooms(cfg);
  place_objects(cfg, path, scene, rng);
  return scene;
}

}  // namespace

Eigen::Isometry3d kinect_mounting(const SimulatorConfig& cfg) {
  // Optical axes in the base frame when level: x right = -y_base, y down = -z_base,
  // z forward = x_base; then a pitch about y_base tilts the optical axis down.
  Eigen::Matrix3d optical;
  optical.col(0) = -Eigen::Vector3d::UnitY();
  optical.col(1) = -Eigen::Vector3d::UnitZ();
  optical.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(cfg.camera_tilt, Eigen::Vector3d::UnitY()) * optical;
  T.translation() = Eigen::Vector3d(0.0, 0.0, cfg.camera_height);
  return T;
}

Simulator::Simulator(const Validated<SimulatorConfig>& cfg, Rng& rng)
    : cfg_(*cfg),
      rng_(rng),
      path_(build_path(cfg, build_rooms(cfg))),
      scene_(build_scene(cfg, path_, rng_)),
      camera_(cfg),
      odometry_(cfg, ground_truth(0)),
      T_base_camera_(kinect_mounting(cfg_)) {}

std::size_t Simulator::frame_count() const {
  return static_cast<std::size_t>(cfg_.laps) * static_cast<std::size_t>(cfg_.frames_per_lap);
}

Eigen::Isometry3d Simulator::ground_truth(std::size_t index) const {
  const auto per_lap = static_cast<std::size_t>(cfg_.frames_per_lap);
  const double fraction = static_cast<double>(index % per_lap) / static_cast<double>(per_lap);
  return path_.pose_at(fraction * path_.length());
}

bool Simulator::next(SimulatedFrame& frame) {
  if (next_index_ >= frame_count()) return false;
  const std::size_t i = next_index_++;
  frame.index = i;
  frame.lap = static_cast<int>(i / static_cast<std::size_t>(cfg_.frames_per_lap));
  frame.stamp_ns =
      static_cast<StampNs>(std::llround(static_cast<double>(i) * 1e9 / cfg_.frame_rate));
  frame.T_map_base = ground_truth(i);
  frame.T_odom_base =
      i == 0 ? odometry_.pose()
             : odometry_.advance(ground_truth(i - 1).inverse() * frame.T_map_base, rng_);
  frame.cloud = camera_.render(scene_, frame.T_map_base * T_base_camera_, rng_);
  frame.cloud.stamp_ns = frame.stamp_ns;
  return true;
}

}  // namespace signature_slam
