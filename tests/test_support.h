#pragma once
// Helpers shared by the tests: paths to bundled and shared data, temporary files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "regrasp/math.h"
#include "regrasp/robot_model.h"

namespace regrasp::test {

inline std::string sourcePath(const std::string& rel) { return std::string(REGRASP_SOURCE_DIR) + "/" + rel; }
inline std::string dataPath(const std::string& rel) { return std::string(TEST_DATA_DIR) + "/" + rel; }
inline std::string sharedRobots() { return REGRASP_SHARED_ROBOTS; }
inline bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

/// A configuration drawn uniformly within the joint bounds (continuous joints over one turn).
inline VectorX uniformConfig(const RobotModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  VectorX q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const Variable& v = m.variables()[static_cast<std::size_t>(i)];
    const double lo = v.continuous ? -kPi : v.lower, hi = v.continuous ? kPi : v.upper;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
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

/// Runs `regrasp ARGS...` in-process; returns the exit code and captures stdout / stderr.
inline int runCli(const std::vector<std::string>& args, std::string* out = nullptr, std::string* err = nullptr) {
  std::vector<const char*> argv{"regrasp"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  const int code = cli::run(static_cast<int>(argv.size()), argv.data(), o, e);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return code;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The Cage scene text with its relative paths made absolute, so variants can live in a
/// temporary directory.
inline std::string cageText() {
  std::string s = readFile(sourcePath("scenes/cage/scene.yaml"));
  const std::string rel = "../../resources/";
  s.replace(s.find(rel), rel.size(), sourcePath("resources/"));
  return s;
}

}  // namespace regrasp::test
