#include "signature_slam/io/image_io.hpp"

#include <png.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace signature_slam {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

struct PngReader {
  png_image image{};
  ~PngReader() { png_image_free(&image); }
};

}  // namespace

RgbImage read_png(const std::string& path) {
  PngReader reader;
  reader.image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&reader.image, path.c_str()) == 0) {
    fail(path, std::string("cannot read PNG: ") + reader.image.message);
  }
  reader.image.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = reader.image.width;
  out.height = reader.image.height;
  out.rgb.resize(PNG_IMAGE_SIZE(reader.image));
  if (png_image_finish_read(&reader.image, nullptr, out.rgb.data(), 0, nullptr) == 0) {
    fail(path, std::string("cannot decode PNG: ") + reader.image.message);
  }
  return out;
}

Depth16Image read_pgm16(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(path, "cannot open");
  std::string magic;
  long width = 0;
  long height = 0;
  long maxval = 0;
  file >> magic >> width >> height >> maxval;
  if (!file || magic != "P5") fail(path, "not a binary PGM (P5) file");
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) fail(path, "bad image size");
  if (maxval <= 255 || maxval > 65535) fail(path, "not a 16-bit PGM (maxval must be 256..65535)");
  file.get();  // the single whitespace byte before the samples
  Depth16Image out;
  out.width = static_cast<std::uint32_t>(width);
  out.height = static_cast<std::uint32_t>(height);
  std::vector<unsigned char> bytes(2 * static_cast<std::size_t>(width) * height);
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (file.gcount() != static_cast<std::streamsize>(bytes.size())) fail(path, "truncated data");
  out.values.resize(bytes.size() / 2);
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    out.values[i] = static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1]);
  }
  return out;
}

}  // namespace signature_slam
