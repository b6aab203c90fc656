#include "signature_slam/io/rgbd_sequence.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "signature_slam/io/image_io.hpp"

namespace signature_slam {
namespace {

Eigen::Isometry3d parse_pose(const std::string& line, const std::string& where) {
  std::istringstream in(line);
  double t[3];
  double q[4];
  if (!(in >> t[0] >> t[1] >> t[2] >> q[0] >> q[1] >> q[2] >> q[3])) {
    throw std::runtime_error(where + ": expected 'tx ty tz qx qy qz qw'");
  }
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!std::isfinite(quat.norm()) || std::abs(quat.norm() - 1.0) > 1e-3) {
    throw std::runtime_error(where + ": quaternion is not of unit length");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return pose;
}

}  // namespace

RgbdSequence::RgbdSequence(std::string folder, PinholeIntrinsics intrinsics, double depth_scale)
    : folder_(std::move(folder)), intrinsics_(intrinsics), depth_scale_(depth_scale) {
  if (!(depth_scale_ > 0.0)) throw std::invalid_argument("depth_scale must be > 0");
  const std::string path = folder_ + "/pose.txt";
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open");
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    poses_.push_back(parse_pose(line, path + ":" + std::to_string(number)));
  }
  if (poses_.empty()) throw std::runtime_error(path + ": no poses");
}

RgbdFrame RgbdSequence::frame(std::size_t i) const {
  const std::string n = std::to_string(i + 1);
  const RgbImage colour = read_png(folder_ + "/color/" + n + ".png");
  const Depth16Image depth = read_pgm16(folder_ + "/depth/" + n + ".pgm");
  if (colour.width != depth.width || colour.height != depth.height) {
    throw std::runtime_error(folder_ + ": frame " + n + ": colour and depth sizes differ");
  }
  std::vector<float> metres(depth.values.size());
  for (std::size_t p = 0; p < metres.size(); ++p) {
    metres[p] = static_cast<float>(depth.values[p] / depth_scale_);
  }
  RgbdFrame frame;
  frame.cloud = back_project({depth.width, depth.height, metres.data(), nullptr}, colour.rgb.data(),
                             intrinsics_);
  frame.T_world_camera = poses_.at(i);
  return frame;
}

}  // namespace signature_slam
