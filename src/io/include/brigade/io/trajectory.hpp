#pragma once
// Trajectories in the KITTI odometry format (3x4 row-major pose per line, no time) and the TUM
// format (t x y z qx qy qz qw), with the parsing rules of evo so both tools read the same poses.

#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

namespace brigade::io {

struct Trajectory {
  std::vector<double> stamps;  ///< seconds; empty for KITTI files
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> poses;

  std::size_t size() const { return poses.size(); }
  bool hasStamps() const { return !stamps.empty(); }
};

enum class TrajectoryFormat { Kitti, Tum };

/// "kitti" or "tum"; throws brigade::Error on other names.
TrajectoryFormat trajectoryFormatFromName(std::string_view name);

/// Rotation blocks are kept as written (evo does not re-orthonormalise them); TUM quaternions are
/// normalised. Lines starting with '#' are comments.
Trajectory readKittiTrajectory(const std::filesystem::path& path);
Trajectory readTumTrajectory(const std::filesystem::path& path);
Trajectory readTrajectory(const std::filesystem::path& path, TrajectoryFormat format);

void writeKittiTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);
void writeTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace brigade::io
