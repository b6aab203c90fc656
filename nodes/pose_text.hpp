// Poses and lists of numbers as the tools take them on their command lines.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace signature_slam::cli {

/// Comma-separated finite numbers. Throws std::invalid_argument naming `option`.
inline std::vector<double> numbers(const std::string& option, const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v.back()))
      throw std::invalid_argument(option + ": '" + item + "' is not a number");
  }
  return v;
}

/// A pose given on a command line: X,Y,YAW (planar; m, rad) or X,Y,Z,QX,QY,QZ,QW. Throws
/// std::invalid_argument naming `option`.
inline Eigen::Isometry3d parse_pose(const std::string& option, const std::string& text) {
  const std::vector<double> v = numbers(option, text);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (v.size() == 3) {
    T.translation() = Eigen::Vector3d(v[0], v[1], 0.0);
    T.linear() = Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  }
  const Eigen::Quaterniond q(v.size() == 7 ? v[6] : 0.0, v.size() == 7 ? v[3] : 0.0,
                             v.size() == 7 ? v[4] : 0.0, v.size() == 7 ? v[5] : 0.0);
  if (v.size() != 7 || std::abs(q.norm() - 1.0) > 1e-3)
    throw std::invalid_argument(option + " takes X,Y,YAW or X,Y,Z,QX,QY,QZ,QW (unit quaternion)");
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

}  // namespace signature_slam::cli
