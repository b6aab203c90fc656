// Validation of SimulatorConfig (issue 7): every field is checked and named "simulator/<field>".
#include <algorithm>
#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

const std::string kPrefix = std::string(SimulatorConfig::kSection) + "/";

void positive(double value, const char* field) {
  require(std::isfinite(value) && value > 0.0, kPrefix + field, "must be finite and > 0");
}

void non_negative(double value, const char* field) {
  require(std::isfinite(value) && value >= 0.0, kPrefix + field, "must be finite and >= 0");
}

void colour(const Eigen::Vector3d& c, const char* field) {
  require(c.allFinite() && (c.array() >= 0.0).all() && (c.array() <= 255.0).all(), kPrefix + field,
          "each channel must be in [0, 255]");
}

void validate_scene(const SimulatorConfig& c) {
  require(c.layout == "one_room" || c.layout == "two_rooms", kPrefix + "layout",
          "must be one_room or two_rooms, got '" + c.layout + "'");
  positive(c.room_length, "room_length");
  positive(c.room_width, "room_width");
  positive(c.room_height, "room_height");
  positive(c.door_width, "door_width");
  require(c.door_width < c.room_width, kPrefix + "door_width", "must be < room_width");
  positive(c.door_height, "door_height");
  require(c.door_height <= c.room_height, kPrefix + "door_height", "must be <= room_height");
  require(c.boxes >= 0, kPrefix + "boxes", "must be >= 0");
  require(c.cylinders >= 0, kPrefix + "cylinders", "must be >= 0");
  require(c.spheres >= 0, kPrefix + "spheres", "must be >= 0");
  positive(c.object_size_min, "object_size_min");
  require(std::isfinite(c.object_size_max) && c.object_size_max >= c.object_size_min,
          kPrefix + "object_size_max", "must be >= object_size_min");
  require(c.object_size_max < c.room_height, kPrefix + "object_size_max", "must be < room_height");
  require(c.object_size_max <= std::min(c.room_length, c.room_width) / 2.0,
          kPrefix + "object_size_max", "must be <= half the smaller room side");
  non_negative(c.object_clearance, "object_clearance");
  colour(c.floor_colour, "floor_colour");
  colour(c.wall_colour, "wall_colour");
  colour(c.ceiling_colour, "ceiling_colour");
}

void validate_path(const SimulatorConfig& c) {
  positive(c.loop_radius, "loop_radius");
  require(c.waypoints.size() % 2 == 0, kPrefix + "waypoints", "needs x y pairs (an even count)");
  require(c.waypoints.empty() || c.waypoints.size() >= 6, kPrefix + "waypoints",
          "needs at least 3 points for a loop");
  for (const double w : c.waypoints)
    require(std::isfinite(w), kPrefix + "waypoints", "must be finite numbers");
  for (std::size_t i = 0; i + 1 < c.waypoints.size(); i += 2) {
    const std::size_t j = (i + 2) % c.waypoints.size();
    const double gap =
        std::hypot(c.waypoints[j] - c.waypoints[i], c.waypoints[j + 1] - c.waypoints[i + 1]);
    require(gap > 1e-2, kPrefix + "waypoints", "consecutive points must be > 1 cm apart");
  }
  require(c.laps >= 1, kPrefix + "laps", "must be >= 1");
  require(c.frames_per_lap >= 1, kPrefix + "frames_per_lap", "must be >= 1");
  positive(c.frame_rate, "frame_rate");
  require(std::isfinite(c.start_phase) && c.start_phase >= 0.0 && c.start_phase < 1.0,
          kPrefix + "start_phase", "must be in [0, 1)");
  non_negative(c.start_time, "start_time");
  require(c.start_time < 9e9, kPrefix + "start_time", "must be < 9e9 s (stamps in int64 ns)");
  require(c.odometry_start == "map" || c.odometry_start == "identity", kPrefix + "odometry_start",
          "must be map or identity, got '" + c.odometry_start + "'");
}

void validate_camera(const SimulatorConfig& c) {
  require(c.width >= 1 && c.width <= 2048, kPrefix + "width", "must be in [1, 2048]");
  require(c.height >= 1 && c.height <= 2048, kPrefix + "height", "must be in [1, 2048]");
  positive(c.fx, "fx");
  positive(c.fy, "fy");
  require(std::isfinite(c.cx), kPrefix + "cx", "must be finite");
  require(std::isfinite(c.cy), kPrefix + "cy", "must be finite");
  positive(c.camera_height, "camera_height");
  require(c.camera_height < c.room_height, kPrefix + "camera_height", "must be < room_height");
  require(std::isfinite(c.camera_tilt) && std::abs(c.camera_tilt) < M_PI / 2.0,
          kPrefix + "camera_tilt", "must be in (-pi/2, pi/2)");
  non_negative(c.min_range, "min_range");
  require(std::isfinite(c.max_range) && c.max_range > c.min_range, kPrefix + "max_range",
          "must be finite and > min_range");
  non_negative(c.depth_noise, "depth_noise");
  non_negative(c.colour_noise, "colour_noise");
  require(!c.camera_frame.empty(), kPrefix + "camera_frame", "must not be empty");
  non_negative(c.odom_translation_noise, "odom_translation_noise");
  non_negative(c.odom_rotation_noise, "odom_rotation_noise");
  non_negative(c.odom_rotation_per_metre, "odom_rotation_per_metre");
}

}  // namespace

void SimulatorConfig::validate() const {
  validate_scene(*this);
  validate_path(*this);
  validate_camera(*this);
}

}  // namespace signature_slam
