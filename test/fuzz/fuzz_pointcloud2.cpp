// libFuzzer: from_message on arbitrary serialized sensor_msgs/PointCloud2 (test/common/ros_wire.hpp
// reads the bytes; inputs that are not a whole message are skipped). A message is converted or
// refused with std::invalid_argument; anything else is a finding.
#include <cstdint>
#include <stdexcept>

#include "common/ros_wire.hpp"
#include "signature_slam/ros/cloud_msg.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto msg = signature_slam::test::read_point_cloud2(data, size);
  if (!msg) return -1;  // not a message: not added to the corpus
  try {
    signature_slam::ros_glue::from_message(*msg);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
