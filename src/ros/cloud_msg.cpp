#include "signature_slam/ros/cloud_msg.hpp"

#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "signature_slam/io/depth_image.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

using sensor_msgs::PointField;

const PointField* find_field(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const auto& field : msg.fields)
    if (field.name == name) return &field;
  return nullptr;
}

std::string field_list(const sensor_msgs::PointCloud2& msg) {
  std::string out;
  for (const auto& field : msg.fields) out += (out.empty() ? "" : ", ") + field.name;
  return out.empty() ? "none" : out;
}

void check_layout(const sensor_msgs::PointCloud2& msg) {
  if (msg.is_bigendian) throw std::invalid_argument("PointCloud2: big-endian data not supported");
  const std::size_t row_bytes = std::size_t{msg.width} * msg.point_step;
  if (msg.row_step < row_bytes || std::size_t{msg.row_step} * msg.height != msg.data.size()) {
    throw std::invalid_argument("PointCloud2: width x height x point_step (" +
                                std::to_string(msg.width) + " x " + std::to_string(msg.height) +
                                " x " + std::to_string(msg.point_step) + ", row_step " +
                                std::to_string(msg.row_step) + ") disagrees with data size " +
                                std::to_string(msg.data.size()));
  }
  for (const auto& field : msg.fields) {
    if (field.offset + 4u > msg.point_step) {
      throw std::invalid_argument("PointCloud2: field " + field.name + " lies outside point_step");
    }
  }
}

const PointField& float_field(const sensor_msgs::PointCloud2& msg, const char* name) {
  const PointField* field = find_field(msg, name);
  if (field == nullptr || field->datatype != PointField::FLOAT32 || field->count != 1) {
    throw std::invalid_argument(std::string("PointCloud2: needs FLOAT32 fields x, y, z (has: ") +
                                field_list(msg) + ")");
  }
  return *field;
}

const PointField* colour_field(const sensor_msgs::PointCloud2& msg) {
  const PointField* field = find_field(msg, "rgb");
  if (field == nullptr) field = find_field(msg, "rgba");
  if (field == nullptr) return nullptr;
  if (field->datatype != PointField::FLOAT32 && field->datatype != PointField::UINT32) {
    throw std::invalid_argument("PointCloud2: field " + field->name + " must be FLOAT32 or UINT32");
  }
  return field;
}

// Appends a UINT32 "label" field after the existing ones (the ground-truth object of a point).
void add_label_field(sensor_msgs::PointCloud2& msg) {
  sensor_msgs::PointField field;
  field.name = "label";
  field.offset = msg.point_step;
  field.datatype = PointField::UINT32;
  field.count = 1;
  msg.fields.push_back(field);
  msg.point_step += 4;
}

}  // namespace

