#include "brigade/core/error.hpp"

namespace brigade {

FileError::FileError(const std::filesystem::path& path, const std::string& reason)
    : Error(path.string() + ": " + reason), path_(path), reason_(reason) {}

}  // namespace brigade
