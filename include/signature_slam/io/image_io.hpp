// Reading the image files of RGB-D datasets (the slambook layout: color/N.png, depth/N.pgm).
// Errors throw std::runtime_error naming the file and the problem.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace signature_slam {

struct RgbImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, R G B
};

struct Depth16Image {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint16_t> values;  // width * height, row-major, in the file's unit (e.g. mm)
};

/// An 8-bit PNG (RGB, RGBA, grey or palette; converted to RGB).
RgbImage read_png(const std::string& path);

/// A binary 16-bit PGM (P5, maxval > 255, big-endian samples as the format specifies).
Depth16Image read_pgm16(const std::string& path);

}  // namespace signature_slam
