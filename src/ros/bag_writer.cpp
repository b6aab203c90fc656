#include "signature_slam/ros/bag_writer.hpp"

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

// An image of the cloud's size, `bytes` per pixel, zeroed.
sensor_msgs::Image image_of(const std_msgs::Header& header, const RawCloud& cloud,
                            const std::string& encoding, std::uint32_t bytes) {
  sensor_msgs::Image image;
  image.header = header;
  image.width = cloud.width;
  image.height = cloud.height;
  image.encoding = encoding;
  image.step = cloud.width * bytes;
  image.data.resize(std::size_t{image.step} * image.height);
  return image;
}

}  // namespace

BagWriter::BagWriter(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
  try {
    bag_.open(tmp_path_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(tmp_path_ + ": cannot write bag: " + e.what());
  }
}

BagWriter::~BagWriter() {
  if (closed_) return;
  bag_.close();
  std::remove(tmp_path_.c_str());
}

void BagWriter::write_cloud(const std::string& topic, const RawCloud& cloud) {
  const sensor_msgs::PointCloud2 msg = to_message(cloud);
  bag_.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_images(const ImageTopics& topics, const RawCloud& cloud,
                             const PinholeIntrinsics& k) {
  if (cloud.height < 2 || std::size_t{cloud.width} * cloud.height != cloud.size()) {
    throw std::invalid_argument("write_images: the cloud is not organised (an image of points)");
  }
  std_msgs::Header header;
  header.frame_id = cloud.frame_id;
  header.stamp = to_ros_time(cloud.stamp_ns);
  sensor_msgs::Image depth = image_of(header, cloud, sensor_msgs::image_encodings::TYPE_32FC1, 4);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    std::memcpy(&depth.data[4 * i], &cloud.xyz[3 * i + 2], sizeof(float));
  bag_.write(topics.depth, header.stamp, depth);
  if (cloud.has_colour()) {
    sensor_msgs::Image colour = image_of(header, cloud, sensor_msgs::image_encodings::RGB8, 3);
    colour.data = cloud.rgb;
    bag_.write(topics.colour, header.stamp, colour);
  }
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = cloud.width;
  info.height = cloud.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  bag_.write(topics.info, header.stamp, info);
}

void BagWriter::write_transform(const std::string& parent, const std::string& child,
                                const Eigen::Isometry3d& T_parent_child, StampNs stamp,
                                bool is_static) {
  geometry_msgs::TransformStamped transform = tf2::eigenToTransform(T_parent_child);
  transform.header.frame_id = parent;
  transform.child_frame_id = child;
  transform.header.stamp = to_ros_time(stamp);
  tf2_msgs::TFMessage msg;
  msg.transforms.push_back(transform);
  bag_.write(is_static ? "/tf_static" : "/tf", transform.header.stamp, msg);
}

void BagWriter::close() {
  bag_.close();
  closed_ = true;
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    throw std::runtime_error(path_ + ": cannot move the finished bag into place");
  }
}

}  // namespace signature_slam::ros_glue
