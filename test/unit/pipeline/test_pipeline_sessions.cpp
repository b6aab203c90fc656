// Sessions over a stored map (docs/model.md section 11): a second session that starts elsewhere
// on the loop finds itself in the first session's map before mapping into it; a map of another
// room is never matched; localisation mode leaves the map as it was; a pose given from outside;
// bad maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

SimulatorConfig room(double start_phase = 0.0) {
  SimulatorConfig config;
  config.width = 160;
  config.height = 120;
  config.laps = 1;
  config.frames_per_lap = 100;  // 12.6 cm between frames on the default 2 m loop
  config.start_phase = start_phase;
  config.start_time = start_phase > 0.0 ? 100.0 : 0.0;
  config.odometry_start = start_phase > 0.0 ? "identity" : "map";
  return config;
}

std::vector<SimulatedFrame> frames(const SimulatorConfig& config, std::uint64_t seed, int count) {
  Rng rng(seed);
  Simulator simulator(config, rng);
  std::vector<SimulatedFrame> out;
  SimulatedFrame frame;
  while (static_cast<int>(out.size()) < count && simulator.next(frame)) {
    frame.cloud.stamp_ns += 1'000'000'000;
    out.push_back(frame);
  }
  return out;
}

// 160x120 clouds give coarser cluster means than the 640x480 ones the relocalisation's precision
// gate is set for: the gate is widened (a wrong match is then easier to accept, not harder).
// The mapping filter's outline test is off here: at 160x120 with it on, the search's reported
// covariance is optimistic for the second session below (BENCHMARKS.md, "With the outline test of
// the mapping filter"); the 640x480 sessions benchmark runs with it on.
PipelineConfig config() {
  PipelineConfig c;
  c.features.plane_count = 4;
  c.pipeline.min_landmark_points = 10;
  c.pipeline.min_outline_edge = 0.0;
  c.relocalization.max_position_std = 0.08;
  c.relocalization.max_heading_std = 0.035;
  return c;
}

Eigen::Isometry3d mounting() {
  return kinect_mounting(SimulatorConfig());
}

// The first session's map frame is its base's first true pose.
Eigen::Isometry3d truth_in_map(const Eigen::Isometry3d& T_world_base, std::uint64_t seed) {
  Rng rng(seed);
  const Simulator simulator(room(), rng);
  return simulator.ground_truth(0).inverse() * T_world_base;
}

// Per first session: its true and estimated pose (map frame) at every frame.
using Trajectory = std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>>;
std::map<std::uint64_t, Trajectory>& first_trajectories() {
  static std::map<std::uint64_t, Trajectory> trajectories;
  return trajectories;
}

// The map of one lap of the room of `seed` (a first session, from the origin), made once.
MapStore first_session(std::uint64_t seed) {
  const std::string path = ::testing::TempDir() + "/sessions_" + std::to_string(seed) + ".db";
  if (first_trajectories().count(seed) == 0) {
    PipelineConfig c = config();
    c.pipeline.start = "origin";
    Pipeline pipeline(c, mounting());
    Trajectory trajectory;
    for (const SimulatedFrame& f : frames(room(), seed, 100)) {
      const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
      trajectory.emplace_back(truth_in_map(f.T_map_base, seed), r.T_map_base);
    }
    pipeline.map().save(path);
    first_trajectories()[seed] = std::move(trajectory);
  }
  return MapStore::load(path);
}

// Where the map of `seed` puts the true pose T: the first session's estimate where it truly was
// nearest, moved by the true offset. The landmarks there were placed with that estimate, so a
// pose found in the map is judged against it; the first session's own drift (0.2 m after a lap
// at 160x120) is the map's error, not the search's.
Eigen::Isometry3d placed_by_map(std::uint64_t seed, const Eigen::Isometry3d& T) {
  first_session(seed);
  const Trajectory& poses = first_trajectories().at(seed);
  const auto distance = [&](const Trajectory::value_type& p) {
    return (p.first.translation() - T.translation()).norm();
  };
  const auto nearest =
      std::min_element(poses.begin(), poses.end(),
                       [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  return nearest->second * nearest->first.inverse() * T;
}

std::vector<Landmark> landmarks(const MapStore& map) {
  return map.all();
}

bool same(const std::vector<Landmark>& a, const std::vector<Landmark>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].mean != b[i].mean || a[i].covariance != b[i].covariance ||
        a[i].weight != b[i].weight || a[i].observations != b[i].observations) {
      return false;
    }
  }
  return true;
}

