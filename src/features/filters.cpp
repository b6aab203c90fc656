// The optional filters of the feature pipeline (docs/model.md section 1):
// statistical outlier removal, removal of dominant planes (floor, walls, table top) and the
// plane contacts given back. The arithmetic follows pcl::StatisticalOutlierRemoval and
// pcl::SACSegmentation (RANSAC, least-squares refit), checked against them in
// test_features_pcl; RANSAC scores its hypotheses on a fixed-size sample of the points, so a
// plane costs its iterations times the sample plus a few passes over the points.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "features/sort.hpp"
#include "features/stages.hpp"

namespace signature_slam::features {
namespace {

// RANSAC scores a hypothesis on at most this many points, drawn once per plane.
constexpr std::size_t kPlaneSample = 2000;
// RANSAC stops once a better plane is this unlikely to be drawn (pcl::SampleConsensus).
constexpr double kPlaneConfidence = 0.99;
// Least-squares refits of a plane to its inliers, at most.
constexpr int kPlaneRefits = 5;
// RANSAC's fixed seed: the same frame gives the same planes.
constexpr std::uint32_t kPlaneSeed = 12345;

// A uniform index below n (n < 2^32) from one 32-bit draw.
std::uint32_t below(std::mt19937& rng, std::size_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(rng()) * n) >> 32);
}

// The points with keep[p] set.
std::vector<std::uint32_t> kept_rows(const std::vector<std::uint8_t>& keep) {
  std::vector<std::uint32_t> rows;
  for (std::uint32_t p = 0; p < keep.size(); ++p) {
    if (keep[p] != 0) rows.push_back(p);
  }
  return rows;
}

// (n, d) through three points with |n| = 1, or false when they are (nearly) collinear.
bool plane_through(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                   Eigen::Vector4f& plane) {
  const Eigen::Vector3f normal = (b - a).cross(c - a);
  const float norm = normal.norm();
  if (!(norm > 1e-12f)) return false;
  plane.head<3>() = normal / norm;
  plane[3] = -plane.head<3>().dot(a);
  return true;
}

// The least-squares plane (smallest principal axis through the centroid) of `rows`.
Eigen::Vector4f fit_plane(const PointsF& points, const std::vector<std::uint32_t>& rows) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::uint32_t p : rows) mean += points.row(p).cast<double>().transpose();
  mean /= static_cast<double>(rows.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const std::uint32_t p : rows) {
    const Eigen::Vector3d d = points.row(p).cast<double>().transpose() - mean;
    scatter.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
  Eigen::Vector4f plane;
  plane.head<3>() = normal.cast<float>();
  plane[3] = static_cast<float>(-normal.dot(mean));
  return plane;
}

// Points as separate coordinate arrays with each point's inlier band, so that scoring a plane
// over them is one pass the compiler vectorises.
struct Columns {
  std::vector<float> x, y, z, band;
  Columns(const PointsF& points, const std::vector<std::uint32_t>& rows, const PlaneBand& band);
  std::size_t size() const { return x.size(); }
  Eigen::Vector3f at(std::size_t i) const { return {x[i], y[i], z[i]}; }
};

Columns::Columns(const PointsF& points, const std::vector<std::uint32_t>& rows,
                 const PlaneBand& plane_band)
    : x(rows.size()), y(rows.size()), z(rows.size()), band(rows.size()) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    x[i] = points(rows[i], 0);
    y[i] = points(rows[i], 1);
    z[i] = points(rows[i], 2);
    band[i] = plane_band.at(z[i]);
  }
}

// Whether point i of the columns lies within its band of `plane`: |n . p + d| < band, the sum
// grouped as Eigen's dot product of a row with the normal, so that the decision is the same as for
// the points' rows. Plain pointers, so that loops over it vectorise.
struct Within {
  const float *x, *y, *z, *band;
  float a, b, c, d;
  Within(const Columns& cols, const Eigen::Vector4f& plane)
      : x(cols.x.data()),
        y(cols.y.data()),
        z(cols.z.data()),
        band(cols.band.data()),
        a(plane[0]),
        b(plane[1]),
        c(plane[2]),
        d(plane[3]) {}
  bool operator()(std::size_t i) const {
    return std::abs(x[i] * a + (y[i] * b + z[i] * c) + d) < band[i];
  }
};

std::uint32_t count_within(const Columns& cols, const Eigen::Vector4f& plane) {
  const Within in(cols, plane);
  std::uint32_t count = 0;
  for (std::size_t i = 0, n = cols.size(); i < n; ++i) count += in(i) ? 1u : 0u;
  return count;
}

