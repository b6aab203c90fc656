// The simulated sequence: determinism per seed, the loop revisiting the same poses, odometry
// drift statistics, object placement and labels, and bad configurations.
#include <gtest/gtest.h>

#include <cmath>

#include "common/config_values.hpp"
#include "common/test_data.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

SimulatorConfig small(const std::string& layout, int width, int height) {
  SimulatorConfig cfg;
  cfg.layout = layout;
  cfg.width = width;
  cfg.height = height;
  cfg.laps = 2;
  cfg.frames_per_lap = 6;
  return cfg;
}

std::vector<SimulatedFrame> run_all(const SimulatorConfig& cfg, std::uint64_t seed) {
  Rng rng(seed);
  Simulator sim(cfg, rng);
  std::vector<SimulatedFrame> frames;
  SimulatedFrame frame;
  while (sim.next(frame)) frames.push_back(frame);
  return frames;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

double yaw_of(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

TEST(SimulatorSequence, SameSeedSameFramesBitForBit) {
  const SimulatorConfig cfg = small("two_rooms", 40, 30);
  const auto a = run_all(cfg, 42), b = run_all(cfg, 42), c = run_all(cfg, 43);
  ASSERT_EQ(a.size(), 12u);
  ASSERT_EQ(b.size(), a.size());
  bool any_difference = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bits(a[i].cloud.xyz, b[i].cloud.xyz)) << "frame " << i;
    EXPECT_EQ(a[i].cloud.rgb, b[i].cloud.rgb);
    EXPECT_EQ(a[i].cloud.labels, b[i].cloud.labels);
    EXPECT_TRUE(a[i].T_odom_base.matrix() == b[i].T_odom_base.matrix());
    any_difference = any_difference || !same_bits(a[i].cloud.xyz, c[i].cloud.xyz);
  }
  EXPECT_TRUE(any_difference) << "another seed should give other noise";
}

TEST(SimulatorSequence, LapsRevisitTheSamePoses) {
  // Frame i and frame i + frames_per_lap are the same place on the loop; stamps are i / rate;
  // on the default circle every base pose is at loop_radius from the room's centre, heading
  // along the tangent (counter-clockwise: yaw = polar angle + pi / 2).
  SimulatorConfig cfg = small("one_room", 8, 6);
  cfg.laps = 3;
  const auto frames = run_all(cfg, 1);
  ASSERT_EQ(frames.size(), 18u);
  const Eigen::Vector2d centre(cfg.room_length / 2, cfg.room_width / 2);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].lap, static_cast<int>(i / 6));
    EXPECT_EQ(frames[i].stamp_ns, static_cast<StampNs>(i) * 100000000);
    EXPECT_EQ(frames[i].cloud.stamp_ns, frames[i].stamp_ns);
    EXPECT_TRUE(frames[i].T_map_base.matrix() == frames[i % 6].T_map_base.matrix());
    const Eigen::Vector2d rel = frames[i].T_map_base.translation().head<2>() - centre;
    EXPECT_NEAR(rel.norm(), cfg.loop_radius, 1e-12);
    const double expected_yaw = std::atan2(rel.y(), rel.x()) + M_PI / 2;
    EXPECT_NEAR(std::remainder(yaw_of(frames[i].T_map_base) - expected_yaw, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(SimulatorSequence, WaypointLoopHasConstantSpeedAndPassesItsPoints) {
  // The two_rooms figure-eight: frames are equally spaced in arc length (chords of equal arcs
  // differ only by the curvature, < 1 % at 5 cm steps), the spline passes every waypoint (some
  // sample within one step of it) and the loop closes (the last step is a normal step).
  SimulatorConfig cfg = small("two_rooms", 4, 3);
  cfg.frames_per_lap = 600;
  cfg.laps = 1;
  Rng rng(1);
  const Simulator sim(cfg, rng);
  const double step = sim.path().length() / 600;
  std::vector<Eigen::Vector2d> p;
  for (std::size_t i = 0; i <= 600; ++i) p.push_back(sim.ground_truth(i).translation().head<2>());
  for (std::size_t i = 0; i < 600; ++i) EXPECT_NEAR((p[i + 1] - p[i]).norm(), step, 0.01 * step);
  const double L = cfg.room_length, y = cfg.room_width / 2, r = cfg.loop_radius;
  for (const Eigen::Vector2d& w :
       {Eigen::Vector2d(L, y), Eigen::Vector2d(L / 2 - r, y), Eigen::Vector2d(1.5 * L + r, y)}) {
    double best = 1e9;
    for (const auto& q : p) best = std::min(best, (q - w).norm());
    EXPECT_LT(best, step);
  }
}

TEST(SimulatorSequence, KinectIsMountedAboveTheBaseTiltedDown) {
  // Camera origin 0.5 m above the base; its optical axis (z) is the base's forward axis pitched
  // down by the tilt: (cos t, 0, -sin t); image right (x) is the base's right, -y.
  SimulatorConfig cfg;
  cfg.camera_tilt = 0.2;
  const Eigen::Isometry3d T = kinect_mounting(cfg);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d(std::cos(0.2), 0, -std::sin(0.2))));
  EXPECT_TRUE(T.linear().col(0).isApprox(Eigen::Vector3d(0, -1, 0)));
}

