// EkfSlam: measurement updates, landmark insertion through the inverse measurement model and
// eviction (docs/model.md section 7). Only the pose and the observed landmark blocks of H
// are non-zero, so one update costs O(n^2) for n state entries, not O(n^3).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam {
namespace {

// A cluster spread must be finite, symmetric and positive semi-definite.
bool valid_spread(const Eigen::Matrix3d& C) {
  if (!C.allFinite()) return false;
  const double scale = std::max(1.0, C.cwiseAbs().maxCoeff());
  if ((C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C, Eigen::EigenvaluesOnly)
             .eigenvalues()
             .minCoeff() >= -1e-12 * scale;
}

}  // namespace

std::optional<EkfSlam::Prepared> EkfSlam::prepare(const LandmarkMeasurement& m) const {
  if (!m.position.allFinite() || m.n_points == 0 || !valid_spread(m.covariance)) {
    return std::nullopt;
  }
  const Eigen::Matrix3d R_bc = T_base_camera_.linear();
  Prepared p;
  if (m.frame == MeasurementFrame::kCamera) {
    p.z = T_base_camera_ * m.position;
    p.R = R_bc * ekf::measurement_noise(config_, m.covariance, m.n_points, m.position.z()) *
          R_bc.transpose();
  } else {
    const double depth = (T_base_camera_.inverse() * m.position).z();
    p.z = m.position;
    p.R = ekf::measurement_noise(config_, m.covariance, m.n_points, depth);
  }
  // Finite input can still overflow (a depth of 1e160 m squares to infinity).
  if (!p.z.allFinite() || !p.R.allFinite()) return std::nullopt;
  return p;
}

EkfFrameResult EkfSlam::update(StampNs stamp, const std::vector<LandmarkMeasurement>& matched) {
  check_stamp(stamp, "update");
  EkfFrameResult result;
  for (const LandmarkMeasurement& m : matched) {
    MeasurementOutcome outcome{m.landmark_id, MeasurementStatus::kUnknownLandmark, 0.0};
    if (slots_.count(m.landmark_id) > 0) {
      outcome = update_one(m, stamp);
    } else if (dormant_.count(m.landmark_id) > 0) {
      outcome = reenter(m, stamp, result);
    }
    count(outcome.status);
    result.outcomes.push_back(outcome);
  }
  evict_stale(stamp, result);
  last_stamp_ = stamp;
  return result;
}

EkfFrameResult EkfSlam::add_landmarks(StampNs stamp,
                                      const std::vector<LandmarkMeasurement>& fresh) {
  check_stamp(stamp, "add_landmarks");
  EkfFrameResult result;
  for (const LandmarkMeasurement& m : fresh) {
    MeasurementOutcome outcome{m.landmark_id, MeasurementStatus::kDuplicate, 0.0};
    if (dormant_.count(m.landmark_id) > 0) {
      outcome = reenter(m, stamp, result);
    } else if (slots_.count(m.landmark_id) == 0) {
      outcome = insert(m, stamp, MeasurementStatus::kAdded, result);
    }
    count(outcome.status);
    result.outcomes.push_back(outcome);
  }
  evict_stale(stamp, result);
  last_stamp_ = stamp;
  return result;
}

MeasurementOutcome EkfSlam::update_one(const LandmarkMeasurement& m, StampNs stamp) {
  MeasurementOutcome outcome{m.landmark_id, MeasurementStatus::kInvalid, 0.0};
  const std::optional<Prepared> prep = prepare(m);
  if (!prep) return outcome;
  const std::size_t slot = slots_.at(m.landmark_id);
  const Eigen::Index p = pose_dim_;
  const Eigen::Index c = p + 3 * static_cast<Eigen::Index>(slot);
  const ekf::ObservationJacobians H = ekf::observation_jacobians(model_, T_map_base_);
  const Eigen::Vector3d nu = prep->z - ekf::observe(T_map_base_, positions_[slot]);
  // M = P H^T and S = H P H^T + R from the two non-zero blocks of H.
  const Eigen::MatrixXd M =
      sym_cols(0, p) * H.H_pose.transpose() + sym_cols(c, 3) * H.H_landmark.transpose();
  Eigen::Matrix3d S = H.H_pose * M.topRows(p) + H.H_landmark * M.middleRows(c, 3) + prep->R;
  S = (0.5 * (S + S.transpose())).eval();
  const Eigen::LLT<Eigen::Matrix3d> llt(S);
  if (llt.info() != Eigen::Success) return outcome;
  outcome.mahalanobis2 = nu.dot(llt.solve(nu));
  if (!(outcome.mahalanobis2 <= config_.gate_chi2)) {
    outcome.status = MeasurementStatus::kGated;
    return outcome;
  }
  correct(M, S, llt.solve(M.transpose()).transpose(), nu);
  last_seen_[slot] = stamp;
  outcome.status = MeasurementStatus::kAccepted;
  return outcome;
}

void EkfSlam::correct(const Eigen::MatrixXd& M, const Eigen::Matrix3d& S, const Eigen::MatrixXd& K,
                      const Eigen::Vector3d& nu) {
  // Joseph form (I - K H) P (I - K H)^T + K R K^T = P - K M^T - M K^T + K S K^T, written as the
  // symmetric rank-6 update P - (K N^T + N K^T) with N = M - K S / 2, on the lower triangle.
  const Eigen::MatrixXd N = M - 0.5 * K * S;
  Eigen::MatrixXd A(dim_, 6);
  Eigen::MatrixXd B(dim_, 6);
  A << K, N;
  B << N, K;
  P_.topLeftCorner(dim_, dim_).triangularView<Eigen::Lower>() -= A * B.transpose();
  const Eigen::VectorXd dx = K * nu;
  const Eigen::VectorXd d_pose = dx.head(pose_dim_);
  T_map_base_ = ekf::retract(model_, T_map_base_, d_pose);
  const ekf::LandmarkRetraction move = ekf::landmark_retraction(model_, d_pose);
  for (std::size_t i = 0; i < positions_.size(); ++i) {
    positions_[i] =
        move.apply(positions_[i], dx.segment<3>(pose_dim_ + 3 * static_cast<Eigen::Index>(i)));
  }
}

std::optional<std::size_t> EkfSlam::least_recently_seen_before(StampNs stamp) const {
  std::optional<std::size_t> oldest;
  for (std::size_t i = 0; i < last_seen_.size(); ++i) {
    if (last_seen_[i] < stamp && (!oldest || last_seen_[i] < last_seen_[*oldest])) oldest = i;
  }
  return oldest;
}

MeasurementOutcome EkfSlam::insert(const LandmarkMeasurement& m, StampNs stamp,
                                   MeasurementStatus ok, EkfFrameResult& result) {
  MeasurementOutcome outcome{m.landmark_id, MeasurementStatus::kInvalid, 0.0};
  const std::optional<Prepared> prep = prepare(m);
  if (!prep) return outcome;
  if (!make_room(stamp, result)) {
    outcome.status = MeasurementStatus::kStateFull;
    return outcome;
  }
  insert_prepared(m.landmark_id, *prep, stamp);
  outcome.status = ok;
  return outcome;
}

MeasurementOutcome EkfSlam::reenter(const LandmarkMeasurement& m, StampNs stamp,
                                    EkfFrameResult& result) {
  MeasurementOutcome outcome{m.landmark_id, MeasurementStatus::kInvalid, 0.0};
  if (!prepare(m)) return outcome;
  if (!make_room(stamp, result)) {
    outcome.status = MeasurementStatus::kStateFull;
    return outcome;
  }
  const auto dormant = dormant_.find(m.landmark_id);
  insert_estimate(m.landmark_id, dormant->second, stamp);
  dormant_.erase(dormant);
  outcome = update_one(m, stamp);
  if (outcome.status == MeasurementStatus::kAccepted)
    outcome.status = MeasurementStatus::kReinserted;
  return outcome;
}

// At the cap, evicts the least recently seen landmark not seen at `stamp`; false if there is none.
bool EkfSlam::make_room(StampNs stamp, EkfFrameResult& result) {
  if (slots_.size() < static_cast<std::size_t>(config_.max_active_landmarks)) return true;
  const std::optional<std::size_t> oldest = least_recently_seen_before(stamp);
  if (!oldest) return false;
  evict_slot(*oldest, result);
  return true;
}

// A landmark whose physical error dm is uncorrelated with the state. Its invariant error
// rho_m = dm - A phi (A = rotation_action(m)) is not: Cov(rho_m, x) = -A Cov(phi, x).
void EkfSlam::insert_estimate(std::uint64_t id, const Estimate& e, StampNs stamp) {
  const Eigen::Index r = pose_dim_ - rotation_row_;
  const Eigen::MatrixXd A = ekf::rotation_action(model_, e.position);
  const Eigen::MatrixXd phi_cols = sym_cols(rotation_row_, r);
  reserve(dim_ + 3);
  P_.block(dim_, 0, 3, dim_) = -A * phi_cols.transpose();
  P_.block<3, 3>(dim_, dim_) =
      e.covariance + A * phi_cols.middleRows(rotation_row_, r) * A.transpose();
  dim_ += 3;
  slots_[id] = positions_.size();
  positions_.push_back(e.position);
  slot_ids_.push_back(id);
  last_seen_.push_back(stamp);
}

void EkfSlam::insert_prepared(std::uint64_t id, const Prepared& prep, StampNs stamp) {
  const Eigen::Index p = pose_dim_;
  const ekf::InverseJacobians J = ekf::inverse_jacobians(model_, T_map_base_);
  const Eigen::MatrixXd pose_cols = sym_cols(0, p);
  // P_ll = G_x P_xx G_x^T + G_z R G_z^T; P_l,rest = G_x P_x,rest.
  const Eigen::Matrix3d Pll =
      J.G_pose * pose_cols.topRows(p) * J.G_pose.transpose() + J.G_z * prep.R * J.G_z.transpose();
  const Eigen::MatrixXd cross = J.G_pose * pose_cols.transpose();
  reserve(dim_ + 3);
  P_.block(dim_, 0, 3, dim_) = cross;
  P_.block<3, 3>(dim_, dim_) = Pll;
  dim_ += 3;
  slots_[id] = positions_.size();
  positions_.push_back(ekf::inverse_observe(T_map_base_, prep.z));
  slot_ids_.push_back(id);
  last_seen_.push_back(stamp);
}

void EkfSlam::evict_slot(std::size_t slot, EkfFrameResult& result) {
  const std::size_t last = slot_ids_.size() - 1;
  const std::uint64_t id = slot_ids_[slot];
  dormant_[id] = {positions_[slot], physical_covariance(slot)};
  if (slot != last) {
    // The last landmark moves into the freed slot: its rows and columns, its own block onto the
    // diagonal.
    const Eigen::Index c = pose_dim_ + 3 * static_cast<Eigen::Index>(slot);
    const Eigen::Index cl = pose_dim_ + 3 * static_cast<Eigen::Index>(last);
    Eigen::MatrixXd moved = sym_cols(cl, 3);
    moved.middleRows(c, 3) = moved.middleRows(cl, 3);
    dim_ -= 3;
    set_sym_cols(c, moved.topRows(dim_));
    positions_[slot] = positions_[last];
    slot_ids_[slot] = slot_ids_[last];
    last_seen_[slot] = last_seen_[last];
    slots_[slot_ids_[slot]] = slot;
  } else {
    dim_ -= 3;
  }
  positions_.pop_back();
  slot_ids_.pop_back();
  last_seen_.pop_back();
  slots_.erase(id);
  result.evicted.push_back(id);
  ++counters_.evicted;
}

void EkfSlam::evict_stale(StampNs stamp, EkfFrameResult& result) {
  const double age_ns = config_.eviction_age_s * 1e9;
  for (std::size_t i = slot_ids_.size(); i-- > 0;) {
    if (static_cast<double>(stamp - last_seen_[i]) > age_ns) evict_slot(i, result);
  }
}

}  // namespace signature_slam
