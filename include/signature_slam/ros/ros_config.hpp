// The ROS side's own settings (section "ros"): topics, frames, input mode, map file. The node
// reads them from its private parameters, process_bag from --config and its options.
#pragma once

#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"

namespace signature_slam::ros_glue {

struct RosConfig {
  static constexpr const char* kSection = "ros";
  std::string input = "cloud";  // name, "cloud" (PointCloud2) or "images" (depth + colour + info)
  std::string cloud_topic = "/camera/depth_registered/points";     // topic, PointCloud2
  std::string depth_topic = "/camera/depth_registered/image_raw";  // topic, 32FC1 m or 16UC1 mm
  std::string colour_topic = "/camera/rgb/image_rect_color";       // topic, rgb8/bgr8; "" = none
  std::string info_topic = "/camera/rgb/camera_info";              // topic, CameraInfo (K)
  std::string map_frame = "map";                                   // frame name
  std::string odom_frame = "odom";                                 // frame name
  std::string base_frame = "base_link";                            // frame name
  std::string map_path;        // file, SQLite map loaded at start (if it exists) and saved to
  double tf_timeout = 0.1;     // s, how long the node waits for a frame's transforms
  int path_max_poses = 10000;  // poses, the ~path message keeps the latest this many
  // name, "mapping" or "localization" (landmarks correct the pose, the map is never changed or
  // written)
  std::string mode = "mapping";

  void validate() const {
    require(input == "cloud" || input == "images", "ros/input",
            "must be \"cloud\" or \"images\", got \"" + input + "\"");
    require(!cloud_topic.empty(), "ros/cloud_topic", "must not be empty");
    require(!map_frame.empty() && !odom_frame.empty() && !base_frame.empty(), "ros/*_frame",
            "frame names must not be empty");
    require(tf_timeout >= 0.0, "ros/tf_timeout", "must be >= 0");
    require(path_max_poses >= 1, "ros/path_max_poses", "must be >= 1");
    require(mode == "mapping" || mode == "localization", "ros/mode",
            "must be \"mapping\" or \"localization\", got \"" + mode + "\"");
  }
  template <class V>
  void visit(V&& v) {
    v("input", input);
    v("cloud_topic", cloud_topic);
    v("depth_topic", depth_topic);
    v("colour_topic", colour_topic);
    v("info_topic", info_topic);
    v("map_frame", map_frame);
    v("odom_frame", odom_frame);
    v("base_frame", base_frame);
    v("map_path", map_path);
    v("tf_timeout", tf_timeout);
    v("path_max_poses", path_max_poses);
    v("mode", mode);
  }
};

/// Throws ConfigError "<prefix><section>: unknown section in <origin>" for the first of
/// `present` that is neither a pipeline section nor "ros".
void require_known_sections(const std::vector<std::string>& present, const std::string& prefix,
                            const std::string& origin);

}  // namespace signature_slam::ros_glue
