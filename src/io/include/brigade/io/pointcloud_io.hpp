#pragma once
// Point clouds in PCD (v0.7: ascii, binary, binary_compressed) and PLY (ascii, binary little and
// big endian). Columns are matched by name: x y z, intensity (also "scalar_intensity", "i"), ring,
// time (also "t", "timestamp"); other columns are skipped.

#include <filesystem>

#include "brigade/msgs/sensors.hpp"

namespace brigade::io {

/// What to do with points whose coordinates are NaN or infinite (organized PCD files use NaN for
/// "no return"). The default rejects the file: silently dropping data hides broken inputs.
enum class NonFinitePoints { Reject, Drop };

struct PointCloudReadOptions {
  NonFinitePoints non_finite = NonFinitePoints::Reject;
};

enum class PcdEncoding { Ascii, Binary };
enum class PlyEncoding { Ascii, BinaryLittleEndian };

msgs::PointCloud readPcd(const std::filesystem::path& path, PointCloudReadOptions options = {});
msgs::PointCloud readPly(const std::filesystem::path& path, PointCloudReadOptions options = {});
/// Parses PCD/PLY bytes; `source` names them in errors (the file they came from).
msgs::PointCloud parsePcd(std::string_view bytes, const std::filesystem::path& source,
                          PointCloudReadOptions options = {});
msgs::PointCloud parsePly(std::string_view bytes, const std::filesystem::path& source,
                          PointCloudReadOptions options = {});
/// By extension: .pcd or .ply.
msgs::PointCloud readPointCloud(const std::filesystem::path& path,
                                PointCloudReadOptions options = {});

void writePcd(const std::filesystem::path& path, const msgs::PointCloud& cloud,
              PcdEncoding encoding = PcdEncoding::Binary);
void writePly(const std::filesystem::path& path, const msgs::PointCloud& cloud,
              PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);
/// By extension: .pcd (binary) or .ply (binary little endian).
void writePointCloud(const std::filesystem::path& path, const msgs::PointCloud& cloud);

}  // namespace brigade::io
