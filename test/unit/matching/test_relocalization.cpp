// Global relocalisation on constructed landmark sets with known transforms: exact answers without
// noise, outliers on both sides, symmetric layouts refused, an unrelated map refused, the
// covariance of the fit against its closed form, and the signature-only divergences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "common/random_landmarks.hpp"
#include "signature_slam/ekf/ekf_models.hpp"
#include "signature_slam/matching/relocalization.hpp"

namespace signature_slam {
namespace {

constexpr int kBins = 9;

// A landmark whose colour is mostly bin `colour`, with axis stds size, 0.8 size, 0.6 size
// turned by `yaw` about z, at `mean`.
Landmark object(std::uint64_t id, const Eigen::Vector3d& mean, int colour, double size,
                double lambda = 2.0, double yaw = 0.0) {
  Landmark lm;
  lm.id = id;
  lm.mean = mean.cast<float>();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d sd(size, 0.8 * size, 0.6 * size);
  lm.covariance = (R * sd.cwiseAbs2().asDiagonal() * R.transpose()).cast<float>();
  lm.colour_probs = Eigen::VectorXf::Constant(kBins, 0.02f);
  lm.colour_probs[colour % kBins] += 1.0f - 0.02f * kBins;
  lm.lambda = static_cast<float>(lambda);
  lm.weight = 200.0f;
  lm.first_seen = lm.last_seen = 1;
  lm.observations = 1;
  return lm;
}

// Ten objects of a room 8 x 6 m, on the floor (means 0.1-0.35 m high), of distinct colours
// and sizes where possible.
std::vector<Landmark> room(std::uint64_t seed = 3) {
  std::vector<Landmark> map;
  Rng rng(seed);
  std::uniform_real_distribution<double> x(0.5, 7.5), y(0.5, 5.5), h(0.1, 0.35), s(0.06, 0.15);
  for (std::uint64_t i = 0; i < 10; ++i) {
    map.push_back(object(100 + i, {x(rng), y(rng), h(rng)}, static_cast<int>(i), s(rng),
                         1.0 + 0.3 * static_cast<double>(i % 4), x(rng)));
  }
  return map;
}

// The landmarks as seen from a frame in which the map is T_query_map: positions and shapes
// moved, ids from 1.
std::vector<QueryLandmark> seen(const std::vector<Landmark>& landmarks,
                                const Eigen::Isometry3d& T_query_map, double std = 0.02) {
  std::vector<QueryLandmark> out;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    Landmark lm = landmarks[i];
    const Eigen::Matrix3d R = T_query_map.linear();
    lm.id = i + 1;
    lm.mean = (T_query_map * lm.mean.cast<double>()).cast<float>();
    lm.covariance = (R * lm.covariance.cast<double>() * R.transpose()).cast<float>();
    out.push_back({lm, std * std * Eigen::Matrix3d::Identity()});
  }
  return out;
}

Relocalizer planar() {
  return Relocalizer(RelocalizationConfig(), DecisionConfig(), PoseModel::kPlanar);
}

double yaw(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

TEST(Relocalization, FindsTheExactPlanarTransformOfAPartialView) {
  // Five of the ten objects, seen from a robot at (3, 2) facing 2 rad: the query frame is the
  // robot's, T_map_query its pose. Without noise the fit is exact.
  const std::vector<Landmark> map = room();
  const Eigen::Isometry3d T_map_query = ekf::planar_pose(3.0, 2.0, 2.0);
  const std::vector<Landmark> part(map.begin() + 2, map.begin() + 7);
  const RelocalizationResult r = planar().search(seen(part, T_map_query.inverse()), map, 1e-4);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(r.T_map_query.isApprox(T_map_query, 1e-6)) << r.T_map_query.matrix();
  ASSERT_EQ(r.matches.size(), 5u);
  for (const auto& [query_id, map_id] : r.matches) EXPECT_EQ(map_id, 100 + query_id + 1);
  EXPECT_EQ(r.rival_matches, 0u);
}

TEST(Relocalization, OutliersOnBothSidesAreLeftOut) {
  // Six of the room's objects with noise of 3 cm, plus two objects the map does not hold (of
  // colours the room has); the map also holds four objects never seen. The pose comes out within
  // the noise and the two strangers are not matched.
  const std::vector<Landmark> map = room();
  const Eigen::Isometry3d T_map_query = ekf::planar_pose(6.0, 1.0, -2.5);
  std::vector<Landmark> part(map.begin(), map.begin() + 6);
  part.push_back(object(900, {1.0, 5.0, 0.2}, 2, 0.1));
  part.push_back(object(901, {7.0, 3.0, 0.2}, 4, 0.1));
  Rng rng(7);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  for (Landmark& lm : part) lm.mean += Eigen::Vector3f(noise(rng), noise(rng), 0.0f);
  const RelocalizationResult r = planar().search(seen(part, T_map_query.inverse()), map, 1e-3);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_LT((r.T_map_query.translation() - T_map_query.translation()).norm(), 0.05);
  EXPECT_LT(std::abs(yaw(r.T_map_query.inverse() * T_map_query)), 0.02);
  EXPECT_EQ(r.matches.size(), 6u);
  for (const auto& [query_id, map_id] : r.matches) EXPECT_LE(query_id, 6u);
}

TEST(Relocalization, SixDofTransformWithTiltIsExact) {
  const std::vector<Landmark> map = room();
  Eigen::Isometry3d T_map_query = Eigen::Isometry3d::Identity();
  T_map_query.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.4, 1.0).normalized()).toRotationMatrix();
  T_map_query.translation() = Eigen::Vector3d(1.0, -2.0, 0.6);
  const Relocalizer six(RelocalizationConfig(), DecisionConfig(), PoseModel::kSixDof);
  const std::vector<Landmark> part(map.begin() + 1, map.begin() + 6);
  const RelocalizationResult r = six.search(seen(part, T_map_query.inverse(), 0.002), map, 1e-6);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(r.T_map_query.isApprox(T_map_query, 1e-6)) << r.T_map_query.matrix();
  EXPECT_EQ(r.covariance.rows(), 6);
}

