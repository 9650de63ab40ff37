#include "planner_options.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace regrasp::cli {

namespace {
std::string flagName(const std::string& param) {
  std::string f = param;
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}
}  // namespace

std::vector<std::string> plannerFlags() {
  std::vector<std::string> flags;
  for (const auto& d : plannerParameters()) flags.push_back(flagName(d.name));
  return flags;
}

void applyPlannerFlags(const Args& args, PlannerSettings& settings, const std::vector<std::string>& skip) {
  for (const auto& d : plannerParameters()) {
    if (std::find(skip.begin(), skip.end(), d.name) != skip.end()) continue;
    const std::string flag = flagName(d.name);
    const auto text = args.get(flag);
    if (!text) continue;
    std::optional<double> v;
    if (d.kind == ParameterDecl::Kind::Switch) {  // true/false as in a scene file, or 1/0
      v = parseSwitch(*text);
      if (!v) throw UsageError("option --" + flag + ": expects true, false, 1 or 0, got '" + *text + "'");
    } else {
      v = args.getDouble(flag);
    }
    try {
      setParameter(settings, d, *v);
    } catch (const std::invalid_argument& e) {
      throw UsageError("option --" + flag + ": " + e.what());
    }
  }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write (" + tmp + " could not be created)");
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace the file");
  }
}

}  // namespace regrasp::cli
