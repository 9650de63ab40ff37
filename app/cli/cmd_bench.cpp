// regrasp bench SCENE...: the manipulation planner over every (scene, alpha, seed), each run in a
// fresh planner, with the statistics of the paper's Table 1 (Siméon et al. 2004, §7) per run as CSV
// and JSON lines, a summary table, and an OMPL benchmark log (the text format read by OMPL's
// ompl_benchmark_statistics.py and Planner Arena).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench.h"
#include "cli.h"
#include "planner_options.h"
#include "regrasp/manip/path_validator.h"
#include "regrasp/manip/planner.h"
#include "regrasp/parameters.h"

namespace regrasp::cli {

std::vector<BenchRun> benchRunList(std::size_t scenes, const std::vector<double>& alphas, int seeds,
                                   std::uint64_t firstSeed) {
  std::vector<BenchRun> runs;
  for (std::size_t s = 0; s < scenes; ++s)
    for (double a : alphas)
      for (int k = 0; k < seeds; ++k) {
        BenchRun r;
        r.index = runs.size();
        r.scene = s;
        r.alpha = a;
        r.seed = firstSeed + static_cast<std::uint64_t>(k);
        runs.push_back(r);
      }
  return runs;
}

std::pair<std::size_t, std::size_t> shardRange(std::size_t total, int k, int n) {
  const auto lo = [&](int i) { return total * static_cast<std::size_t>(i) / static_cast<std::size_t>(n); };
  return {lo(k - 1), lo(k)};
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  int k = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    k = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("");
    n = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError("option --shard: '" + text + "' is not K/N");
  }
  if (n < 1 || k < 1 || k > n) throw UsageError("option --shard: '" + text + "' needs 1 <= K <= N");
  return {k, n};
}

std::vector<double> parseAlphaList(const std::string& text) {
  std::vector<double> alphas;
  std::stringstream ss(text);
  std::string item;
  PlannerSettings probe;
  while (std::getline(ss, item, ',')) {
    double v = 0;
    try {
      std::size_t used = 0;
      v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw UsageError("option --alpha: '" + item + "' is not a number (expected a list like 0,0.5,0.9)");
    }
    try {
      setParameter(probe, *findParameter("alpha"), v);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("option --alpha: ") + e.what());
    }
    alphas.push_back(v);
  }
  if (alphas.empty() || text.empty() || text.back() == ',') throw UsageError("option --alpha: empty value in '" + text + "'");
  return alphas;
}

namespace {

// The paper's Table 1, then what a benchmark adds to it: every row of the CSV, the JSON lines
// and the OMPL log carries these, in this order.
struct Column {
  const char* name;
  enum class Kind { Real, Integer } kind;
};
const Column kStatColumns[] = {
    {"total_time_s", Column::Kind::Real},          {"cgcp_time_s", Column::Kind::Real},
    {"connection_time_s", Column::Kind::Real},     {"collision_checks", Column::Kind::Integer},
    {"local_cgcp_paths", Column::Kind::Integer},   {"transit_transfer_paths", Column::Kind::Integer},
    {"dynamic_updates", Column::Kind::Integer},    {"manipulation_nodes", Column::Kind::Integer},
    {"manipulation_paths", Column::Kind::Integer}, {"components", Column::Kind::Integer},
    {"iterations", Column::Kind::Integer},         {"regrasps", Column::Kind::Integer},
    {"segments", Column::Kind::Integer},           {"path_length", Column::Kind::Real},
    {"smoothing_time_s", Column::Kind::Real},      {"smoothing_checks", Column::Kind::Integer},
};

// Planner outcomes as one enum for the OMPL log; "error" is an exception thrown by a run.
const char* const kStatuses[] = {"solved",        "timeout",          "aborted",   "invalid_start", "invalid_goal",
                                 "not_connected", "transform_failed", "exhausted", "invalid_path",  "error"};

int statusIndex(const std::string& s) {
  for (std::size_t i = 0; i < std::size(kStatuses); ++i)
    if (s == kStatuses[i]) return static_cast<int>(i);
  return static_cast<int>(std::size(kStatuses)) - 1;
}

double threadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

// A scene name as a file-name stem: lower case, [a-z0-9_-] only.
std::string stem(const std::string& name) {
  std::string s;
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    s += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : (c == '-' ? '-' : '_');
  }
  return s.empty() ? "scene" : s;
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == 0) return "UNKNOWN";
  std::string h = buf;
  for (char& c : h)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return h;
}