TEST(Relocalization, SymmetricLayoutsAreRefused) {
  // Four identical round objects at the corners of a square: each quarter turn about its centre
  // explains all four, so no pose is the pose. Three at the corners of an equilateral triangle:
  // the same with thirds. A fifth object of another colour at one side breaks the symmetry.
  const auto round = [](std::uint64_t id, double x, double y, int colour = 0) {
    Landmark lm = object(id, {x, y, 0.2}, colour, 0.1);
    lm.covariance = Eigen::Matrix3f::Identity() * 0.01f;
    return lm;
  };
  const std::vector<Landmark> square = {round(1, 2, 2), round(2, 4, 2), round(3, 4, 4),
                                        round(4, 2, 4)};
  const Eigen::Isometry3d T_map_query = ekf::planar_pose(3.2, 2.9, 0.4);
  RelocalizationResult r = planar().search(seen(square, T_map_query.inverse()), square, 1e-4);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("ambiguous"), std::string::npos) << r.message;
  EXPECT_EQ(r.rival_matches, 4u);

  const double c = std::cos(2 * M_PI / 3), s = std::sin(2 * M_PI / 3);
  const std::vector<Landmark> triangle = {round(1, 3 + 1, 3), round(2, 3 + c, 3 + s),
                                          round(3, 3 + c, 3 - s)};
  r = planar().search(seen(triangle, T_map_query.inverse()), triangle, 1e-4);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("ambiguous"), std::string::npos) << r.message;

  std::vector<Landmark> broken = square;
  broken.push_back(round(5, 3, 1, 5));
  r = planar().search(seen(broken, T_map_query.inverse()), broken, 1e-4);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(r.T_map_query.isApprox(T_map_query, 1e-6));
}

TEST(Relocalization, AnUnrelatedMapIsRefused) {
  // Rooms made alike (the same ten colours and sizes of the same range, other places): every
  // object has a counterpart of its colour, and the layouts still differ. And landmarks of random
  // signatures and places. Over 20 rooms of each kind no transform is accepted.
  const std::vector<Landmark> map = room();
  for (std::uint64_t seed = 10; seed < 30; ++seed) {
    const std::vector<Landmark> other = room(seed);
    const std::vector<Landmark> part(other.begin(), other.begin() + 8);
    const RelocalizationResult r =
        planar().search(seen(part, ekf::planar_pose(1.0, 2.0, 0.5)), map, 1e-3);
    EXPECT_FALSE(r.found) << "seed " << seed << ": " << r.message;
  }
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    std::vector<Landmark> other;
    for (int i = 0; i < 8; ++i) {
      Landmark lm = test::random_landmark(rng, kBins, 8.0);
      lm.mean.z() = 0.25f;
      other.push_back(lm);
    }
    const RelocalizationResult r =
        planar().search(seen(other, Eigen::Isometry3d::Identity()), map, 1e-3);
    EXPECT_FALSE(r.found) << "seed " << seed << ": " << r.message;
  }
}

