// Shared helpers of the EkfSlam test suites: measurements, a filter with a correlated state, and
// a snapshot of the state to check that rejected input leaves it unchanged.
#pragma once

#include <gtest/gtest.h>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam::test {

inline constexpr StampNs kSecond = 1'000'000'000;

inline LandmarkMeasurement base_measurement(std::uint64_t id, const Eigen::Vector3d& z) {
  LandmarkMeasurement m;
  m.landmark_id = id;
  m.position = z;
  m.covariance = Eigen::Vector3d(0.02, 0.03, 0.01).asDiagonal();
  m.n_points = 50;
  m.frame = MeasurementFrame::kBase;
  return m;
}

// A filter with a correlated state: moved, three landmarks added and re-observed.
inline EkfSlam correlated_filter(const EkfConfig& cfg) {
  EkfSlam ekf(cfg);
  ekf.add_landmarks(0, {base_measurement(1, {2.0, 0.5, 0.3}), base_measurement(2, {3.0, -1.0, 0.6}),
                        base_measurement(3, {1.5, 1.2, 0.2})});
  ekf.predict(ekf::planar_pose(0.4, 0.1, 0.2), kSecond);
  ekf.update(kSecond, {base_measurement(1, ekf::observe(ekf.T_map_base(), {2.02, 0.49, 0.3}))});
  ekf.predict(ekf::planar_pose(0.3, -0.05, -0.1), 2 * kSecond);
  return ekf;
}

struct Snapshot {
  Eigen::Isometry3d T;
  Eigen::MatrixXd P;
  std::vector<std::uint64_t> ids;
  std::vector<Eigen::Vector3d> positions;

  explicit Snapshot(const EkfSlam& e)
      : T(e.T_map_base()), P(e.error_covariance()), ids(e.landmark_ids()) {
    for (std::uint64_t id : ids) positions.push_back(e.landmark_position(id));
  }
  void expect_same(const EkfSlam& e) const {
    EXPECT_TRUE(e.T_map_base().isApprox(T, 0.0));
    EXPECT_EQ(e.error_covariance(), P);
    ASSERT_EQ(e.landmark_ids(), ids);
    for (std::size_t i = 0; i < ids.size(); ++i)
      EXPECT_EQ(e.landmark_position(ids[i]), positions[i]);
  }
};

}  // namespace signature_slam::test
