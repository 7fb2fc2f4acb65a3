#include "brigade/perception/thermal_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::perception {
namespace {

// Binary erosion or dilation with a (2r+1)^2 square, separable: a sliding count per row, then
// per column. O(pixels) whatever r. Outside the image counts as background for erosion (so a
// blob cut by the border keeps a rim only where it is wide enough) and as nothing for dilation.
void squareFilter(std::vector<std::uint8_t>& m, int w, int h, int r, bool erode, std::vector<std::uint8_t>& tmp) {
  const int side = 2 * r + 1;
  tmp.assign(m.size(), 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = m.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* out = tmp.data() + static_cast<std::size_t>(y) * w;
    int count = 0;
    for (int x = 0; x < std::min(r, w); ++x) count += row[x];
    for (int x = 0; x < w; ++x) {
      if (x + r < w) count += row[x + r];
      if (x - r - 1 >= 0) count -= row[x - r - 1];
      out[x] = erode ? static_cast<std::uint8_t>(count == side) : static_cast<std::uint8_t>(count > 0);
    }
  }
  std::vector<int> counts(static_cast<std::size_t>(w), 0);
  for (int y = 0; y < std::min(r, h); ++y)
    for (int x = 0; x < w; ++x) counts[x] += tmp[static_cast<std::size_t>(y) * w + x];
  for (int y = 0; y < h; ++y) {
    if (y + r < h)
      for (int x = 0; x < w; ++x) counts[x] += tmp[static_cast<std::size_t>(y + r) * w + x];
    if (y - r - 1 >= 0)
      for (int x = 0; x < w; ++x) counts[x] -= tmp[static_cast<std::size_t>(y - r - 1) * w + x];
    std::uint8_t* out = m.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x)
      out[x] = erode ? static_cast<std::uint8_t>(counts[x] == side) : static_cast<std::uint8_t>(counts[x] > 0);
  }
}

}  // namespace

const ThermalCalibration& ThermalCalibrations::of(const std::string& camera, const std::string& source) const {
  for (const auto& c : cameras)
    if (c.camera == camera) return c;
  throw Error(fmt::format("{}: no thermal calibration for camera '{}' ({} calibrated)", source, camera, cameras.size()));
}

ThermalCalibrations loadThermalCalibrations(const std::filesystem::path& file) {
  auto cal = loadParams<ThermalCalibrations>(file);
  for (std::size_t i = 0; i < cal.cameras.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (cal.cameras[i].camera == cal.cameras[j].camera)
        failFile(file, "cameras: '{}' is calibrated twice", cal.cameras[i].camera);
  return cal;
}

Segmentation segmentFire(const msgs::ThermalImage& image, const ThermalCalibration& calibration,
                         const SegmentationParams& params, const std::string& source) {
  if (image.width != calibration.width || image.height != calibration.height) {
    throw Error(fmt::format("{}: image is {} x {} but camera '{}' is calibrated for {} x {}", source, image.width,
                            image.height, calibration.camera, calibration.width, calibration.height));
  }
  return segmentAbove(image, calibration.threshold(), params, source);
}

Segmentation segmentAbove(const msgs::ThermalImage& image, double threshold_celsius, const SegmentationParams& params,
                          const std::string& source) {
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0 || image.celsius.size() != static_cast<std::size_t>(w) * h) {
    throw Error(fmt::format("{}: image of {} x {} holds {} temperatures", source, w, h, image.celsius.size()));
  }
  if (!std::isfinite(threshold_celsius)) throw Error(fmt::format("{}: threshold is not a number", source));
  Segmentation seg;
  seg.width = w;
  seg.height = h;
  seg.threshold_celsius = threshold_celsius;
  const std::size_t n = image.celsius.size();
  seg.mask.resize(n);
  const float t = static_cast<float>(threshold_celsius);
  bool nan = false;
  for (std::size_t i = 0; i < n; ++i) {
    const float c = image.celsius[i];
    nan |= std::isnan(c);
    seg.mask[i] = static_cast<std::uint8_t>(c >= t);
  }
  if (nan) {
    const auto it = std::find_if(image.celsius.begin(), image.celsius.end(), [](float c) { return std::isnan(c); });
    const auto i = static_cast<std::size_t>(it - image.celsius.begin());
    throw Error(fmt::format("{}: temperature at pixel ({}, {}) is NaN (not a radiometric image, or a broken frame)",
                            source, i % w, i / w));
  }
  if (params.opening_radius_px > 0) {
    std::vector<std::uint8_t> tmp;
    squareFilter(seg.mask, w, h, params.opening_radius_px, true, tmp);
    squareFilter(seg.mask, w, h, params.opening_radius_px, false, tmp);
  }

  // Connected components (8-neighbours) by flood fill with an explicit stack, in scan order, so
  // labels and blob order depend only on the image.
  seg.labels.assign(n, 0);
  std::vector<std::int32_t> stack;
  std::vector<FireBlob> blobs;
  std::int32_t next = 1;
  for (int y0 = 0; y0 < h; ++y0) {
    for (int x0 = 0; x0 < w; ++x0) {
      const std::size_t i0 = static_cast<std::size_t>(y0) * w + x0;
      if (!seg.mask[i0] || seg.labels[i0]) continue;
      FireBlob b;
      b.label = next;
      b.min_px = {x0, y0};
      b.max_px = {x0, y0};
      b.peak_celsius = -std::numeric_limits<double>::infinity();
      double su = 0, sv = 0, sc = 0;
      seg.labels[i0] = next;
      stack.assign(1, static_cast<std::int32_t>(i0));
      while (!stack.empty()) {
        const std::size_t i = static_cast<std::size_t>(stack.back());
        stack.pop_back();
        const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
        const double c = image.celsius[i];
        ++b.area;
        su += x + 0.5;
        sv += y + 0.5;
        sc += c;
        b.peak_celsius = std::max(b.peak_celsius, c);
        b.min_px = b.min_px.cwiseMin(Eigen::Vector2i(x, y));
        b.max_px = b.max_px.cwiseMax(Eigen::Vector2i(x, y));
        for (int dy = -1; dy <= 1; ++dy) {
          const int yy = y + dy;
          if (yy < 0 || yy >= h) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx;
            if (xx < 0 || xx >= w) continue;
            const std::size_t j = static_cast<std::size_t>(yy) * w + xx;
            if (seg.mask[j] && !seg.labels[j]) {
              seg.labels[j] = next;
              stack.push_back(static_cast<std::int32_t>(j));
            }
          }
        }
      }
      b.centroid = {su / b.area, sv / b.area};
      b.mean_celsius = sc / b.area;
      blobs.push_back(b);
      ++next;
    }
  }
  // Drop small blobs from mask and labels; renumber the kept ones 1..k in order of size.
  std::vector<FireBlob> kept;
  for (const auto& b : blobs)
    if (b.area >= params.min_area_px) kept.push_back(b);
  std::stable_sort(kept.begin(), kept.end(), [](const FireBlob& a, const FireBlob& b) { return a.area > b.area; });
  std::vector<std::int32_t> relabel(blobs.size() + 1, 0);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    relabel[kept[k].label] = static_cast<std::int32_t>(k + 1);
    kept[k].label = static_cast<std::int32_t>(k + 1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    seg.labels[i] = relabel[seg.labels[i]];
    seg.mask[i] = static_cast<std::uint8_t>(seg.labels[i] != 0);
  }
  seg.blobs = std::move(kept);
  return seg;
}

