// Binary PCD v0.7 output of simulated clouds, written without PCL: a text header, then
// per point x y z (float32), rgb (the 0x00RRGGBB integer stored in a float32, as PCL packs it)
// and label (uint32), little-endian as on the machines we run on.
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {

void write_pcd(const std::string& path, const RawCloud& cloud) {
  const std::size_t n = cloud.size();
  if (cloud.xyz.size() != 3 * n || static_cast<std::size_t>(cloud.width) * cloud.height != n)
    throw std::invalid_argument("write_pcd: " + path + ": width x height disagrees with xyz");
  if ((cloud.has_colour() && cloud.rgb.size() != 3 * n) ||
      (!cloud.labels.empty() && cloud.labels.size() != n))
    throw std::invalid_argument("write_pcd: " + path + ": rgb or labels size disagrees with xyz");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("write_pcd: cannot open " + path + " for writing");
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      << "FIELDS x y z rgb label\nSIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
      << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height
      << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::vector<char> data(n * 20);
  for (std::size_t i = 0; i < n; ++i) {
    char* p = data.data() + 20 * i;
    std::memcpy(p, &cloud.xyz[3 * i], 12);
    std::uint32_t rgb = 0;
    if (cloud.has_colour())
      rgb = (std::uint32_t{cloud.rgb[3 * i]} << 16) | (std::uint32_t{cloud.rgb[3 * i + 1]} << 8) |
            std::uint32_t{cloud.rgb[3 * i + 2]};
    std::memcpy(p + 12, &rgb, 4);
    const std::uint32_t label = cloud.labels.empty() ? 0 : cloud.labels[i];
    std::memcpy(p + 16, &label, 4);
  }
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) throw std::runtime_error("write_pcd: write failed on " + path);
}

}  // namespace signature_slam
