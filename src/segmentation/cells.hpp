// Private to the segmentation module: the raw points of a frame's voxels grouped into surface
// cells, the cells' neighbourhood graph and their local planes (segmentation.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "signature_slam/common/types.hpp"

namespace signature_slam::segmentation {

/// Moments of a set of points about a frame-wide reference point, so that sets add: the count,
/// the sums of x, y, z (m) and of xx, xy, xz, yy, yz, zz (m^2).
struct Moments {
  double n = 0.0;
  std::array<double, 9> s{};

  void add(double x, double y, double z) {
    n += 1.0;
    s[0] += x;
    s[1] += y;
    s[2] += z;
    s[3] += x * x;
    s[4] += x * y;
    s[5] += x * z;
    s[6] += y * y;
    s[7] += y * z;
    s[8] += z * z;
  }
  void add(const Moments& m) {
    n += m.n;
    for (std::size_t i = 0; i < s.size(); ++i) s[i] += m.s[i];
  }
  Eigen::Vector3d mean() const { return Eigen::Vector3d(s[0], s[1], s[2]) / n; }
};

/// A plane fitted to moments: centroid (relative to the reference), unit normal towards the
/// sensor, valid when at least 3 points span it.
struct Plane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double residual = 0.0;  // m^2, mean squared distance of the points from the plane
  double spread = 0.0;    // m^2, the points' variance along their narrower in-plane axis
  bool valid = false;
};
Plane fit_plane(const Moments& m, const Eigen::Vector3d& reference);

/// The cells of one frame. A voxel (row of the observations) is one cell, or, where the depth
/// noise allows a plane on a finer scale, split into subdivision^3 cells of edge leaf /
/// subdivision (only the occupied ones exist), numbered in the order of their first points.
struct Cells {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // m, sensor frame, origin of the moments
  std::vector<Moments> moments;                         // per cell, its raw points
  std::vector<std::uint32_t> row;                       // per cell, its voxel
  std::vector<double> size;                             // per cell, m, its edge
  std::vector<std::uint32_t> of_point;                  // per point of `points`, its cell
  // Neighbours of cell c (cells whose boxes touch c's, c excluded): index[begin[c] .. begin[c+1]).
  std::vector<std::uint32_t> begin;
  std::vector<std::uint32_t> index;
  std::size_t fine_rows = 0;  // voxels split into finer cells

  std::size_t count() const { return row.size(); }
};

/// The raw points that went into a row of the observations: their indices in the cloud, their
/// rows.
struct RowPoints {
  std::vector<std::uint32_t> raw;
  std::vector<std::uint32_t> row;
};

/// Builds the cells of `points` (in `rows` voxels of edge `leaf`, m). A voxel is split when a
/// plane through a window of 3 x 3 x 3 fine cells keeps its tilt error
/// sqrt(12) depth_noise z^2 / (w sqrt(N)) (N its expected points, w its width) below
/// `max_tilt` (rad).
Cells build_cells(const RawCloud& cloud, const RowPoints& points, std::size_t rows, double leaf,
                  int subdivision, double depth_noise, double max_tilt);

}  // namespace signature_slam::segmentation
