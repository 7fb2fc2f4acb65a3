#pragma once
// Synthetic radiometric frames for the perception tests and benchmark.

#include <cmath>

#include "brigade/core/random.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::perception::testing {

inline msgs::ThermalImage backgroundImage(int w, int h, float celsius, double noise, std::uint64_t seed = 1) {
  msgs::ThermalImage img;
  img.width = w;
  img.height = h;
  img.intrinsics = {w * 1.7, w * 1.7, w / 2.0, h / 2.0};
  img.celsius.resize(static_cast<std::size_t>(w) * h);
  auto rng = RandomStream(seed).at(0);
  for (auto& c : img.celsius) c = celsius + static_cast<float>(noise * rng.normal());
  return img;
}

/// Sets every pixel whose centre lies within `radius` of (u, v) to `celsius`; returns the count.
inline int paintDisc(msgs::ThermalImage& img, double u, double v, double radius, float celsius) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (std::hypot(x + 0.5 - u, y + 0.5 - v) <= radius) {
        img.at(x, y) = celsius;
        ++n;
      }
  return n;
}

inline void paintRect(msgs::ThermalImage& img, int x0, int y0, int x1, int y1, float celsius) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) img.at(x, y) = celsius;
}

}  // namespace brigade::perception::testing