const FireBlob* nearestBlob(const Segmentation& seg, const Eigen::Vector2d& pixel, double max_distance_px) {
  const FireBlob* best = nullptr;
  double best_d = max_distance_px;
  for (const auto& b : seg.blobs) {
    const double d = (b.centroid - pixel).norm();
    if (d <= best_d) {
      best_d = d;
      best = &b;
    }
  }
  return best;
}

FireBlob combineBlobs(const std::vector<const FireBlob*>& members) {
  if (members.empty()) throw Error("combineBlobs: no blob to combine");
  FireBlob out = *members.front();
  if (members.size() == 1) return out;
  double su = 0, sv = 0, sc = 0;
  int area = 0, largest = -1;
  for (const auto* b : members) {
    su += b->centroid.x() * b->area;
    sv += b->centroid.y() * b->area;
    sc += b->mean_celsius * b->area;
    area += b->area;
    out.peak_celsius = std::max(out.peak_celsius, b->peak_celsius);
    out.min_px = out.min_px.cwiseMin(b->min_px);
    out.max_px = out.max_px.cwiseMax(b->max_px);
    if (b->area > largest) {
      largest = b->area;
      out.label = b->label;
    }
  }
  out.area = area;
  out.centroid = {su / area, sv / area};
  out.mean_celsius = sc / area;
  return out;
}

void mergeBlobs(Segmentation& seg, const std::vector<int>& group) {
  if (group.size() != seg.blobs.size()) throw Error("mergeBlobs: one group per blob expected");
  std::map<int, std::vector<const FireBlob*>> members;
  for (std::size_t k = 0; k < group.size(); ++k) members[group[k]].push_back(&seg.blobs[k]);
  std::vector<FireBlob> merged;
  std::vector<std::int32_t> relabel(seg.blobs.size() + 1, 0);
  for (const auto& [g, list] : members) {
    merged.push_back(combineBlobs(list));
    for (const auto* b : list) relabel[b->label] = merged.back().label;  // old label -> surviving old label
  }
  std::stable_sort(merged.begin(), merged.end(), [](const FireBlob& a, const FireBlob& b) {
    return a.area > b.area || (a.area == b.area && a.label < b.label);
  });
  std::vector<std::int32_t> renumber(seg.blobs.size() + 1, 0);
  for (std::size_t k = 0; k < merged.size(); ++k) {
    renumber[merged[k].label] = static_cast<std::int32_t>(k + 1);
    merged[k].label = static_cast<std::int32_t>(k + 1);
  }
  for (auto& l : seg.labels) l = renumber[relabel[l]];
  seg.blobs = std::move(merged);
}

}  // namespace brigade::perception
