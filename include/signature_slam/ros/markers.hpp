// What the node shows in rviz: landmarks as covariance ellipsoids with their ids, and the
// frame's downsampled points coloured by cluster.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

#include "signature_slam/matching/landmark.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam::ros_glue {

/// A DELETEALL (so landmarks removed by a reset disappear), then per landmark a 2-sigma
/// ellipsoid (namespace "landmarks", coloured by its mean colour) and its id as text ("ids").
visualization_msgs::MarkerArray landmark_markers(const std::vector<Landmark>& landmarks,
                                                 const std::string& frame, const ros::Time& stamp);

/// The observations (map frame) with packed rgb: each cluster's colour, grey when unclustered.
sensor_msgs::PointCloud2 cluster_points(const FrameReport& report, const std::string& frame,
                                        const ros::Time& stamp);

}  // namespace signature_slam::ros_glue
