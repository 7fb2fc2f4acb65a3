#include "brigade/io/png_io.hpp"

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <string>

#include <png.h>

#include "brigade/core/error.hpp"

namespace brigade::io {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through a callback that must not return; it longjmps back to the
// setjmp in the caller, after storing its message here (no C++ object with a destructor lives
// between the two, so the jump is safe).
struct PngErrorState {
  std::string message;
};

void pngError(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  if (state) state->message = msg ? msg : "unknown libpng error";
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

// Kept apart from readGrayPng so every object with a destructor lives outside the setjmp frame.
bool decode(std::FILE* file, PngErrorState& err, GrayImage& out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
  if (!png) {
    err.message = "cannot create a libpng reader";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (err.message.empty()) err.message = "cannot create a libpng reader";
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (depth == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_COLOR || color == PNG_COLOR_TYPE_PALETTE) png_set_rgb_to_gray_fixed(png, 1, -1, -1);
  if (color & PNG_COLOR_MASK_ALPHA || png_get_valid(png, info, PNG_INFO_tRNS)) png_set_strip_alpha(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 1 || png_get_rowbytes(png, info) != width) {
    png_error(png, "cannot convert to 8-bit gray");
  }
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.pixels.assign(static_cast<std::size_t>(width) * height, 0);
  // Row by row, so there is no row table to free on the error path (interlaced files would
  // need several passes; label masks are never interlaced).
  if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) png_error(png, "interlaced PNG is not supported");
  for (png_uint_32 r = 0; r < height; ++r) {
    png_read_row(png, out.pixels.data() + static_cast<std::size_t>(r) * width, nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool encode(std::FILE* file, PngErrorState& err, const GrayImage& image) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
  if (!png) {
    err.message = "cannot create a libpng writer";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (err.message.empty()) err.message = "cannot create a libpng writer";
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < image.height; ++r) {
    png_write_row(png, image.pixels.data() + static_cast<std::size_t>(r) * image.width);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

GrayImage readGrayPng(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) failFile(path, "cannot open for reading (does it exist?)");
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) failFile(path, "cannot open for reading");
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    failFile(path, "not a PNG file (bad signature)");
  }
  std::rewind(file.get());
  PngErrorState err;
  GrayImage image;
  if (!decode(file.get(), err, image)) failFile(path, "cannot read PNG: {}", err.message);
  return image;
}

void writeGrayPng(const std::filesystem::path& path, const GrayImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    failFile(path, "cannot write PNG: image of {} x {} holds {} pixels", image.width, image.height, image.pixels.size());
  }
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    FilePtr file(std::fopen(tmp.c_str(), "wb"));
    if (!file) failFile(path, "cannot open for writing");
    PngErrorState err;
    if (!encode(file.get(), err, image)) {
      file.reset();
      std::filesystem::remove(tmp);
      failFile(path, "cannot write PNG: {}", err.message);
    }
    if (std::fflush(file.get()) != 0) {
      file.reset();
      std::filesystem::remove(tmp);
      failFile(path, "cannot write PNG (disk full?)");
    }
  }
  std::filesystem::rename(tmp, path);  // nothing half-written under the real name
}

}  // namespace brigade::io
