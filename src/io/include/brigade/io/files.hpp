#pragma once
// Whole-file reads and all-or-nothing writes: a reader either returns everything or throws, and a
// writer leaves either the complete new file or the old one, never half a file.

#include <filesystem>
#include <string>
#include <string_view>

namespace brigade::io {

/// Reads a whole file; throws FileError when it is missing, unreadable or above `max_bytes`.
std::string readFileBytes(const std::filesystem::path& path,
                          std::size_t max_bytes = std::size_t{4} << 30);

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// Lower-case extension without the dot ("pcd" for "a/b.PCD").
std::string extensionOf(const std::filesystem::path& path);

}  // namespace brigade::io