TEST(SimulatorSequence, OdometryIncrementErrorsMatchTheConfiguredNoise) {
  // On the circle every true increment has the same length d = 2 R sin(pi / N) and turn
  // 2 pi / N. The odometry increment is the true one plus noise of std k_t d (forward, lateral)
  // and k_r |dyaw| + k_rd d (heading), so over 2000 increments the sample std estimates them with
  // a relative standard error of 1 / sqrt(4000) = 1.6 %.
  SimulatorConfig cfg = small("one_room", 2, 2);
  cfg.boxes = cfg.cylinders = cfg.spheres = 0;
  cfg.frames_per_lap = 400;
  cfg.laps = 5;
  const auto frames = run_all(cfg, 3);
  const double d = 2 * cfg.loop_radius * std::sin(M_PI / 400), dyaw = 2 * M_PI / 400;
  double sx = 0, sy = 0, syaw = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const Eigen::Isometry3d truth = frames[i - 1].T_map_base.inverse() * frames[i].T_map_base;
    const Eigen::Isometry3d odom = frames[i - 1].T_odom_base.inverse() * frames[i].T_odom_base;
    const Eigen::Vector3d e = odom.translation() - truth.translation();
    sx += e.x() * e.x();
    sy += e.y() * e.y();
    syaw += std::pow(std::remainder(yaw_of(odom) - yaw_of(truth), 2 * M_PI), 2);
    EXPECT_NEAR(odom.translation().z(), 0.0, 1e-12);
  }
  const double n = static_cast<double>(frames.size() - 1);
  const double sigma_t = cfg.odom_translation_noise * d;
  const double sigma_r = cfg.odom_rotation_noise * dyaw + cfg.odom_rotation_per_metre * d;
  EXPECT_NEAR(std::sqrt(sx / n), sigma_t, 0.06 * sigma_t);
  EXPECT_NEAR(std::sqrt(sy / n), sigma_t, 0.06 * sigma_t);
  EXPECT_NEAR(std::sqrt(syaw / n), sigma_r, 0.06 * sigma_r);
  EXPECT_TRUE(frames[0].T_odom_base.isApprox(frames[0].T_map_base));
}

TEST(SimulatorSequence, HeadingDriftIsARandomWalk) {
  // Independent heading errors add up: after n steps the odometry heading is off by a sum of n
  // errors of std sigma_r, variance n sigma_r^2. 300 runs of 40 steps: the variance's relative
  // standard error is sqrt(2 / 300) = 8 %; 30 % is a 3.7 sigma band.
  SimulatorConfig cfg;
  const double d = 0.05, dyaw = 0.02;
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation().x() = d;
  step.linear() = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Rng rng(11);
  double var = 0.0;
  for (int run = 0; run < 300; ++run) {
    Odometry odom(cfg, Eigen::Isometry3d::Identity());
    for (int k = 0; k < 40; ++k) odom.advance(step, rng);
    var += std::pow(std::remainder(yaw_of(odom.pose()) - 40 * dyaw, 2 * M_PI), 2) / 300.0;
  }
  const double sigma_r = cfg.odom_rotation_noise * dyaw + cfg.odom_rotation_per_metre * d;
  EXPECT_NEAR(var, 40 * sigma_r * sigma_r, 0.3 * 40 * sigma_r * sigma_r);
}