TEST(PipelineSessions, ASecondSessionElsewhereFindsItselfInTheMapFirst) {
  const MapStore stored = first_session(5);
  const std::vector<Landmark> before = landmarks(stored);
  ASSERT_GE(before.size(), 5u);
  Pipeline pipeline(config(), mounting(), first_session(5));
  EXPECT_EQ(pipeline.state(), TrackingState::kRelocalizing);
  int found_at = -1;
  const auto sequence = frames(room(0.6), 5, 60);
  for (int i = 0; i < static_cast<int>(sequence.size()); ++i) {
    const FrameReport r = pipeline.process(sequence[i].cloud, sequence[i].T_odom_base);
    if (!r.localized) {
      // Nothing is mapped into the stored map while the robot is not found in it.
      EXPECT_TRUE(r.decisions.empty());
      EXPECT_TRUE(same(landmarks(pipeline.map()), before));
      EXPECT_TRUE(r.searched);
      continue;
    }
    if (found_at < 0) {
      found_at = i;
      const Eigen::Isometry3d placed = placed_by_map(5, truth_in_map(sequence[i].T_map_base, 5));
      const Eigen::Vector3d error = r.T_map_base.translation() - placed.translation();
      // Within twice the precision gate, as at the defaults (a 0.05 m gate for the 0.10 m a pose
      // found must reach at 640x480), here the widened one.
      EXPECT_LT(error.norm(), 2.0 * config().relocalization.max_position_std)
          << r.relocalization.message;
      EXPECT_GE(r.relocalization.matches.size(), 3u);
      // An honest covariance: the error is within 3 standard deviations on each axis.
      const Eigen::MatrixXd P = pose_covariance_map_axes(pipeline.filter());
      EXPECT_GT(P(0, 0), 0.0);
      EXPECT_LT(std::abs(error.x()), 3.0 * std::sqrt(P(0, 0))) << r.relocalization.message;
      EXPECT_LT(std::abs(error.y()), 3.0 * std::sqrt(P(1, 1))) << r.relocalization.message;
    }
    const Eigen::Isometry3d truth = truth_in_map(sequence[i].T_map_base, 5);
    EXPECT_LT((r.T_map_base.translation() - truth.translation()).norm(), 0.3) << "frame " << i;
  }
  ASSERT_GE(found_at, 0) << "never relocalised";
}

TEST(PipelineSessions, AMapOfAnotherRoomIsNeverMatched) {
  Pipeline pipeline(config(), mounting(), first_session(6));
  const std::vector<Landmark> before = landmarks(pipeline.map());
  for (const SimulatedFrame& f : frames(room(0.3), 5, 60)) {
    const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
    ASSERT_FALSE(r.localized) << r.relocalization.message;
  }
  EXPECT_TRUE(same(landmarks(pipeline.map()), before));
}

