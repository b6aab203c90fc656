// Binary PCD v0.7 output without PCL: a text header naming the fields (every one 4 bytes per
// value), then each point's values in field order, little-endian as on the machines we run on.
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

struct PcdField {
  std::string name;
  char type = 'F';  // F float, U unsigned, I signed integer
  int count = 1;    // values per point
};

// A binary PCD being written: the header at construction, then put() per value.
class PcdFile {
 public:
  PcdFile(const std::string& path, std::string who, const std::string& comment,
          const std::vector<PcdField>& fields, std::uint32_t width, std::uint32_t height)
      : out_(path, std::ios::binary), path_(path), who_(std::move(who)) {
    if (!out_) throw std::runtime_error(who_ + ": cannot open " + path_ + " for writing");
    out_ << "# .PCD v0.7 - " << comment << "\nVERSION 0.7\nFIELDS";
    for (const PcdField& f : fields) out_ << ' ' << f.name;
    out_ << "\nSIZE";
    for (std::size_t i = 0; i < fields.size(); ++i) out_ << " 4";
    out_ << "\nTYPE";
    for (const PcdField& f : fields) out_ << ' ' << f.type;
    out_ << "\nCOUNT";
    for (const PcdField& f : fields) out_ << ' ' << f.count;
    out_ << "\nWIDTH " << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
         << std::uint64_t{width} * height << "\nDATA binary\n";
  }

  template <class T>
  void put(T value) {
    static_assert(sizeof(T) == 4, "every PCD field here is 4 bytes");
    out_.write(reinterpret_cast<const char*>(&value), sizeof value);
  }

  void close() {
    out_.flush();
    if (!out_) throw std::runtime_error(who_ + ": write failed on " + path_);
  }

 private:
  std::ofstream out_;
  std::string path_, who_;
};

std::uint32_t packed_rgb(const std::uint8_t* rgb) {
  return (std::uint32_t{rgb[0]} << 16) | (std::uint32_t{rgb[1]} << 8) | std::uint32_t{rgb[2]};
}

}  // namespace

void save_pcd(const std::string& path, const RawCloud& cloud) {
  const std::size_t n = cloud.size();
  if (cloud.xyz.size() != 3 * n || static_cast<std::size_t>(cloud.width) * cloud.height != n)
    throw std::invalid_argument("save_pcd: " + path + ": width x height disagrees with xyz");
  if ((cloud.has_colour() && cloud.rgb.size() != 3 * n) ||
      (!cloud.labels.empty() && cloud.labels.size() != n))
    throw std::invalid_argument("save_pcd: " + path + ": rgb or labels size disagrees with xyz");
  // rgb is the 0x00RRGGBB integer stored in a float, as PCL packs it.
  PcdFile out(path, "save_pcd", "Point Cloud Data file format",
              {{"x"}, {"y"}, {"z"}, {"rgb"}, {"label", 'U'}}, cloud.width, cloud.height);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) out.put(cloud.xyz[3 * i + d]);
    out.put(cloud.has_colour() ? packed_rgb(&cloud.rgb[3 * i]) : std::uint32_t{0});
    out.put(cloud.labels.empty() ? std::uint32_t{0} : cloud.labels[i]);
  }
  out.close();
}

void save_features_pcd(const std::string& path, const FeatureResult& result) {
  const Observations& obs = result.obs;
  const bool colour = obs.has_colour();
  std::vector<PcdField> fields = {{"x"}, {"y"}, {"z"}};
  if (colour) fields.push_back({"rgb", 'U'});
  fields.push_back({"angle"});
  fields.push_back({"voxel", 'I'});
  if (colour) fields.push_back({"colour", 'I', kColourBins});
  PcdFile out(path, "save_features_pcd", "signature_slam features", fields,
              static_cast<std::uint32_t>(obs.size()), 1);
  for (std::size_t r = 0; r < obs.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    for (int d = 0; d < 3; ++d) out.put(static_cast<float>(obs.positions(row, d)));
    if (colour) out.put(packed_rgb(&result.rgb[3 * r]));
    out.put(static_cast<float>(obs.angles[row]));
    out.put(static_cast<std::int32_t>(obs.voxel[r]));
    for (int b = 0; colour && b < obs.colour_bins(); ++b) out.put(obs.colour_counts(row, b));
  }
  out.close();
}

}  // namespace signature_slam
