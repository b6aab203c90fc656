// Surface normals, FPFH and the angular scalar (docs/model.md section 1, a).
// The FPFH arithmetic is that of pcl::FPFHEstimation (Rusu 2009) so that the result can be
// checked against PCL; only the neighbour search is shared and the work laid out for speed.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "features/stages.hpp"

namespace signature_slam::features {

PointsF estimate_normals(const PointsF& points, const Neighbourhoods& nb, float normal_radius,
                         std::vector<std::uint8_t>& valid, int threads) {
  const auto n = static_cast<std::ptrdiff_t>(points.rows());
  PointsF normals(n, 3);
  valid.assign(static_cast<std::size_t>(n), 0);
  const float r2 = normal_radius * normal_radius;
#pragma omp parallel for schedule(dynamic, 128) num_threads(threads) if (n > 1000)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto u = static_cast<std::size_t>(p);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0;
    const Eigen::Vector3d origin = points.row(p).cast<double>().transpose();
    for (std::uint32_t i = nb.begin[u]; i < nb.end[u]; ++i) {
      if (nb.sq_dist[i] > r2) continue;
      const Eigen::Vector3d d = points.row(nb.index[i]).cast<double>().transpose() - origin;
      sum += d;
      outer.noalias() += d * d.transpose();
      ++count;
    }
    if (count < 3) {
      normals.row(p).setConstant(std::numeric_limits<float>::quiet_NaN());
      continue;
    }
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.dot(-origin) < 0.0) normal = -normal;  // towards the sensor at the origin
    normals.row(p) = normal.cast<float>().transpose();
    valid[u] = 1;
  }
  return normals;
}

namespace {

// atan2 through Abramowitz & Stegun 4.4.49 (|error| <= 2e-8 rad on [0, 1], float rounding
// aside) and octant reduction: a pair's theta bin differs from std::atan2's only within ~1e-6 rad
// of a bin edge (checked in test_features_pcl).
inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = ax > ay ? ax : ay;
  if (hi == 0.0f) return 0.0f;
  const float t = (ax > ay ? ay : ax) / hi;
  const float t2 = t * t;
  float r = 0.0028662257f;
  r = r * t2 - 0.0161657367f;
  r = r * t2 + 0.0429096138f;
  r = r * t2 - 0.0752896400f;
  r = r * t2 + 0.1065626393f;
  r = r * t2 - 0.1420889944f;
  r = r * t2 + 0.1999355085f;
  r = r * t2 - 0.3333314528f;
  r = (r * t2 + 1.0f) * t;
  if (ay > ax) r = 1.57079633f - r;
  if (x < 0.0f) r = 3.14159265f - r;
  return y < 0.0f ? -r : r;
}

inline bool darboux(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2,
                    const Eigen::Vector3f& n2, float& f1, float& f2, float& f3) {
  f1 = f2 = f3 = 0.0f;
  Eigen::Vector3f dp = p2 - p1;
  const float dist = dp.norm();
  if (dist == 0.0f) return false;
  const float angle1 = n1.dot(dp) / dist;
  const float angle2 = n2.dot(dp) / dist;
  // The point whose normal is more orthogonal to the pair direction is the source (Rusu 2009).
  const bool swap = std::fabs(angle1) < std::fabs(angle2);
  const Eigen::Vector3f& u = swap ? n2 : n1;
  const Eigen::Vector3f& other = swap ? n1 : n2;
  if (swap) dp = -dp;
  Eigen::Vector3f v = dp.cross(u);
  const float v_norm = v.norm();
  if (v_norm == 0.0f) return false;
  v /= v_norm;
  const Eigen::Vector3f w = u.cross(v);
  f3 = swap ? -angle2 : angle1;
  f2 = v.dot(other);
  f1 = fast_atan2(w.dot(other), u.dot(other));
  return true;
}

}  // namespace

bool pair_features(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2,
                   const Eigen::Vector3f& n2, float& f1, float& f2, float& f3) {
  return darboux(p1, n1, p2, n2, f1, f2, f3);
}

namespace {

// pcl::FPFHEstimation's binning of one pair feature (double arithmetic as there).
int bin_of(double value_in_unit_interval) {
  const double scaled = kFpfhBins * value_in_unit_interval;
  const int truncated = static_cast<int>(scaled);
  const int bin = truncated - (truncated > scaled ? 1 : 0);  // std::floor, inline
  return bin < 0 ? 0 : (bin >= kFpfhBins ? kFpfhBins - 1 : bin);
}

constexpr float kInvTwoPi = 1.0f / (2.0f * static_cast<float>(M_PI));

constexpr std::uint8_t kNoPair = 0xff;  // pair features undefined (see pair_features)

// Counts the pair-feature bins of the pairs (p, q > p) into p's row of `counts` and records them
// in `bins` (3 per neighbour entry) for q. The pair features are symmetric: the source of the
// Darboux frame is chosen by the normals, not by the order of the pair (Rusu 2009), so each
// unordered pair is computed once.
void count_pairs_forward(const PointsF& points, const PointsF& normals, const Neighbourhoods& nb,
                         const std::vector<std::uint8_t>& normal_ok, std::uint32_t p, float* counts,
                         std::vector<std::uint8_t>& bins) {
  const Eigen::Vector3f p1 = points.row(p).transpose();
  const Eigen::Vector3f n1 = normals.row(p).transpose();
  for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
    const std::uint32_t q = nb.index[i];
    if (q <= p || normal_ok[q] == 0) continue;
    float f1 = 0.0f, f2 = 0.0f, f3 = 0.0f;
    std::uint8_t* b = &bins[3 * static_cast<std::size_t>(i)];
    if (!darboux(p1, n1, points.row(q).transpose(), normals.row(q).transpose(), f1, f2, f3)) {
      b[0] = kNoPair;
      continue;
    }
    b[0] = static_cast<std::uint8_t>(bin_of((f1 + M_PI) * kInvTwoPi));
    b[1] = static_cast<std::uint8_t>(kFpfhBins + bin_of((f2 + 1.0) * 0.5));
    b[2] = static_cast<std::uint8_t>(2 * kFpfhBins + bin_of((f3 + 1.0) * 0.5));
    for (int f = 0; f < 3; ++f) counts[b[f]] += 1.0f;
  }
}