// RANSAC over `sample`: the three-point plane with the most sample points within their band
// (false if no three points make a plane). Adaptive stop as pcl::RandomSampleConsensus, at most
// `iterations` draws.
bool ransac(const Columns& sample, int iterations, std::mt19937& rng, Eigen::Vector4f& best) {
  std::uint32_t best_count = 0;
  const double log_miss = std::log(1.0 - kPlaneConfidence);
  double needed = static_cast<double>(iterations);
  for (int it = 0; it < iterations && it < needed; ++it) {
    const std::uint32_t a = below(rng, sample.size());
    const std::uint32_t b = below(rng, sample.size());
    const std::uint32_t c = below(rng, sample.size());
    Eigen::Vector4f plane;
    if (a == b || b == c || a == c ||
        !plane_through(sample.at(a), sample.at(b), sample.at(c), plane)) {
      continue;
    }
    const std::uint32_t count = count_within(sample, plane);
    if (count <= best_count) continue;
    best_count = count;
    best = plane;
    const double w = static_cast<double>(count) / static_cast<double>(sample.size());
    const double p_good = w * w * w;
    needed = p_good >= 1.0 ? 0.0 : log_miss / std::log1p(-p_good);
  }
  return best_count > 0;
}

// The rows (of `kept`, in `rows`) within their band of `plane`: marked in one vectorised pass,
// then collected.
std::vector<std::uint32_t> inliers_of(const Eigen::Vector4f& plane, const Columns& kept,
                                      const std::vector<std::uint32_t>& rows) {
  const Within in(kept, plane);
  std::vector<std::uint8_t> inside(rows.size());
  std::uint8_t* mark = inside.data();
  for (std::size_t i = 0, n = rows.size(); i < n; ++i) mark[i] = in(i) ? 1 : 0;
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (inside[i] != 0) out.push_back(rows[i]);
  }
  return out;
}

// The area of `rows` on `plane` in cells of edge `cell`: the points projected onto the plane
// and counted once per occupied square. A surface sampled once per voxel has about one voxel
// per cell, but depth noise spreads a face over two or more layers of voxels, which a count of
// its points would take for a larger face.
std::size_t plane_cells(const PointsF& points, const std::vector<std::uint32_t>& rows,
                        const Eigen::Vector4f& plane, float cell) {
  const Eigen::Vector3f n = plane.head<3>();
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3f u = n.cross(Eigen::Vector3f::Unit(least)).normalized();
  const Eigen::Vector3f v = n.cross(u);
  const float inv = 1.0f / cell;
  std::vector<std::int64_t> iu(rows.size()), iv(rows.size());
  std::int64_t lo_u = 0, lo_v = 0, hi_u = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Vector3f q = points.row(rows[r]).transpose();
    iu[r] = static_cast<std::int32_t>(std::floor(q.dot(u) * inv));
    iv[r] = static_cast<std::int32_t>(std::floor(q.dot(v) * inv));
    lo_u = r == 0 ? iu[r] : std::min(lo_u, iu[r]);
    hi_u = r == 0 ? iu[r] : std::max(hi_u, iu[r]);
    lo_v = r == 0 ? iv[r] : std::min(lo_v, iv[r]);
  }
  // The squares numbered row by row from the corner of the points' box, so that a radix sort
  // of few digits finds the distinct ones.
  const auto span_u = static_cast<std::uint64_t>(hi_u - lo_u + 1);
  std::vector<std::uint64_t> keys(rows.size());
  std::uint64_t max_key = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    keys[r] = static_cast<std::uint64_t>(iu[r] - lo_u) +
              span_u * static_cast<std::uint64_t>(iv[r] - lo_v);
    max_key = std::max(max_key, keys[r]);
  }
  detail::radix_sort(keys, detail::bits_of(max_key));
  return static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

}  // namespace

std::size_t remove_outliers(const PointsF& points, std::vector<std::uint8_t>& keep, int mean_k,
                            double stddev) {
  const std::vector<std::uint32_t> rows = kept_rows(keep);
  const auto k = static_cast<std::size_t>(mean_k);
  if (rows.size() <= k) return 0;
  PointsF subset(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::Vector3f lo = points.row(rows[0]).transpose(), hi = lo;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    subset.row(static_cast<Eigen::Index>(i)) = points.row(rows[i]);
    lo = lo.cwiseMin(points.row(rows[i]).transpose());
    hi = hi.cwiseMax(points.row(rows[i]).transpose());
  }
  // A cell holding about k points of a surface spanning the box (the search is exact anyway).
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(1e-6f);
  const float area = extent.prod() / extent.minCoeff();
  const float cell = std::sqrt(area * static_cast<float>(k) / static_cast<float>(rows.size()));
  const PointGrid grid(subset, std::max(cell, 1e-6f));
  const std::vector<std::uint8_t> usable(rows.size(), 1);
  // pcl::StatisticalOutlierRemoval: each point's mean distance to its k nearest others, then
  // mean + stddev * (sample standard deviation) of those means as the threshold.
  std::vector<float> mean_distance(rows.size());
  double sum = 0.0, sq_sum = 0.0;
  for (std::uint32_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::uint32_t> nearest = grid.k_nearest(i, mean_k + 1, usable);
    double total = 0.0;
    for (std::size_t j = 1; j < nearest.size(); ++j) {
      total += std::sqrt((subset.row(nearest[j]) - subset.row(i)).squaredNorm());
    }
    mean_distance[i] = static_cast<float>(total / static_cast<double>(mean_k));
    sum += mean_distance[i];
    sq_sum += static_cast<double>(mean_distance[i]) * mean_distance[i];
  }
  const auto n = static_cast<double>(rows.size());
  const double variance = (sq_sum - sum * sum / n) / (n - 1.0);
  const double threshold = sum / n + stddev * std::sqrt(std::max(variance, 0.0));
  std::size_t removed = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (mean_distance[i] > threshold) {
      keep[rows[i]] = 0;
      ++removed;
    }
  }
  return removed;
}

