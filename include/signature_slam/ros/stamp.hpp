// Library stamps (StampNs, nanoseconds) and ros::Time: the one place the two convert.
#pragma once

#include <ros/time.h>

#include <cstdint>

#include "signature_slam/common/types.hpp"

namespace signature_slam::ros_glue {

inline ros::Time to_ros_time(StampNs stamp) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(stamp));
  return time;
}

inline StampNs to_stamp_ns(const ros::Time& time) {
  return static_cast<StampNs>(time.toNSec());
}

}  // namespace signature_slam::ros_glue
