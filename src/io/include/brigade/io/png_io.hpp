#pragma once
// 8-bit grayscale PNG images (label masks such as FLAME 3's temperature classes), read and
// written with libpng. Colour or 16-bit files are converted to 8-bit gray on read.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace brigade::io {

/// One byte per pixel, row-major.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;

  std::uint8_t at(int u, int v) const { return pixels[static_cast<std::size_t>(v) * width + u]; }
};

/// Throws FileError naming the file when it is missing or not a readable PNG.
GrayImage readGrayPng(const std::filesystem::path& path);
void writeGrayPng(const std::filesystem::path& path, const GrayImage& image);

}  // namespace brigade::io