// What one run produced, flattened: the planner's stats plus the benchmark's own fields.
struct RunRecord {
  BenchRun run;
  bool solved = false;
  std::string status, reason;
  bool hasPath = false, valid = false;
  std::string validator;  // "valid", "invalid: ...", "no path"
  double wallTime = 0, cpuTime = 0, validationTime = 0, timeLimit = 0;
  nlohmann::json stats = nlohmann::json::object();

  double stat(const char* key) const {
    auto it = stats.find(key);
    if (it == stats.end() || !it->is_number()) return std::numeric_limits<double>::quiet_NaN();
    return it->get<double>();
  }
};

struct SceneEntry {
  std::string file, name, stem;
  std::shared_ptr<const Scene> scene;
  PlannerSettings settings;  // scene defaults with the command-line flags applied
  std::unique_ptr<PathValidator> validator;
};

const char* const kCsvHead[] = {"run",    "scene",     "scene_file", "alpha",       "seed",       "time_limit_s",
                                "solved", "status",    "valid",      "validator",   "wall_time_s", "cpu_time_s",
                                "validation_time_s"};

std::string csvHeader() {
  std::string h;
  for (const char* c : kCsvHead) h += std::string(h.empty() ? "" : ",") + c;
  for (const Column& c : kStatColumns) h += std::string(",") + c.name;
  return h + ",reason";
}

std::string csvRow(const RunRecord& r, const SceneEntry& s) {
  std::ostringstream os;
  os << r.run.index << "," << csvField(s.name) << "," << csvField(s.file) << "," << number(r.run.alpha) << "," << r.run.seed
     << "," << number(r.timeLimit) << "," << (r.solved ? 1 : 0) << "," << csvField(r.status) << ","
     << (r.hasPath ? (r.valid ? "1" : "0") : "") << "," << csvField(r.validator) << "," << number(r.wallTime) << ","
     << number(r.cpuTime) << "," << number(r.validationTime);
  for (const Column& c : kStatColumns) {
    const double v = r.stat(c.name);
    os << ",";
    if (!std::isfinite(v)) continue;
    if (c.kind == Column::Kind::Integer) os << static_cast<long long>(std::llround(v));
    else os << number(v);
  }
  os << "," << csvField(r.reason);
  return os.str();
}

nlohmann::json jsonRow(const RunRecord& r, const SceneEntry& s) {
  nlohmann::json j = r.stats;  // every planner statistic, Table 1 and beyond
  j["run"] = r.run.index;
  j["scene"] = s.name;
  j["scene_file"] = s.file;
  j["alpha"] = r.run.alpha;
  j["seed"] = r.run.seed;
  j["time_limit_s"] = r.timeLimit;
  j["solved"] = r.solved;
  j["status"] = r.status;
  j["reason"] = r.reason;
  j["valid"] = r.hasPath ? nlohmann::json(r.valid) : nlohmann::json(nullptr);
  j["validator"] = r.validator;
  j["wall_time_s"] = r.wallTime;
  j["cpu_time_s"] = r.cpuTime;
  j["validation_time_s"] = r.validationTime;
  return j;
}

// One line on a terminal: a bar over the whole shard, the current run, its elapsed time.
class ProgressBar : public PlannerObserver {
public:
  ProgressBar(std::ostream& err, std::size_t total, bool enabled) : err_(err), total_(total), enabled_(enabled) {}
  void startRun(std::size_t done, const std::string& label, int solved) {
    done_ = done;
    label_ = label;
    solved_ = solved;
    last_ = -1;
    draw(0.0);
  }
  void onExpansion(const ExpansionEvent& e) override {
    if (e.elapsed - last_ < 0.25) return;
    last_ = e.elapsed;
    draw(e.elapsed);
  }
  void finish() {
    if (enabled_ && drawn_) err_ << "\r" << std::string(100, ' ') << "\r" << std::flush;
  }

private:
  void draw(double elapsed) {
    if (!enabled_) return;
    constexpr int kWidth = 24;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::ostringstream os;
    os << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done_ << "/" << total_ << "  "
       << label_ << "  " << std::fixed << std::setprecision(1) << elapsed << " s  (" << solved_ << " solved)";
    std::string line = os.str();
    if (line.size() < 100) line += std::string(100 - line.size(), ' ');
    err_ << line << std::flush;
    drawn_ = true;
  }
  std::ostream& err_;
  std::size_t total_, done_ = 0;
  bool enabled_, drawn_ = false;
  std::string label_;
  int solved_ = 0;
  double last_ = -1;
};