TEST(Relocalization, SaysWhyNothingWasFound) {
  const std::vector<Landmark> map = room();
  const auto query = seen(map, Eigen::Isometry3d::Identity());
  EXPECT_EQ(planar().search(query, {}, 1e-4).message, "the map is empty: nothing to match");
  const std::vector<QueryLandmark> two(query.begin(), query.begin() + 2);
  EXPECT_EQ(planar().search(two, map, 1e-4).message, "2 landmarks in view, 3 needed");
  // Three in a line fix a planar pose but not a 6-DoF one (the roll about the line is free).
  std::vector<Landmark> line = {object(1, {1, 1, 0.2}, 0, 0.1), object(2, {2, 1, 0.2}, 1, 0.1),
                                object(3, {3, 1, 0.2}, 2, 0.1)};
  const Relocalizer six(RelocalizationConfig(), DecisionConfig(), PoseModel::kSixDof);
  EXPECT_FALSE(six.search(seen(line, Eigen::Isometry3d::Identity()), line, 1e-4).found);
  EXPECT_TRUE(planar().search(seen(line, Eigen::Isometry3d::Identity()), line, 1e-4).found);
}

TEST(Relocalization, CovarianceIsTheInverseInformationOfTheMatches) {
  // Four objects at (3 +- d, 3) and (3, 3 +- d), d = 1, seen from the map's origin (the query
  // frame is the map frame), each pair with variance s^2 = 0.01 + 0.0004 per axis. The
  // information of the x, y rows J = [1 0 -y; 0 1 x] summed over the four is
  //   [4 0 -12; 0 4 12; -12 12 4 (9 + 9) + 4 d^2] / s^2 ,
  // whose inverse is the covariance of (rho_x, rho_y, phi).
  const std::vector<Landmark> cross = {
      object(1, {4, 3, 0.2}, 0, 0.1), object(2, {3, 4, 0.2}, 1, 0.1),
      object(3, {2, 3, 0.2}, 2, 0.1), object(4, {3, 2, 0.2}, 3, 0.1)};
  const auto query = seen(cross, Eigen::Isometry3d::Identity(), 0.1);
  // At the defaults this is too imprecise to be taken (heading std 2.9 degrees).
  RelocalizationResult r = planar().search(query, cross, 0.0004);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("not precise enough"), std::string::npos) << r.message;
  RelocalizationConfig loose;
  loose.max_position_std = 1.0;
  loose.max_heading_std = 1.0;
  r = Relocalizer(loose, DecisionConfig(), PoseModel::kPlanar).search(query, cross, 0.0004);
  ASSERT_TRUE(r.found) << r.message;
  const double s2 = 0.0104;
  Eigen::Matrix3d information;
  information << 4, 0, -12, 0, 4, 12, -12, 12, 4 * 18 + 4;
  const Eigen::Matrix3d expected = (information / s2).inverse();
  EXPECT_TRUE(r.covariance.isApprox(expected, 1e-9)) << r.covariance << "\n" << expected;
  // At the centroid (3, 3) the position error rho + e_z x (3, 3) phi has the covariance
  // s^2 / 4 I (the cross terms cancel), the heading the std sqrt(s^2 / (4 d^2)) = 0.051 rad.
  EXPECT_NEAR(r.position_std, std::sqrt(s2 / 4), 1e-9);
  EXPECT_NEAR(r.heading_std, std::sqrt(expected(2, 2)), 1e-12);
  EXPECT_NEAR(r.heading_std, std::sqrt(s2 / 4), 1e-9);
}

