#include "signature_slam/ros/bag_writer.hpp"

#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdio>
#include <stdexcept>

#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {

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
