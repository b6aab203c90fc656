// PointCloud2 and image conversion: round trips, driver layouts and malformed messages (the
// hostile ones of the corpus: test_msg_corpus).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "signature_slam/ros/cloud_msg.hpp"

namespace signature_slam::ros_glue {
namespace {

RawCloud small_cloud(bool colour) {
  RawCloud cloud;
  cloud.width = 3;
  cloud.height = 2;
  cloud.frame_id = "camera_rgb_optical_frame";
  cloud.stamp_ns = 1234567890123;
  for (int i = 0; i < 6; ++i) {
    const auto f = static_cast<float>(i);
    cloud.xyz.insert(cloud.xyz.end(), {0.1f * f, -0.2f * f, 1.0f + f});
    if (colour) {
      const auto c = static_cast<std::uint8_t>(40 * i);
      cloud.rgb.insert(cloud.rgb.end(), {c, static_cast<std::uint8_t>(c + 1), 7});
    }
  }
  cloud.xyz[5] = std::nanf("");
  return cloud;
}

TEST(CloudMsg, RoundTripKeepsPointsColourAndHeader) {
  for (const bool colour : {true, false}) {
    const RawCloud in = small_cloud(colour);
    const RawCloud out = from_message(to_message(in));
    EXPECT_EQ(out.width, 3u);
    EXPECT_EQ(out.height, 2u);
    EXPECT_EQ(out.frame_id, in.frame_id);
    EXPECT_EQ(out.stamp_ns, in.stamp_ns);
    EXPECT_EQ(out.rgb, in.rgb);
    ASSERT_EQ(out.xyz.size(), in.xyz.size());
    EXPECT_TRUE(std::isnan(out.xyz[5]));
    for (std::size_t i = 0; i < in.xyz.size(); ++i) {
      if (i != 5) {
        EXPECT_EQ(out.xyz[i], in.xyz[i]);
      }
    }
  }
}

TEST(CloudMsg, LabelsRoundTrip) {
  RawCloud in = small_cloud(true);
  in.labels = {0, 1, 2, 3, 40, 5};
  const sensor_msgs::PointCloud2 msg = to_message(in);
  EXPECT_EQ(msg.fields.back().name, "label");
  EXPECT_EQ(from_message(msg).labels, in.labels);
  in.labels.pop_back();
  EXPECT_THROW(to_message(in), std::invalid_argument);
}

TEST(CloudMsg, ReadsDriverRgbaUint32Layout) {
  // The openni driver's layout: x y z at 0/4/8, padding, rgba UINT32 at 16, point_step 32.
  sensor_msgs::PointCloud2 msg;
  msg.width = 1;
  msg.height = 1;
  msg.point_step = 32;
  msg.row_step = 32;
  for (const auto& [name, offset, type] : {std::tuple<const char*, std::uint32_t, std::uint8_t>{
                                               "x", 0, sensor_msgs::PointField::FLOAT32},
                                           {"y", 4, sensor_msgs::PointField::FLOAT32},
                                           {"z", 8, sensor_msgs::PointField::FLOAT32},
                                           {"rgba", 16, sensor_msgs::PointField::UINT32}}) {
    sensor_msgs::PointField field;
    field.name = name;
    field.offset = offset;
    field.datatype = type;
    field.count = 1;
    msg.fields.push_back(field);
  }
  msg.data.assign(32, 0);
  const float xyz[3] = {1.f, 2.f, 3.f};
  const std::uint32_t rgba = 0xff102030u;  // a=ff r=10 g=20 b=30
  std::memcpy(msg.data.data(), xyz, sizeof(xyz));
  std::memcpy(msg.data.data() + 16, &rgba, sizeof(rgba));
  const RawCloud cloud = from_message(msg);
  EXPECT_EQ(cloud.xyz, (std::vector<float>{1.f, 2.f, 3.f}));
  EXPECT_EQ(cloud.rgb, (std::vector<std::uint8_t>{0x10, 0x20, 0x30}));
}

std::string error_of(const sensor_msgs::PointCloud2& msg) {
  try {
    from_message(msg);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CloudMsg, RefusesMalformedMessages) {
  sensor_msgs::PointCloud2 msg = to_message(small_cloud(true));
  sensor_msgs::PointCloud2 truncated = msg;
  truncated.data.resize(truncated.data.size() - 1);
  EXPECT_NE(error_of(truncated).find("disagrees with data size"), std::string::npos);
  sensor_msgs::PointCloud2 wide = msg;
  wide.width += 1;
  EXPECT_NE(error_of(wide).find("is less than width x point_step = 4 x"), std::string::npos)
      << error_of(wide);
  sensor_msgs::PointCloud2 no_z = msg;
  no_z.fields.erase(no_z.fields.begin() + 2);
  EXPECT_NE(error_of(no_z).find("needs FLOAT32 fields x, y, z (has: x, y, rgb)"),
            std::string::npos);
  sensor_msgs::PointCloud2 outside = msg;
  outside.fields[0].offset = outside.point_step;
  EXPECT_NE(error_of(outside).find("outside point_step"), std::string::npos);
}

TEST(CloudMsg, DepthImagesInMillimetresWithBgr) {
  sensor_msgs::Image depth;
  depth.width = 2;
  depth.height = 1;
  depth.encoding = "16UC1";
  depth.step = 4;
  const std::uint16_t mm[2] = {1000, 0};
  depth.data.resize(4);
  std::memcpy(depth.data.data(), mm, 4);
  sensor_msgs::Image colour;
  colour.width = 2;
  colour.height = 1;
  colour.encoding = "bgr8";
  colour.step = 6;
  colour.data = {1, 2, 3, 4, 5, 6};
  sensor_msgs::CameraInfo info;
  info.K = {100.0, 0.0, 0.5, 0.0, 100.0, 0.0, 0.0, 0.0, 1.0};
  const RawCloud cloud = from_images(depth, &colour, info);
  // u = 0: x = (0 - 0.5) * 1 / 100 = -0.005; v = 0: y = 0.
  EXPECT_FLOAT_EQ(cloud.xyz[0], -0.005f);
  EXPECT_FLOAT_EQ(cloud.xyz[1], 0.0f);
  EXPECT_FLOAT_EQ(cloud.xyz[2], 1.0f);
  EXPECT_TRUE(std::isnan(cloud.xyz[5]));
  EXPECT_EQ(cloud.rgb, (std::vector<std::uint8_t>{3, 2, 1, 6, 5, 4}));
  depth.encoding = "mono8";
  EXPECT_THROW(from_images(depth, nullptr, info), std::invalid_argument);
  depth.encoding = "16UC1";
  depth.data.resize(3);
  EXPECT_THROW(from_images(depth, nullptr, info), std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam::ros_glue