TEST(Relocalization, OdometryDriftSharedByTheQueryDoesNotAverageOut) {
  // The cross of the test above, each pair with variance s^2 per axis, every query landmark seen
  // at the same earlier frame: the odometry's drift since then is one displacement of all four.
  // A shared translation of variance D is indistinguishable from the pose's own: at the centroid
  // the position variance is s^2 / 4 + D, not (s^2 + D) / 4; the heading is not affected. A
  // shared heading drift of variance h about the robot (the origin, where the increments were)
  // turns all four about it: the heading variance is s^2 / (4 d^2) + h, and the position at the
  // robot, which such a turn does not move, is as without it.
  const std::vector<Landmark> cross = {
      object(1, {4, 3, 0.2}, 0, 0.1), object(2, {3, 4, 0.2}, 1, 0.1),
      object(3, {2, 3, 0.2}, 2, 0.1), object(4, {3, 2, 0.2}, 3, 0.1)};
  RelocalizationConfig loose;
  loose.max_position_std = 1.0;
  loose.max_heading_std = 1.0;
  const Relocalizer relocalizer(loose, DecisionConfig(), PoseModel::kPlanar);
  const double s2 = 0.0104;
  const double D = 0.0025;
  auto query = seen(cross, Eigen::Isometry3d::Identity(), 0.1);
  for (QueryLandmark& q : query) q.drift.translation = D;
  RelocalizationResult r = relocalizer.search(query, cross, 0.0004);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.position_std, std::sqrt(s2 / 4 + D), 1e-9);
  EXPECT_NEAR(r.heading_std, std::sqrt(s2 / 4), 1e-9);

  const Eigen::Vector3d robot = Eigen::Vector3d::Zero();
  const RelocalizationResult still =
      relocalizer.search(seen(cross, Eigen::Isometry3d::Identity(), 0.1), cross, 0.0004, robot);
  const double h = 0.0009;
  query = seen(cross, Eigen::Isometry3d::Identity(), 0.1);
  for (QueryLandmark& q : query) q.drift.add(0.0, h, robot);
  r = relocalizer.search(query, cross, 0.0004, robot);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.heading_std, std::sqrt(s2 / 4 + h), 1e-9);
  EXPECT_NEAR(r.position_std, still.position_std, 1e-9);

  // Two seen then and two seen now (no drift since): the later two are not displaced with the
  // earlier ones, so the position is better fixed than when all four drifted, worse than when
  // none did.
  query = seen(cross, Eigen::Isometry3d::Identity(), 0.1);
  for (std::size_t i = 0; i < 2; ++i) query[i].drift.translation = D;
  for (std::size_t i = 2; i < 4; ++i) query[i].landmark.last_seen = 2;
  r = relocalizer.search(query, cross, 0.0004);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_GT(r.position_std, std::sqrt(s2 / 4) + 1e-3);
  EXPECT_LT(r.position_std, std::sqrt(s2 / 4 + D) - 1e-3);
}

TEST(Relocalization, SignatureDivergencesIgnoreTheRigidMotion) {
  // Turned and moved anywhere, a signature compares the same; at the best rotation (the shapes'
  // axes aligned) and the same mean it equals the decision layer's divergences.
  const Landmark a = object(1, {1, 2, 0.3}, 4, 0.12, 1.5, 0.3);
  Landmark b = object(2, {5, -1, 0.3}, 4, 0.09, 2.5, 1.2);
  const DivergenceVector d = signature_divergences(a.view(), b.view(), true);
  Landmark aligned = object(3, {5, -1, 0.3}, 4, 0.12, 1.5, 1.2);
  const DivergenceVector full = divergences(aligned.view(), b.view());
  EXPECT_NEAR(d.gaussian_kl, full.gaussian_kl, 1e-6);
  EXPECT_NEAR(d.gaussian_w2, full.gaussian_w2, 1e-6);
  EXPECT_NEAR(d.exponential_kl, full.exponential_kl, 1e-12);
  EXPECT_NEAR(d.categorical_kl, full.categorical_kl, 1e-9);
  // Sorted pairing by hand: a's variances (0.6, 0.8, 1)^2 0.12^2, b's the same times 0.09^2.
  const double r2 = std::pow(0.12 / 0.09, 2);
  EXPECT_NEAR(d.gaussian_kl, 0.5 * (3 * r2 - 3 - 3 * std::log(r2)), 1e-6);
  EXPECT_NEAR(d.gaussian_w2, std::sqrt((0.36 + 0.64 + 1.0) * std::pow(0.12 - 0.09, 2)), 1e-6);
  // A height difference counts only for frames sharing the floor.
  b.mean.z() = 0.7f;
  EXPECT_NEAR(signature_divergences(a.view(), b.view(), true).gaussian_w2,
              std::hypot(d.gaussian_w2, 0.4), 1e-6);
  EXPECT_NEAR(signature_divergences(a.view(), b.view(), false).gaussian_w2, d.gaussian_w2, 1e-6);
}

TEST(Relocalization, BadSettingsNameTheField) {
  RelocalizationConfig c;
  c.min_matches = 2;
  EXPECT_THROW(Relocalizer(c, DecisionConfig(), PoseModel::kPlanar), ConfigError);
  c = RelocalizationConfig();
  c.min_match_share = 0.0;
  EXPECT_THROW(Validated<RelocalizationConfig>{c}, ConfigError);
  c = RelocalizationConfig();
  c.window_s = -1.0;
  try {
    static_cast<void>(Validated<RelocalizationConfig>{c});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("relocalization/window_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace signature_slam
