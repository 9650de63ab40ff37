#pragma once
// Helpers shared by the tests: paths to bundled and shared data, temporary files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

namespace regrasp::test {

inline std::string sourcePath(const std::string& rel) { return std::string(REGRASP_SOURCE_DIR) + "/" + rel; }
inline std::string dataPath(const std::string& rel) { return std::string(TEST_DATA_DIR) + "/" + rel; }
inline std::string sharedRobots() { return REGRASP_SHARED_ROBOTS; }
inline bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

/// Skips the current test when ../shared/robots is absent.
#define REGRASP_REQUIRE_SHARED_ROBOTS()                                                              \
  do {                                                                                               \
    if (!::regrasp::test::exists(::regrasp::test::sharedRobots() + "/README.md"))                    \
      GTEST_SKIP() << "real robot models not found at " << ::regrasp::test::sharedRobots()           \
                   << " (../shared/robots next to the project); skipping";                           \
  } while (0)

/// Writes `text` to a file in the test's temporary directory and returns its path.
inline std::string writeTemp(const std::string& name, const std::string& text) {
  std::string dir = ::testing::TempDir();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  const std::string path = dir + name;
  std::ofstream(path) << text;
  return path;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace regrasp::test
