// EkfSlam: construction, prediction (docs/model.md section 7), accessors and the storage of the
// joint covariance (its lower triangle only, so that every update keeps it exactly symmetric).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam {
namespace {

constexpr Eigen::Index kInitialLandmarkCapacity = 16;

void require_rigid(const Eigen::Isometry3d& T, const std::string& what) {
  const Eigen::Matrix4d M = T.matrix();
  if (!M.allFinite()) throw std::invalid_argument(what + ": not finite (NaN or infinity)");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const bool orthonormal =
      (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6;
  const bool last_row = M.row(3).isApprox(Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0));
  if (!orthonormal || R.determinant() <= 0.0 || !last_row) {
    throw std::invalid_argument(what + ": not a rigid transform (rotation not orthonormal)");
  }
}

}  // namespace

EkfSlam::EkfSlam(Validated<EkfConfig> config, const Eigen::Isometry3d& T_base_camera)
    : config_(*config), T_base_camera_(T_base_camera) {
  require_rigid(T_base_camera, "EkfSlam: T_base_camera");
  model_ = config_.model();
  pose_dim_ = ekf::pose_dim(model_);
  rotation_row_ = pose_dim_ - ekf::rotation_dim(model_);
  dim_ = pose_dim_;
  const Eigen::Index capacity = pose_dim_ + 3 * std::min<Eigen::Index>(config_.max_active_landmarks,
                                                                       kInitialLandmarkCapacity);
  P_ = Eigen::MatrixXd::Zero(capacity, capacity);
}

void EkfSlam::set_T_base_camera(const Eigen::Isometry3d& T_base_camera) {
  require_rigid(T_base_camera, "EkfSlam::set_T_base_camera");
  T_base_camera_ = T_base_camera;
}

void EkfSlam::check_stamp(StampNs stamp, const char* what) const {
  if (last_stamp_ && stamp < *last_stamp_) {
    throw std::invalid_argument(std::string("EkfSlam::") + what + ": stamp " +
                                std::to_string(stamp) + " ns is before the last one (" +
                                std::to_string(*last_stamp_) + " ns)");
  }
}

void EkfSlam::predict(const Eigen::Isometry3d& T_prev_curr, StampNs stamp) {
  require_rigid(T_prev_curr, "EkfSlam::predict: odometry increment T_prev_curr");
  check_stamp(stamp, "predict");
  // The invariant error's Jacobian is the identity, so P' = P + G Q G^T with G's pose rows and
  // each landmark's rows (ekf_models.hpp): a rank-noise_dim update of the lower triangle.
  const Eigen::MatrixXd G_pose = ekf::motion_noise_jacobian(model_, T_map_base_, T_prev_curr);
  const Eigen::VectorXd q_std =
      ekf::odometry_noise(config_, model_, T_prev_curr).diagonal().cwiseSqrt();
  const Eigen::Matrix3Xd G_rotation = ekf::rotation_noise_jacobian(model_, G_pose);
  Eigen::MatrixXd L(dim_, G_pose.cols());
  L.topRows(pose_dim_) = G_pose;
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    L.middleRows(pose_dim_ + 3 * static_cast<Eigen::Index>(i), 3) =
        ekf::landmark_noise_jacobian(positions_[i], G_rotation);
  }
  L = L * q_std.asDiagonal();
  P_.topLeftCorner(dim_, dim_).selfadjointView<Eigen::Lower>().rankUpdate(L);
  T_map_base_ = ekf::compose(model_, T_map_base_, T_prev_curr);
  last_stamp_ = stamp;
  ++counters_.predictions;
}

Eigen::MatrixXd EkfSlam::pose_covariance() const {
  const Eigen::MatrixXd J = ekf::physical_pose_jacobian(model_, T_map_base_);
  const Eigen::MatrixXd P = P_.topLeftCorner(pose_dim_, pose_dim_).selfadjointView<Eigen::Lower>();
  return J * P * J.transpose();
}

Eigen::MatrixXd EkfSlam::error_covariance() const {
  return P_.topLeftCorner(dim_, dim_).selfadjointView<Eigen::Lower>();
}

void EkfSlam::add_known_landmark(std::uint64_t id, const Eigen::Vector3d& position,
                                 const Eigen::Matrix3d& covariance) {
  const std::string what = "add_known_landmark " + std::to_string(id) + ": ";
  if (knows_landmark(id)) throw std::invalid_argument(what + "the filter already knows this id");
  if (!position.allFinite()) throw std::invalid_argument(what + "position not finite");
  const bool symmetric =
      covariance.allFinite() && (covariance - covariance.transpose()).cwiseAbs().maxCoeff() <=
                                    1e-12 * std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if (!symmetric || Eigen::LLT<Eigen::Matrix3d>(covariance).info() != Eigen::Success) {
    throw std::invalid_argument(what + "covariance not symmetric positive definite");
  }
  dormant_[id] = {position, covariance};
}

