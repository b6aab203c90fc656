#include "signature_slam/io/depth_image.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace signature_slam {
namespace {

void check(const DepthImage& depth, const PinholeIntrinsics& k) {
  if (depth.width == 0 || depth.height == 0) throw std::invalid_argument("depth image is empty");
  if ((depth.metres == nullptr) == (depth.millimetres == nullptr)) {
    throw std::invalid_argument("depth image needs exactly one of metres or millimetres");
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw std::invalid_argument("camera intrinsics: focal lengths must be > 0, centre finite");
  }
}

double depth_at(const DepthImage& depth, std::size_t i) {
  if (depth.metres != nullptr) return static_cast<double>(depth.metres[i]);
  return depth.millimetres[i] * 1e-3;
}

}  // namespace

RawCloud back_project(const DepthImage& depth, const std::uint8_t* rgb,
                      const PinholeIntrinsics& intrinsics) {
  check(depth, intrinsics);
  RawCloud cloud;
  cloud.width = depth.width;
  cloud.height = depth.height;
  const std::size_t n = std::size_t{depth.width} * depth.height;
  cloud.xyz.resize(3 * n);
  if (rgb != nullptr) cloud.rgb.assign(rgb, rgb + 3 * n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t v = 0; v < depth.height; ++v) {
    for (std::uint32_t u = 0; u < depth.width; ++u) {
      const std::size_t i = std::size_t{v} * depth.width + u;
      const double z = depth_at(depth, i);
      float* p = &cloud.xyz[3 * i];
      if (!(z > 0.0) || !std::isfinite(z)) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      p[0] = static_cast<float>((u - intrinsics.cx) * z / intrinsics.fx);
      p[1] = static_cast<float>((v - intrinsics.cy) * z / intrinsics.fy);
      p[2] = static_cast<float>(z);
    }
  }
  return cloud;
}

}  // namespace signature_slam
