#pragma once
// CLI flags generated from the planner's parameter declarations (regrasp/parameters.h).
#include <string>
#include <vector>

#include "cli.h"
#include "regrasp/parameters.h"

namespace regrasp::cli {

/// `--alpha`, `--ntry`, `--time-limit`, ... : one valued flag per declared parameter.
std::vector<std::string> plannerFlags();
/// Applies the flags present in `args` on top of `settings`, but for the parameters named in
/// `skip` (a command that reads those flags its own way); throws UsageError naming the flag.
void applyPlannerFlags(const Args& args, PlannerSettings& settings, const std::vector<std::string>& skip = {});
/// Writes `text` to `path` through a temporary file and a rename, so a failed write never
/// leaves a truncated file behind. Throws std::runtime_error naming the file.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace regrasp::cli
