#pragma once
// Helpers shared by the tests: the reference data folder (tests skip when it is absent) and
// self-cleaning temporary folders.

#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace brigade::testing {

inline std::filesystem::path sharedData(const std::string& relative) {
  return std::filesystem::path(BRIGADE_SHARED_DATA) / relative;
}

/// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("brigade_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace brigade::testing

/// Skips the test with a message when a reference data file is missing (fresh clone elsewhere).
#define BRIGADE_REQUIRE_DATA(relative)                                                    \
  do {                                                                                    \
    if (!std::filesystem::exists(::brigade::testing::sharedData(relative))) {             \
      GTEST_SKIP() << "reference data " << ::brigade::testing::sharedData(relative)       \
                   << " is absent; skipping";                                             \
    }                                                                                     \
  } while (0)
