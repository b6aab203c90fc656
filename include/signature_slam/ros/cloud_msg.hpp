// Conversions between ROS messages and the library's RawCloud. Every malformed message is refused
// with std::invalid_argument saying what is wrong; nothing is read out of bounds.
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "signature_slam/common/types.hpp"

namespace signature_slam::ros_glue {

/// A PointCloud2 with FLOAT32 x, y, z and optionally a packed `rgb` or `rgba` field (FLOAT32 or
/// UINT32, 0x00RRGGBB as the openni/freenect drivers publish) and a UINT32 `label` (ground truth
/// of simulated bags). Organisation is kept.
RawCloud from_message(const sensor_msgs::PointCloud2& msg);

/// A registered depth image (`32FC1` metres or `16UC1` millimetres) and an optional colour image
/// (`rgb8` or `bgr8`, same size), back-projected with the camera_info's K (pinhole).
RawCloud from_images(const sensor_msgs::Image& depth, const sensor_msgs::Image* colour,
                     const sensor_msgs::CameraInfo& info);

/// The cloud as x, y, z (+ packed rgb when it has colour, + UINT32 label when it has labels)
/// fields, dense = false.
sensor_msgs::PointCloud2 to_message(const RawCloud& cloud);

}  // namespace signature_slam::ros_glue
