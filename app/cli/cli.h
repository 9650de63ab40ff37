#pragma once
// The `regrasp` command line: one function per sub-command, callable in-process by tests.
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace regrasp::cli {

/// Exit codes shared by every command.
enum Exit : int { kOk = 0, kFailed = 1, kBadInput = 2 };

/// Parsed arguments: positionals plus `--name value` / `--flag` options.
class Args {
public:
  /// `valued`: options taking a value; `flags`: options without one. Unknown options throw
  /// UsageError.
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
       const std::vector<std::string>& flags = {});
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const { return options_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  /// Typed getters; throw UsageError naming the option on a malformed or non-finite number.
  std::optional<double> getDouble(const std::string& name) const;
  std::optional<long long> getInt(const std::string& name) const;

private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> options_;
};

/// Wrong command-line usage (exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};


/// Sub-commands. Each parses its own options from the raw argument list.
int cmdInfo(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdPlan(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdValidate(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdExplore(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdBenchConnect(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdBench(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);
int cmdDisablePairs(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);

/// Entry point: dispatches argv[1]; never throws (bad input becomes exit 2 with one
/// `error: ...` line on err).
int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

/// Writes `error: what` as one line and returns kBadInput.
int reportError(std::ostream& err, const std::string& what);

/// True when `out` is a terminal (for progress lines).
bool isTerminal(std::ostream& out);

}  // namespace regrasp::cli