RunRecord runOne(const BenchRun& run, SceneEntry& s, ProgressBar& progress) {
  RunRecord rec;
  rec.run = run;
  PlannerSettings settings = s.settings;
  settings.alpha = run.alpha;
  settings.seed = run.seed;
  rec.timeLimit = settings.timeLimit;
  const Stopwatch wall;
  const double cpu0 = threadCpuSeconds();
  PlanResult result;
  try {
    ManipulationPlanner planner(s.scene, settings);
    planner.setObserver(&progress);
    result = planner.solve(StopCondition());
  } catch (const std::exception& e) {
    // A throwing run is a benchmark outcome, not a reason to lose the campaign.
    result = PlanResult();
    result.status = "error";
    result.reason = e.what();
  }
  rec.wallTime = wall.seconds();
  rec.cpuTime = threadCpuSeconds() - cpu0;
  rec.solved = result.solved;
  rec.status = result.status.empty() ? "error" : result.status;
  rec.reason = result.reason;
  rec.stats = result.stats.is_object() ? result.stats : nlohmann::json::object();
  rec.hasPath = !result.path.segments.empty();
  if (rec.hasPath) {
    const Stopwatch v;
    const ValidationReport report = s.validator->validate(result);
    rec.validationTime = v.seconds();
    rec.valid = report.valid;
    rec.validator = report.valid ? "valid" : "invalid: " + report.first.describe();
  } else {
    rec.validator = "no path";
  }
  return rec;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cell(double v, bool integer) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  if (integer && std::abs(v - std::round(v)) < 1e-9) os << static_cast<long long>(std::llround(v));
  else os << std::fixed << std::setprecision(integer ? 1 : 3) << v;
  return os.str();
}

// Median, min, max per (scene, alpha) over the solved runs, beside the success rate.
void printSummary(std::ostream& out, const std::vector<RunRecord>& records, const std::vector<SceneEntry>& scenes) {
  std::map<std::pair<std::size_t, double>, std::vector<const RunRecord*>> groups;
  for (const auto& r : records) groups[{r.run.scene, r.run.alpha}].push_back(&r);
  out << "summary (median, min, max over solved runs):\n";
  for (const auto& group : groups) {
    const auto& key = group.first;
    const std::vector<const RunRecord*>& rows = group.second;  // a plain reference: lambdas below capture it (C++17)
    const int solved = static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const RunRecord* r) { return r->solved; }));
    const int valid = static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const RunRecord* r) { return r->hasPath && r->valid; }));
    std::ostringstream rate;
    rate << std::fixed << std::setprecision(0) << 100.0 * solved / static_cast<double>(rows.size());
    out << "  " << scenes[key.first].name << "  alpha " << key.second << ": " << solved << "/" << rows.size() << " solved ("
        << rate.str() << " %), " << valid << " paths valid\n";
    std::map<std::string, int> failures;
    for (const RunRecord* r : rows)
      if (!r->solved) ++failures[r->status];
    auto printFailures = [&]() {
      if (failures.empty()) return;
      out << "    failures:";
      for (const auto& [status, n] : failures) out << " " << status << " x" << n;
      out << "\n";
    };
    if (solved == 0) {
      // No statistics over solved runs: say how long the failures took instead.
      std::vector<double> wall;
      for (const RunRecord* r : rows) wall.push_back(r->wallTime);
      out << "    no solved run; median wall time " << cell(median(wall), false) << " s over all runs\n";
      printFailures();
      continue;
    }
    out << "    " << std::left << std::setw(24) << "statistic" << std::right << std::setw(12) << "median" << std::setw(12)
        << "min" << std::setw(12) << "max" << "\n";
    auto line = [&](const std::string& name, bool integer, auto value) {
      std::vector<double> v;
      for (const RunRecord* r : rows)
        if (r->solved && std::isfinite(value(*r))) v.push_back(value(*r));
      const double mn = v.empty() ? NAN : *std::min_element(v.begin(), v.end());
      const double mx = v.empty() ? NAN : *std::max_element(v.begin(), v.end());
      out << "    " << std::left << std::setw(24) << name << std::right << std::setw(12) << cell(median(v), integer)
          << std::setw(12) << cell(mn, integer) << std::setw(12) << cell(mx, integer) << "\n";
    };
    line("wall_time_s", false, [](const RunRecord& r) { return r.wallTime; });
    for (const Column& c : kStatColumns)
      line(c.name, c.kind == Column::Kind::Integer, [&](const RunRecord& r) { return r.stat(c.name); });
    // Failures, by status, so a low success rate says why.
    printFailures();
  }
}