RawCloud from_message(const sensor_msgs::PointCloud2& msg) {
  check_layout(msg);
  const std::uint32_t offsets[3] = {float_field(msg, "x").offset, float_field(msg, "y").offset,
                                    float_field(msg, "z").offset};
  const PointField* rgb = colour_field(msg);
  const PointField* label = find_field(msg, "label");
  if (label != nullptr && label->datatype != PointField::UINT32) label = nullptr;
  RawCloud cloud;
  cloud.width = msg.width;
  cloud.height = msg.height;
  cloud.frame_id = msg.header.frame_id;
  cloud.stamp_ns = to_stamp_ns(msg.header.stamp);
  const std::size_t n = std::size_t{msg.width} * msg.height;
  cloud.xyz.resize(3 * n);
  if (rgb != nullptr) cloud.rgb.resize(3 * n);
  if (label != nullptr) cloud.labels.resize(n);
  for (std::uint32_t row = 0; row < msg.height; ++row) {
    for (std::uint32_t col = 0; col < msg.width; ++col) {
      const std::size_t i = std::size_t{row} * msg.width + col;
      const std::uint8_t* point =
          &msg.data[std::size_t{row} * msg.row_step + std::size_t{col} * msg.point_step];
      for (int axis = 0; axis < 3; ++axis)
        std::memcpy(&cloud.xyz[3 * i + axis], point + offsets[axis], sizeof(float));
      if (label != nullptr)
        std::memcpy(&cloud.labels[i], point + label->offset, sizeof(std::uint32_t));
      if (rgb == nullptr) continue;
      std::uint32_t packed = 0;
      std::memcpy(&packed, point + rgb->offset, sizeof(packed));
      cloud.rgb[3 * i + 0] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
      cloud.rgb[3 * i + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
      cloud.rgb[3 * i + 2] = static_cast<std::uint8_t>(packed & 0xff);
    }
  }
  return cloud;
}

RawCloud from_images(const sensor_msgs::Image& depth, const sensor_msgs::Image* colour,
                     const sensor_msgs::CameraInfo& info) {
  namespace enc = sensor_msgs::image_encodings;
  const bool metres = depth.encoding == enc::TYPE_32FC1;
  const bool millimetres = depth.encoding == enc::TYPE_16UC1 || depth.encoding == enc::MONO16;
  if (!metres && !millimetres) {
    throw std::invalid_argument("depth image: encoding '" + depth.encoding +
                                "' is not 32FC1 (m) or 16UC1 (mm)");
  }
  const std::size_t bytes_per_pixel = metres ? 4 : 2;
  if (depth.is_bigendian || depth.step != depth.width * bytes_per_pixel ||
      depth.data.size() != std::size_t{depth.step} * depth.height) {
    throw std::invalid_argument("depth image: step or data size disagrees with width x height");
  }
  std::vector<std::uint8_t> rgb;
  if (colour != nullptr) {
    const bool bgr = colour->encoding == enc::BGR8;
    if ((colour->encoding != enc::RGB8 && !bgr) || colour->width != depth.width ||
        colour->height != depth.height || colour->step != colour->width * 3 ||
        colour->data.size() != std::size_t{colour->step} * colour->height) {
      throw std::invalid_argument("colour image: must be rgb8 or bgr8 of the depth image's size");
    }
    rgb = colour->data;
    if (bgr)
      for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) std::swap(rgb[i], rgb[i + 2]);
  }
  std::vector<float> m;
  std::vector<std::uint16_t> mm;
  DepthImage image{depth.width, depth.height, nullptr, nullptr};
  if (metres) {
    m.resize(std::size_t{depth.width} * depth.height);
    std::memcpy(m.data(), depth.data.data(), depth.data.size());
    image.metres = m.data();
  } else {
    mm.resize(std::size_t{depth.width} * depth.height);
    std::memcpy(mm.data(), depth.data.data(), depth.data.size());
    image.millimetres = mm.data();
  }
  const PinholeIntrinsics k{info.K[0], info.K[4], info.K[2], info.K[5]};
  RawCloud cloud = back_project(image, rgb.empty() ? nullptr : rgb.data(), k);
  cloud.frame_id = depth.header.frame_id;
  cloud.stamp_ns = to_stamp_ns(depth.header.stamp);
  return cloud;
}

sensor_msgs::PointCloud2 to_message(const RawCloud& cloud) {
  if (std::size_t{cloud.width} * cloud.height != cloud.size() ||
      (cloud.has_colour() && cloud.rgb.size() != cloud.xyz.size()) ||
      (!cloud.labels.empty() && cloud.labels.size() != cloud.size())) {
    throw std::invalid_argument("RawCloud: width x height or rgb size disagrees with its points");
  }
  sensor_msgs::PointCloud2 msg;
  msg.header.frame_id = cloud.frame_id;
  msg.header.stamp = to_ros_time(cloud.stamp_ns);
  sensor_msgs::PointCloud2Modifier modifier(msg);
  if (cloud.has_colour()) {
    modifier.setPointCloud2FieldsByString(2, "xyz", "rgb");
  } else {
    modifier.setPointCloud2FieldsByString(1, "xyz");
  }
  if (!cloud.labels.empty()) add_label_field(msg);
  modifier.resize(cloud.size());
  msg.width = cloud.width;
  msg.height = cloud.height;
  msg.row_step = msg.width * msg.point_step;
  msg.is_dense = false;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  for (std::size_t i = 0; i < cloud.size(); ++i, ++x) {
    x[0] = cloud.xyz[3 * i];
    x[1] = cloud.xyz[3 * i + 1];
    x[2] = cloud.xyz[3 * i + 2];
  }
  if (!cloud.labels.empty()) {
    sensor_msgs::PointCloud2Iterator<std::uint32_t> label(msg, "label");
    for (std::size_t i = 0; i < cloud.size(); ++i, ++label) *label = cloud.labels[i];
  }
  if (!cloud.has_colour()) return msg;
  sensor_msgs::PointCloud2Iterator<std::uint8_t> rgb(msg, "rgb");  // bytes b, g, r, a
  for (std::size_t i = 0; i < cloud.size(); ++i, ++rgb) {
    rgb[0] = cloud.rgb[3 * i + 2];
    rgb[1] = cloud.rgb[3 * i + 1];
    rgb[2] = cloud.rgb[3 * i];
  }
  return msg;
}

}  // namespace signature_slam::ros_glue
