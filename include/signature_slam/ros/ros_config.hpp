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
  std::string map_path;           // file, SQLite map loaded at start (if it exists) and saved to
  std::string mode = "mapping";   // name, "mapping" or "localization" (the map is not changed)
  double tf_timeout = 0.1;        // s (wall clock), how long a frame waits for its transforms
  double tf_rate = 20.0;          // Hz, rate of the map -> odom broadcast
  double tf_tolerance = 0.1;      // s, map -> odom is stamped this far ahead (now + tolerance)
  int sync_queue = 10;            // messages per input kept while pairing depth, colour, info
  double sync_slop = 0.02;        // s, largest stamp spread of a paired depth/colour/info set
  double input_timeout = 5.0;     // s (wall clock), no input this long is warned and diagnosed
  double autosave_period = 60.0;  // s (wall clock), map saved this often by the worker; 0 = off
  bool save_after_reset = false;  // switch, after ~reset the exit/autosave may replace map_path
  int diagnostics_window = 30;    // frames, per-stage median times over the latest this many
  int path_max_poses = 10000;     // poses, the ~path message keeps the latest this many

  template <class V>
  void visit(V&& v) {
    v("input", input, one_of({"cloud", "images"}));
    v("cloud_topic", cloud_topic, non_empty());
    v("depth_topic", depth_topic);
    v("colour_topic", colour_topic);
    v("info_topic", info_topic);
    v("map_frame", map_frame, non_empty());
    v("odom_frame", odom_frame, non_empty());
    v("base_frame", base_frame, non_empty());
    v("map_path", map_path);
    v("mode", mode, one_of({"mapping", "localization"}));
    // tf keeps 10 s of transforms: a longer wait could never find an older one.
    v("tf_timeout", tf_timeout, between(0.0, 10.0));
    v("tf_rate", tf_rate, positive() && at_most(1000.0));
    v("tf_tolerance", tf_tolerance, between(0.0, 10.0));
    v("sync_queue", sync_queue, at_least(1));
    v("sync_slop", sync_slop, between(0.0, 10.0));
    v("input_timeout", input_timeout, positive() && at_most(3600.0));
    v("autosave_period", autosave_period, between(0.0, 1e6));
    v("save_after_reset", save_after_reset);
    v("diagnostics_window", diagnostics_window, at_least(1));
    v("path_max_poses", path_max_poses, at_least(1));
  }
};

/// Throws ConfigError "<prefix><section>: unknown section in <origin>" for the first of
/// `present` that is neither a pipeline section nor "ros".
void require_known_sections(const std::vector<std::string>& present, const std::string& prefix,
                            const std::string& origin);

}  // namespace signature_slam::ros_glue