// The OMPL benchmark log of one scene: one "planner" per alpha, one run per seed. Read by
// ompl_benchmark_statistics.py (several logs, e.g. of several shards, go into one database).
std::string omplLog(const SceneEntry& s, const std::vector<const RunRecord*>& rows, const std::string& startedAt,
                    double duration, std::uint64_t firstSeed) {
  std::map<double, std::vector<const RunRecord*>> byAlpha;
  for (const RunRecord* r : rows) byAlpha[r->run.alpha].push_back(r);
  std::size_t runsPerPlanner = 0;
  for (const auto& [alpha, runs] : byAlpha) runsPerPlanner = std::max(runsPerPlanner, runs.size());
  std::ostringstream os;
  os << "Regrasp version " << REGRASP_VERSION_STRING << "\n";
  os << "Experiment " << s.stem << "\n";
  os << "Running on " << hostName() << "\n";
  os << "Starting at " << startedAt << "\n";
  os << "<<<|\n";
  os << "Regrasp manipulation planner (Simeon et al. 2004) on scene '" << s.name << "' (" << s.file << ")\n";
  for (const auto& d : plannerParameters())
    if (d.name != "alpha" && d.name != "seed") os << d.name << " = " << d.get(s.settings) << "\n";
  os << "|>>>\n";
  os << firstSeed << " is the random seed\n";
  os << s.settings.timeLimit << " seconds per run\n";
  os << "0 MB per run\n";
  os << runsPerPlanner << " runs per planner\n";
  os << duration << " seconds spent to collect the data\n";
  os << "1 enum type\n";
  os << "status";
  for (const char* st : kStatuses) os << "|" << st;
  os << "\n";
  os << byAlpha.size() << " planners\n";
  // Property names: OMPL's own first (time, solved, status, solution length), then Table 1.
  std::vector<std::pair<std::string, std::string>> props = {
      {"time", "REAL"},        {"solved", "BOOLEAN"},       {"status", "ENUM"},          {"solution length", "REAL"},
      {"valid", "BOOLEAN"},    {"seed", "INTEGER"},         {"wall time", "REAL"},       {"cpu time", "REAL"},
  };
  for (const Column& c : kStatColumns) props.emplace_back(c.name, c.kind == Column::Kind::Real ? "REAL" : "INTEGER");
  for (const auto& [alpha, runs] : byAlpha) {
    os << "regrasp_alpha_" << alpha << "\n";
    os << "2 common properties\n";
    os << "alpha REAL = " << alpha << "\n";
    os << "ntry INTEGER = " << s.settings.ntry << "\n";
    os << props.size() << " properties for each run\n";
    for (const auto& [name, type] : props) os << name << " " << type << "\n";
    os << runs.size() << " runs\n";
    for (const RunRecord* r : runs) {
      os << number(r->stat("total_time_s")) << "; " << (r->solved ? 1 : 0) << "; " << statusIndex(r->status) << "; "
         << (r->solved ? number(r->stat("path_length")) : "") << "; " << (r->hasPath ? (r->valid ? "1" : "0") : "") << "; "
         << r->run.seed << "; " << number(r->wallTime) << "; " << number(r->cpuTime) << "; ";
      for (const Column& c : kStatColumns) os << number(r->stat(c.name)) << "; ";
      os << "\n";
    }
    os << ".\n";
  }
  return os.str();
}

// Opens a file for the rows written as runs finish, so an interrupted campaign keeps them.
std::ofstream openRows(const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot write");
  return f;
}

}  // namespace

