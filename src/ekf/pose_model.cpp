// Pose models of the EKF: the invariant retraction, odometry composition, motion Jacobians and
// odometry noise (docs/model.md section 7). Each Jacobian's derivation is beside it.
#include <cmath>

#include "ekf/error.hpp"
#include "ekf/so3.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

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

Eigen::Index rotation_dim(PoseModel model) {
  return model == PoseModel::kPlanar ? 1 : 3;
}

Eigen::Isometry3d retract(PoseModel model, const Eigen::Isometry3d& T,
                          const Eigen::VectorXd& delta) {
  const Eigen::Vector3d phi = rotation_part(model, delta);
  const Eigen::Matrix3d R = so3_exp(phi);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = normalised(R * T.linear());
  out.translation() = R * T.translation() + so3_left_jacobian(phi) * translation_part(model, delta);
  if (model == PoseModel::kSixDof) return out;
  // Exact algebra keeps a planar pose planar; rebuilding it keeps rounding from tilting it.
  const Eigen::Vector3d c = planar_coordinates(out);
  return planar_pose(c.x(), c.y(), c.z());
}

Eigen::VectorXd local(PoseModel model, const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  const Eigen::Vector3d phi = so3_log(B.linear() * A.linear().transpose());
  const Eigen::Vector3d rho =
      so3_left_jacobian_inverse(phi) * (B.translation() - so3_exp(phi) * A.translation());
  Eigen::VectorXd d(pose_dim(model));
  if (model == PoseModel::kPlanar) {
    d << rho.x(), rho.y(), phi.z();
  } else {
    d << rho, phi;
  }
  return d;
}

LandmarkRetraction landmark_retraction(PoseModel model, const Eigen::VectorXd& delta_pose) {
  const Eigen::Vector3d phi = rotation_part(model, delta_pose);
  return {so3_exp(phi), so3_left_jacobian(phi)};
}

Eigen::Vector3d retract_landmark(PoseModel model, const Eigen::VectorXd& delta_pose,
                                 const Eigen::Vector3d& m, const Eigen::Vector3d& rho) {
  return landmark_retraction(model, delta_pose).apply(m, rho);
}

Eigen::Vector3d local_landmark(PoseModel model, const Eigen::VectorXd& delta_pose,
                               const Eigen::Vector3d& m, const Eigen::Vector3d& m_true) {
  const Eigen::Vector3d phi = rotation_part(model, delta_pose);
  return so3_left_jacobian_inverse(phi) * (m_true - so3_exp(phi) * m);
}

Eigen::MatrixXd rotation_action(PoseModel model, const Eigen::Vector3d& x) {
  // Exp(phi) x = x + phi x x = x - [x]x phi to first order.
  return -skew(x) * rotation_embedding(model);
}

Eigen::MatrixXd physical_pose_jacobian(PoseModel model, const Eigen::Isometry3d& T) {
  // p = p^ + rho + rotation_action(p^) phi to first order; the rotation: planar yaw = yaw^ + phi,
  // 6dof R^ Exp(dtheta) = Exp(phi) R^ gives dtheta = R^T phi.
  const Eigen::Index t = translation_dim(model);
  const Eigen::Index p = pose_dim(model);
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(p, p);
  J.topRightCorner(t, p - t) = rotation_action(model, T.translation()).topRows(t);
  if (model == PoseModel::kSixDof) J.bottomRightCorner<3, 3>() = T.linear().transpose();
  return J;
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

Eigen::MatrixXd motion_noise_jacobian(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                                      const Eigen::Isometry3d& u) {
  // Nominal R' = R R_u, p' = p + R t_u. The true state with its errors and the noise w:
  //   R' = Exp(phi) R R_u Exp(w_r) = Exp(phi + R' w_r) R'  =>  phi' = phi + R' w_r,
  //   p' = Exp(phi) p' + rho_p + R w_p = Exp(phi') p' + rho_p + R w_p + [p']x R' w_r.
  // Planar: the yaw noise is phi's (R' w_r becomes e_z w_yaw) and w_xy turns with R's 2 x 2 block.
  const Eigen::Isometry3d T1 = compose(model, T_map_prev, u);
  const Eigen::Matrix3d R = T_map_prev.linear();
  const Eigen::Index t = translation_dim(model);
  const Eigen::Index n = noise_dim(model);
  Eigen::MatrixXd G_phi = Eigen::MatrixXd::Zero(3, n);  // d phi (in 3-D) / dw
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(pose_dim(model), n);
  if (model == PoseModel::kPlanar) {
    G_phi(2, 2) = 1.0;
    G.topLeftCorner(2, 2) = R.topLeftCorner<2, 2>();
    G(2, 2) = 1.0;
  } else {
    G_phi.rightCols<3>() = T1.linear();
    G.topLeftCorner<3, 3>() = R;
    G.bottomRightCorner<3, 3>() = T1.linear();
  }
  G.topRows(t) += (skew(T1.translation()) * G_phi).topRows(t);
  return G;
}

Eigen::Matrix3Xd rotation_noise_jacobian(PoseModel model, const Eigen::MatrixXd& G_pose) {
  return rotation_embedding(model) * G_pose.bottomRows(rotation_dim(model));
}

Eigen::Matrix3Xd landmark_noise_jacobian(const Eigen::Vector3d& m,
                                         const Eigen::Matrix3Xd& G_rotation) {
  // m = Exp(phi) m^ + rho = Exp(phi') m^ + rho' with phi' = phi + dphi: rho' = rho + [m^]x dphi.
  return skew(m) * G_rotation;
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
