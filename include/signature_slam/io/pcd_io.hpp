// Reading Kinect PCD files into RawCloud, and writing clouds and the features of a frame as
// binary PCD files. No PCL in this header.
#pragma once

#include <iosfwd>
#include <string>

#include "signature_slam/common/types.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {

/// Reads a PCD file (VERSION 0.5 to 0.7, DATA ascii, binary or binary_compressed) with 4-byte
/// float fields x y z, an optional 4-byte colour `rgb` or `rgba` (packed 0x00RRGGBB, TYPE F, U
/// or I) and an optional 4-byte integer `label`; other fields are ignored. Keeps the organisation
/// (width x height) and NaN points. The header is checked in full before any point is read
/// (SIZE/TYPE/COUNT per field, WIDTH x HEIGHT = POINTS, a DATA line, the data's length and the
/// compressed sizes against the file). Throws std::runtime_error "load_pcd: <file>: <problem>"
/// when the file cannot be read, is malformed, lacks x, y or z, or has a colour or label field
/// of another size.
RawCloud load_pcd(const std::string& path);
/// The same from a seekable stream; `origin` names it in messages.
RawCloud read_pcd(std::istream& in, const std::string& origin);

/// Writes `cloud` as a binary PCD v0.7 file with fields x y z rgb (packed as PCL does) label, its
/// organisation kept; rgb and label are 0 when the cloud has none. Throws std::invalid_argument
/// for a malformed cloud and std::runtime_error naming the file when it cannot be written.
void save_pcd(const std::string& path, const RawCloud& cloud);

/// Writes the output points of `result` as a binary PCD (unorganised, map frame): fields
/// x y z (float), rgb (packed, only with colour), angle (float, a), voxel (int32) and colour
/// (int32, COUNT kColourBins, only with colour). Throws std::runtime_error naming the file.
void save_features_pcd(const std::string& path, const FeatureResult& result);

}  // namespace signature_slam
