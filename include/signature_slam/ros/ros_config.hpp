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

  void validate() const {
    require(input == "cloud" || input == "images", "ros/input",
            "must be \"cloud\" or \"images\", got \"" + input + "\"");
    require(!cloud_topic.empty(), "ros/cloud_topic", "must not be empty");
    require(!map_frame.empty() && !odom_frame.empty() && !base_frame.empty(), "ros/*_frame",
            "frame names must not be empty");
    require(mode == "mapping" || mode == "localization", "ros/mode",
            "must be \"mapping\" or \"localization\", got \"" + mode + "\"");
    // tf keeps 10 s of transforms: a longer wait could never find an older one.
    require(tf_timeout >= 0.0 && tf_timeout <= 10.0, "ros/tf_timeout", "must be in [0, 10] s");
    require(tf_rate > 0.0 && tf_rate <= 1000.0, "ros/tf_rate", "must be in (0, 1000] Hz");
    require(tf_tolerance >= 0.0 && tf_tolerance <= 10.0, "ros/tf_tolerance",
            "must be in [0, 10] s");
    require(sync_queue >= 1, "ros/sync_queue", "must be >= 1");
    require(sync_slop >= 0.0 && sync_slop <= 10.0, "ros/sync_slop", "must be in [0, 10] s");
    require(input_timeout > 0.0 && input_timeout <= 3600.0, "ros/input_timeout",
            "must be in (0, 3600] s");
    require(autosave_period >= 0.0 && autosave_period <= 1e6, "ros/autosave_period",
            "must be 0 (off) or in (0, 1e6] s");
    require(diagnostics_window >= 1, "ros/diagnostics_window", "must be >= 1");
    require(path_max_poses >= 1, "ros/path_max_poses", "must be >= 1");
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
    v("mode", mode);
    v("tf_timeout", tf_timeout);
    v("tf_rate", tf_rate);
    v("tf_tolerance", tf_tolerance);
    v("sync_queue", sync_queue);
    v("sync_slop", sync_slop);
    v("input_timeout", input_timeout);
    v("autosave_period", autosave_period);
    v("save_after_reset", save_after_reset);
    v("diagnostics_window", diagnostics_window);
    v("path_max_poses", path_max_poses);
  }
};

/// Throws ConfigError "<prefix><section>: unknown section in <origin>" for the first of
/// `present` that is neither a pipeline section nor "ros".
void require_known_sections(const std::vector<std::string>& present, const std::string& prefix,
                            const std::string& origin);

}  // namespace signature_slam::ros_glue
