// Pairs a registered depth image with its colour image and camera_info by stamp
// (message_filters' ApproximateTime policy), for the node's image input and for process_bag's
// image bags alike, so both see the same frames. A set is emitted as soon as no better match can
// come: at once when its messages share a stamp (a driver's registered images), else when later
// messages show it (so the last frame of a finite stream may then stay unpaired).
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <functional>
#include <memory>

namespace signature_slam::ros_glue {

class RgbdSync {
 public:
  /// `colour` is null when the sync was made without colour.
  using Callback = std::function<void(const sensor_msgs::ImageConstPtr& depth,
                                      const sensor_msgs::ImageConstPtr& colour,
                                      const sensor_msgs::CameraInfoConstPtr& info)>;

  /// `with_colour` false pairs depth and camera_info only. `queue`: messages kept per input
  /// (>= 1); `slop_s`: the largest stamp spread within a set (s, >= 0).
  RgbdSync(bool with_colour, int queue, double slop_s, Callback callback);
  ~RgbdSync();
  RgbdSync(const RgbdSync&) = delete;
  RgbdSync& operator=(const RgbdSync&) = delete;

  /// Each runs the callback for every set the message completes. A message the synchroniser
  /// cannot order against the others (e.g. stamps whose difference exceeds ros::Duration's
  /// range) throws std::invalid_argument; the messages waiting are then dropped and pairing
  /// starts afresh. An exception from the callback propagates unchanged.
  void add_depth(const sensor_msgs::ImageConstPtr& depth);
  void add_colour(const sensor_msgs::ImageConstPtr& colour);
  void add_info(const sensor_msgs::CameraInfoConstPtr& info);

  bool with_colour() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace signature_slam::ros_glue
