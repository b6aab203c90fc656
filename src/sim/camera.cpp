// The simulated Kinect: per-pixel ray casting with screen-space culling of objects,
// range limits, depth noise sigma(z) = k z^2 and colour noise.
#include <algorithm>
#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
};

constexpr double kNearPlane = 1e-3;  // m, objects are clipped to depth >= this

// Image rectangle covering the camera-frame points `pts`, all in front of the camera.
PixelRect project_points(const std::vector<Eigen::Vector3d>& pts, const Intrinsics& k) {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const auto& p : pts)
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], p[a] / p.z());
      hi[a] = std::max(hi[a], p[a] / p.z());
    }
  const auto pixel = [](double x, int n) {
    return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(n)));
  };
  PixelRect rect;
  if (pts.empty()) return rect;
  rect.u0 = std::max(0, pixel(std::floor(k.cx + k.fx * lo[0]), k.width));
  rect.u1 = std::min(k.width - 1, pixel(std::ceil(k.cx + k.fx * hi[0]), k.width));
  rect.v0 = std::max(0, pixel(std::floor(k.cy + k.fy * lo[1]), k.height));
  rect.v1 = std::min(k.height - 1, pixel(std::ceil(k.cy + k.fy * hi[1]), k.height));
  return rect;
}

// A conservative image rectangle of the object (camera pose T_camera_map). The object lies in a
// box (its bounding box; for a sphere, centre +/- r along the camera axes); the part of that box
// in front of the near plane is the convex hull of its corners there and of its edges' crossings
// of the plane, and a convex set projects inside the hull of its vertices' projections.
PixelRect project_bound(const SceneObject& obj, const Eigen::Isometry3d& T_camera_map,
                        const Intrinsics& k) {
  std::array<Eigen::Vector3d, 8> corners;
  const bool sphere = obj.kind == ShapeKind::kSphere;
  const Eigen::Vector3d c = T_camera_map * obj.centre;
  for (int j = 0; j < 8; ++j) {
    const Eigen::Vector3d sign((j & 1) ? 1.0 : -1.0, (j & 2) ? 1.0 : -1.0, (j & 4) ? 1.0 : -1.0);
    corners[static_cast<std::size_t>(j)] =
        sphere ? Eigen::Vector3d(c + obj.half_extents.x() * sign)
               : T_camera_map * Eigen::Vector3d(obj.centre + obj.half_extents.cwiseProduct(sign));
  }
  std::vector<Eigen::Vector3d> hull;
  for (std::size_t j = 0; j < 8; ++j) {
    const Eigen::Vector3d& a = corners[j];
    if (a.z() >= kNearPlane) hull.push_back(a);
    for (const std::size_t bit : {1u, 2u, 4u}) {
      if ((j & bit) != 0) continue;
      const Eigen::Vector3d& b = corners[j | bit];
      if ((a.z() < kNearPlane) != (b.z() < kNearPlane))
        hull.push_back(a + (kNearPlane - a.z()) / (b.z() - a.z()) * (b - a));
    }
  }
  return project_points(hull, k);
}

// Normal noise by table: entry k is the standard normal quantile at the middle of the k-th of
// 2^16 equally likely bins, so a 16-bit uniform index draws a (finely discretised) normal with
// tails cut at 4.3 sigma, rescaled to variance exactly 1. A pixel needs four draws (depth and
// three colour channels), all from one 64-bit draw of the generator: this is the hot loop.
constexpr std::size_t kNormalBins = 1u << 16;

std::vector<float> build_normal_table() {
  std::vector<double> upper(kNormalBins / 2);
  double x = 0.0;
  for (std::size_t j = 0; j < upper.size(); ++j) {
    // Upper-tail probability of bin kNormalBins / 2 + j; Newton on 0.5 erfc(x / sqrt 2) = q
    // from the previous (smaller) root converges monotonically (the tail is convex).
    const double q = (static_cast<double>(upper.size() - j) - 0.5) / kNormalBins;
    for (int it = 0; it < 8; ++it)
      x += (0.5 * std::erfc(x / M_SQRT2) - q) * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
    upper[j] = x;
  }
  double var = 0.0;
  for (const double u : upper) var += u * u / static_cast<double>(upper.size());
  std::vector<float> table(kNormalBins);
  for (std::size_t j = 0; j < upper.size(); ++j) {
    table[upper.size() + j] = static_cast<float>(upper[j] / std::sqrt(var));
    table[upper.size() - 1 - j] = -table[upper.size() + j];
  }
  return table;
}

