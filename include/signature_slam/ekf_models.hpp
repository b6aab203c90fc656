// The motion and measurement models of the EKF (MODEL.md section 7) with their Jacobians, as free
// functions so that tests check each one against finite differences.
//
// Error state of the pose: planar (x, y, yaw) with the base on the z = 0 plane; 6dof
// (dp, dtheta) with p = p_nominal + dp in the map frame and R = R_nominal Exp(dtheta).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "signature_slam/ekf.hpp"

namespace signature_slam::ekf {

/// Size of the pose error state: 3 (planar) or 6 (6dof).
Eigen::Index pose_dim(PoseModel model);
/// Size of the odometry noise vector: (dx, dy, dyaw) planar, (dp, dphi) 6dof.
Eigen::Index noise_dim(PoseModel model);

/// The planar pose (x, y, yaw) as an isometry on the z = 0 plane.
Eigen::Isometry3d planar_pose(double x, double y, double yaw);
/// (x, y, yaw) of a pose: its translation and the heading of its x axis in the map plane.
Eigen::Vector3d planar_coordinates(const Eigen::Isometry3d& T);

/// The pose moved by the error-state vector `delta` (pose_dim entries).
Eigen::Isometry3d retract(PoseModel model, const Eigen::Isometry3d& T,
                          const Eigen::VectorXd& delta);
/// The inverse of retract: the delta with retract(model, A, delta) == B (yaw wrapped to +-pi).
Eigen::VectorXd local(PoseModel model, const Eigen::Isometry3d& A, const Eigen::Isometry3d& B);

/// T_map_curr = T_map_prev * u, the planar model using only u's x, y and yaw.
Eigen::Isometry3d compose(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                          const Eigen::Isometry3d& u);
/// An odometry increment perturbed by the noise vector `w` (noise_dim entries): planar
/// (dx, dy, dyaw) added to u's (x, y, yaw); 6dof translation + w.head(3), rotation Exp(w.tail(3))
/// on the right.
Eigen::Isometry3d perturb_increment(PoseModel model, const Eigen::Isometry3d& u,
                                    const Eigen::VectorXd& w);

struct MotionJacobians {
  Eigen::MatrixXd F;  // d(pose error after) / d(pose error before), pose_dim x pose_dim
  Eigen::MatrixXd G;  // d(pose error after) / d(noise w), pose_dim x noise_dim
};
MotionJacobians motion_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_prev,
                                 const Eigen::Isometry3d& u);

/// Covariance of the noise w of the increment u: diagonal, translation std
/// floor + per_m d + per_rad |a| and rotation std floor + per_rad |a| + per_m d, with d the
/// distance and a the angle of u (planar: its yaw).
Eigen::MatrixXd odometry_noise(const EkfConfig& cfg, PoseModel model, const Eigen::Isometry3d& u);

/// z = T_map_base^-1 m, the landmark in the base frame.
Eigen::Vector3d observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& m_map);

struct ObservationJacobians {
  Eigen::MatrixXd H_pose;      // dz / d(pose error), 3 x pose_dim
  Eigen::Matrix3d H_landmark;  // dz / dm, 3 x 3
};
ObservationJacobians observation_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                           const Eigen::Vector3d& m_map);

/// m = T_map_base z, the inverse measurement model.
Eigen::Vector3d inverse_observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& z_base);

struct InverseJacobians {
  Eigen::MatrixXd G_pose;  // dm / d(pose error), 3 x pose_dim
  Eigen::Matrix3d G_z;     // dm / dz, 3 x 3
};
InverseJacobians inverse_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                   const Eigen::Vector3d& z_base);

/// Sensor noise std at camera depth `depth`: meas_floor + meas_depth_coeff depth^2
/// (Khoshelham & Elberink 2012 give 1.425e-3 z^2 m for the Kinect).
double sensor_noise_std(const EkfConfig& cfg, double depth);

/// Noise of a cluster mean in its own frame:
///   (meas_view_share + 1 / n_points) spread + sensor_noise_std^2 I.
Eigen::Matrix3d measurement_noise(const EkfConfig& cfg, const Eigen::Matrix3d& spread,
                                  std::size_t n_points, double depth);

}  // namespace signature_slam::ekf
