// Reading Kinect PCD files into RawCloud, and writing clouds and the features of a frame as
// binary PCD files. No PCL in this header.
#pragma once

#include <string>

#include "signature_slam/common/types.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {

/// Reads a PCD file (any DATA encoding) with float fields x y z, optional colour `rgb` or `rgba`
/// (4 bytes, packed b g r a) and optional unsigned `label`; other fields are ignored. Keeps the
/// organisation (width x height) and NaN points. Throws std::runtime_error naming the file when
/// it cannot be read or lacks x, y or z.
RawCloud load_pcd(const std::string& path);

/// Writes `cloud` as a binary PCD v0.7 file with fields x y z rgb (packed as PCL does) label, its
/// organisation kept; rgb and label are 0 when the cloud has none. Throws std::invalid_argument
/// for a malformed cloud and std::runtime_error naming the file when it cannot be written.
void save_pcd(const std::string& path, const RawCloud& cloud);

/// Writes the output points of `result` as a binary PCD (unorganised, map frame): fields
/// x y z (float), rgb (packed, only with colour), angle (float, a), voxel (int32) and colour
/// (int32, COUNT kColourBins, only with colour). Throws std::runtime_error naming the file.
void save_features_pcd(const std::string& path, const FeatureResult& result);

}  // namespace signature_slam