const std::vector<float>& normal_table() {
  static const std::vector<float> table = build_normal_table();
  return table;
}

// round(c + noise) clamped to [0, 255]; the offset keeps the truncated value positive, so the
// cast rounds half up without a call to floor.
std::uint8_t noisy_channel(std::uint8_t c, double noise) {
  const double shifted = std::clamp(c + noise + 0.5, 0.0, 255.5) + 256.0;
  return static_cast<std::uint8_t>(static_cast<int>(shifted) - 256);
}

}  // namespace

Intrinsics scaled_intrinsics(const SimulatorConfig& cfg) {
  const double sx = cfg.width / 640.0;
  const double sy = cfg.height / 480.0;
  // Pixel centres scale about the image corner: u + 0.5 is a continuous coordinate.
  const PinholeIntrinsics pinhole{cfg.fx * sx, cfg.fy * sy, (cfg.cx + 0.5) * sx - 0.5,
                                  (cfg.cy + 0.5) * sy - 0.5};
  return Intrinsics{pinhole, cfg.width, cfg.height};
}

DepthCamera::DepthCamera(const Validated<SimulatorConfig>& cfg)
    : k_(scaled_intrinsics(cfg)),
      min_range_(cfg->min_range),
      max_range_(cfg->max_range),
      depth_noise_(cfg->depth_noise),
      colour_noise_(cfg->colour_noise),
      frame_id_(cfg->camera_frame) {
  rays_.reserve(static_cast<std::size_t>(k_.width) * static_cast<std::size_t>(k_.height));
  for (int v = 0; v < k_.height; ++v)
    for (int u = 0; u < k_.width; ++u)
      rays_.emplace_back((u - k_.cx) / k_.fx, (v - k_.cy) / k_.fy, 1.0);
}

void DepthCamera::cast_objects(const Scene& scene, const Eigen::Isometry3d& T_map_camera,
                               std::vector<Hit>& hits) const {
  const Eigen::Matrix3d R = T_map_camera.linear();
  const Eigen::Vector3d o = T_map_camera.translation();
  const Eigen::Isometry3d T_camera_map = T_map_camera.inverse();
  for (const auto& obj : scene.objects()) {
    // Nothing of an object wholly beyond max_range can be valid, nor anything it hides.
    if ((T_camera_map * obj.centre).z() - obj.half_extents.norm() > max_range_) continue;
    const PixelRect rect = project_bound(obj, T_camera_map, k_);
    for (int v = rect.v0; v <= rect.v1; ++v)
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * k_.width + u;
        const double t = intersect(obj, o, R * rays_[i]);
        if (t < hits[i].t) hits[i] = Hit{t, obj.id, obj.colour};
      }
  }
}

RawCloud DepthCamera::render(const Scene& scene, const Eigen::Isometry3d& T_map_camera,
                             Rng& rng) const {
  const Eigen::Matrix3d R = T_map_camera.linear();
  const Eigen::Vector3d o = T_map_camera.translation();
  const int room = scene.room_of(o);
  std::vector<Hit> hits(rays_.size());
  for (std::size_t i = 0; i < rays_.size(); ++i)
    hits[i] = scene.cast_structure(o, R * rays_[i], room);
  cast_objects(scene, T_map_camera, hits);

  RawCloud cloud;
  cloud.width = static_cast<std::uint32_t>(k_.width);
  cloud.height = static_cast<std::uint32_t>(k_.height);
  cloud.frame_id = frame_id_;
  cloud.xyz.assign(3 * rays_.size(), kNaN);
  cloud.rgb.assign(3 * rays_.size(), 0);
  cloud.labels.assign(rays_.size(), 0);
  const std::vector<float>& normal = normal_table();
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    // Rays have z = 1 in the camera frame, so the ray parameter is the depth z.
    const double z = hits[i].t;
    if (!(z >= min_range_ && z <= max_range_)) continue;
    std::uint64_t bits = rng();
    const double z_noisy = z + depth_noise_ * z * z * normal[bits & 0xffffu];
    for (int a = 0; a < 3; ++a) cloud.xyz[3 * i + a] = static_cast<float>(z_noisy * rays_[i][a]);
    for (int a = 0; a < 3; ++a) {
      bits >>= 16;
      cloud.rgb[3 * i + a] =
          noisy_channel(hits[i].colour[a], colour_noise_ * normal[bits & 0xffffu]);
    }
    cloud.labels[i] = hits[i].label;
  }
  return cloud;
}

}  // namespace signature_slam
