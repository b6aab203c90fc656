// The simulated world: rooms and doors, the robot's loop, and objects placed at random
// on the floor clear of the loop.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

constexpr double kPathStep = 0.02;     // m, spacing of the path samples used for checks
constexpr double kWallGap = 0.05;      // m, least gap between an object and a wall
constexpr double kObjectGap = 0.1;     // m, least gap between two objects' footprints
constexpr int kPlacementTries = 2000;  // draws per object before giving up

Rgb to_rgb(const Eigen::Vector3d& c) {
  return {static_cast<std::uint8_t>(std::lround(c.x())),
          static_cast<std::uint8_t>(std::lround(c.y())),
          static_cast<std::uint8_t>(std::lround(c.z()))};
}

std::vector<Eigen::Vector2d> path_samples(const LoopPath& path) {
  const auto n = static_cast<std::size_t>(std::ceil(path.length() / kPathStep));
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(path.pose_at(path.length() * static_cast<double>(i) / static_cast<double>(n))
                      .translation()
                      .head<2>());
  return out;
}

// The default figure-eight of two_rooms: a lobe of loop_radius around each room's centre, both
// passing through the door at (L, W / 2).
std::vector<Eigen::Vector2d> figure_eight(const SimulatorConfig& c) {
  const double L = c.room_length, y = c.room_width / 2.0, r = c.loop_radius;
  return {{L, y}, {L / 2.0, y + r}, {L / 2.0 - r, y}, {L / 2.0, y - r},
          {L, y}, {1.5 * L, y + r}, {1.5 * L + r, y}, {1.5 * L, y - r}};
}

// Random hue, strong saturation and value, so objects differ in colour from the structure.
Rgb random_colour(Rng& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 6.0 * unit(rng);
  const double s = 0.6 + 0.4 * unit(rng);
  const double v = 0.5 + 0.5 * unit(rng);
  const double f = h - std::floor(h);
  const double p = v * (1.0 - s), q = v * (1.0 - s * f), t = v * (1.0 - s * (1.0 - f));
  const Eigen::Vector3d table[6] = {{v, t, p}, {q, v, p}, {p, v, t},
                                    {p, q, v}, {t, p, v}, {v, p, q}};
  return to_rgb(255.0 * table[static_cast<int>(h) % 6]);
}

// Horizontal distance from p to the object's footprint (rectangle or disc).
double footprint_distance(const SceneObject& obj, const Eigen::Vector2d& p) {
  const Eigen::Vector2d rel = p - obj.centre.head<2>();
  if (obj.kind != ShapeKind::kBox) return rel.norm() - obj.half_extents.x();
  const Eigen::Vector2d out = (rel.cwiseAbs() - obj.half_extents.head<2>()).cwiseMax(0.0);
  return out.norm();
}

SceneObject draw_object(const SimulatorConfig& c, ShapeKind kind, const Eigen::AlignedBox3d& room,
                        Rng& rng) {
  std::uniform_real_distribution<double> size(c.object_size_min, c.object_size_max);
  SceneObject obj;
  obj.kind = kind;
  if (kind == ShapeKind::kBox) {
    const double sx = size(rng), sy = size(rng), sz = size(rng);
    obj.half_extents = 0.5 * Eigen::Vector3d(sx, sy, sz);
  } else if (kind == ShapeKind::kCylinder) {
    const double r = 0.5 * size(rng), h = size(rng);
    obj.half_extents = Eigen::Vector3d(r, r, 0.5 * h);
  } else {
    obj.half_extents = Eigen::Vector3d::Constant(0.5 * size(rng));
  }
  for (int a = 0; a < 2; ++a) {
    const double margin = obj.half_extents[a] + kWallGap;
    obj.centre[a] =
        std::uniform_real_distribution<double>(room.min()[a] + margin, room.max()[a] - margin)(rng);
  }
  obj.centre.z() = room.min().z() + obj.half_extents.z();
  obj.colour = random_colour(rng);
  return obj;
}

bool fits(const SceneObject& obj, const Scene& scene, const std::vector<Eigen::Vector2d>& path,
          double clearance) {
  for (const auto& p : path)
    if (footprint_distance(obj, p) < clearance) return false;
  for (const auto& other : scene.objects()) {
    const Eigen::Vector2d gap = (obj.centre - other.centre).head<2>().cwiseAbs() -
                                (obj.half_extents + other.half_extents).head<2>();
    if (gap.maxCoeff() < kObjectGap) return false;
  }
  return true;
}

