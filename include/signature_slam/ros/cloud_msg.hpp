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
/// of simulated bags; a `label` of another type is ignored). Organisation is kept; rows may be
/// padded (row_step > width x point_step). Before anything is allocated, every field must have
/// a known datatype and lie inside point_step, row_step must hold a row and row_step x height
/// must be the data's size (all in 64-bit arithmetic); little-endian data only.
RawCloud from_message(const sensor_msgs::PointCloud2& msg);

/// A registered depth image (`32FC1` metres, or `16UC1` / `mono16` millimetres; little-endian)
/// and an optional colour image (`rgb8` or `bgr8`, same size), back-projected with the
/// camera_info's K (pinhole; fx, fy > 0, all finite). Rows may be padded (step > width x pixel
/// size); step x height must be the data's size. A camera_info whose width and height are set
/// must be the depth image's size.
RawCloud from_images(const sensor_msgs::Image& depth, const sensor_msgs::Image* colour,
                     const sensor_msgs::CameraInfo& info);

/// The cloud as x, y, z (+ packed rgb when it has colour, + UINT32 label when it has labels)
/// fields, dense = false.
sensor_msgs::PointCloud2 to_message(const RawCloud& cloud);

}  // namespace signature_slam::ros_glue
