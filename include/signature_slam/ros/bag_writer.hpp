// Writes a bag atomically: into FILE.tmp, renamed to FILE on close(). A run that fails half-way
// leaves no half-written bag under the final name.
#pragma once

#include <rosbag/bag.h>

#include <Eigen/Geometry>
#include <string>

#include "signature_slam/common/types.hpp"
#include "signature_slam/io/depth_image.hpp"

namespace signature_slam::ros_glue {

/// Where write_images puts a frame's three messages.
struct ImageTopics {
  std::string depth, colour, info;
};

class BagWriter {
 public:
  explicit BagWriter(std::string path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// The cloud as a PointCloud2 stamped with cloud.stamp_ns.
  void write_cloud(const std::string& topic, const RawCloud& cloud);
  /// An organised cloud in its optical frame as a registered depth image (32FC1, its z in m; NaN
  /// where there is no point), a colour image (rgb8; none without colour) and a camera_info with
  /// `intrinsics` as K, all stamped and framed as the cloud. Throws std::invalid_argument for an
  /// unorganised cloud.
  void write_images(const ImageTopics& topics, const RawCloud& cloud,
                    const PinholeIntrinsics& intrinsics);
  /// One transform T_parent_child on /tf (or /tf_static when `is_static`).
  void write_transform(const std::string& parent, const std::string& child,
                       const Eigen::Isometry3d& T_parent_child, StampNs stamp, bool is_static);
  /// Closes the bag and moves it to its final name; throws std::runtime_error on failure.
  void close();

 private:
  std::string path_;
  std::string tmp_path_;
  rosbag::Bag bag_;
  bool closed_ = false;
};

}  // namespace signature_slam::ros_glue
