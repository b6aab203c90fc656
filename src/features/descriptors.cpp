// Surface normals and the angular scalar of the FPFH (docs/model.md section 1, a).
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
constexpr int kCentre = kFpfhBins / 2;  // the bin of a plane's pair features

constexpr std::uint8_t kNoPair = 0xff;  // pair features undefined (see pair_features)

// A pair's distance from the plane's histogram: sum over its three features of |bin - 5|, in
// 0..15 (the pair's share of a's earth mover's distance, docs/model.md section 1).
std::uint8_t pair_distance(float f1, float f2, float f3) {
  const int d = std::abs(bin_of((f1 + M_PI) * kInvTwoPi) - kCentre) +
                std::abs(bin_of((f2 + 1.0) * 0.5) - kCentre) +
                std::abs(bin_of((f3 + 1.0) * 0.5) - kCentre);
  return static_cast<std::uint8_t>(d);
}

// The pairs (p, q > p): their distances summed into moved[p] and counted into good[p], and
// recorded in `dist` (one per neighbour entry) for q. The pair features are symmetric: the source
// of the Darboux frame is chosen by the normals, not by the order of the pair (Rusu 2009), so each
// unordered pair is computed once.
void pairs_forward(const PointsF& points, const PointsF& normals, const Neighbourhoods& nb,
                   const std::vector<std::uint8_t>& normal_ok, std::uint32_t p,
                   std::uint32_t& moved, std::uint32_t& good, std::vector<std::uint8_t>& dist) {
  const Eigen::Vector3f p1 = points.row(p).transpose();
  const Eigen::Vector3f n1 = normals.row(p).transpose();
  for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
    const std::uint32_t q = nb.index[i];
    if (q <= p || normal_ok[q] == 0) continue;
    float f1 = 0.0f, f2 = 0.0f, f3 = 0.0f;
    if (!darboux(p1, n1, points.row(q).transpose(), normals.row(q).transpose(), f1, f2, f3)) {
      continue;
    }
    dist[i] = pair_distance(f1, f2, f3);
    moved += dist[i];
    ++good;
  }
}

// What a needs of each point's SPFH (pcl::FPFHEstimation::computePointSPFHSignature, 100 /
// (neighbours with valid normals) per pair in each sub-histogram): `moved`, the SPFH's summed
// distance from the plane's histogram, sum_f sum_b SPFH_f[b] |b - 5|; and `mass`, the mass of one
// sub-histogram (100 unless some pair features are undefined; the same in all three).
struct SpfhMoments {
  std::vector<float> moved, mass;
};

SpfhMoments spfh_moments(const PointsF& points, const PointsF& normals, const Neighbourhoods& nb,
                         const std::vector<std::uint8_t>& normal_ok, int threads) {
  const auto n = static_cast<std::ptrdiff_t>(points.rows());
  const auto count = static_cast<std::size_t>(n);
  std::vector<std::uint32_t> moved(count, 0), good(count, 0);
  std::vector<std::uint8_t> dist(nb.index.size(), kNoPair);
#pragma omp parallel for schedule(dynamic, 128) num_threads(threads) if (n > 1000)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto u = static_cast<std::size_t>(p);
    if (normal_ok[u] != 0) {
      pairs_forward(points, normals, nb, normal_ok, static_cast<std::uint32_t>(p), moved[u],
                    good[u], dist);
    }
  }
  for (std::uint32_t p = 0; p < count; ++p) {  // the pairs seen from q
    for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
      if (nb.index[i] <= p || dist[i] == kNoPair) continue;
      moved[nb.index[i]] += dist[i];
      ++good[nb.index[i]];
    }
  }
  SpfhMoments out{std::vector<float>(count, 0.0f), std::vector<float>(count, 0.0f)};
  for (std::uint32_t p = 0; p < count; ++p) {
    std::uint32_t pairs = 0;
    for (std::uint32_t i = nb.begin[p]; i < nb.end[p]; ++i) {
      pairs += (nb.index[i] != p && normal_ok[nb.index[i]] != 0) ? 1u : 0u;
    }
    if (pairs == 0) continue;
    const float scale = 100.0f / static_cast<float>(pairs);
    out.moved[p] = scale * static_cast<float>(moved[p]);
    out.mass[p] = scale * static_cast<float>(good[p]);
  }
  return out;
}

}  // namespace

// a is linear in the FPFH (docs/model.md section 1): with the FPFH's weights w_q = 1 / d_pq^2
// and each sub-histogram normalised to 100 by sum_q w_q mass_q (pcl::FPFHEstimation::
// weightPointSPFHSignature),
//     a = (1/1500) sum_f 100 (sum_q w_q SPFH_qf) . |b - 5| / sum_q w_q mass_q
//       = (sum_q w_q moved_q) / (15 sum_q w_q mass_q),
// so the 33 bins are never formed; a equals the scalar of PCL's FPFH up to float rounding.
std::vector<double> angle_scalars(const PointsF& points, const PointsF& normals,
                                  const Neighbourhoods& nb, std::vector<std::uint8_t>& valid,
                                  int threads) {
  const auto n = static_cast<std::ptrdiff_t>(points.rows());
  const std::vector<std::uint8_t> normal_ok = valid;
  const SpfhMoments spfh = spfh_moments(points, normals, nb, normal_ok, threads);
  std::vector<double> angles(static_cast<std::size_t>(n), 0.0);
#pragma omp parallel for schedule(dynamic, 128) num_threads(threads) if (n > 1000)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    const auto u = static_cast<std::size_t>(p);
    if (normal_ok[u] == 0) continue;
    double moved = 0.0, mass = 0.0;
    for (std::uint32_t i = nb.begin[u]; i < nb.end[u]; ++i) {
      const std::uint32_t q = nb.index[i];
      if (nb.sq_dist[i] == 0.0f || normal_ok[q] == 0) continue;
      const float weight = 1.0f / nb.sq_dist[i];
      moved += static_cast<double>(weight * spfh.moved[q]);
      mass += static_cast<double>(weight * spfh.mass[q]);
    }
    if (mass == 0.0) {
      valid[u] = 0;  // no neighbour has a pair: the FPFH is undefined
    } else {
      angles[u] = moved / (3.0 * kCentre * mass);
    }
  }
  return angles;
}

}  // namespace signature_slam::features
