// A seeded Kinect simulator with known ground truth: a room (or two rooms joined by a
// door) with a floor, walls and coloured objects, a robot driving a loop several times with a
// Kinect 0.5 m above its base, depth noise growing with range, and drifting odometry.
//
//   Simulator sim(cfg, rng);
//   SimulatedFrame frame;
//   while (sim.next(frame)) { ... frame.cloud, frame.T_map_base, frame.T_odom_base ... }
//
// Frames: map (fixed, z up, floor at z = 0), odom (coincides with map at the first frame, then
// drifts), base (robot, x forward, z up, on the floor), camera (optical: z forward, x right,
// y down, as the openni driver's camera_rgb_optical_frame).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"
#include "signature_slam/io/depth_image.hpp"

namespace signature_slam {

struct SimulatorConfig {
  static constexpr const char* kSection = "simulator";
  static constexpr double kHalfPi = 1.5707963267948966;  // rad, the camera_tilt bound

  // Scene.
  std::string layout = "one_room";  // name: "one_room", or "two_rooms" side by side along x
  double room_length = 8.0;         // m, x extent of each room
  double room_width = 6.0;          // m, y extent of each room
  double room_height = 2.5;         // m, floor to ceiling
  double door_width = 1.0;          // m, opening in the shared wall (two_rooms)
  double door_height = 2.0;         // m, height of that opening
  int boxes = 4;                    // objects per room, axis-aligned boxes on the floor
  int cylinders = 3;                // objects per room, vertical cylinders on the floor
  int spheres = 3;                  // objects per room, spheres resting on the floor
  double object_size_min = 0.25;    // m, smallest object extent (box edge, diameter, height)
  double object_size_max = 0.7;     // m, largest object extent
  double object_clearance = 0.5;    // m, least horizontal distance from the path to an object
  Eigen::Vector3d floor_colour{150.0, 120.0, 90.0};     // 0-255 RGB
  Eigen::Vector3d wall_colour{205.0, 200.0, 185.0};     // 0-255 RGB
  Eigen::Vector3d ceiling_colour{235.0, 235.0, 235.0};  // 0-255 RGB

  // Path.
  double loop_radius = 2.0;       // m, circle (one_room) or lobes of the figure-eight (two_rooms)
  std::vector<double> waypoints;  // m, x0 y0 x1 y1 ... of a closed loop; empty = default loop
  int laps = 3;                   // times the loop is driven
  int frames_per_lap = 200;       // frames, evenly spaced along the loop
  double frame_rate = 10.0;       // Hz, stamps are index / frame_rate

  // Camera (Kinect defaults; intrinsics are given at 640x480 and scaled to width x height).
  int width = 640;                // px
  int height = 480;               // px
  double fx = 525.0;              // px at 640x480
  double fy = 525.0;              // px at 640x480
  double cx = 319.5;              // px at 640x480
  double cy = 239.5;              // px at 640x480
  double camera_height = 0.5;     // m, optical centre above the base
  double camera_tilt = 0.1;       // rad, downward pitch of the optical axis
  double min_range = 0.5;         // m, nearer depths are invalid (NaN)
  double max_range = 5.0;         // m, farther depths are invalid (NaN)
  double depth_noise = 1.425e-3;  // 1/m, sigma(z) = depth_noise * z^2 (Khoshelham 2012)
  double colour_noise = 3.0;      // 0-255 levels, std of the noise on each channel
  std::string camera_frame = "camera_rgb_optical_frame";  // name, RawCloud::frame_id

  // Odometry drift: each frame's increment gets Gaussian noise.
  // The defaults are the EKF's default odometry model (ekf/odom_trans_per_m, odom_rot_per_rad,
  // odom_rot_per_m): a filter whose noise model matches the robot it runs on.
  double odom_translation_noise = 0.05;   // m/m, std of forward and lateral error per metre
  double odom_rotation_noise = 0.05;      // rad/rad, std of heading error per radian turned
  double odom_rotation_per_metre = 0.02;  // rad/m, std of heading error per metre driven

  template <class V>
  void visit(V&& v) {
    v("layout", layout, one_of({"one_room", "two_rooms"}));
    v("room_length", room_length, positive());
    v("room_width", room_width, positive());
    v("room_height", room_height, positive());
    v("door_width", door_width, positive());
    v("door_height", door_height, positive());
    v("boxes", boxes, non_negative());
    v("cylinders", cylinders, non_negative());
    v("spheres", spheres, non_negative());
    v("object_size_min", object_size_min, positive());
    v("object_size_max", object_size_max);
    v("object_clearance", object_clearance, non_negative());
    v("floor_colour", floor_colour, each(between(0.0, 255.0)));
    v("wall_colour", wall_colour, each(between(0.0, 255.0)));
    v("ceiling_colour", ceiling_colour, each(between(0.0, 255.0)));
    v("loop_radius", loop_radius, positive());
    v("waypoints", waypoints,
      satisfies(is_waypoint_loop,
                "none, or x y pairs of at least 3 points, consecutive ones more than 1 cm apart"));
    v("laps", laps, at_least(1));
    v("frames_per_lap", frames_per_lap, at_least(1));
    v("frame_rate", frame_rate, positive());
    v("width", width, between(1, 2048));
    v("height", height, between(1, 2048));
    v("fx", fx, positive());
    v("fy", fy, positive());
    v("cx", cx);
    v("cy", cy);
    v("camera_height", camera_height, positive());
    v("camera_tilt", camera_tilt, greater_than(-kHalfPi) && less_than(kHalfPi));
    v("min_range", min_range, non_negative());
    v("max_range", max_range);
    v("depth_noise", depth_noise, non_negative());
    v("colour_noise", colour_noise, non_negative());
    v("camera_frame", camera_frame, non_empty());
    v("odom_translation_noise", odom_translation_noise, non_negative());
    v("odom_rotation_noise", odom_rotation_noise, non_negative());
    v("odom_rotation_per_metre", odom_rotation_per_metre, non_negative());
  }

