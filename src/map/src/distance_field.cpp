#include "brigade/map/distance_field.hpp"

#include <cmath>
#include <limits>

namespace brigade::map {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

// One line of the Felzenszwalb-Huttenlocher transform: d[q] = min_p (q - p)^2 + f[p].
// `v` and `z` are scratch buffers of n and n + 1 entries. Sites with f = inf never enter the
// envelope, so a line without sites stays at inf.
void transformLine(const float* f, float* d, int n, int* v, float* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kFar) continue;
    const float fq = f[q] + static_cast<float>(q) * static_cast<float>(q);
    float s = -kFar;
    while (k >= 0) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<float>(p) * static_cast<float>(p))) / (2.0f * static_cast<float>(q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kFar : s;
    z[k + 1] = kFar;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = kFar;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < static_cast<float>(q)) ++j;
    const float dq = static_cast<float>(q - v[j]);
    d[q] = dq * dq + f[v[j]];
  }
}

}  // namespace

void squaredDistanceTransform(std::vector<float>& f, const Eigen::Vector3i& size) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const int longest = std::max({nx, ny, nz});
  std::vector<float> in(longest), out(longest), z(longest + 1);
  std::vector<int> v(longest);
  // x: contiguous lines.
  for (std::size_t line = 0; line < static_cast<std::size_t>(ny) * nz; ++line) {
    float* row = f.data() + line * nx;
    std::copy(row, row + nx, in.begin());
    transformLine(in.data(), row, nx, v.data(), z.data());
  }
  // y and z: gather strided lines into the scratch buffer.
  auto strided = [&](int n, std::size_t stride, auto&& starts) {
    starts([&](std::size_t base) {
      for (int i = 0; i < n; ++i) in[i] = f[base + i * stride];
      transformLine(in.data(), out.data(), n, v.data(), z.data());
      for (int i = 0; i < n; ++i) f[base + i * stride] = out[i];
    });
  };
  if (ny > 1) {
    strided(ny, static_cast<std::size_t>(nx), [&](auto&& run) {
      for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) run(static_cast<std::size_t>(k) * nx * ny + i);
    });
  }
  if (nz > 1) {
    strided(nz, static_cast<std::size_t>(nx) * ny, [&](auto&& run) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) run(static_cast<std::size_t>(j) * nx + i);
    });
  }
}

DistanceField computeDistanceField(const VoxelGrid& grid) {
  const auto& g = grid.geometry();
  std::vector<float> f(g.cellCount());
  const auto& cells = grid.cells();
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = cells[i] == CellState::Occupied ? 0.0f : kFar;
  squaredDistanceTransform(f, g.size);
  const float res = static_cast<float>(g.resolution);
  for (auto& d : f) d = d == kFar ? kFar : std::sqrt(d) * res;
  return DistanceField(g, std::move(f));
}

}  // namespace brigade::map