std::vector<Eigen::Vector4f> remove_planes(const PointsF& points, std::vector<std::uint8_t>& keep,
                                           int count, const PlaneBand& band, int iterations,
                                           int min_points, float cell, std::size_t& removed) {
  removed = 0;
  std::vector<Eigen::Vector4f> planes;
  std::mt19937 rng(kPlaneSeed);
  for (int plane = 0; plane < count; ++plane) {
    const std::vector<std::uint32_t> rows = kept_rows(keep);
    if (rows.size() < static_cast<std::size_t>(min_points)) break;
    // A uniform sample without replacement (the first kPlaneSample of a partial shuffle).
    std::vector<std::uint32_t> sample = rows;
    const std::size_t size = std::min(rows.size(), kPlaneSample);
    for (std::size_t i = 0; i < size; ++i)
      std::swap(sample[i], sample[i + below(rng, rows.size() - i)]);
    sample.resize(size);
    // As pcl::SACSegmentation: the best hypothesis's inliers, their least-squares plane and its
    // inliers; then refitted to its own inliers while that gains points (the result depends
    // less on which hypothesis won).
    Eigen::Vector4f hypothesis;
    if (!ransac(Columns(points, sample, band), iterations, rng, hypothesis)) break;
    const Columns kept(points, rows, band);
    const std::vector<std::uint32_t> support = inliers_of(hypothesis, kept, rows);
    if (support.size() < 3) break;
    Eigen::Vector4f model = fit_plane(points, support);
    std::vector<std::uint32_t> inliers = inliers_of(model, kept, rows);
    for (int refit = 1; refit < kPlaneRefits; ++refit) {
      const Eigen::Vector4f again = fit_plane(points, inliers);
      std::vector<std::uint32_t> more = inliers_of(again, kept, rows);
      if (more.size() <= inliers.size()) break;
      model = again;
      inliers.swap(more);
    }
    if (plane_cells(points, inliers, model, cell) < static_cast<std::size_t>(min_points)) break;
    for (const std::uint32_t p : inliers) keep[p] = 0;
    removed += inliers.size();
    planes.push_back(model);
  }
  return planes;
}

std::size_t restore_plane_contacts(const PointsF& points,
                                   const std::vector<Eigen::Vector4f>& planes,
                                   const std::vector<std::uint8_t>& keep_before,
                                   std::vector<std::uint8_t>& keep, const PlaneBand& band,
                                   double min_height, double radius) {
  const auto height = [&](std::uint32_t p) {
    float h = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector4f& plane : planes) {
      h = std::min(h, std::abs(points.row(p).dot(plane.head<3>()) + plane[3]));
    }
    return h;
  };
  const auto r = static_cast<float>(radius);
  std::vector<std::uint32_t> candidates, anchors;
  for (std::uint32_t p = 0; p < keep.size(); ++p) {
    if (keep_before[p] == 0) continue;
    const float h = height(p);
    // An anchor farther than a band and a radius from the planes cannot touch a candidate.
    const float z = points(p, 2);
    if (keep[p] == 0 && h > min_height) {
      candidates.push_back(p);
    } else if (keep[p] != 0 && h > 2.0f * band.at(z) && h < band.at(z + r) + r) {
      anchors.push_back(p);
    }
  }
  // Few anchors, many candidates: each anchor gives back the candidates around it.
  if (anchors.empty()) return 0;
  PointsF subset(static_cast<Eigen::Index>(candidates.size()), 3);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    subset.row(static_cast<Eigen::Index>(i)) = points.row(candidates[i]);
  }
  const PointGrid grid(subset, r);
  std::size_t restored = 0;
  for (const std::uint32_t a : anchors) {
    for (const std::uint32_t i : grid.within(points.row(a).transpose(), r)) {
      if (keep[candidates[i]] != 0) continue;
      keep[candidates[i]] = 1;
      ++restored;
    }
  }
  return restored;
}

}  // namespace signature_slam::features
