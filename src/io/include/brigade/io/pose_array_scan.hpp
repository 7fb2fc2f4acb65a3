#pragma once
// A scan stored as a ROS 1 serialized geometry_msgs/PoseArray (amcl3d's test data): header (seq,
// stamp, frame_id), then one pose per point of which only the position is used.

#include <filesystem>

#include "brigade/msgs/sensors.hpp"

namespace brigade::io {

msgs::PointCloud readPoseArrayScan(const std::filesystem::path& path);
msgs::PointCloud parsePoseArrayScan(std::string_view bytes, const std::filesystem::path& source);

}  // namespace brigade::io
