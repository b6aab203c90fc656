// libFuzzer: from_images on an arbitrary serialized depth Image, optional colour Image and
// CameraInfo (the image corpus's format, test/common/ros_wire.hpp). The images are converted or
// refused with std::invalid_argument; anything else is a finding.
#include <cstdint>
#include <stdexcept>

#include "common/ros_wire.hpp"
#include "signature_slam/ros/cloud_msg.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto set = signature_slam::test::read_image_set(data, size);
  if (!set) return -1;  // not a message set: not added to the corpus
  try {
    signature_slam::ros_glue::from_images(set->depth, set->colour ? &*set->colour : nullptr,
                                          set->info);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
