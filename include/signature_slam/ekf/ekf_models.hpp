// The motion and measurement models of the EKF (docs/model.md section 7) with their Jacobians, as
// free functions so that tests check each one against finite differences.
//
// Right-invariant error state (Barrau & Bonnabel, "An EKF-SLAM algorithm with consistency
// properties", 2015): the pose and the landmarks form one group element, and the true state is
// the estimate moved by the group exponential of the error xi on the left,
//   R = Exp(phi) R^,  p = Exp(phi) p^ + J_l(phi) rho_p,  m_i = Exp(phi) m^_i + J_l(phi) rho_i,
// with J_l the left Jacobian of SO(3). The pose error is (rho_p, phi): planar (rho_x, rho_y, phi)
// with phi about the map z axis (the base on the z = 0 plane), 6dof (rho_p, phi) in R^6; each
// landmark's error rho_i is in R^3. In these coordinates the motion Jacobian is the identity
// and the observation Jacobian does not depend on the estimated positions, so the filter never
// gains information about the unobservable global position and heading from its own
// linearisation point (Huang et al. 2010): the cause of the plain EKF's overconfidence.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "signature_slam/ekf/ekf.hpp"

namespace signature_slam::ekf {

/// Size of the pose error state: 3 (planar) or 6 (6dof).
Eigen::Index pose_dim(PoseModel model);
/// Size of the odometry noise vector: (dx, dy, dyaw) planar, (dp, dphi) 6dof.
Eigen::Index noise_dim(PoseModel model);

/// The planar pose (x, y, yaw) as an isometry on the z = 0 plane.
Eigen::Isometry3d planar_pose(double x, double y, double yaw);
/// (x, y, yaw) of a pose: its translation and the heading of its x axis in the map plane.
Eigen::Vector3d planar_coordinates(const Eigen::Isometry3d& T);

/// Size of the rotation part of the pose error: 1 (planar, about z) or 3 (6dof).
Eigen::Index rotation_dim(PoseModel model);

/// The pose moved by the error `delta` (pose_dim entries): Exp(delta) T.
Eigen::Isometry3d retract(PoseModel model, const Eigen::Isometry3d& T,
                          const Eigen::VectorXd& delta);
/// The inverse of retract: the delta with retract(model, A, delta) == B, i.e. Log(B A^-1).
Eigen::VectorXd local(PoseModel model, const Eigen::Isometry3d& A, const Eigen::Isometry3d& B);

/// The landmark part of the retraction by the pose error `delta_pose`, computed once for every
/// landmark: apply(m, rho) = Exp(phi) m + J_l(phi) rho.
struct LandmarkRetraction {
  Eigen::Matrix3d R;    // Exp(phi)
  Eigen::Matrix3d J_l;  // J_l(phi)
  Eigen::Vector3d apply(const Eigen::Vector3d& m, const Eigen::Vector3d& rho) const {
    return R * m + J_l * rho;
  }
};
LandmarkRetraction landmark_retraction(PoseModel model, const Eigen::VectorXd& delta_pose);

/// A landmark moved by the pose error `delta_pose` and its own error `rho`:
/// Exp(phi) m + J_l(phi) rho.
Eigen::Vector3d retract_landmark(PoseModel model, const Eigen::VectorXd& delta_pose,
                                 const Eigen::Vector3d& m, const Eigen::Vector3d& rho);
/// The inverse of retract_landmark in rho: J_l(phi)^-1 (m_true - Exp(phi) m).
Eigen::Vector3d local_landmark(PoseModel model, const Eigen::VectorXd& delta_pose,
                               const Eigen::Vector3d& m, const Eigen::Vector3d& m_true);

/// d(Exp(phi) x) / d(phi) at phi = 0: 3 x rotation_dim, -[x]x (6dof) or e_z x x (planar). A
/// physical error of a point is its rho plus this times phi.
Eigen::MatrixXd rotation_action(PoseModel model, const Eigen::Vector3d& x);

/// d(physical pose error) / d(pose error) at the estimate T: the physical error is planar
/// (dx, dy, dyaw) and 6dof (dp in the map frame, dtheta in the base frame, R = R^ Exp(dtheta)).
Eigen::MatrixXd physical_pose_jacobian(PoseModel model, const Eigen::Isometry3d& T);

/// T_map_curr = T_map_prev * u, the planar model using only u's x, y and yaw.
Eigen::Isometry3d compose(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                          const Eigen::Isometry3d& u);
/// An odometry increment perturbed by the noise vector `w` (noise_dim entries): planar
/// (dx, dy, dyaw) added to u's (x, y, yaw); 6dof translation + w.head(3), rotation Exp(w.tail(3))
/// on the right.
Eigen::Isometry3d perturb_increment(PoseModel model, const Eigen::Isometry3d& u,
                                    const Eigen::VectorXd& w);

/// The prediction moves the error as xi' = xi + G w: the pose rows of G (pose_dim x noise_dim)
/// at the previous estimate T_map_prev and the increment u. The error's own Jacobian is the
/// identity, for the pose and for every landmark.
Eigen::MatrixXd motion_noise_jacobian(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                                      const Eigen::Isometry3d& u);
/// d(phi in 3-D) / dw (3 x noise_dim) from G's pose rows: E_phi G_phi, the same for every
/// landmark of a prediction.
Eigen::Matrix3Xd rotation_noise_jacobian(PoseModel model, const Eigen::MatrixXd& G_pose);
/// A landmark's rows of G (3 x noise_dim): the rotation noise turns the frame in which its error
/// is expressed, [m]x G_rotation (= -rotation_action(m) G_phi).
Eigen::Matrix3Xd landmark_noise_jacobian(const Eigen::Vector3d& m,
                                         const Eigen::Matrix3Xd& G_rotation);

/// Covariance of the noise w of the increment u: diagonal, translation std
/// floor + per_m d + per_rad |a| and rotation std floor + per_rad |a| + per_m d, with d the
/// distance and a the angle of u (planar: its yaw).
Eigen::MatrixXd odometry_noise(const EkfConfig& cfg, PoseModel model, const Eigen::Isometry3d& u);

/// z = T_map_base^-1 m, the landmark in the base frame.
Eigen::Vector3d observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& m_map);

struct ObservationJacobians {
  Eigen::MatrixXd H_pose;      // dz / d(pose error), 3 x pose_dim
  Eigen::Matrix3d H_landmark;  // dz / d(rho of the landmark), 3 x 3
};
ObservationJacobians observation_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base);

/// m = T_map_base z, the inverse measurement model.
Eigen::Vector3d inverse_observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& z_base);

struct InverseJacobians {
  Eigen::MatrixXd G_pose;  // d(rho of the new landmark) / d(pose error), 3 x pose_dim
  Eigen::Matrix3d G_z;     // d(rho of the new landmark) / dz, 3 x 3
};
InverseJacobians inverse_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base);

/// Sensor noise std at camera depth `depth`: meas_floor + meas_depth_coeff depth^2
/// (Khoshelham & Elberink 2012 give 1.425e-3 z^2 m for the Kinect).
double sensor_noise_std(const EkfConfig& cfg, double depth);

/// Noise of a cluster mean in its own frame:
///   (meas_view_share + 1 / n_points) spread + sensor_noise_std^2 I.
Eigen::Matrix3d measurement_noise(const EkfConfig& cfg, const Eigen::Matrix3d& spread,
                                  std::size_t n_points, double depth);

}  // namespace signature_slam::ekf
