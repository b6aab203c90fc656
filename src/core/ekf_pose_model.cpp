// Pose models of the EKF: retraction, odometry composition, motion Jacobians and odometry noise
// (MODEL.md section 7; thesis 5.3). Derivations of the Jacobians are written beside each one.
#include <cmath>

#include "signature_slam/ekf_models.hpp"
#include "so3.hpp"

namespace signature_slam::ekf {

Eigen::Index pose_dim(PoseModel model) {
  return model == PoseModel::kPlanar ? 3 : 6;
}

Eigen::Index noise_dim(PoseModel model) {
  return model == PoseModel::kPlanar ? 3 : 6;
}

Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

Eigen::Vector3d planar_coordinates(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return Eigen::Vector3d(T.translation().x(), T.translation().y(), std::atan2(R(1, 0), R(0, 0)));
}

Eigen::Isometry3d retract(PoseModel model, const Eigen::Isometry3d& T,
                          const Eigen::VectorXd& delta) {
  if (model == PoseModel::kPlanar) {
    const Eigen::Vector3d c = planar_coordinates(T) + delta.head<3>();
    return planar_pose(c.x(), c.y(), wrap_angle(c.z()));
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = T.translation() + delta.head<3>();
  out.linear() = normalised(T.linear() * so3_exp(delta.tail<3>()));
  return out;
}

Eigen::VectorXd local(PoseModel model, const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  if (model == PoseModel::kPlanar) {
    Eigen::Vector3d d = planar_coordinates(B) - planar_coordinates(A);
    d.z() = wrap_angle(d.z());
    return d;
  }
  Eigen::VectorXd d(6);
  d.head<3>() = B.translation() - A.translation();
  d.tail<3>() = so3_log(A.linear().transpose() * B.linear());
  return d;
}

Eigen::Isometry3d compose(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                          const Eigen::Isometry3d& u) {
  if (model == PoseModel::kPlanar) {
    const Eigen::Vector3d c = planar_coordinates(T_map_prev);
    const Eigen::Vector3d d = planar_coordinates(u);
    const double cs = std::cos(c.z());
    const double sn = std::sin(c.z());
    return planar_pose(c.x() + cs * d.x() - sn * d.y(), c.y() + sn * d.x() + cs * d.y(),
                       wrap_angle(c.z() + d.z()));
  }
  Eigen::Isometry3d out = T_map_prev * u;
  out.linear() = normalised(out.linear());
  return out;
}

Eigen::Isometry3d perturb_increment(PoseModel model, const Eigen::Isometry3d& u,
                                    const Eigen::VectorXd& w) {
  if (model == PoseModel::kPlanar) {
    const Eigen::Vector3d d = planar_coordinates(u) + w.head<3>();
    return planar_pose(d.x(), d.y(), d.z());
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = u.translation() + w.head<3>();
  out.linear() = u.linear() * so3_exp(w.tail<3>());
  return out;
}

MotionJacobians motion_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                                 const Eigen::Isometry3d& u) {
  MotionJacobians J;
  if (model == PoseModel::kPlanar) {
    // x' = x + c dx - s dy, y' = y + s dx + c dy, yaw' = yaw + dyaw (c, s of yaw).
    const double yaw = planar_coordinates(T_map_prev).z();
    const Eigen::Vector3d d = planar_coordinates(u);
    const double cs = std::cos(yaw);
    const double sn = std::sin(yaw);
    J.F = Eigen::Matrix3d::Identity();
    J.F(0, 2) = -sn * d.x() - cs * d.y();
    J.F(1, 2) = cs * d.x() - sn * d.y();
    J.G = Eigen::Matrix3d::Identity();
    J.G.topLeftCorner<2, 2>() << cs, -sn, sn, cs;
    return J;
  }
  // p' = p + R Exp(dtheta) (dp_u + w_p) => dp' = dp - R [dp_u]x dtheta + R w_p;
  // R' = R Exp(dtheta) R_u Exp(w_r) = R R_u Exp(R_u^T dtheta + w_r) to first order.
  const Eigen::Matrix3d R = T_map_prev.linear();
  J.F = Eigen::MatrixXd::Identity(6, 6);
  J.F.block<3, 3>(0, 3) = -R * skew(u.translation());
  J.F.block<3, 3>(3, 3) = u.linear().transpose();
  J.G = Eigen::MatrixXd::Identity(6, 6);
  J.G.block<3, 3>(0, 0) = R;
  return J;
}

Eigen::MatrixXd odometry_noise(const EkfConfig& cfg, PoseModel model, const Eigen::Isometry3d& u) {
  double dist = 0.0;
  double angle = 0.0;
  if (model == PoseModel::kPlanar) {
    const Eigen::Vector3d d = planar_coordinates(u);
    dist = std::hypot(d.x(), d.y());
    angle = std::abs(d.z());
  } else {
    dist = u.translation().norm();
    angle = Eigen::AngleAxisd(u.linear()).angle();
  }
  const double st =
      cfg.odom_trans_floor + cfg.odom_trans_per_m * dist + cfg.odom_trans_per_rad * angle;
  const double sr = cfg.odom_rot_floor + cfg.odom_rot_per_rad * angle + cfg.odom_rot_per_m * dist;
  Eigen::VectorXd var(noise_dim(model));
  if (model == PoseModel::kPlanar) {
    var << st * st, st * st, sr * sr;
  } else {
    var << st * st, st * st, st * st, sr * sr, sr * sr, sr * sr;
  }
  return var.asDiagonal();
}

}  // namespace signature_slam::ekf