TEST(PipelineSessions, StartAtTheOriginKeepsTheOldBehaviour) {
  PipelineConfig c = config();
  c.pipeline.start = "origin";
  Pipeline pipeline(c, mounting(), first_session(5));
  const FrameReport r =
      pipeline.process(frames(room(0.6), 5, 1)[0].cloud, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.localized);
  EXPECT_FALSE(r.searched);
  EXPECT_TRUE(r.T_map_base.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(PipelineSessions, LocalisationModeLeavesTheMapAsItWas) {
  // Started at the first session's own start, in localisation mode: the pose follows the
  // truth and not one landmark changes (the mapping run changes many).
  Pipeline localising(config(), mounting(), first_session(5));
  localising.set_mode(MapMode::kLocalization);
  localising.set_pose(Eigen::Isometry3d::Identity(), Eigen::Matrix<double, 6, 6>::Zero());
  const std::vector<Landmark> before = landmarks(localising.map());
  std::size_t accepted = 0;
  for (const SimulatedFrame& f : frames(room(), 5, 60)) {
    const FrameReport r = localising.process(f.cloud, f.T_odom_base);
    ASSERT_TRUE(r.localized);
    for (const MeasurementOutcome& o : r.outcomes) {
      accepted +=
          o.status == MeasurementStatus::kAccepted || o.status == MeasurementStatus::kReinserted;
    }
    for (const ClusterDecision& d : r.decisions) EXPECT_FALSE(d.is_new && d.landmark_id != 0);
    const Eigen::Isometry3d truth = truth_in_map(f.T_map_base, 5);
    EXPECT_LT((r.T_map_base.translation() - truth.translation()).norm(), 0.2);
  }
  EXPECT_GT(accepted, 10u);
  EXPECT_TRUE(same(landmarks(localising.map()), before));
}

TEST(PipelineSessions, APoseGivenFromOutsideStartsTracking) {
  // A second session at phase 0.6 given its true pose (as /initialpose would): tracking at once
  // from that pose, covariance as given (x, y 0.1 m; yaw 0.05 rad).
  Pipeline pipeline(config(), mounting(), first_session(5));
  const auto sequence = frames(room(0.6), 5, 20);
  const Eigen::Isometry3d start = truth_in_map(sequence[0].T_map_base, 5);
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  covariance.diagonal() << 0.01, 0.01, 0.0, 0.0, 0.0, 0.0025;
  pipeline.set_pose(start, covariance);
  EXPECT_EQ(pipeline.state(), TrackingState::kTracking);
  EXPECT_TRUE(pose_covariance_map_axes(pipeline.filter()).isApprox(covariance, 1e-12));
  const FrameReport r = pipeline.process(sequence[0].cloud, sequence[0].T_odom_base);
  EXPECT_TRUE(r.localized);
  EXPECT_LT((r.T_map_base.translation() - start.translation()).norm(), 0.1);
  Eigen::Matrix<double, 6, 6> skewed = covariance;
  skewed(0, 1) = 0.5;
  EXPECT_THROW(pipeline.set_pose(start, skewed), std::invalid_argument);
  covariance(0, 0) = -1.0;
  EXPECT_THROW(pipeline.set_pose(start, covariance), std::invalid_argument);
  EXPECT_EQ(pipeline.state(), TrackingState::kTracking);
}

TEST(PipelineSessions, APoseCovarianceInMapAxesIsTheFiltersOwn) {
  // 6-DoF: a full covariance in map axes (x, y, z, rotations about the map axes) given with a
  // tilted pose comes back unchanged from the filter's error coordinates.
  PipelineConfig c = config();
  c.ekf.pose_model = "6dof";
  Pipeline pipeline(c, mounting());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.2, 0.5, 1.0).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0, -1.0, 0.4);
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
  const Eigen::Matrix<double, 6, 6> covariance =
      1e-3 * (A * A.transpose()) + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
  pipeline.set_pose(T, covariance);
  EXPECT_TRUE(pipeline.filter().T_map_base().isApprox(T, 1e-12));
  EXPECT_TRUE(pose_covariance_map_axes(pipeline.filter()).isApprox(covariance, 1e-10));
}

TEST(PipelineSessions, AnEmptyMapSaysThereIsNothingToMatch) {
  Pipeline pipeline(config(), mounting());
  const FrameReport r =
      pipeline.process(frames(room(), 5, 1)[0].cloud, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.searched);
  EXPECT_NE(r.relocalization.message.find("nothing to match"), std::string::npos);
  EXPECT_TRUE(r.localized);
}

TEST(PipelineSessions, AMapOfOtherColourBinsIsRefused) {
  MapStore map;
  Landmark lm;
  lm.mean = Eigen::Vector3f(1, 2, 0.2f);
  lm.covariance = Eigen::Matrix3f::Identity() * 0.01f;
  lm.colour_probs = Eigen::VectorXf::Constant(12, 1.0f / 12);
  lm.weight = 10;
  lm.observations = 1;
  map.add(lm);
  try {
    Pipeline pipeline(config(), mounting(), std::move(map));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("12 colour bins"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace signature_slam
