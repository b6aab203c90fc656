// Analytic ray casting of the simulator's primitives: axis-aligned boxes, vertical
// cylinders, spheres, and rooms seen from inside.
#include <algorithm>
#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

// Smallest root of a t^2 + 2 b t + c = 0 that is > kEps, or infinity.
double first_positive_root(double a, double b, double c) {
  const double disc = b * b - a * c;
  if (disc < 0.0 || a <= 0.0) return kInf;
  const double sq = std::sqrt(disc);
  const double t0 = (-b - sq) / a;
  if (t0 > kEps) return t0;
  const double t1 = (-b + sq) / a;
  return t1 > kEps ? t1 : kInf;
}

// Slab method: the entry parameter of the ray into the box (or the exit if it starts inside).
double intersect_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d) {
  double t_near = -kInf;
  double t_far = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return kInf;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a];
    double t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far) return kInf;
  if (t_near > kEps) return t_near;
  return t_far > kEps ? t_far : kInf;
}

// Side: (o + t d - c)_xy^2 = r^2 with the hit's z inside; caps: the planes z = c_z -/+ h.
double intersect_cylinder(const SceneObject& obj, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d) {
  const double r = obj.half_extents.x();
  const double z_lo = obj.centre.z() - obj.half_extents.z();
  const double z_hi = obj.centre.z() + obj.half_extents.z();
  const Eigen::Vector2d oc = o.head<2>() - obj.centre.head<2>();
  const Eigen::Vector2d dxy = d.head<2>();
  double best = kInf;
  const double a = dxy.squaredNorm();  // a t^2 + 2 b t + c = 0 on the side
  const double b = oc.dot(dxy);
  const double disc = b * b - a * (oc.squaredNorm() - r * r);
  if (a > 0.0 && disc >= 0.0) {
    const double sq = std::sqrt(disc);
    for (const double t : {(-b - sq) / a, (-b + sq) / a}) {
      const double z = o.z() + t * d.z();
      if (t > kEps && z >= z_lo && z <= z_hi) best = std::min(best, t);
    }
  }
  if (d.z() != 0.0) {
    for (const double zc : {z_lo, z_hi}) {
      const double t = (zc - o.z()) / d.z();
      if (t > kEps && (oc + t * dxy).squaredNorm() <= r * r) best = std::min(best, t);
    }
  }
  return best;
}

double intersect_sphere(const SceneObject& obj, const Eigen::Vector3d& o,
                        const Eigen::Vector3d& d) {
  const double r = obj.half_extents.x();
  const Eigen::Vector3d oc = o - obj.centre;
  return first_positive_root(d.squaredNorm(), oc.dot(d), oc.squaredNorm() - r * r);
}

bool inside(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p, double tol) {
  return (p.array() >= box.min().array() - tol).all() &&
         (p.array() <= box.max().array() + tol).all();
}

}  // namespace

double intersect(const SceneObject& object, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& dir) {
  switch (object.kind) {
    case ShapeKind::kBox:
      return intersect_box(object.centre - object.half_extents, object.centre + object.half_extents,
                           origin, dir);
    case ShapeKind::kCylinder:
      return intersect_cylinder(object, origin, dir);
    case ShapeKind::kSphere:
      return intersect_sphere(object, origin, dir);
  }
  return kInf;
}

Scene::Scene(const Rgb& floor, const Rgb& wall, const Rgb& ceiling)
    : floor_(floor), wall_(wall), ceiling_(ceiling) {}

int Scene::room_of(const Eigen::Vector3d& p) const {
  for (std::size_t r = 0; r < rooms_.size(); ++r)
    if (inside(rooms_[r], p, 0.0)) return static_cast<int>(r);
  return -1;
}

// From inside room r the ray leaves through the nearest far-side face; if that point lies in a
// door, it goes on in the room beyond (the exit of that room is again its nearest far face).
Hit Scene::cast_structure(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                          int room) const {
  Hit hit;
  for (std::size_t pass = 0; room >= 0 && pass <= rooms_.size(); ++pass) {
    const Eigen::AlignedBox3d& box = rooms_[static_cast<std::size_t>(room)];
    double t_exit = kInf;
    int face = -1;
    for (int a = 0; a < 3; ++a) {
      if (dir[a] == 0.0) continue;
      const double bound = dir[a] > 0.0 ? box.max()[a] : box.min()[a];
      const double t = (bound - origin[a]) / dir[a];
      if (t < t_exit) {
        t_exit = t;
        face = a == 2 ? (dir[a] > 0.0 ? 2 : 3) : a;
      }
    }
    if (face < 0) return hit;
    const Eigen::Vector3d p = origin + t_exit * dir;
    int beyond = -1;
    for (const auto& door : doors_) {
      if (!inside(door, p, 1e-9)) continue;
      const Eigen::Vector3d ahead = p + 1e-6 * dir.normalized();
      for (std::size_t r = 0; r < rooms_.size(); ++r)
        if (static_cast<int>(r) != room && inside(rooms_[r], ahead, 0.0))
          beyond = static_cast<int>(r);
    }
    if (beyond < 0) {
      hit.t = t_exit;
      hit.colour = face == 3 ? floor_ : face == 2 ? ceiling_ : wall_;
      return hit;
    }
    room = beyond;
  }
  return hit;
}

Hit Scene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  Hit hit = cast_structure(origin, dir);
  for (const auto& obj : objects_) {
    const double t = intersect(obj, origin, dir);
    if (t < hit.t) hit = Hit{t, obj.id, obj.colour};
  }
  return hit;
}

}  // namespace signature_slam
