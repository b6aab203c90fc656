// Private to the segmentation module: the segments of a frame's cells (segmentation.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "segmentation/cells.hpp"
#include "signature_slam/segmentation/segmentation.hpp"

namespace signature_slam::segmentation {

struct RegionStats {
  std::size_t fragment_cells = 0;  // cells of regions too small for a plane of their own
  std::size_t boundary_pairs = 0;  // cells of two regions not yet joined, examined
  std::size_t joined_pairs = 0;    // of those, connected
};

/// The segment of every point of `points` (the cells built from them; a cell index stands for
/// the segment).
std::vector<std::uint32_t> segment_cells(const RawCloud& cloud, const RowPoints& points,
                                         const Cells& cells, const SegmentationConfig& config,
                                         RegionStats& stats);

}  // namespace signature_slam::segmentation
