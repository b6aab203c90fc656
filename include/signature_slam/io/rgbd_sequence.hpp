// An RGB-D folder in the slambook layout: color/N.png (RGB), depth/N.pgm (16-bit, depth_scale
// units per metre) and pose.txt (one camera-to-world pose per frame: tx ty tz qx qy qz qw),
// frames numbered from 1. Each frame becomes an organised cloud in the camera's optical frame.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "signature_slam/common/types.hpp"
#include "signature_slam/io/depth_image.hpp"

namespace signature_slam {

struct RgbdFrame {
  RawCloud cloud;  // camera optical frame
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
};

class RgbdSequence {
 public:
  /// Reads pose.txt; throws std::runtime_error naming the file and line of a malformed pose.
  /// Defaults are the slambook dataset's: fx 518, fy 519, cx 325.5, cy 253.5, 1000 units per m.
  explicit RgbdSequence(std::string folder,
                        PinholeIntrinsics intrinsics = PinholeIntrinsics{518.0, 519.0, 325.5,
                                                                         253.5},
                        double depth_scale = 1000.0);

  std::size_t size() const { return poses_.size(); }
  /// Frame i (0-based): reads color/(i+1).png and depth/(i+1).pgm.
  RgbdFrame frame(std::size_t i) const;

 private:
  std::string folder_;
  PinholeIntrinsics intrinsics_;
  double depth_scale_;
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> poses_;
};

}  // namespace signature_slam
