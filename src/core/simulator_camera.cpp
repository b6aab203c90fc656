// The simulated Kinect (issue 7): per-pixel ray casting with screen-space culling of objects,
// range limits, depth noise sigma(z) = k z^2 and colour noise.
#include <algorithm>
#include <cmath>

#include "signature_slam/simulator.hpp"

namespace signature_slam {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
};

// Conservative image rectangle of a sphere (centre c in the camera frame, radius r): every point
// of it has x/z within [min, max] of the ratios at the extremes of x and z (z > 0 throughout).
PixelRect project_bound(const Eigen::Vector3d& c, double r, const Intrinsics& k) {
  PixelRect rect;
  if (c.z() + r <= 0.0) return rect;
  if (c.z() - r <= 1e-3) return PixelRect{0, k.width - 1, 0, k.height - 1};
  const double zs[2] = {c.z() - r, c.z() + r};
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (int a = 0; a < 2; ++a)
    for (const double z : zs)
      for (const double x : {c[a] - r, c[a] + r}) {
        lo[a] = std::min(lo[a], x / z);
        hi[a] = std::max(hi[a], x / z);
      }
  const auto clampi = [](double x, int n) {
    return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(n)));
  };
  rect.u0 = std::max(0, clampi(std::floor(k.cx + k.fx * lo[0]), k.width));
  rect.u1 = std::min(k.width - 1, clampi(std::ceil(k.cx + k.fx * hi[0]), k.width));
  rect.v0 = std::max(0, clampi(std::floor(k.cy + k.fy * lo[1]), k.height));
  rect.v1 = std::min(k.height - 1, clampi(std::ceil(k.cy + k.fy * hi[1]), k.height));
  return rect;
}

std::uint8_t noisy_channel(std::uint8_t c, double noise) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(c + noise), 0L, 255L));
}

}  // namespace

Intrinsics scaled_intrinsics(const SimulatorConfig& cfg) {
  const double sx = cfg.width / 640.0;
  const double sy = cfg.height / 480.0;
  // Pixel centres scale about the image corner: u + 0.5 is a continuous coordinate.
  return Intrinsics{cfg.width,
                    cfg.height,
                    cfg.fx * sx,
                    cfg.fy * sy,
                    (cfg.cx + 0.5) * sx - 0.5,
                    (cfg.cy + 0.5) * sy - 0.5};
}

DepthCamera::DepthCamera(const SimulatorConfig& cfg)
    : k_((cfg.validate(), scaled_intrinsics(cfg))),
      min_range_(cfg.min_range),
      max_range_(cfg.max_range),
      depth_noise_(cfg.depth_noise),
      colour_noise_(cfg.colour_noise),
      frame_id_(cfg.camera_frame) {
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
    const Eigen::Vector3d c = T_camera_map * obj.centre;
    const double r = obj.half_extents.norm();
    // Nothing of an object wholly beyond max_range can be valid, nor anything it hides.
    if (c.z() - r > max_range_) continue;
    const PixelRect rect = project_bound(c, r, k_);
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
  std::vector<Hit> hits(rays_.size());
  for (std::size_t i = 0; i < rays_.size(); ++i) hits[i] = scene.cast_structure(o, R * rays_[i]);
  cast_objects(scene, T_map_camera, hits);

  RawCloud cloud;
  cloud.width = static_cast<std::uint32_t>(k_.width);
  cloud.height = static_cast<std::uint32_t>(k_.height);
  cloud.frame_id = frame_id_;
  cloud.xyz.assign(3 * rays_.size(), kNaN);
  cloud.rgb.assign(3 * rays_.size(), 0);
  cloud.labels.assign(rays_.size(), 0);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    // Rays have z = 1 in the camera frame, so the ray parameter is the depth z.
    const double z = hits[i].t;
    if (!(z >= min_range_ && z <= max_range_)) continue;
    const double z_noisy = z + depth_noise_ * z * z * unit(rng);
    for (int a = 0; a < 3; ++a) cloud.xyz[3 * i + a] = static_cast<float>(z_noisy * rays_[i][a]);
    for (int a = 0; a < 3; ++a)
      cloud.rgb[3 * i + a] = noisy_channel(hits[i].colour[a], colour_noise_ * unit(rng));
    cloud.labels[i] = hits[i].label;
  }
  return cloud;
}

}  // namespace signature_slam
