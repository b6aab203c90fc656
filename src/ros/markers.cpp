#include "signature_slam/ros/markers.hpp"

#include <tf2_eigen/tf2_eigen.h>

#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/display/ellipsoid.hpp"
#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/stamp.hpp"

namespace signature_slam::ros_glue {
namespace {

visualization_msgs::Marker base_marker(const std::string& ns, std::uint64_t id,
                                       const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = static_cast<int>(id & 0x7fffffff);
  m.action = visualization_msgs::Marker::ADD;
  return m;
}

visualization_msgs::Marker ellipsoid_marker(const Landmark& lm, const std::string& frame,
                                            const ros::Time& stamp) {
  visualization_msgs::Marker m = base_marker("landmarks", lm.id, frame, stamp);
  m.type = visualization_msgs::Marker::SPHERE;
  const Ellipsoid e = ellipsoid_from_covariance(lm.covariance.cast<double>(), 2.0, 0.01);
  m.pose.position = tf2::toMsg(Eigen::Vector3d(lm.mean.cast<double>()));
  m.pose.orientation = tf2::toMsg(e.orientation);
  m.scale.x = e.diameters.x();
  m.scale.y = e.diameters.y();
  m.scale.z = e.diameters.z();
  const Eigen::Vector3f c = display_colour(lm.colour_probs);
  m.color.r = c.x();
  m.color.g = c.y();
  m.color.b = c.z();
  m.color.a = 0.8f;
  return m;
}

// The id in white above the landmark's ellipsoid, large enough to read in a room-sized view.
visualization_msgs::Marker id_marker(const Landmark& lm, const std::string& frame,
                                     const ros::Time& stamp) {
  visualization_msgs::Marker m = base_marker("ids", lm.id, frame, stamp);
  m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  m.text = std::to_string(lm.id);
  const Ellipsoid e = ellipsoid_from_covariance(lm.covariance.cast<double>(), 2.0, 0.01);
  m.pose.position = tf2::toMsg(Eigen::Vector3d(lm.mean.cast<double>()));
  m.pose.position.z += 0.5 * e.diameters.maxCoeff() + 0.15;
  m.pose.orientation.w = 1.0;
  m.scale.z = 0.2;
  m.color.r = m.color.g = m.color.b = 1.0f;
  m.color.a = 1.0f;
  return m;
}

}  // namespace

visualization_msgs::MarkerArray landmark_markers(const std::vector<Landmark>& landmarks,
                                                 const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (const Landmark& lm : landmarks) {
    out.markers.push_back(ellipsoid_marker(lm, frame, stamp));
    out.markers.push_back(id_marker(lm, frame, stamp));
  }
  return out;
}

sensor_msgs::PointCloud2 cluster_points(const FrameReport& report, const std::string& frame,
                                        const ros::Time& stamp) {
  const Positions& positions = report.features.obs.positions;
  RawCloud cloud;
  cloud.width = static_cast<std::uint32_t>(positions.rows());
  cloud.height = 1;
  cloud.frame_id = frame;
  cloud.stamp_ns = to_stamp_ns(stamp);
  cloud.xyz.resize(3 * static_cast<std::size_t>(positions.rows()));
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    for (int k = 0; k < 3; ++k) cloud.xyz[3 * i + k] = static_cast<float>(positions(i, k));
  cloud.rgb = cluster_rgb(cloud.size(), report.clusters, 90);
  return to_message(cloud);
}

}  // namespace signature_slam::ros_glue
