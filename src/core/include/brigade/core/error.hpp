#pragma once
// Errors that reach a user: each names what was wrong and, for files, which file.

#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace brigade {

/// Base of every error Brigade throws on purpose; the message is meant for the user as it is.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read, parsed or written. what() is "<path>: <reason>".
class FileError : public Error {
 public:
  FileError(const std::filesystem::path& path, const std::string& reason);
  const std::filesystem::path& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path path_;
  std::string reason_;
};

/// Throws FileError(path, fmt::format(...)).
template <class... Args>
[[noreturn]] void failFile(const std::filesystem::path& path, fmt::format_string<Args...> f,
                           Args&&... args) {
  throw FileError(path, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace brigade
