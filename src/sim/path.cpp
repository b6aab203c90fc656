// The robot's loop (a circle or a closed Catmull-Rom spline driven at constant speed) and its
// drifting planar odometry.
#include <algorithm>
#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

constexpr int kSamplesPerSegment = 256;  // arc-length table resolution

Eigen::Isometry3d planar_pose(const Eigen::Vector2d& p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace

LoopPath LoopPath::circle(const Eigen::Vector2d& centre, double radius) {
  LoopPath path;
  path.is_circle_ = true;
  path.centre_ = centre;
  path.radius_ = radius;
  path.length_ = 2.0 * M_PI * radius;
  return path;
}

LoopPath LoopPath::through(const std::vector<Eigen::Vector2d>& waypoints) {
  LoopPath path;
  path.knots_ = waypoints;
  const std::size_t segments = waypoints.size();
  path.table_u_.push_back(0.0);
  path.table_s_.push_back(0.0);
  Eigen::Vector2d prev = path.point(0.0);
  for (std::size_t j = 1; j <= segments * kSamplesPerSegment; ++j) {
    const double u = static_cast<double>(j) / kSamplesPerSegment;
    const Eigen::Vector2d p = path.point(std::min(u, static_cast<double>(segments) - 1e-12));
    path.table_u_.push_back(u);
    path.table_s_.push_back(path.table_s_.back() + (p - prev).norm());
    prev = p;
  }
  path.length_ = path.table_s_.back();
  return path;
}

namespace {

// The four knots around segment floor(u) of a closed loop and the position t in [0, 1) on it.
struct Segment {
  Eigen::Vector2d p0, p1, p2, p3;
  double t;
};

Segment segment(const std::vector<Eigen::Vector2d>& knots, double u) {
  const std::size_t n = knots.size();
  const auto i = static_cast<std::size_t>(std::floor(u));
  return {knots[(i + n - 1) % n], knots[i % n], knots[(i + 1) % n], knots[(i + 2) % n],
          u - static_cast<double>(i)};
}

}  // namespace

// Uniform closed Catmull-Rom: segment i runs from knot i to knot i + 1 (indices modulo n).
Eigen::Vector2d LoopPath::point(double u) const {
  const auto [p0, p1, p2, p3, t] = segment(knots_, u);
  return 0.5 * (2.0 * p1 + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t +
                (3.0 * p1 - p0 - 3.0 * p2 + p3) * t * t * t);
}

Eigen::Vector2d LoopPath::tangent(double u) const {
  const auto [p0, p1, p2, p3, t] = segment(knots_, u);
  return 0.5 * ((p2 - p0) + 2.0 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t +
                3.0 * (3.0 * p1 - p0 - 3.0 * p2 + p3) * t * t);
}

double LoopPath::parameter_at(double s) const {
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const std::size_t j = std::clamp<std::size_t>(it - table_s_.begin(), 1, table_s_.size() - 1);
  const double span = table_s_[j] - table_s_[j - 1];
  const double w = span > 0.0 ? (s - table_s_[j - 1]) / span : 0.0;
  return std::min(table_u_[j - 1] + w * (table_u_[j] - table_u_[j - 1]),
                  static_cast<double>(knots_.size()) - 1e-12);
}

Eigen::Isometry3d LoopPath::pose_at(double s) const {
  s = std::fmod(s, length_);
  if (s < 0.0) s += length_;
  if (is_circle_) {
    const double theta = s / radius_;  // counter-clockwise
    return planar_pose(centre_ + radius_ * Eigen::Vector2d(std::cos(theta), std::sin(theta)),
                       theta + M_PI / 2.0);
  }
  const double u = parameter_at(s);
  const Eigen::Vector2d d = tangent(u);
  return planar_pose(point(u), std::atan2(d.y(), d.x()));
}

Odometry::Odometry(const Validated<SimulatorConfig>& cfg, const Eigen::Isometry3d& T_odom_base0)
    : translation_noise_(cfg->odom_translation_noise),
      rotation_noise_(cfg->odom_rotation_noise),
      rotation_per_metre_(cfg->odom_rotation_per_metre),
      T_odom_base_(T_odom_base0) {}

const Eigen::Isometry3d& Odometry::advance(const Eigen::Isometry3d& T_prev_next, Rng& rng) {
  const Eigen::Vector2d step = T_prev_next.translation().head<2>();
  const double dyaw = std::atan2(T_prev_next.linear()(1, 0), T_prev_next.linear()(0, 0));
  const double d = step.norm();
  std::normal_distribution<double> unit(0.0, 1.0);
  const double ex = translation_noise_ * d * unit(rng);
  const double ey = translation_noise_ * d * unit(rng);
  const double eyaw = (rotation_noise_ * std::abs(dyaw) + rotation_per_metre_ * d) * unit(rng);
  T_odom_base_ = T_odom_base_ * planar_pose(step + Eigen::Vector2d(ex, ey), dyaw + eyaw);
  return T_odom_base_;
}

}  // namespace signature_slam
