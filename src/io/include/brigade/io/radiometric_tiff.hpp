#pragma once
// Radiometric thermal images as single-channel float32 TIFF in degrees Celsius (the FLAME 3 format).

#include <filesystem>

#include "brigade/msgs/sensors.hpp"

namespace brigade::io {

/// Reads a one-sample float32 TIFF (stripped or tiled, any compression libtiff has).
msgs::ThermalImage readRadiometricTiff(const std::filesystem::path& path);
void writeRadiometricTiff(const std::filesystem::path& path, const msgs::ThermalImage& image);

}  // namespace brigade::io
