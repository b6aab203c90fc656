// Serialized sensor_msgs (the ROS wire format, no length prefix) read back into messages, for the
// corpus tests and the fuzz targets. ros::serialization allocates a vector's claimed length
// before it checks that the bytes are there (4 GB from a 4-byte prefix), so every length is
// first walked against the buffer; only a buffer that holds all it claims is deserialized.
#pragma once

#include <ros/serialization.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <cstring>
#include <optional>

namespace signature_slam::test {

class WireWalk {
 public:
  WireWalk(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t position() const { return pos_; }
  bool skip(std::uint64_t n) {
    if (n > size_ - pos_) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  bool u32(std::uint32_t& value) {
    if (4 > size_ - pos_) return false;
    std::memcpy(&value, data_ + pos_, 4);
    pos_ += 4;
    return true;
  }
  // A string or a vector of `element` bytes: uint32 count, then the elements.
  bool array(std::uint64_t element = 1) {
    std::uint32_t n = 0;
    return u32(n) && skip(element * n);
  }
  bool header() { return skip(12) && array(); }  // seq, stamp, frame_id

  bool point_cloud2() {
    std::uint32_t fields = 0;
    if (!header() || !skip(8) || !u32(fields)) return false;  // height, width
    for (std::uint32_t i = 0; i < fields; ++i)
      if (!array() || !skip(9)) return false;  // name, offset, datatype, count
    return skip(9) && array() && skip(1);      // is_bigendian, point_step, row_step, data, is_dense
  }
  bool image() { return header() && skip(8) && array() && skip(5) && array(); }
  bool camera_info() {
    // height, width, distortion_model, D, K, R, P, binning x y, roi (4 uint32, do_rectify)
    return header() && skip(8) && array() && array(8) && skip(8 * (9 + 9 + 12)) && skip(8) &&
           skip(17);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Deserializes a message of `walk_one`'s layout at data[start...]; nullopt if it does not fit.
template <class Message, class Walk>
std::optional<Message> read_wire(const std::uint8_t* data, std::size_t size, std::size_t& start,
                                 Walk walk_one) {
  WireWalk walk(data + start, size - start);
  if (!walk_one(walk)) return std::nullopt;
  Message msg;
  ros::serialization::IStream stream(const_cast<std::uint8_t*>(data + start),
                                     static_cast<std::uint32_t>(walk.position()));
  ros::serialization::deserialize(stream, msg);
  start += walk.position();
  return msg;
}

inline std::optional<sensor_msgs::PointCloud2> read_point_cloud2(const std::uint8_t* data,
                                                                 std::size_t size) {
  std::size_t start = 0;
  return read_wire<sensor_msgs::PointCloud2>(data, size, start,
                                             [](WireWalk& w) { return w.point_cloud2(); });
}

/// The image corpus's format: depth Image, one byte (1: a colour Image follows), CameraInfo.
struct ImageSet {
  sensor_msgs::Image depth;
  std::optional<sensor_msgs::Image> colour;
  sensor_msgs::CameraInfo info;
};

inline std::optional<ImageSet> read_image_set(const std::uint8_t* data, std::size_t size) {
  const auto image = [](WireWalk& w) { return w.image(); };
  std::size_t start = 0;
  ImageSet set;
  auto depth = read_wire<sensor_msgs::Image>(data, size, start, image);
  if (!depth || start >= size) return std::nullopt;
  set.depth = *depth;
  if (data[start++] != 0) {
    set.colour = read_wire<sensor_msgs::Image>(data, size, start, image);
    if (!set.colour) return std::nullopt;
  }
  auto info = read_wire<sensor_msgs::CameraInfo>(data, size, start,
                                                 [](WireWalk& w) { return w.camera_info(); });
  if (!info) return std::nullopt;
  set.info = *info;
  return set;
}

}  // namespace signature_slam::test