int cmdBench(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  // Every declared planner parameter is a flag applied to all runs, except alpha (a list here)
  // and seed (the run's own).
  std::vector<std::string> valued;
  for (const auto& f : plannerFlags())
    if (f != "seed") valued.push_back(f);
  for (const char* v : {"seeds", "first-seed", "out", "shard"}) valued.push_back(v);
  Args args(argv, valued, {"quiet", "list"});
  if (args.positional().empty()) throw UsageError("expected at least one scene file");

  const int seeds = static_cast<int>(args.getInt("seeds").value_or(10));
  if (seeds < 1 || seeds > 1000000) throw UsageError("option --seeds: must be in [1, 1000000]");
  const long long firstSeed = args.getInt("first-seed").value_or(1);
  if (firstSeed < 0) throw UsageError("option --first-seed: must be >= 0");
  const auto [shardK, shardN] = args.has("shard") ? parseShard(*args.get("shard")) : std::pair<int, int>{1, 1};
  const std::string outDir = args.get("out").value_or("bench-results");

  // Load every scene first: a bad scene is bad input, before any time is spent.
  std::vector<SceneEntry> scenes;
  std::map<std::string, int> stems;
  for (const auto& file : args.positional()) {
    SceneEntry e;
    e.file = file;
    e.scene = loadScene(file);
    e.name = e.scene->name;
    e.stem = stem(e.name);
    if (int n = stems[e.stem]++; n > 0) e.stem += "_" + std::to_string(n + 1);
    e.settings = e.scene->planner;
    applyPlannerFlags(args, e.settings, {"alpha", "seed"});  // --alpha is a list here; seeds are --first-seed, --seeds
    for (const auto& w : e.scene->warnings) err << "warning: " << file << ": " << w << "\n";
    scenes.push_back(std::move(e));
  }
  // Without --alpha, each scene's own alpha; a list applies to every scene.
  std::vector<double> alphas;
  if (auto a = args.get("alpha")) alphas = parseAlphaList(*a);

  std::vector<BenchRun> all;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    auto part = benchRunList(1, alphas.empty() ? std::vector<double>{scenes[s].settings.alpha} : alphas, seeds,
                             static_cast<std::uint64_t>(firstSeed));
    for (auto& r : part) {
      r.scene = s;
      r.index = all.size();
      all.push_back(r);
    }
  }
  const auto [begin, end] = shardRange(all.size(), shardK, shardN);
  const std::vector<BenchRun> mine(all.begin() + static_cast<std::ptrdiff_t>(begin), all.begin() + static_cast<std::ptrdiff_t>(end));

  if (args.has("list")) {
    // The shard's run list only: what a batch scheduler needs to check a split.
    for (const BenchRun& r : mine)
      out << r.index << " " << scenes[r.scene].file << " alpha " << r.alpha << " seed " << r.seed << "\n";
    return kOk;
  }

  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (ec) throw std::runtime_error(outDir + ": cannot create the output directory (" + ec.message() + ")");
  const std::string suffix = shardN > 1 ? ".shard-" + std::to_string(shardK) + "-of-" + std::to_string(shardN) : "";
  const std::string csvPath = outDir + "/runs" + suffix + ".csv";
  const std::string jsonPath = outDir + "/runs" + suffix + ".jsonl";
  std::ofstream csv = openRows(csvPath), jsonl = openRows(jsonPath);
  // Only the first shard carries the header, so `cat` of shards 1..N is one CSV file.
  if (shardK == 1) csv << csvHeader() << "\n" << std::flush;

  out << "bench: " << mine.size() << " of " << all.size() << " runs (shard " << shardK << "/" << shardN << "), "
      << scenes.size() << " scene(s), " << seeds << " seed(s) from " << firstSeed << "; results in " << outDir << "\n";
  const std::string startedAt = isoNow();
  const Stopwatch campaign;
  ProgressBar progress(err, mine.size(), isTerminal(err) && !args.has("quiet"));
  std::vector<RunRecord> records;
  int solved = 0;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const BenchRun& run = mine[i];
    SceneEntry& s = scenes[run.scene];
    if (!s.validator) s.validator = std::make_unique<PathValidator>(s.scene);
    std::ostringstream label;
    label << s.name << " alpha " << run.alpha << " seed " << run.seed;
    progress.startRun(i, label.str(), solved);
    RunRecord rec = runOne(run, s, progress);
    solved += rec.solved ? 1 : 0;
    csv << csvRow(rec, s) << "\n" << std::flush;
    jsonl << jsonRow(rec, s).dump() << "\n" << std::flush;
    records.push_back(std::move(rec));
  }
  progress.finish();
  if (!csv || !jsonl) throw std::runtime_error(csvPath + " / " + jsonPath + ": write failed (disk full?)");
  const double duration = campaign.seconds();

  std::vector<std::string> logs;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    std::vector<const RunRecord*> rows;
    for (const auto& r : records)
      if (r.run.scene == s) rows.push_back(&r);
    if (rows.empty()) continue;
    const std::string path = outDir + "/" + scenes[s].stem + suffix + ".ompl.log";
    writeFileAtomically(path, omplLog(scenes[s], rows, startedAt, duration, static_cast<std::uint64_t>(firstSeed)));
    logs.push_back(path);
  }

  printSummary(out, records, scenes);
  out << "wrote " << csvPath << ", " << jsonPath;
  for (const auto& l : logs) out << ", " << l;
  out << " (" << std::fixed << std::setprecision(1) << duration << " s)\n";
  return kOk;
}

}  // namespace regrasp::cli