  void validate_relations(const RelationCheck& check) const;

  /// Whether `waypoints` is empty or a closed loop: x y pairs, at least 3 points, consecutive
  /// points (the last and the first included) more than 1 cm apart.
  static bool is_waypoint_loop(const std::vector<double>& waypoints);
};

using Rgb = std::array<std::uint8_t, 3>;

enum class ShapeKind { kBox, kCylinder, kSphere };

/// An object standing on the floor. `half_extents` is its axis-aligned bounding box: the box
/// itself, (r, r, h/2) for a vertical cylinder, (r, r, r) for a sphere.
struct SceneObject {
  std::uint32_t id = 0;  // label of its points, >= 1 (0 is floor, walls and ceiling)
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // m, map frame
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  // m
  Rgb colour{};                                            // 0-255
};

/// Ray parameter of the first hit of `origin + t * dir` (t > 0) with the object, or infinity.
/// Analytic per primitive: slabs for boxes, a quadratic plus two caps for cylinders, a quadratic
/// for spheres. `dir` need not be unit length; t is in units of |dir|.
double intersect(const SceneObject& object, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& dir);

struct Hit {
  double t = std::numeric_limits<double>::infinity();  // ray parameter (units of |dir|)
  std::uint32_t label = 0;                             // object id, 0 for the structure
  Rgb colour{};                                        // 0-255
};

/// Rooms (axis-aligned interiors whose faces are floor, walls and ceiling), doors (openings in a
/// shared wall, zero-thickness boxes) and objects.
class Scene {
 public:
  Scene(const Rgb& floor, const Rgb& wall, const Rgb& ceiling);

  void add_room(const Eigen::AlignedBox3d& interior) { rooms_.push_back(interior); }
  void add_door(const Eigen::AlignedBox3d& opening) { doors_.push_back(opening); }
  void add_object(const SceneObject& object) { objects_.push_back(object); }

  const std::vector<Eigen::AlignedBox3d>& rooms() const { return rooms_; }
  const std::vector<Eigen::AlignedBox3d>& doors() const { return doors_; }
  const std::vector<SceneObject>& objects() const { return objects_; }

  /// Index of the room containing `p`, or -1.
  int room_of(const Eigen::Vector3d& p) const;
  /// Where a ray from inside a room leaves it through a wall, the floor or the ceiling (passing
  /// through doors into the next room). No hit (t = infinity) from outside every room.
  Hit cast_structure(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
    return cast_structure(origin, dir, room_of(origin));
  }
  /// The same with the origin's room already known (`room` = room_of(origin)): many rays of one
  /// camera share it.
  Hit cast_structure(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int room) const;
  /// The nearest hit among the structure and every object.
  Hit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

 private:
  Rgb floor_, wall_, ceiling_;
  std::vector<Eigen::AlignedBox3d> rooms_;
  std::vector<Eigen::AlignedBox3d> doors_;
  std::vector<SceneObject> objects_;
};

/// The simulated image: its pinhole model (io/depth_image.hpp) and its size.
struct Intrinsics : PinholeIntrinsics {
  int width = 0;   // px
  int height = 0;  // px
};

/// The configured 640x480 intrinsics scaled to cfg.width x cfg.height (pixel centres kept).
Intrinsics scaled_intrinsics(const SimulatorConfig& cfg);

/// A Kinect: organised clouds of a Scene with range limits, depth noise sigma(z) = k z^2 along
/// each pixel's ray (Khoshelham and Oude Elberink 2012, "Accuracy and resolution of Kinect depth
/// data", eq. 10 fitted: sigma_Z = 1.425e-3 Z^2) and Gaussian colour noise.
class DepthCamera {
 public:
  explicit DepthCamera(const Validated<SimulatorConfig>& cfg);

  const Intrinsics& intrinsics() const { return k_; }
  /// The cloud seen from `T_map_camera` (optical frame), in the camera frame: NaN where there is
  /// no hit or the depth is outside [min_range, max_range]; rgb and labels (object id, 0 for the
  /// structure and invalid points) for every pixel. Noise: one draw of `rng` per valid pixel,
  /// in pixel order, gives its four normal variates (a 2^16-bin quantile table, tails cut at
  /// 4.3 sigma).
  RawCloud render(const Scene& scene, const Eigen::Isometry3d& T_map_camera, Rng& rng) const;

