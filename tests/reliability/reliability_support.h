#pragma once
// Helpers of the reliability tests: in-process CLI runs, a private directory per test for
// scene variants (so a scene can name itself or its neighbours by a relative path).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "../test_support.h"

namespace regrasp::test {

// Sanitizer builds run the same code several times slower, and AddressSanitizer's allocator
// keeps freed blocks in quarantine (256 MiB by default) and pads every block with redzones, so
// the peak resident set there is nearer the bytes allocated than the bytes live. Time and memory
// bounds scale with the build; they still tell a bounded load from one that grows with its input.
#if defined(__SANITIZE_THREAD__)
#define REGRASP_TEST_TSAN 1
#elif defined(__SANITIZE_ADDRESS__)
#define REGRASP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define REGRASP_TEST_TSAN 1
#elif __has_feature(address_sanitizer)
#define REGRASP_TEST_ASAN 1
#endif
#endif
#if defined(REGRASP_TEST_TSAN)
constexpr double kSanitizerSlowdown = 10.0;
#elif defined(REGRASP_TEST_ASAN)
constexpr double kSanitizerSlowdown = 4.0;
#else
constexpr double kSanitizerSlowdown = 1.0;
#endif

/// Peak resident set of this process, in MiB.
inline double peakRssMiB() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

/// A bound on the growth of the peak resident set, in MiB, for this build.
inline double memoryBoundMiB(double mib) {
#if defined(REGRASP_TEST_ASAN)
  return 2.0 * mib + 256.0;
#else
  return mib;
#endif
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline CliRun runRegrasp(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"regrasp"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  CliRun r;
  r.code = cli::run(static_cast<int>(argv.size()), argv.data(), o, e);
  r.out = o.str();
  r.err = e.str();
  return r;
}

/// A fresh directory under the test temp dir, named after the running test.
inline std::string testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  std::string dir = ::testing::TempDir();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  dir += "regrasp-rel-" + std::to_string(::getpid()) + "-" + name;
  ::mkdir(dir.c_str(), 0700);
  return dir;
}

inline std::string writeFileAt(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

/// Replaces the first `from` by `to`; a missing `from` fails the test (the base scene changed).
inline std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in the base scene";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

/// tests/data/reliability/base.yaml with its URDF path made absolute (variants live elsewhere).
inline std::string baseScene() {
  return replaced(readFile(dataPath("reliability/base.yaml")), "../../../resources/", sourcePath("resources/"));
}

/// The one-line `error: FILE[:LINE]: what` the CLI prints on bad input (exit 2).
inline ::testing::AssertionResult isLoadErrorLine(const CliRun& r, const std::string& file, const std::string& what) {
  if (r.code != 2) return ::testing::AssertionFailure() << "exit " << r.code << ", expected 2; err: " << r.err;
  const std::regex line("^error: (.+?)(:[0-9]+)?: (.+)\n$");
  std::smatch m;
  if (!std::regex_match(r.err, m, line)) return ::testing::AssertionFailure() << "not one 'error: FILE[:LINE]: what' line: " << r.err;
  if (r.err.find("error: " + file) != 0) return ::testing::AssertionFailure() << "does not name " << file << ": " << r.err;
  if (r.err.find(what) == std::string::npos) return ::testing::AssertionFailure() << "does not say '" << what << "': " << r.err;
  return ::testing::AssertionSuccess();
}

}  // namespace regrasp::test
