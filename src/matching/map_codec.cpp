// The map store's row codec and landmark checks (layout in map_store.hpp).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "matching/map_sqlite.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the map file stores little-endian floats by copying memory");

namespace signature_slam::map_detail {
namespace {

constexpr int kFixedFloats = 9;  // mean 3, covariance upper triangle 6 ... then lambda, weight
constexpr int kHeaderFloats = kFixedFloats + 2;
constexpr int kUpper[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

std::string covariance_problem(const Eigen::Matrix3f& c) {
  if (!c.allFinite()) return "covariance is not finite";
  const Eigen::Matrix3d s = c.cast<double>();
  const double scale = std::max(1e-30, s.cwiseAbs().maxCoeff());
  if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale)
    return "covariance is not symmetric";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-6 * scale) {
    return "covariance is not positive semi-definite";
  }
  return "";
}

}  // namespace

std::vector<unsigned char> encode_signature(const Landmark& lm) {
  std::vector<float> f(static_cast<std::size_t>(kHeaderFloats + lm.colour_probs.size()));
  for (int i = 0; i < 3; ++i) f[i] = lm.mean[i];
  for (int k = 0; k < 6; ++k) f[3 + k] = lm.covariance(kUpper[k][0], kUpper[k][1]);
  f[kFixedFloats] = lm.lambda;
  f[kFixedFloats + 1] = lm.weight;
  for (Eigen::Index j = 0; j < lm.colour_probs.size(); ++j)
    f[kHeaderFloats + j] = lm.colour_probs[j];
  std::vector<unsigned char> bytes(f.size() * sizeof(float));
  std::memcpy(bytes.data(), f.data(), bytes.size());
  return bytes;
}

bool decode_signature(const void* data, int bytes, Landmark& lm) {
  const int floats = bytes / static_cast<int>(sizeof(float));
  if (data == nullptr || bytes % static_cast<int>(sizeof(float)) != 0 || floats < kHeaderFloats) {
    return false;
  }
  std::vector<float> f(static_cast<std::size_t>(floats));
  std::memcpy(f.data(), data, static_cast<std::size_t>(bytes));
  for (int i = 0; i < 3; ++i) lm.mean[i] = f[i];
  for (int k = 0; k < 6; ++k) {
    lm.covariance(kUpper[k][0], kUpper[k][1]) = f[3 + k];
    lm.covariance(kUpper[k][1], kUpper[k][0]) = f[3 + k];
  }
  lm.lambda = f[kFixedFloats];
  lm.weight = f[kFixedFloats + 1];
  lm.colour_probs.resize(floats - kHeaderFloats);
  for (int j = 0; j < floats - kHeaderFloats; ++j) lm.colour_probs[j] = f[kHeaderFloats + j];
  return true;
}

Box3 extent(const Landmark& lm) {
  const Eigen::Vector3d m = lm.mean.cast<double>();
  const Eigen::Vector3d half =
      MapStore::kExtentSigmas * lm.covariance.diagonal().cast<double>().cwiseMax(0.0).cwiseSqrt();
  return {m - half, m + half};
}

Landmark read_landmark(sqlite3_stmt* stmt) {
  for (int column = 0; column < 4; ++column) {
    if (sqlite3_column_type(stmt, column) != SQLITE_INTEGER) {
      throw SqliteError("landmark row with a non-integer id, stamp or count");
    }
  }
  Landmark lm;
  lm.id = static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 0));
  lm.first_seen = sqlite3_column_int64(stmt, 1);
  lm.last_seen = sqlite3_column_int64(stmt, 2);
  const std::int64_t observations = sqlite3_column_int64(stmt, 3);
  if (observations < 0 || observations > static_cast<std::int64_t>(UINT32_MAX)) {
    throw SqliteError("landmark " + std::to_string(lm.id) + ": observations out of range");
  }
  lm.observations = static_cast<std::uint32_t>(observations);
  const void* blob = sqlite3_column_blob(stmt, 4);
  if (sqlite3_column_type(stmt, 4) != SQLITE_BLOB ||
      !decode_signature(blob, sqlite3_column_bytes(stmt, 4), lm)) {
    throw SqliteError("landmark " + std::to_string(lm.id) + ": malformed signature blob");
  }
  return lm;
}

}  // namespace signature_slam::map_detail

namespace signature_slam {

std::string landmark_problem(const Landmark& lm) {
  if (!lm.mean.allFinite()) return "mean is not finite";
  const std::string cov = map_detail::covariance_problem(lm.covariance);
  if (!cov.empty()) return cov;
  if (lm.colour_probs.size() > 0) {
    const Eigen::VectorXd p = lm.colour_probs.cast<double>();
    if (!p.allFinite() || !(p.minCoeff() > 0.0)) return "colour probabilities not finite and > 0";
    if (std::abs(p.sum() - 1.0) > 1e-4) return "colour probabilities do not sum to 1";
  }
  if (!std::isfinite(lm.lambda) || !(lm.lambda > 0.0f)) return "lambda is not finite and > 0";
  if (!std::isfinite(lm.weight) || !(lm.weight > 0.0f)) return "weight is not finite and > 0";
  if (lm.last_seen < lm.first_seen) return "last_seen is before first_seen";
  if (lm.observations == 0) return "observations is 0";
  return "";
}

}  // namespace signature_slam
