#pragma once
// Helpers shared by the tests: the reference data folder (tests skip when it is absent) and
// self-cleaning temporary folders.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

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

#ifdef BRIGADE_SOURCE_DIR
/// A scenario in `dir` on the shipped arena with the given robots (YAML list items, e.g.
/// "{name: m210_1, profile: robots/m210.yaml, start: [-1, -12, 0], yaw: 1.5708}") and extra
/// top-level lines; copies the arena and the robot profiles it needs. Returns its path. Needs
/// BRIGADE_SOURCE_DIR.
inline std::filesystem::path writeArenaScenario(const TempDir& dir, const std::vector<std::string>& robots,
                                                const std::string& extra = "") {
  const auto src = std::filesystem::path(BRIGADE_SOURCE_DIR) / "scenarios/mbzirc2020_c3";
  std::filesystem::copy(src / "arena.yaml", dir / "arena.yaml", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::create_directories(dir / "robots");
  for (const char* p : {"m600.yaml", "m210.yaml", "siar.yaml"})
    std::filesystem::copy(src / "robots" / p, dir / "robots" / p, std::filesystem::copy_options::overwrite_existing);
  std::ofstream out(dir / "scenario.yaml");
  out << "name: test\narena: arena.yaml\n" << extra << "robots:\n";
  for (const auto& r : robots) out << "  - " << r << "\n";
  return dir / "scenario.yaml";
}
#endif

/// Runs a shell command line; its stdout (and stderr with `with_stderr`) goes to `out`. Returns
/// the exit code.
inline int runCommand(const std::string& command_line, std::string& out, bool with_stderr = false) {
  const std::string cmd = command_line + (with_stderr ? " 2>&1" : " 2>/dev/null");
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  char buffer[4096];
  out.clear();
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe.get())) out.append(buffer, n);
  const int status = pclose(pipe.release());
  return WEXITSTATUS(status);
}

}  // namespace brigade::testing

/// Skips the test with a message when a reference data file is missing (fresh clone elsewhere).
#define BRIGADE_REQUIRE_DATA(relative)                                                    \
  do {                                                                                    \
    if (!std::filesystem::exists(::brigade::testing::sharedData(relative))) {             \
      GTEST_SKIP() << "reference data " << ::brigade::testing::sharedData(relative)       \
                   << " is absent; skipping";                                             \
    }                                                                                     \
  } while (0)