void EkfSlam::reset_pose(const Eigen::Isometry3d& T_map_base, const Eigen::MatrixXd& covariance) {
  require_rigid(T_map_base, "EkfSlam::reset_pose: T_map_base");
  const std::string what = "EkfSlam::reset_pose: covariance ";
  if (covariance.rows() != pose_dim_ || covariance.cols() != pose_dim_) {
    throw std::invalid_argument(what + "must be " + std::to_string(pose_dim_) + " x " +
                                std::to_string(pose_dim_));
  }
  const double scale = std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if (!covariance.allFinite() ||
      (covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale ||
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(covariance, Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff() < -1e-12 * scale) {
    throw std::invalid_argument(what + "must be finite, symmetric and positive semi-definite");
  }
  EkfFrameResult ignored;
  while (!slot_ids_.empty()) evict_slot(slot_ids_.size() - 1, ignored);
  counters_.evicted -= ignored.evicted.size();  // made dormant by the reset, not by age
  const Eigen::Vector3d planar = ekf::planar_coordinates(T_map_base);
  T_map_base_ = model_ == PoseModel::kPlanar ? ekf::planar_pose(planar.x(), planar.y(), planar.z())
                                             : T_map_base;
  P_.topLeftCorner(pose_dim_, pose_dim_) = 0.5 * (covariance + covariance.transpose());
}

const EkfSlam::Estimate& EkfSlam::dormant(std::uint64_t id) const {
  const auto it = dormant_.find(id);
  if (it == dormant_.end()) {
    throw std::out_of_range("EkfSlam: landmark " + std::to_string(id) + " is not known");
  }
  return it->second;
}

Eigen::Vector3d EkfSlam::landmark_position(std::uint64_t id) const {
  const auto it = slots_.find(id);
  return it != slots_.end() ? positions_[it->second] : dormant(id).position;
}

Eigen::Matrix3d EkfSlam::landmark_covariance(std::uint64_t id) const {
  const auto it = slots_.find(id);
  return it != slots_.end() ? physical_covariance(it->second) : dormant(id).covariance;
}

Eigen::Matrix3d EkfSlam::physical_covariance(std::size_t slot) const {
  // The physical error of the landmark is dm = rho_m + A phi (A = rotation_action(m)); the
  // landmark's rows come after phi's, so its block with phi is in the stored lower triangle.
  const Eigen::Index c = pose_dim_ + 3 * static_cast<Eigen::Index>(slot);
  const Eigen::Index r = pose_dim_ - rotation_row_;
  const Eigen::MatrixXd A = ekf::rotation_action(model_, positions_[slot]);
  const Eigen::Matrix3d P_mm = P_.block<3, 3>(c, c).selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd P_phi =
      P_.block(rotation_row_, rotation_row_, r, r).selfadjointView<Eigen::Lower>();
  const Eigen::Matrix3d P_m_phi_At = P_.block(c, rotation_row_, 3, r) * A.transpose();
  return P_mm + P_m_phi_At + P_m_phi_At.transpose() + A * P_phi * A.transpose();
}

void EkfSlam::reserve(Eigen::Index dim) {
  if (P_.rows() >= dim) return;
  const Eigen::Index max_dim =
      pose_dim_ + 3 * static_cast<Eigen::Index>(config_.max_active_landmarks);
  const Eigen::Index capacity = std::max(dim, std::min(2 * P_.rows(), max_dim));
  P_.conservativeResize(capacity, capacity);
}

Eigen::MatrixXd EkfSlam::sym_cols(Eigen::Index c0, Eigen::Index w) const {
  Eigen::MatrixXd out(dim_, w);
  for (Eigen::Index k = 0; k < w; ++k) {
    const Eigen::Index c = c0 + k;
    out.col(k).tail(dim_ - c) = P_.col(c).segment(c, dim_ - c);
    out.col(k).head(c) = P_.row(c).head(c).transpose();
  }
  return out;
}

void EkfSlam::set_sym_cols(Eigen::Index c0, const Eigen::MatrixXd& cols) {
  for (Eigen::Index k = 0; k < cols.cols(); ++k) {
    const Eigen::Index c = c0 + k;
    P_.col(c).segment(c, dim_ - c) = cols.col(k).tail(dim_ - c);
    P_.row(c).head(c) = cols.col(k).head(c).transpose();
  }
}

void EkfSlam::count(MeasurementStatus status) {
  switch (status) {
    case MeasurementStatus::kAccepted:
      ++counters_.accepted;
      break;
    case MeasurementStatus::kAdded:
      ++counters_.added;
      break;
    case MeasurementStatus::kReinserted:
      ++counters_.reinserted;
      break;
    case MeasurementStatus::kGated:
      ++counters_.gated;
      break;
    case MeasurementStatus::kInvalid:
      ++counters_.invalid;
      break;
    case MeasurementStatus::kUnknownLandmark:
      ++counters_.unknown;
      break;
    case MeasurementStatus::kDuplicate:
      ++counters_.duplicate;
      break;
    case MeasurementStatus::kStateFull:
      ++counters_.state_full;
      break;
  }
}

}  // namespace signature_slam