std::string near(const Eigen::Vector3d& p) {
  return " near (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
}

// Every path sample (at the camera's height) is inside a room, and consecutive samples in
// different rooms pass through a door; otherwise ConfigError naming simulator/<field>.
void check_inside(const LoopPath& path, const Scene& rooms, double height, const char* field) {
  const std::string key = std::string(SimulatorConfig::kSection) + "/" + field;
  const std::vector<Eigen::Vector2d> samples = path_samples(path);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d& a = samples[i];
    const Eigen::Vector2d& b = samples[(i + 1) % samples.size()];
    const Eigen::Vector3d p(a.x(), a.y(), height), q(b.x(), b.y(), height);
    const int ra = rooms.room_of(p), rb = rooms.room_of(q);
    require(ra >= 0, key, "the loop leaves the rooms" + near(p));
    bool through_door = ra == rb || rb < 0;  // leaving is reported at the next sample
    for (const auto& door : rooms.doors())
      through_door = through_door || door.exteriorDistance(0.5 * (p + q)) <= (q - p).norm();
    require(through_door, key, "the loop crosses a wall outside the door" + near(p));
  }
}

const char* kind_name(ShapeKind kind) {
  return kind == ShapeKind::kBox ? "box" : kind == ShapeKind::kCylinder ? "cylinder" : "sphere";
}

}  // namespace

Scene build_rooms(const Validated<SimulatorConfig>& validated) {
  const SimulatorConfig& c = validated;
  Scene scene(to_rgb(c.floor_colour), to_rgb(c.wall_colour), to_rgb(c.ceiling_colour));
  const Eigen::Vector3d size(c.room_length, c.room_width, c.room_height);
  scene.add_room(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), size));
  if (c.layout == "two_rooms") {
    const Eigen::Vector3d shift(c.room_length, 0.0, 0.0);
    scene.add_room(Eigen::AlignedBox3d(shift, shift + size));
    const double y = c.room_width / 2.0;
    scene.add_door(
        Eigen::AlignedBox3d(Eigen::Vector3d(c.room_length, y - c.door_width / 2.0, 0.0),
                            Eigen::Vector3d(c.room_length, y + c.door_width / 2.0, c.door_height)));
  }
  return scene;
}

LoopPath build_path(const Validated<SimulatorConfig>& validated, const Scene& rooms) {
  const SimulatorConfig& c = validated;
  if (!c.waypoints.empty()) {
    std::vector<Eigen::Vector2d> points;
    for (std::size_t i = 0; i + 1 < c.waypoints.size(); i += 2)
      points.emplace_back(c.waypoints[i], c.waypoints[i + 1]);
    const LoopPath path = LoopPath::through(points);
    check_inside(path, rooms, c.camera_height, "waypoints");
    return path;
  }
  const LoopPath path =
      c.layout == "two_rooms"
          ? LoopPath::through(figure_eight(c))
          : LoopPath::circle(Eigen::Vector2d(c.room_length / 2.0, c.room_width / 2.0),
                             c.loop_radius);
  check_inside(path, rooms, c.camera_height, "loop_radius");
  return path;
}

void place_objects(const SimulatorConfig& c, const LoopPath& path, Scene& scene, Rng& rng) {
  const std::vector<Eigen::Vector2d> samples = path_samples(path);
  const std::pair<ShapeKind, int> kinds[3] = {{ShapeKind::kBox, c.boxes},
                                              {ShapeKind::kCylinder, c.cylinders},
                                              {ShapeKind::kSphere, c.spheres}};
  auto next_id = static_cast<std::uint32_t>(scene.objects().size() + 1);
  const std::vector<Eigen::AlignedBox3d> rooms = scene.rooms();
  for (std::size_t r = 0; r < rooms.size(); ++r) {
    for (const auto& [kind, count] : kinds) {
      for (int k = 0; k < count; ++k) {
        bool placed = false;
        for (int attempt = 0; attempt < kPlacementTries && !placed; ++attempt) {
          SceneObject obj = draw_object(c, kind, rooms[r], rng);
          placed = fits(obj, scene, samples, c.object_clearance);
          if (!placed) continue;
          obj.id = next_id++;
          scene.add_object(obj);
        }
        if (!placed)
          throw std::runtime_error(
              std::string("simulator: cannot place a ") + kind_name(kind) + " in room " +
              std::to_string(r) +
              " clear of the path and of the other objects; lower "
              "simulator/boxes, cylinders, spheres, object_size_max or object_clearance");
      }
    }
  }
}

}  // namespace signature_slam