 private:
  void cast_objects(const Scene& scene, const Eigen::Isometry3d& T_map_camera,
                    std::vector<Hit>& hits) const;

  Intrinsics k_;
  double min_range_, max_range_, depth_noise_, colour_noise_;
  std::string frame_id_;
  std::vector<Eigen::Vector3d> rays_;  // per pixel, camera frame, z = 1
};

/// A closed planar loop driven at constant speed: a circle, or a closed Catmull-Rom spline
/// through waypoints. Poses are those of the base (z = 0, heading along the path).
class LoopPath {
 public:
  static LoopPath circle(const Eigen::Vector2d& centre, double radius);
  static LoopPath through(const std::vector<Eigen::Vector2d>& waypoints);

  double length() const { return length_; }  // m
  /// Pose at arc length `s` (m, taken modulo the length).
  Eigen::Isometry3d pose_at(double s) const;

 private:
  Eigen::Vector2d point(double u) const;    // spline parameter u in [0, segments)
  Eigen::Vector2d tangent(double u) const;  // d point / du
  double parameter_at(double s) const;

  bool is_circle_ = false;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  double radius_ = 0.0;
  std::vector<Eigen::Vector2d> knots_;
  std::vector<double> table_u_, table_s_;  // arc-length table of the spline
  double length_ = 0.0;
};

/// Planar odometry: the true increment between consecutive base poses plus Gaussian noise with
/// std translation_noise * d on the forward and lateral parts and
/// rotation_noise * |dyaw| + rotation_per_metre * d on the heading (d = distance driven),
/// accumulated into T_odom_base.
class Odometry {
 public:
  Odometry(const Validated<SimulatorConfig>& cfg, const Eigen::Isometry3d& T_odom_base0);
  const Eigen::Isometry3d& pose() const { return T_odom_base_; }
  /// Moves by the noisy version of T_prev_next (a planar motion of the base).
  const Eigen::Isometry3d& advance(const Eigen::Isometry3d& T_prev_next, Rng& rng);

 private:
  double translation_noise_, rotation_noise_, rotation_per_metre_;
  Eigen::Isometry3d T_odom_base_;
};

struct SimulatedFrame {
  std::size_t index = 0;                                          // frame number from 0
  int lap = 0;                                                    // from 0
  StampNs stamp_ns = 0;                                           // ns, index / frame_rate
  RawCloud cloud;                                                 // camera frame
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();   // ground truth
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();  // drifting odometry
};

/// The configured rooms and doors, without objects.
Scene build_rooms(const Validated<SimulatorConfig>& cfg);
/// The configured loop (the waypoints, or the layout's default: a circle of loop_radius around
/// the room's centre; in two_rooms a figure-eight through the door). Throws ConfigError naming
/// simulator/waypoints or simulator/loop_radius when the loop leaves the rooms.
LoopPath build_path(const Validated<SimulatorConfig>& cfg, const Scene& rooms);
/// Adds boxes, cylinders and spheres per room, sizes uniform in [object_size_min,
/// object_size_max], colours of random hue, on the floor, at least object_clearance from the path
/// and apart from each other. Throws std::runtime_error when they do not fit.
void place_objects(const SimulatorConfig& cfg, const LoopPath& path, Scene& scene, Rng& rng);

/// The whole sequence. Construction builds the scene (object sizes, colours and places drawn
/// from `rng`, clear of the path and of each other); `next` then draws odometry and sensor
/// noise from the same `rng`, which must outlive the simulator.
class Simulator {
 public:
  /// Throws ConfigError for an invalid config or a path leaving the rooms, std::runtime_error
  /// when the objects cannot be placed clear of the path.
  Simulator(const Validated<SimulatorConfig>& cfg, Rng& rng);

  /// Fills `frame` with the next frame; false (frame untouched) after the last one.
  bool next(SimulatedFrame& frame);

  std::size_t frame_count() const;
  const SimulatorConfig& config() const { return cfg_; }
  const Scene& scene() const { return scene_; }
  const LoopPath& path() const { return path_; }
  const DepthCamera& camera() const { return camera_; }
  /// The true base pose of frame `index` (laps repeat the same poses).
  Eigen::Isometry3d ground_truth(std::size_t index) const;
  /// The Kinect's extrinsics: camera_height above the base, pitched down by camera_tilt.
  Eigen::Isometry3d T_base_camera() const { return T_base_camera_; }

 private:
  SimulatorConfig cfg_;
  Rng& rng_;
  LoopPath path_;
  Scene scene_;
  DepthCamera camera_;
  Odometry odometry_;
  Eigen::Isometry3d T_base_camera_;
  std::size_t next_index_ = 0;
};

/// The Kinect mounting of `cfg` as T_base_camera (optical frame).
Eigen::Isometry3d kinect_mounting(const SimulatorConfig& cfg);

}  // namespace signature_slam
