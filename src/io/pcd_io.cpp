// PCD input through pcl::io (every DATA encoding the PCL writer produces); the writers are in
// pcd_write.cpp.
#include "signature_slam/io/pcd_io.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace signature_slam {
namespace {

const pcl::PCLPointField* field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

const pcl::PCLPointField& require_float(const pcl::PCLPointCloud2& blob, const std::string& name,
                                        const std::string& path) {
  const pcl::PCLPointField* f = field(blob, name);
  if (f == nullptr || f->datatype != pcl::PCLPointField::FLOAT32) {
    throw std::runtime_error("load_pcd: " + path + " has no float field '" + name + "'");
  }
  return *f;
}

template <class T>
T read_at(const pcl::PCLPointCloud2& blob, std::size_t point, std::uint32_t offset) {
  T value;
  const std::size_t row = point / blob.width, col = point % blob.width;
  std::memcpy(&value, &blob.data[row * blob.row_step + col * blob.point_step + offset], sizeof(T));
  return value;
}

}  // namespace

RawCloud load_pcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // The header is checked first: pcl::PCDReader::read crashes on a file without fields.
  if (!std::ifstream(path).good() || reader.readHeader(path, blob) != 0) {
    throw std::runtime_error("load_pcd: cannot read " + path);
  }
  for (const char* name : {"x", "y", "z"}) require_float(blob, name, path);
  if (reader.read(path, blob) != 0) throw std::runtime_error("load_pcd: cannot read " + path);
  const std::uint32_t offsets[3] = {require_float(blob, "x", path).offset,
                                    require_float(blob, "y", path).offset,
                                    require_float(blob, "z", path).offset};
  const pcl::PCLPointField* colour = field(blob, "rgb");
  if (colour == nullptr) colour = field(blob, "rgba");
  const pcl::PCLPointField* label = field(blob, "label");
  RawCloud cloud;
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.frame_id = blob.header.frame_id;
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  cloud.xyz.resize(3 * n);
  if (colour != nullptr) cloud.rgb.resize(3 * n);
  if (label != nullptr) cloud.labels.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) cloud.xyz[3 * i + d] = read_at<float>(blob, i, offsets[d]);
    if (colour != nullptr) {
      const auto packed = read_at<std::uint32_t>(blob, i, colour->offset);
      cloud.rgb[3 * i] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
      cloud.rgb[3 * i + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
      cloud.rgb[3 * i + 2] = static_cast<std::uint8_t>(packed & 0xff);
    }
    if (label != nullptr) cloud.labels[i] = read_at<std::uint32_t>(blob, i, label->offset);
  }
  return cloud;
}

}  // namespace signature_slam
