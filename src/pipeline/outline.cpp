#include "pipeline/outline.hpp"

#include <cmath>
#include <limits>

namespace signature_slam::outline {

std::vector<bool> rows_at_border(const RawCloud& cloud, const FeatureResult& features, int margin) {
  std::vector<bool> cut(features.obs.size(), false);
  const auto m = static_cast<std::uint32_t>(margin);
  if (cloud.height <= 1 || m == 0 || features.point_of_raw.size() != cloud.size()) return cut;
  const auto mark = [&](std::uint32_t u, std::uint32_t v) {
    const std::int32_t row = features.point_of_raw[static_cast<std::size_t>(v) * cloud.width + u];
    if (row >= 0) cut[static_cast<std::size_t>(row)] = true;
  };
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    const bool edge_row = v < m || v + m >= cloud.height;
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      if (edge_row || u < m || u + m >= cloud.width) mark(u, v);
      if (!edge_row && u + 1 == m && cloud.width > 2 * m) u = cloud.width - m - 1;
    }
  }
  return cut;
}

namespace {

// Inverse depth (1/m) at pixel q of the cluster's surface through p, extended from the pixel
// inward of p (as far from p as q, on the other side): 1/z is affine in the pixel coordinates on a
// plane, so 2 / z_p - 1 / z_inward. Without a depth inward in the cluster (NaN), the surface is
// taken fronto-parallel.
double extended_inverse_depth(double z_p, double z_inward) {
  return std::isfinite(z_inward) ? 2.0 / z_p - 1.0 / z_inward : 1.0 / z_p;
}

}  // namespace

std::vector<double> edge_shares(const RawCloud& cloud,
                                const std::vector<std::int32_t>& cluster_of_raw,
                                std::size_t clusters, const DepthStep& step) {
  std::vector<double> share(clusters, -1.0);
  if (cloud.height <= 1 || cluster_of_raw.size() != cloud.size()) return share;
  std::vector<std::size_t> samples(clusters, 0), edges(clusters, 0);
  const auto w = static_cast<std::ptrdiff_t>(cloud.width);
  const auto h = static_cast<std::ptrdiff_t>(cloud.height);
  const auto depth = [&](std::ptrdiff_t u, std::ptrdiff_t v) {
    const bool inside = u >= 0 && v >= 0 && u < w && v < h;
    return inside ? static_cast<double>(cloud.xyz[3 * static_cast<std::size_t>(v * w + u) + 2])
                  : std::numeric_limits<double>::quiet_NaN();
  };
  const auto in_cluster = [&](std::ptrdiff_t u, std::ptrdiff_t v, std::int32_t c) {
    const bool inside = u >= 0 && v >= 0 && u < w && v < h;
    return inside && cluster_of_raw[static_cast<std::size_t>(v * w + u)] == c;
  };
  constexpr std::ptrdiff_t s = kStepPixels;
  const std::ptrdiff_t du[4] = {s, -s, 0, 0}, dv[4] = {0, 0, s, -s};
  for (std::ptrdiff_t v = 0; v < h; ++v) {
    for (std::ptrdiff_t u = 0; u < w; ++u) {
      const std::int32_t c = cluster_of_raw[static_cast<std::size_t>(v * w + u)];
      if (c < 0) continue;
      const auto k = static_cast<std::size_t>(c);
      const double z = depth(u, v);
      for (int d = 0; d < 4; ++d) {
        const std::ptrdiff_t uq = u + du[d], vq = v + dv[d];
        if (uq < 0 || vq < 0 || uq >= w || vq >= h) continue;
        if (cluster_of_raw[static_cast<std::size_t>(vq * w + uq)] == c) continue;
        const double zq = depth(uq, vq);
        // Behind the surface extended to q; a surface that recedes to infinity within the step
        // (1/z <= 0 there) has nothing behind it.
        const double z_inward = in_cluster(u - du[d], v - dv[d], c)
                                    ? depth(u - du[d], v - dv[d])
                                    : std::numeric_limits<double>::quiet_NaN();
        const double wq = extended_inverse_depth(z, z_inward);
        const double tolerance = step.at(z, std::isfinite(z_inward));
        ++samples[k];
        edges[k] += (!std::isfinite(zq) || (wq > 0.0 && zq > 1.0 / wq + tolerance)) ? 1 : 0;
      }
    }
  }
  for (std::size_t k = 0; k < clusters; ++k) {
    if (samples[k] > 0) share[k] = static_cast<double>(edges[k]) / static_cast<double>(samples[k]);
  }
  return share;
}

}  // namespace signature_slam::outline
