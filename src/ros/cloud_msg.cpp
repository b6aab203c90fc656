#include "signature_slam/ros/cloud_msg.hpp"

#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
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

// Bytes of one element of a PointField datatype (1 INT8 ... 8 FLOAT64), 0 if unknown.
std::uint64_t element_bytes(std::uint8_t datatype) {
  static constexpr std::uint64_t kBytes[9] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  return datatype < 9 ? kBytes[datatype] : 0;
}

// Every size in 64 bits: a field's offset + size within point_step, each row within row_step, and
// the rows exactly the data. Nothing is allocated before this passes.
void check_layout(const sensor_msgs::PointCloud2& msg) {
  const auto n = [](std::uint64_t v) { return std::to_string(v); };
  if (msg.is_bigendian)
    throw std::invalid_argument("PointCloud2: big-endian data is not supported");
  for (const auto& field : msg.fields) {
    const std::uint64_t bytes = element_bytes(field.datatype) * field.count;
    if (element_bytes(field.datatype) == 0) {
      throw std::invalid_argument("PointCloud2: field '" + field.name + "' has datatype " +
                                  n(field.datatype) + " (sensor_msgs/PointField knows 1 to 8)");
    }
    if (std::uint64_t{field.offset} + bytes > msg.point_step) {
      throw std::invalid_argument("PointCloud2: field '" + field.name + "' (offset " +
                                  n(field.offset) + ", " + n(bytes) +
                                  " bytes) lies outside point_step " + n(msg.point_step));
    }
  }
  if (msg.row_step < std::uint64_t{msg.width} * msg.point_step) {
    throw std::invalid_argument("PointCloud2: row_step " + n(msg.row_step) +
                                " is less than width x point_step = " + n(msg.width) + " x " +
                                n(msg.point_step));
  }
  const std::uint64_t data = std::uint64_t{msg.row_step} * msg.height;
  if (data != msg.data.size()) {
    throw std::invalid_argument("PointCloud2: row_step x height = " + n(msg.row_step) + " x " +
                                n(msg.height) + " = " + n(data) + " disagrees with data size " +
                                n(msg.data.size()));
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
  if ((field->datatype != PointField::FLOAT32 && field->datatype != PointField::UINT32) ||
      field->count != 1) {
    throw std::invalid_argument("PointCloud2: field '" + field->name +
                                "' must be FLOAT32 or UINT32, count 1");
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
  if (label != nullptr && (label->datatype != PointField::UINT32 || label->count != 1)) {
    label = nullptr;
  }
  RawCloud cloud;
  cloud.width = msg.width;
  cloud.height = msg.height;
  cloud.frame_id = msg.header.frame_id;
  cloud.stamp_ns = to_stamp_ns(msg.header.stamp);
  const std::size_t n = std::size_t{msg.width} * msg.height;
  cloud.xyz.resize(3 * n);
  if (rgb != nullptr) cloud.rgb.resize(3 * n);
  if (label != nullptr) cloud.labels.resize(n);
  for (std::uint32_t row = 0; n > 0 && row < msg.height; ++row) {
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

namespace {

// An image's step and data size against its width and height (64-bit arithmetic); returns the
// bytes of one row's pixels. Pixels of several bytes must be little-endian.
std::size_t check_image(const sensor_msgs::Image& image, const char* what,
                        std::uint64_t bytes_per_pixel, bool multi_byte) {
  const auto n = [](std::uint64_t v) { return std::to_string(v); };
  const std::string name = what;
  if (image.is_bigendian && multi_byte) {
    throw std::invalid_argument(name + ": big-endian data is not supported");
  }
  const std::uint64_t row = std::uint64_t{image.width} * bytes_per_pixel;
  if (image.step < row) {
    throw std::invalid_argument(name + ": step " + n(image.step) + " is less than width x " +
                                n(bytes_per_pixel) + " = " + n(row));
  }
  const std::uint64_t data = std::uint64_t{image.step} * image.height;
  if (data != image.data.size()) {
    throw std::invalid_argument(name + ": step x height = " + n(image.step) + " x " +
                                n(image.height) + " = " + n(data) + " disagrees with data size " +
                                n(image.data.size()));
  }
  return static_cast<std::size_t>(row);
}

// The pixels without row padding.
template <class T>
std::vector<T> pixels(const sensor_msgs::Image& image, std::size_t row_bytes) {
  std::vector<T> out(row_bytes / sizeof(T) * image.height);
  auto* dst = reinterpret_cast<std::uint8_t*>(out.data());
  for (std::uint32_t r = 0; !out.empty() && r < image.height; ++r) {
    std::memcpy(dst + r * row_bytes, image.data.data() + std::size_t{r} * image.step, row_bytes);
  }
  return out;
}

PinholeIntrinsics intrinsics(const sensor_msgs::CameraInfo& info, const sensor_msgs::Image& depth) {
  const PinholeIntrinsics k{info.K[0], info.K[4], info.K[2], info.K[5]};
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw std::invalid_argument(
        "camera_info: K must have finite fx, fy > 0 and finite cx, cy "
        "(an uncalibrated camera publishes K = 0)");
  }
  if ((info.width != 0 || info.height != 0) &&
      (info.width != depth.width || info.height != depth.height)) {
    throw std::invalid_argument("camera_info: " + std::to_string(info.width) + " x " +
                                std::to_string(info.height) + ", the depth image is " +
                                std::to_string(depth.width) + " x " + std::to_string(depth.height));
  }
  return k;
}

std::vector<std::uint8_t> colour_pixels(const sensor_msgs::Image& colour,
                                        const sensor_msgs::Image& depth) {
  namespace enc = sensor_msgs::image_encodings;
  const bool bgr = colour.encoding == enc::BGR8;
  if (colour.encoding != enc::RGB8 && !bgr) {
    throw std::invalid_argument("colour image: encoding '" + colour.encoding +
                                "' is not rgb8 or bgr8");
  }
  if (colour.width != depth.width || colour.height != depth.height) {
    throw std::invalid_argument("colour image: " + std::to_string(colour.width) + " x " +
                                std::to_string(colour.height) + ", the depth image is " +
                                std::to_string(depth.width) + " x " + std::to_string(depth.height));
  }
  std::vector<std::uint8_t> rgb =
      pixels<std::uint8_t>(colour, check_image(colour, "colour image", 3, false));
  if (bgr)
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) std::swap(rgb[i], rgb[i + 2]);
  return rgb;
}

}  // namespace

RawCloud from_images(const sensor_msgs::Image& depth, const sensor_msgs::Image* colour,
                     const sensor_msgs::CameraInfo& info) {
  namespace enc = sensor_msgs::image_encodings;
  const bool metres = depth.encoding == enc::TYPE_32FC1;
  const bool millimetres = depth.encoding == enc::TYPE_16UC1 || depth.encoding == enc::MONO16;
  if (!metres && !millimetres) {
    throw std::invalid_argument("depth image: encoding '" + depth.encoding +
                                "' is not 32FC1 (m) or 16UC1 / mono16 (mm)");
  }
  const std::size_t row = check_image(depth, "depth image", metres ? 4 : 2, true);
  const PinholeIntrinsics k = intrinsics(info, depth);
  const std::vector<std::uint8_t> rgb =
      colour != nullptr ? colour_pixels(*colour, depth) : std::vector<std::uint8_t>();
  std::vector<float> m;
  std::vector<std::uint16_t> mm;
  DepthImage image{depth.width, depth.height, nullptr, nullptr};
  if (metres) {
    m = pixels<float>(depth, row);
    image.metres = m.data();
  } else {
    mm = pixels<std::uint16_t>(depth, row);
    image.millimetres = mm.data();
  }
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
