// Pinhole back-projection of a registered depth image (and optional colour image) to an
// organised RawCloud in the camera's optical frame (x right, y down, z forward):
//   z = depth(u, v),  x = (u - cx) z / fx,  y = (v - cy) z / fy.
// Pixels with no depth (0, NaN or infinite) become NaN points, as a Kinect driver's cloud has.
#pragma once

#include <cstdint>

#include "signature_slam/common/types.hpp"

namespace signature_slam {

struct PinholeIntrinsics {
  double fx = 525.0;  // px, focal length along u
  double fy = 525.0;  // px, focal length along v
  double cx = 319.5;  // px, principal point u
  double cy = 239.5;  // px, principal point v
};

/// A row-major depth image: metres as float (32FC1) or millimetres as uint16 (16UC1).
struct DepthImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  const float* metres = nullptr;               // width * height values, or null
  const std::uint16_t* millimetres = nullptr;  // width * height values, or null
};

/// `rgb` is null or width * height * 3 bytes (RGB order). Throws std::invalid_argument for an
/// empty image, both or neither depth buffers, or non-positive focal lengths.
RawCloud back_project(const DepthImage& depth, const std::uint8_t* rgb,
                      const PinholeIntrinsics& intrinsics);

}  // namespace signature_slam