TEST(SimulatorSequence, ObjectsStandOnTheFloorClearOfThePathAndOfEachOther) {
  const SimulatorConfig cfg = small("two_rooms", 4, 3);
  Rng rng(7);
  const Simulator sim(cfg, rng);
  const auto& objects = sim.scene().objects();
  ASSERT_EQ(objects.size(), 2u * static_cast<std::size_t>(cfg.boxes + cfg.cylinders + cfg.spheres));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& o = objects[i];
    EXPECT_EQ(o.id, i + 1);
    EXPECT_DOUBLE_EQ(o.centre.z(), o.half_extents.z());
    const double extent = 2 * o.half_extents.maxCoeff();
    EXPECT_GE(extent, cfg.object_size_min - 1e-12);
    EXPECT_LE(extent, cfg.object_size_max + 1e-12);
    EXPECT_GE(sim.scene().room_of(o.centre), 0);
    for (double s = 0; s < sim.path().length(); s += 0.01) {
      const Eigen::Vector2d p = sim.path().pose_at(s).translation().head<2>();
      const Eigen::Vector2d rel = (p - o.centre.head<2>()).cwiseAbs();
      const double dist = o.kind == ShapeKind::kBox
                              ? (rel - o.half_extents.head<2>()).cwiseMax(0.0).norm()
                              : rel.norm() - o.half_extents.x();
      ASSERT_GE(dist, cfg.object_clearance - 0.02) << "object " << o.id << " at s = " << s;
    }
    for (std::size_t j = 0; j < i; ++j) {
      const Eigen::Vector2d gap = (o.centre - objects[j].centre).head<2>().cwiseAbs() -
                                  (o.half_extents + objects[j].half_extents).head<2>();
      EXPECT_GT(gap.maxCoeff(), 0.0) << "objects " << o.id << " and " << objects[j].id;
    }
  }
}

// Whether the map point p lies on the surface of object o (within tol).
bool on_surface(const SceneObject& o, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d rel = p - o.centre;
  if (o.kind == ShapeKind::kSphere) return std::abs(rel.norm() - o.half_extents.x()) < tol;
  const Eigen::Vector3d excess = rel.cwiseAbs() - o.half_extents;
  if (o.kind == ShapeKind::kBox) return excess.maxCoeff() < tol && excess.maxCoeff() > -tol;
  const double radial = rel.head<2>().norm() - o.half_extents.x();
  return std::max(radial, excess.z()) < tol && std::max(radial, excess.z()) > -tol;
}

TEST(SimulatorSequence, LabelsNameTheSurfaceEachPointLiesOn) {
  // Noise-free: every labelled point, pushed to the map frame through the ground truth and the
  // mounting, lies on its object's surface; label-0 points lie on a floor, wall or ceiling.
  SimulatorConfig cfg = small("one_room", 80, 60);
  cfg.depth_noise = 0.0;
  cfg.laps = 1;
  Rng rng(5);
  Simulator sim(cfg, rng);
  SimulatedFrame frame;
  int object_points = 0;
  const Eigen::AlignedBox3d& box = sim.scene().rooms().front();
  while (sim.next(frame)) {
    const Eigen::Isometry3d T = frame.T_map_base * sim.T_base_camera();
    for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
      const bool valid = std::isfinite(frame.cloud.xyz[3 * i]);
      ASSERT_EQ(std::isfinite(frame.cloud.xyz[3 * i + 1]), valid) << "partly NaN point";
      ASSERT_EQ(std::isfinite(frame.cloud.xyz[3 * i + 2]), valid) << "partly NaN point";
      if (!valid) continue;
      const Eigen::Vector3d p =
          T * Eigen::Vector3d(frame.cloud.xyz[3 * i], frame.cloud.xyz[3 * i + 1],
                              frame.cloud.xyz[3 * i + 2]);
      const std::uint32_t label = frame.cloud.labels[i];
      if (label == 0) {
        const double face =
            std::min((p - box.min()).cwiseAbs().minCoeff(), (p - box.max()).cwiseAbs().minCoeff());
        ASSERT_LT(face, 1e-4) << "structure point off the room's faces";
      } else {
        ASSERT_LE(label, sim.scene().objects().size());
        ASSERT_TRUE(on_surface(sim.scene().objects()[label - 1], p, 1e-4)) << "label " << label;
        ++object_points;
      }
    }
  }
  EXPECT_GT(object_points, 100);
}

