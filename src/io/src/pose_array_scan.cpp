#include "brigade/io/pose_array_scan.hpp"

#include <cmath>
#include <cstring>

#include "brigade/core/error.hpp"
#include "brigade/io/files.hpp"

namespace brigade::io {
namespace {

template <class T>
T take(std::string_view bytes, std::size_t& pos, const std::filesystem::path& source,
       const char* what) {
  if (bytes.size() - pos < sizeof(T)) failFile(source, "truncated while reading {}", what);
  T v;
  std::memcpy(&v, bytes.data() + pos, sizeof(T));  // ROS 1 serialization is little endian
  pos += sizeof(T);
  return v;
}

}  // namespace

msgs::PointCloud parsePoseArrayScan(std::string_view bytes, const std::filesystem::path& source) {
  std::size_t pos = 0;
  const auto seq = take<std::uint32_t>(bytes, pos, source, "header.seq");
  (void)seq;
  const auto sec = take<std::uint32_t>(bytes, pos, source, "header.stamp.sec");
  const auto nsec = take<std::uint32_t>(bytes, pos, source, "header.stamp.nsec");
  if (nsec >= 1'000'000'000u) failFile(source, "header.stamp.nsec {} is not below 1e9", nsec);
  const auto frame_len = take<std::uint32_t>(bytes, pos, source, "header.frame_id length");
  if (frame_len > bytes.size() - pos) failFile(source, "frame_id length {} exceeds the file", frame_len);
  msgs::PointCloud cloud;
  cloud.header.frame_id.assign(bytes.data() + pos, frame_len);
  pos += frame_len;
  cloud.header.stamp = Time{static_cast<std::int64_t>(sec) * 1'000'000'000 + nsec};
  const auto count = take<std::uint32_t>(bytes, pos, source, "pose count");
  constexpr std::size_t kPoseBytes = 7 * sizeof(double);
  if (count > (bytes.size() - pos) / kPoseBytes) {
    failFile(source, "says {} poses but only {} bytes follow ({} needed)", count, bytes.size() - pos,
             std::size_t{count} * kPoseBytes);
  }
  if (bytes.size() - pos != std::size_t{count} * kPoseBytes) {
    failFile(source, "has {} bytes after its {} poses", bytes.size() - pos - std::size_t{count} * kPoseBytes, count);
  }
  cloud.points.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    double v[7];
    std::memcpy(v, bytes.data() + pos, kPoseBytes);
    pos += kPoseBytes;
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
      failFile(source, "point {} has a non-finite coordinate", i);
    }
    cloud.points.emplace_back(static_cast<float>(v[0]), static_cast<float>(v[1]),
                              static_cast<float>(v[2]));
  }
  return cloud;
}

msgs::PointCloud readPoseArrayScan(const std::filesystem::path& path) {
  return parsePoseArrayScan(readFileBytes(path), path);
}

}  // namespace brigade::io
