#include "cli.h"

#include <unistd.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "regrasp/error.h"

namespace regrasp::cli {

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
           const std::vector<std::string>& flags) {
  auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v)
      if (x == s) return true;
    return false;
  };
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), value;
      bool inlineValue = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inlineValue = true;
      }
      if (contains(valued, name)) {
        if (!inlineValue) {
          if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value");
          value = argv[++i];
        }
        options_[name] = value;
      } else if (contains(flags, name)) {
        if (inlineValue) throw UsageError("option --" + name + " takes no value");
        options_[name] = "";
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::optional<double> Args::getDouble(const std::string& name) const {
  auto s = get(name);
  if (!s) return std::nullopt;
  try {
    std::size_t used = 0;
    double v = std::stod(*s, &used);
    if (used != s->size() || !std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw UsageError("option --" + name + ": '" + *s + "' is not a finite number");
  }
}

std::optional<long long> Args::getInt(const std::string& name) const {
  auto s = get(name);
  if (!s) return std::nullopt;
  try {
    std::size_t used = 0;
    long long v = std::stoll(*s, &used);
    if (used != s->size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw UsageError("option --" + name + ": '" + *s + "' is not an integer");
  }
}

int reportError(std::ostream& err, const std::string& what) {
  std::string line = what;
  for (char& c : line)
    if (c == '\n') c = ' ';
  err << "error: " << line << std::endl;
  return kBadInput;
}

bool isTerminal(std::ostream& out) {
  if (&out == &std::cout) return ::isatty(STDOUT_FILENO) != 0;
  if (&out == &std::cerr) return ::isatty(STDERR_FILENO) != 0;
  return false;
}

namespace {

struct CommandEntry {
  const char* name;
  int (*fn)(const std::vector<std::string>&, std::ostream&, std::ostream&);
  const char* usage;
};

// One row per sub-command; each area adds its own.
const CommandEntry kCommands[] = {
    {"info", cmdInfo, "info SCENE                      describe a scene and check start/goal"},
    {"plan", cmdPlan, "plan SCENE [--alpha A] [--ntry N] [--seed S] [--time-limit T] [--out FILE.json]  solve the scene"},
    {"validate", cmdValidate, "validate SCENE FILE.json        re-check a result file"},
    {"explore", cmdExplore, "explore SCENE [--seed S] [--ntry N] [--query-draws N] [--out FILE.json] [--nodes]  CG∩CP visibility roadmap"},
    {"bench-connect", cmdBenchConnect,
     "bench-connect SCENE [--queries N] [--seed S] [--budget SEC] [--out FILE.json] [--cache FILE|auto] [--no-ompl] [--per-query]  transit/transfer planners side by side"},
    {"bench", cmdBench,
     "bench SCENE... [--seeds N] [--first-seed S] [--alpha A,B,...] [--time-limit T] [--out DIR] [--shard K/N] [--list] [--quiet]  Table-1 statistics per (scene, alpha, seed): CSV, JSON lines, OMPL log"},
    {"disable-pairs", cmdDisablePairs,
     "disable-pairs SCENE [--samples N] [--seed S] [--out FILE.srdf]  self-collision pairs that never (or always) collide, as an SRDF"},
};

void printUsage(std::ostream& os) {
  os << "usage: regrasp COMMAND [ARGS]\n\ncommands:\n";
  for (const auto& c : kCommands) os << "  " << c.usage << "\n";
}

}  // namespace

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (argc < 2) {
    printUsage(err);
    return kBadInput;
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printUsage(out);
    return kOk;
  }
  std::vector<std::string> rest(argv + 2, argv + argc);
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.fn(rest, out, err);
    } catch (const UsageError& e) {
      reportError(err, std::string(e.what()) + " (usage: regrasp " + c.usage + ")");
      return kBadInput;
    } catch (const LoadError& e) {
      return reportError(err, e.what());
    } catch (const std::exception& e) {
      return reportError(err, e.what());
    }
  }
  reportError(err, "unknown command '" + name + "'");
  printUsage(err);
  return kBadInput;
}

}  // namespace regrasp::cli