std::string error_of(const std::string& yaml) {
  try {
    const Validated<SimulatorConfig> cfg =
        load_config<SimulatorConfig>(YamlParamSource::from_string(yaml, "test.yaml"));
    Rng rng(1);
    Simulator sim(cfg, rng);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SimulatorSequence, BadConfigurationsNameTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"simulator: {layout: three_rooms}", "simulator/layout"},
      {"simulator: {room_width: .nan}", "simulator/room_width"},
      {"simulator: {width: 0}", "simulator/width"},
      {"simulator: {fx: -1}", "simulator/fx"},
      {"simulator: {max_range: 0.2}", "simulator/max_range"},
      {"simulator: {depth_noise: -1}", "simulator/depth_noise"},
      {"simulator: {waypoints: [1, 2, 3]}", "simulator/waypoints"},
      {"simulator: {waypoints: [1, 1, 1, 1, 2, 2]}", "simulator/waypoints"},
      {"simulator: {laps: 0}", "simulator/laps"},
      {"simulator: {camera_tilt: 2}", "simulator/camera_tilt"},
      {"simulator: {floor_colour: [0, 300, 0]}", "simulator/floor_colour"},
      {"simulator: {object_size_min: 0.5, object_size_max: 0.4}", "simulator/object_size_max"},
      {"simulator: {odom_rotation_noise: -0.1}", "simulator/odom_rotation_noise"},
      {"simulator: {loop_radius: 3.5}", "simulator/loop_radius: the loop leaves the rooms"},
      {"simulator: {waypoints: [1, 1, 7, 1, 9, 4]}", "simulator/waypoints: the loop leaves"},
      {"simulator: {layout: two_rooms, waypoints: [4, 2, 12, 2, 12, 5, 4, 5]}",
       "simulator/waypoints: the loop crosses a wall outside the door"},
  };
  for (const auto& [yaml, expected] : cases)
    EXPECT_NE(error_of(yaml).find(expected), std::string::npos)
        << yaml << " gave '" << error_of(yaml) << "'";
  const std::pair<const char*, const char*> more[] = {
      {"simulator: {camera_height: 2.5}", "simulator/camera_height"},
      {"simulator: {door_width: 6}", "simulator/door_width"},
      {"simulator: {frame_rate: 0}", "simulator/frame_rate"},
      {"simulator: {waypoints: 3}", "simulator/waypoints"},
  };
  for (const auto& [yaml, expected] : more)
    EXPECT_NE(error_of(yaml).find(expected), std::string::npos)
        << yaml << " gave '" << error_of(yaml) << "'";
  EXPECT_EQ(error_of("simulator: {width: 16, height: 12, laps: 1}"), "");
  EXPECT_EQ(error_of("simulator: {waypoints: [2, 2, 6, 2, 6, 4, 2, 4], width: 8, height: 6}"), "");
}

TEST(SimulatorSequence, TooManyObjectsIsAClearError) {
  const std::string message = error_of("simulator: {boxes: 200, width: 4, height: 3}");
  EXPECT_NE(message.find("cannot place a box"), std::string::npos) << message;
}

TEST(SimulatorSequence, SimulatorYamlDocumentsEveryFieldWithItsDefault) {
  // config/simulator.yaml lists every field of the struct, and loading it changes nothing.
  const YamlParamSource source =
      YamlParamSource::from_file(test::repo_file("config/simulator.yaml"));
  EXPECT_EQ(source.keys(SimulatorConfig::kSection), field_names(SimulatorConfig{}));
  EXPECT_EQ(test::field_values<SimulatorConfig>(load_config<SimulatorConfig>(source)),
            test::field_values(SimulatorConfig{}));
}

}  // namespace
}  // namespace signature_slam
