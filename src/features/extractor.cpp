// FeatureExtractor: the stages of features/stages.hpp chained into one frame's observations
// (docs/model.md sections 1 and 8, step 2).
#include <stdexcept>
#include <string>
#include <utility>

#include "features/stages.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {
namespace {

// leaves: a plane point touches a kept point closer than this (the centroids of adjacent voxels
// are about one leaf apart).
constexpr double kContactLeaves = 1.5;

void check_input(const RawCloud& cloud, const Eigen::Isometry3d& T_map_sensor) {
  const std::string where = "features: cloud ";
  if (cloud.xyz.size() % 3 != 0) {
    throw std::invalid_argument(where + "has " + std::to_string(cloud.xyz.size()) +
                                " coordinates, not 3 per point");
  }
  if (static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size()) {
    throw std::invalid_argument(where + "is " + std::to_string(cloud.width) + " x " +
                                std::to_string(cloud.height) + " but has " +
                                std::to_string(cloud.size()) + " points");
  }
  if (cloud.has_colour() && cloud.rgb.size() != 3 * cloud.size()) {
    throw std::invalid_argument(where + "has " + std::to_string(cloud.rgb.size()) +
                                " colour bytes for " + std::to_string(cloud.size()) + " points");
  }
  if (!cloud.labels.empty() && cloud.labels.size() != cloud.size()) {
    throw std::invalid_argument(where + "has " + std::to_string(cloud.labels.size()) +
                                " labels for " + std::to_string(cloud.size()) + " points");
  }
  if (!T_map_sensor.matrix().allFinite()) {
    throw std::invalid_argument("features: T_map_sensor is not finite");
  }
}

// The voxels that survive the optional filters, as a compact point set.
struct Kept {
  std::vector<std::uint32_t> voxel;  // voxel index of each kept point
  features::PointsF points;          // m, sensor frame
  std::vector<std::uint8_t> rgb;     // 3 per kept point, empty without colour
};

Kept compact(const features::VoxelGrid& grid, const std::vector<std::uint8_t>& keep) {
  Kept kept;
  for (std::uint32_t v = 0; v < keep.size(); ++v) {
    if (keep[v] != 0) kept.voxel.push_back(v);
  }
  kept.points.resize(static_cast<Eigen::Index>(kept.voxel.size()), 3);
  for (std::size_t i = 0; i < kept.voxel.size(); ++i) {
    kept.points.row(static_cast<Eigen::Index>(i)) = grid.points.row(kept.voxel[i]);
    for (std::size_t d = 0; d < 3 && !grid.rgb.empty(); ++d) {
      kept.rgb.push_back(grid.rgb[3 * kept.voxel[i] + d]);
    }
  }
  return kept;
}

// Stages 3-4: the optional statistical outlier and plane removal; the voxels they keep.
std::vector<std::uint8_t> optional_filters(const FeaturesConfig& config,
                                           const features::VoxelGrid& grid, FeatureResult& out,
                                           Stopwatch& stage) {
  std::vector<std::uint8_t> keep(out.counts.voxels, 1);
  if (config.outlier_removal) {
    out.counts.outliers_removed =
        features::remove_outliers(grid.points, keep, config.outlier_mean_k, config.outlier_stddev);
  }
  out.ms.outliers = stage.lap();
  if (config.plane_removal) {
    const std::vector<std::uint8_t> keep_before = keep;
    const features::PlaneBand band{static_cast<float>(config.plane_distance),
                                   static_cast<float>(config.plane_depth_noise)};
    const auto planes = features::remove_planes(
        grid.points, keep, config.plane_count, band, config.plane_iterations,
        config.plane_min_points, static_cast<float>(config.leaf), out.counts.plane_points_removed);
    out.counts.planes_removed = planes.size();
    if (config.plane_contact_height < config.plane_distance) {
      out.counts.plane_contacts_kept = features::restore_plane_contacts(
          grid.points, planes, keep_before, keep, band, config.plane_contact_height,
          kContactLeaves * config.leaf);
      out.counts.plane_points_removed -= out.counts.plane_contacts_kept;
    }
  }
  out.ms.planes = stage.lap();
  return keep;
}

// Stage 9: map-frame positions and voxels of the output rows (kept points `rows`), and the row
// of every raw point.
void place_rows(const Kept& kept, const std::vector<std::uint32_t>& rows,
                const features::VoxelGrid& grid, const Eigen::Isometry3d& T_map_sensor,
                FeatureResult& out) {
  std::vector<std::int32_t> row_of_voxel(out.counts.voxels, -1);
  out.obs.positions.resize(static_cast<Eigen::Index>(rows.size()), 3);
  out.obs.voxel.resize(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Vector3d s = kept.points.row(rows[r]).cast<double>().transpose();
    out.obs.positions.row(static_cast<Eigen::Index>(r)) = (T_map_sensor * s).transpose();
    out.obs.voxel[r] = kept.voxel[rows[r]];
    row_of_voxel[kept.voxel[rows[r]]] = static_cast<std::int32_t>(r);
  }
  for (std::size_t i = 0; i < grid.of_raw.size(); ++i) {
    if (grid.of_raw[i] >= 0) out.point_of_raw[i] = row_of_voxel[grid.of_raw[i]];
  }
  out.counts.output_points = rows.size();
}

}  // namespace

