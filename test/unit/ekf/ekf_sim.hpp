// A small seeded EKF-SLAM simulator for the tests: a robot drives a loop among point landmarks,
// with odometry and landmark observations drawn from the noise models the filter assumes, and
// known data association. Ground truth, the filter's estimate and dead reckoning are recorded.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam::test {

struct SimWorld {
  PoseModel model = PoseModel::kPlanar;
  double radius = 4.0;             // m, radius of the loop
  double step = 0.15;              // m, path length per frame
  int landmarks = 36;              // landmarks outside the loop, on three rings
  double laps = 1.0;               // loops driven
  int extra_steps = 25;            // frames after the loop (re-observing the first ones)
  double max_range = 4.0;          // m, camera depth limit
  double spread = 0.03;            // m, cluster std in each axis
  std::size_t points = 40;         // points per cluster
  StampNs frame_ns = 200'000'000;  // ns between frames
};

/// The Kinect on the base: 0.5 m up, 0.1 m forward, looking along the base x axis (optical
/// frame: z forward, x right, y down).
inline Eigen::Isometry3d sim_T_base_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = -Eigen::Vector3d::UnitY();
  T.linear().col(1) = -Eigen::Vector3d::UnitZ();
  T.linear().col(2) = Eigen::Vector3d::UnitX();
  T.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  return T;
}

/// True pose after travelling arc length s: a circle through the origin, heading +x, turning
/// left. The 6dof path also climbs and rolls / pitches a little.
inline Eigen::Isometry3d sim_true_pose(const SimWorld& w, double s) {
  const double a = s / w.radius;
  Eigen::Isometry3d T = ekf::planar_pose(w.radius * std::sin(a), w.radius * (1.0 - std::cos(a)), a);
  if (w.model == PoseModel::kSixDof) {
    T.translation().z() = 0.3 * std::sin(2.0 * a);
    T.linear() = T.linear() *
                 Eigen::AngleAxisd(0.15 * std::sin(3.0 * a), Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(0.1 * std::sin(2.0 * a), Eigen::Vector3d::UnitY());
  }
  return T;
}

inline std::vector<Eigen::Vector3d> sim_landmarks(const SimWorld& w, Rng& rng) {
  std::uniform_real_distribution<double> height(0.3, 0.8);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < w.landmarks; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5) / w.landmarks;
    const double r = w.radius + 0.7 + 0.8 * (i % 3);
    out.emplace_back(r * std::sin(a), w.radius - r * std::cos(a), height(rng));
  }
  return out;
}

inline Eigen::VectorXd sim_gaussian(const Eigen::MatrixXd& cov, Rng& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::VectorXd e(cov.rows());
  for (Eigen::Index i = 0; i < e.size(); ++i) e(i) = n01(rng);
  return Eigen::MatrixXd(cov.llt().matrixL()) * e;
}

struct SimFrame {
  Eigen::Isometry3d truth;
  Eigen::Isometry3d estimate;
  Eigen::Isometry3d dead_reckoning;
  Eigen::MatrixXd pose_cov;  // invariant error covariance of the pose
  int reobserved_first = 0;  // updates of landmarks first seen in the first 10 frames, after 3/4
};

struct SimRun {
  std::vector<SimFrame> frames;
  EkfCounters counters;
  double min_eigenvalue = 0.0;  // of the final joint covariance / its largest (when checked)
};

/// Runs the simulated loop; `check_psd_every` > 0 also checks the joint covariance that often.
inline SimRun run_sim(const SimWorld& w, const EkfConfig& cfg, std::uint64_t seed,
                      int check_psd_every = 0) {
  Rng rng(seed);
  const std::vector<Eigen::Vector3d> world = sim_landmarks(w, rng);
  const Eigen::Isometry3d T_bc = sim_T_base_camera();
  EkfSlam ekf(cfg, T_bc);
  const int steps =
      static_cast<int>(std::lround(w.laps * 2.0 * M_PI * w.radius / w.step)) + w.extra_steps;
  std::set<std::size_t> seen;
  std::set<std::size_t> first_ids;
  Eigen::Isometry3d dr = Eigen::Isometry3d::Identity();
  SimRun run;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Isometry3d T0 = sim_true_pose(w, (k - 1) * w.step);
    const Eigen::Isometry3d T1 = sim_true_pose(w, k * w.step);
    const Eigen::Isometry3d u_true = T0.inverse() * T1;
    const Eigen::VectorXd noise = sim_gaussian(ekf::odometry_noise(cfg, w.model, u_true), rng);
    const Eigen::Isometry3d u = ekf::perturb_increment(w.model, u_true, noise);
    const StampNs stamp = k * w.frame_ns;
    ekf.predict(u, stamp);
    dr = ekf::compose(w.model, dr, u);
    std::vector<LandmarkMeasurement> matched;
    std::vector<LandmarkMeasurement> fresh;
    SimFrame frame;
    const Eigen::Isometry3d T_cam_map = (T1 * T_bc).inverse();
    for (std::size_t i = 0; i < world.size(); ++i) {
      const Eigen::Vector3d zc = T_cam_map * world[i];
      if (zc.z() < 0.5 || zc.z() > w.max_range || std::abs(zc.x()) > 0.55 * zc.z() ||
          std::abs(zc.y()) > 0.41 * zc.z())
        continue;
      LandmarkMeasurement m;
      m.landmark_id = 100 + i;
      m.covariance = Eigen::Matrix3d::Identity() * w.spread * w.spread;
      m.n_points = w.points;
      m.frame = MeasurementFrame::kCamera;
      m.position =
          zc + sim_gaussian(ekf::measurement_noise(cfg, m.covariance, m.n_points, zc.z()), rng);
      if (seen.insert(i).second) {
        fresh.push_back(m);
        if (k <= 10) first_ids.insert(i);
      } else {
        matched.push_back(m);
        if (first_ids.count(i) > 0 && k > 3 * steps / 4) ++frame.reobserved_first;
      }
    }
    ekf.update(stamp, matched);
    ekf.add_landmarks(stamp, fresh);
    frame.truth = T1;
    frame.estimate = ekf.T_map_base();
    frame.dead_reckoning = dr;
    const Eigen::Index p = ekf::pose_dim(w.model);
    frame.pose_cov = ekf.error_covariance().topLeftCorner(p, p);
    run.frames.push_back(frame);
    if (check_psd_every > 0 && k % check_psd_every == 0) {
      const Eigen::MatrixXd P = ekf.error_covariance();
      const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
      EXPECT_GE(ev.minCoeff(), -1e-9 * ev.maxCoeff()) << "frame " << k;
    }
  }
  if (check_psd_every > 0) {
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ekf.error_covariance()).eigenvalues();
    run.min_eigenvalue = ev.minCoeff() / ev.maxCoeff();
  }
  run.counters = ekf.counters();
  return run;
}

/// Normalised estimation error squared of the pose, in the filter's invariant error coordinates.
inline double pose_nees(PoseModel model, const SimFrame& f) {
  const Eigen::VectorXd e = ekf::local(model, f.estimate, f.truth);
  return e.dot(f.pose_cov.ldlt().solve(e));
}

/// Wilson-Hilferty approximation of the chi-square quantile with k dof at standard normal z.
inline double chi2_quantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

}  // namespace signature_slam::test