// SPFH of every point with a valid normal: 100 / (neighbours with valid normals) per pair in
// each sub-histogram (pcl::FPFHEstimation::computePointSPFHSignature).
Fpfh compute_spfh(const PointsF& points, const PointsF& normals, const Neighbourhoods& nb,
                  const std::vector<std::uint8_t>& normal_ok, int threads) {
  const auto n = static_cast<std::ptrdiff_t>(points.rows());
  Fpfh spfh = Fpfh::Zero(n, 33);
  std::vector<std::uint8_t> bins(3 * nb.index.size(), kNoPair);
#pragma omp parallel for schedule(dynamic, 128) num_threads(threads) if (n > 1000)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    if (normal_ok[static_cast<std::size_t>(p)] != 0) {
      count_pairs_forward(points, normals, nb, normal_ok, static_cast<std::uint32_t>(p),
                          spfh.row(p).data(), bins);
    }
  }
  for (std::uint32_t p = 0; p < static_cast<std::uint32_t>(n); ++p) {  // the pairs seen from q
    for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
      const std::uint8_t* b = &bins[3 * static_cast<std::size_t>(i)];
      if (nb.index[i] <= p || b[0] == kNoPair) continue;
      for (int f = 0; f < 3; ++f) spfh(nb.index[i], b[f]) += 1.0f;
    }
  }
  for (std::uint32_t p = 0; p < static_cast<std::uint32_t>(n); ++p) {
    std::uint32_t pairs = 0;
    for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
      pairs += (nb.index[i] != p && normal_ok[nb.index[i]] != 0) ? 1u : 0u;
    }
    if (pairs > 0) spfh.row(p) *= 100.0f / static_cast<float>(pairs);
  }
  return spfh;
}

// FPFH of one point: the 1/d^2-weighted sum of its neighbours' SPFH, each sub-histogram
// normalised to 100 (pcl::FPFHEstimation::weightPointSPFHSignature). False if undefined.
// The sub-histogram sums are accumulated as weight x (the neighbour's SPFH sub-sum, 100 or 0),
// which equals PCL's bin-by-bin sum up to rounding.
bool weight_spfh(const Fpfh& spfh, const std::vector<float>& spfh_mass, const Neighbourhoods& nb,
                 const std::vector<std::uint8_t>& ok, std::size_t p, float* out) {
  double sums[3] = {0.0, 0.0, 0.0};
  for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
    const std::uint32_t q = nb.index[i];
    if (nb.sq_dist[i] == 0.0f || ok[q] == 0) continue;
    const float weight = 1.0f / nb.sq_dist[i];
    const float* h = spfh.row(q).data();
    for (int b = 0; b < 3 * kFpfhBins; ++b) out[b] += h[b] * weight;
    for (int f = 0; f < 3; ++f) sums[f] += static_cast<double>(weight * spfh_mass[3 * q + f]);
  }
  if (sums[0] == 0.0 || sums[1] == 0.0 || sums[2] == 0.0) return false;
  for (int b = 0; b < 3 * kFpfhBins; ++b) {
    out[b] = static_cast<float>(out[b] * (100.0 / sums[b / kFpfhBins]));
  }
  return true;
}

}  // namespace

Fpfh compute_fpfh(const PointsF& points, const PointsF& normals, const Neighbourhoods& nb,
                  std::vector<std::uint8_t>& valid, int threads) {
  const auto n = static_cast<std::ptrdiff_t>(points.rows());
  const std::vector<std::uint8_t> normal_ok = valid;
  const Fpfh spfh = compute_spfh(points, normals, nb, normal_ok, threads);
  std::vector<float> spfh_mass(3 * static_cast<std::size_t>(n));
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    for (int f = 0; f < 3; ++f) {
      spfh_mass[3 * static_cast<std::size_t>(p) + f] =
          spfh.row(p).segment<kFpfhBins>(f * kFpfhBins).sum();
    }
  }
  Fpfh fpfh = Fpfh::Zero(n, 33);
#pragma omp parallel for schedule(dynamic, 128) num_threads(threads) if (n > 1000)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto u = static_cast<std::size_t>(p);
    if (normal_ok[u] != 0 && !weight_spfh(spfh, spfh_mass, nb, normal_ok, u, fpfh.row(p).data())) {
      fpfh.row(p).setZero();
      valid[u] = 0;
    }
  }
  return fpfh;
}

double angle_scalar(const float* fpfh_row) {
  // (1/1500) sum_f sum_b H_f[b] |b - 5|: the mean earth mover's distance to the plane's FPFH.
  double moved = 0.0;
  for (int b = 0; b < 3 * kFpfhBins; ++b) {
    moved += static_cast<double>(fpfh_row[b]) * std::abs(b % kFpfhBins - kFpfhBins / 2);
  }
  return moved / (3.0 * 100.0 * (kFpfhBins / 2));
}

}  // namespace signature_slam::features