FeatureExtractor::FeatureExtractor(Validated<FeaturesConfig> config) : config_(*config) {}

FeatureResult FeatureExtractor::extract(const RawCloud& cloud,
                                        const Eigen::Isometry3d& T_map_sensor) const {
  check_input(cloud, T_map_sensor);
  const Stopwatch total;
  Stopwatch stage;
  FeatureResult out;
  out.colour = cloud.has_colour();
  out.obs.stamp_ns = cloud.stamp_ns;
  out.obs.colour_k = out.colour ? config_.colour_k : 0;
  out.point_of_raw.assign(cloud.size(), -1);
  out.counts.input_points = cloud.size();

  const auto finish = [&](const std::string& reason) {
    out.empty_reason = reason;
    out.ms.total = total.ms();
    return std::move(out);
  };
  const features::VoxelGrid grid = features::voxel_downsample(
      cloud, config_.min_depth, config_.max_depth, config_.leaf, config_.threads);
  out.counts.finite_points = grid.finite;
  out.counts.in_range_points = grid.in_range;
  out.counts.voxels = static_cast<std::size_t>(grid.points.rows());
  out.ms.voxel = stage.lap();
  if (grid.in_range == 0) return finish("no finite point within the depth range");
  const Kept kept = compact(grid, optional_filters(config_, grid, out, stage));
  if (kept.voxel.empty()) {
    return finish("the outlier and plane removal took every voxel (" +
                  std::to_string(out.counts.planes_removed) + " planes)");
  }
  const features::PointGrid search(kept.points, static_cast<float>(config_.fpfh_radius));
  const features::Neighbourhoods nb =
      search.radius_neighbours(static_cast<float>(config_.fpfh_radius), config_.threads);
  out.ms.neighbours = stage.lap();
  std::vector<std::uint8_t> valid;
  const features::PointsF normals = features::estimate_normals(
      kept.points, nb, static_cast<float>(config_.normal_radius), valid, config_.threads);
  out.ms.normals = stage.lap();
  const std::vector<double> angles =
      features::angle_scalars(kept.points, normals, nb, valid, config_.threads);
  std::vector<std::uint32_t> rows;  // kept point of each output row
  for (std::uint32_t i = 0; i < valid.size(); ++i) {
    if (valid[i] != 0) rows.push_back(i);
  }
  out.counts.isolated_removed = kept.voxel.size() - rows.size();
  out.obs.angles.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    out.obs.angles[static_cast<Eigen::Index>(r)] = angles[rows[r]];
  }
  out.ms.fpfh = stage.lap();
  if (rows.empty()) return finish("no point has a full neighbourhood (normal and FPFH)");
  if (out.colour && rows.size() < static_cast<std::size_t>(config_.colour_k)) {
    out.obs.angles.resize(0);
    return finish("only " + std::to_string(rows.size()) +
                  " points have features, fewer than features/colour_neighbours = " +
                  std::to_string(config_.colour_k));
  }

  if (out.colour) {
    const ColourCounts all =
        features::colour_signatures(search, nb, kept.rgb, valid, config_.colour_k, config_.threads);
    out.obs.colour_counts.resize(static_cast<Eigen::Index>(rows.size()), kColourBins);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      out.obs.colour_counts.row(static_cast<Eigen::Index>(r)) = all.row(rows[r]);
      for (std::size_t d = 0; d < 3; ++d) out.rgb.push_back(kept.rgb[3 * rows[r] + d]);
    }
  }
  out.ms.colour = stage.lap();

  place_rows(kept, rows, grid, T_map_sensor, out);
  return finish("");
}

}  // namespace signature_slam
