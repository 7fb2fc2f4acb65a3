#include "brigade/io/radiometric_tiff.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

#include <tiffio.h>
#include <unistd.h>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {
namespace {

// libtiff reports through global handlers; collect the last message per thread instead of
// letting it print to stderr, so the error we throw carries it.
thread_local std::string tiff_last_error;

void collectTiffMessage(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  tiff_last_error = (module ? std::string(module) + ": " : std::string()) + buf;
}
void ignoreTiffWarning(const char*, const char*, va_list) {}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(collectTiffMessage);
    TIFFSetWarningHandler(ignoreTiffWarning);
  });
}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

}  // namespace

std::unique_ptr<TIFF, TiffCloser> openTiff(const std::filesystem::path& path, const char* mode) {
  installHandlers();
  tiff_last_error.clear();
  TIFF* t = TIFFOpen(path.c_str(), mode);
  if (!t) {
    failFile(path, "cannot open as TIFF{}", tiff_last_error.empty() ? "" : " (" + tiff_last_error + ")");
  }
  return std::unique_ptr<TIFF, TiffCloser>(t);
}

msgs::ThermalImage readRadiometricTiff(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) failFile(path, "cannot open for reading (does it exist?)");
  auto tif = openTiff(path, "rm");  // "m": no memory-mapping, so a truncated file reads as an error
  std::uint32_t width = 0, height = 0;
  std::uint16_t samples = 1, bits = 0, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  if (width == 0 || height == 0 || width > 32768 || height > 32768) {
    failFile(path, "image size {} x {} is not usable", width, height);
  }
  if (samples != 1 || bits != 32 || format != SAMPLEFORMAT_IEEEFP) {
    failFile(path, "is not a radiometric image: expected 1 float32 sample per pixel, found {} sample(s) of {} bits, format {}",
             samples, bits, format == SAMPLEFORMAT_IEEEFP ? "float" : (format == SAMPLEFORMAT_INT ? "signed int" : "unsigned int"));
  }
  msgs::ThermalImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.celsius.assign(std::size_t{width} * height, 0.0f);
  if (TIFFIsTiled(tif.get())) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif.get(), TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif.get(), TIFFTAG_TILELENGTH, &th);
    if (tw == 0 || th == 0 || tw > 65536 || th > 65536) failFile(path, "tile size {} x {} is not usable", tw, th);
    std::vector<float> tile(std::size_t{tw} * th);
    if (static_cast<std::size_t>(TIFFTileSize(tif.get())) != tile.size() * sizeof(float)) {
      failFile(path, "tile byte size does not match its {} x {} float pixels", tw, th);
    }
    for (std::uint32_t y0 = 0; y0 < height; y0 += th) {
      for (std::uint32_t x0 = 0; x0 < width; x0 += tw) {
        if (TIFFReadTile(tif.get(), tile.data(), x0, y0, 0, 0) < 0) {
          failFile(path, "cannot read the tile at ({}, {}): {}", x0, y0, tiff_last_error);
        }
        for (std::uint32_t y = y0; y < std::min(height, y0 + th); ++y)
          for (std::uint32_t x = x0; x < std::min(width, x0 + tw); ++x)
            img.celsius[std::size_t{y} * width + x] = tile[std::size_t{y - y0} * tw + (x - x0)];
      }
    }
  } else {
    if (static_cast<std::size_t>(TIFFScanlineSize(tif.get())) != std::size_t{width} * sizeof(float)) {
      failFile(path, "scanline byte size does not match its {} float pixels", width);
    }
    for (std::uint32_t y = 0; y < height; ++y) {
      if (TIFFReadScanline(tif.get(), img.celsius.data() + std::size_t{y} * width, y, 0) < 0) {
        failFile(path, "cannot read row {}: {}", y, tiff_last_error);
      }
    }
  }
  for (std::size_t i = 0; i < img.celsius.size(); ++i) {
    if (!std::isfinite(img.celsius[i])) {
      failFile(path, "pixel ({}, {}) is not a finite temperature", i % width, i / width);
    }
  }
  return img;
}

void writeRadiometricTiff(const std::filesystem::path& path, const msgs::ThermalImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.celsius.size() != static_cast<std::size_t>(image.width) * image.height) {
    failFile(path, "refusing to write an image whose pixel count does not match {} x {}", image.width, image.height);
  }
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(static_cast<long>(::getpid()));
  {
    auto tif = openTiff(tmp, "w");
    TIFFSetField(tif.get(), TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(image.width));
    TIFFSetField(tif.get(), TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(image.height));
    TIFFSetField(tif.get(), TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif.get(), TIFFTAG_BITSPERSAMPLE, 32);
    TIFFSetField(tif.get(), TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
    TIFFSetField(tif.get(), TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif.get(), TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif.get(), TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    TIFFSetField(tif.get(), TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(image.height));
    TIFFSetField(tif.get(), TIFFTAG_IMAGEDESCRIPTION, "radiometric, degrees Celsius");
    for (int y = 0; y < image.height; ++y) {
      auto* row = const_cast<float*>(image.celsius.data() + static_cast<std::size_t>(y) * image.width);
      if (TIFFWriteScanline(tif.get(), row, static_cast<std::uint32_t>(y), 0) < 0) {
        tif.reset();
        std::filesystem::remove(tmp);
        failFile(path, "write error: {}", tiff_last_error);
      }
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    failFile(path, "cannot replace the file: {}", ec.message());
  }
}

}  // namespace brigade::io
