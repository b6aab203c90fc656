// Library-wide data types shared by the pipeline stages (docs/model.md section 8).
// No PCL and no ROS here: every module and every user of the library can include it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace signature_slam {

/// The one random generator type of the library. It is always passed in by the caller, seeded
/// once, so the same seed and the same input give the same output.
using Rng = std::mt19937_64;

/// Time stamps inside the library: nanoseconds since an arbitrary epoch (ROS time in the node).
using StampNs = std::int64_t;

/// A depth-camera cloud in the sensor frame, as it arrives from a driver or a PCD file.
/// Organised clouds keep their width x height layout with NaN coordinates where depth is invalid;
/// unorganised clouds have height == 1.
struct RawCloud {
  std::uint32_t width = 0;            // points per row
  std::uint32_t height = 0;           // rows (1 for an unorganised cloud)
  std::vector<float> xyz;             // m, sensor frame; 3 floats per point, row-major
  std::vector<std::uint8_t> rgb;      // 0-255; 3 bytes per point, or empty when there is no colour
  std::vector<std::uint32_t> labels;  // ground-truth label per point (mOSD PCDs), or empty
  StampNs stamp_ns = 0;               // ns, acquisition time
  std::string frame_id;               // sensor frame name (informational)

  std::size_t size() const { return xyz.size() / 3; }
  bool has_colour() const { return !rgb.empty(); }
};

/// Row-major N x 3 positions: point n's coordinates are contiguous.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Row-major N x V colour-bin counts: point n's signature is contiguous.
using ColourCounts = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One frame's observations x_n = (s_n, c_n, a_n) (docs/model.md section 1), as a structure of
/// arrays so that the sampler reads them without per-point copies.
struct Observations {
  Positions positions;              // m, map frame, N x 3 (s)
  ColourCounts colour_counts;       // counts, N x V, each row sums to colour_k (c); 0 x 0 if none
  Eigen::VectorXd angles;           // dimensionless, >= 0, N (a)
  std::vector<std::int64_t> voxel;  // index of the voxel of the downsampled grid each point is
  // Segment of each row, 0 .. N - 1 (docs/model.md section 1b): the sampler moves a segment's
  // rows together. Empty: every row is its own unit.
  std::vector<std::int32_t> segment;
  int colour_k = 0;      // neighbours counted per colour signature (0 = no colour)
  StampNs stamp_ns = 0;  // ns, acquisition time of the frame

  std::size_t size() const { return static_cast<std::size_t>(positions.rows()); }
  bool has_colour() const { return colour_counts.size() > 0; }
  int colour_bins() const { return static_cast<int>(colour_counts.cols()); }
};

/// Sufficient statistics of a set of observations (docs/model.md section 2): a running mean and
/// scatter rather than raw sums, for conditioning.
struct SufficientStats {
  double n = 0.0;                                     // points (real-valued: decayed merges)
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();     // m, sbar
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();  // m^2, S = sum (s - sbar)(s - sbar)^T
  Eigen::VectorXd colour_sum;                         // counts, sum c (V; empty without colour)
  double angle_sum = 0.0;                             // sum a
};

/// A cluster of one frame as the sampler outputs it (docs/model.md section 4, "Output").
struct ClusterSummary {
  std::uint64_t id = 0;                          // stable while the cluster lives, never reused
  std::size_t n_points = 0;                      // points of this frame in the cluster
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();  // m, E[mu] = mu_n (map frame)
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Identity();  // m^2, E[Sigma] = Psi_n / (nu_n - d - 1)
  Eigen::VectorXd colour_probs;              // E[delta] = q_n / sum q_n (V; empty if none)
  double lambda = 1.0;                       // 1/angle unit, E[lambda] = a_n / b_n
  SufficientStats stats;                     // this frame's points only
  std::vector<std::uint32_t> point_indices;  // rows of Observations in the cluster
};

}  // namespace signature_slam
