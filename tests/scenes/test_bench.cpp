// regrasp bench: the run list and its shards, bad input, and one real campaign on the Wall
// scene whose CSV, JSON lines and OMPL log are read back the way their consumers read them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench.h"
#include "cli.h"
#include "../test_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) v.push_back(l);
  return v;
}

std::vector<std::string> splitCsv(const std::string& line) {
  // Enough for our rows: quoted fields may hold commas and doubled quotes.
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else f.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

// The keys of the paper's Table 1 and what the issue adds (solved, status, regrasps, length,
// validator verdict).
const std::vector<std::string> kRequired = {
    "total_time_s", "cgcp_time_s", "connection_time_s", "collision_checks", "local_cgcp_paths",
    "transit_transfer_paths", "dynamic_updates", "manipulation_nodes", "manipulation_paths", "regrasps",
    "segments", "path_length", "seed", "alpha", "solved", "status", "valid", "validator", "wall_time_s"};

// An OMPL benchmark log read with the rules of ompl_benchmark_statistics.py (readBenchmarkLog):
// header lines recognised by their trailing words, then per planner its properties and runs.
struct OmplLog {
  std::string experiment;
  int runsPerPlanner = -1;
  std::vector<std::string> statuses;
  struct Planner {
    std::string name;
    std::vector<std::pair<std::string, std::string>> properties;  // name, type
    std::vector<std::vector<std::string>> runs;
  };
  std::vector<Planner> planners;
};

std::vector<std::string> words(const std::string& l) {
  std::stringstream ss(l);
  std::vector<std::string> w;
  std::string x;
  while (ss >> x) w.push_back(x);
  return w;
}

OmplLog parseOmplLog(const std::string& text) {
  OmplLog log;
  auto ls = lines(text);
  std::size_t i = 0;
  auto next = [&]() -> const std::string& {
    if (i >= ls.size()) throw std::runtime_error("log ends early");
    return ls[i++];
  };
  auto w = words(next());
  if (w.size() < 3 || w[1] != "version") throw std::runtime_error("first line is not 'NAME version V'");
  w = words(next());
  if (w.empty() || w[0] != "Experiment") throw std::runtime_error("no Experiment line");
  log.experiment = w.back();
  if (words(next())[0] != "Running") throw std::runtime_error("no 'Running on'");
  if (next().rfind("Starting", 0) != 0) throw std::runtime_error("no 'Starting at'");
  if (next().rfind("<<<|", 0) != 0) throw std::runtime_error("no setup block");
  while (next().rfind("|>>>", 0) != 0) {
  }
  auto expect = [&](const std::vector<std::string>& tail) {
    auto x = words(next());
    if (x.size() < tail.size() + 1) throw std::runtime_error("short header line");
    for (std::size_t k = 0; k < tail.size(); ++k)
      if (x[x.size() - tail.size() + k] != tail[k]) throw std::runtime_error("expected '... " + tail.back() + "'");
    return x[0];
  };
  std::stoull(expect({"is", "the", "random", "seed"}));
  std::stod(expect({"seconds", "per", "run"}));
  std::stod(expect({"MB", "per", "run"}));
  log.runsPerPlanner = std::stoi(expect({"runs", "per", "planner"}));
  std::stod(expect({"seconds", "spent", "to", "collect", "the", "data"}));
  const int enums = std::stoi(expect({"enum", "type"}));
  for (int e = 0; e < enums; ++e) {
    std::stringstream ss(next());
    std::string item;
    std::getline(ss, item, '|');
    if (item == "status")
      while (std::getline(ss, item, '|')) log.statuses.push_back(item);
  }
  const int planners = std::stoi(expect({"planners"}));
  for (int p = 0; p < planners; ++p) {
    OmplLog::Planner pl;
    pl.name = next();
    const int common = std::stoi(words(next())[0]);
    for (int c = 0; c < common; ++c) next();
    const int props = std::stoi(words(next())[0]);
    for (int k = 0; k < props; ++k) {
      auto f = words(next());
      std::string name;
      for (std::size_t t = 0; t + 1 < f.size(); ++t) name += (t ? "_" : "") + f[t];
      pl.properties.emplace_back(name, f.back());
    }
    const int runs = std::stoi(words(next())[0]);
    for (int r = 0; r < runs; ++r) {
      // Values are "; "-separated and the line ends with "; " (the script drops the last piece).
      std::string line = next();
      std::vector<std::string> values;
      std::size_t pos = 0, hit;
      while ((hit = line.find("; ", pos)) != std::string::npos) {
        values.push_back(line.substr(pos, hit - pos));
        pos = hit + 2;
      }
      if (pos != line.size()) throw std::runtime_error("run line does not end with '; '");
      pl.runs.push_back(values);
    }
    if (next() != ".") throw std::runtime_error("planner block does not end with '.'");
    log.planners.push_back(pl);
  }
  if (i != ls.size()) throw std::runtime_error("trailing lines after the last planner");
  return log;
}

std::string freshDir(const std::string& name) {
  std::string dir = ::testing::TempDir();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  dir += name;
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST(BenchRunList, SceneMajorThenAlphaThenSeed) {
  const auto runs = cli::benchRunList(2, {0.0, 0.9}, 3, 5);
  ASSERT_EQ(runs.size(), 12u);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, i);
  EXPECT_EQ(runs[0].scene, 0u);
  EXPECT_EQ(runs[0].alpha, 0.0);
  EXPECT_EQ(runs[0].seed, 5u);
  EXPECT_EQ(runs[2].seed, 7u);
  EXPECT_EQ(runs[3].alpha, 0.9);
  EXPECT_EQ(runs[6].scene, 1u);
  EXPECT_EQ(runs[11].seed, 7u);
}

TEST(BenchRunList, ShardsPartitionTheRunListInOrder) {
  for (std::size_t total : {0u, 1u, 2u, 7u, 20u, 120u})
    for (int n : {1, 2, 3, 7, 8}) {
      std::size_t expectBegin = 0, smallest = total, largest = 0;
      for (int k = 1; k <= n; ++k) {
        const auto [b, e] = cli::shardRange(total, k, n);
        EXPECT_EQ(b, expectBegin) << total << " " << k << "/" << n;  // contiguous, no gap or overlap
        EXPECT_LE(b, e);
        expectBegin = e;
        smallest = std::min(smallest, e - b);
        largest = std::max(largest, e - b);
      }
      EXPECT_EQ(expectBegin, total) << "shards cover every run";
      EXPECT_LE(largest - smallest, 1u) << "balanced";
    }
}

TEST(BenchRunList, ParsesShardsAndAlphaLists) {
  EXPECT_EQ(cli::parseShard("2/5"), std::make_pair(2, 5));
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/2/3", "-1/2"}) EXPECT_THROW(cli::parseShard(bad), cli::UsageError) << bad;
  EXPECT_EQ(cli::parseAlphaList("0,0.5,1"), (std::vector<double>{0.0, 0.5, 1.0}));
  for (const char* bad : {"", "1.5", "0,,1", "0,", "x", "-0.1", "0.5x"})
    EXPECT_THROW(cli::parseAlphaList(bad), cli::UsageError) << bad;
}

TEST(BenchCli, ListedShardsConcatenateToTheWholeList) {
  const std::string wall = sourcePath("scenes/wall/scene.yaml"), cage = sourcePath("scenes/cage/scene.yaml");
  std::string whole;
  ASSERT_EQ(runCli({"bench", wall, cage, "--seeds", "3", "--alpha", "0,0.9", "--list"}, &whole), 0);
  EXPECT_EQ(lines(whole).size(), 12u);
  EXPECT_NE(whole.find("0 " + wall + " alpha 0 seed 1\n"), std::string::npos) << whole;
  EXPECT_NE(whole.find("11 " + cage + " alpha 0.9 seed 3\n"), std::string::npos) << whole;
  std::string joined;
  for (int k = 1; k <= 5; ++k) {
    std::string part;
    ASSERT_EQ(runCli({"bench", wall, cage, "--seeds", "3", "--alpha", "0,0.9", "--list", "--shard", std::to_string(k) + "/5"}, &part), 0);
    joined += part;
  }
  EXPECT_EQ(joined, whole);
}

TEST(BenchCli, BadInputExitsTwo) {
  const std::string wall = sourcePath("scenes/wall/scene.yaml");
  const std::vector<std::vector<std::string>> cases = {
      {"bench"},
      {"bench", "/nonexistent.yaml"},
      {"bench", wall, "--seeds", "0"},
      {"bench", wall, "--alpha", "1.5"},
      {"bench", wall, "--shard", "3/2"},
      {"bench", wall, "--ntry", "0"},
      {"bench", wall, "--static-roadmap-lazy", "maybe"},  // a switch: true, false, 1 or 0
      {"bench", wall, "--static-roadmap-lazy", "2"},
      {"bench", wall, "--seed", "3"},  // the seed is each run's own: --first-seed
      {"bench", wall, wall, "--bogus"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_EQ(runCli(c, nullptr, &err), 2) << c.back();
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
  }
}

TEST(BenchCli, SwitchFlagsTakeTrueFalseOneOrZero) {
  const std::string wall = sourcePath("scenes/wall/scene.yaml");
  for (const char* v : {"true", "false", "1", "0"}) {
    std::string out, err;
    EXPECT_EQ(runCli({"bench", wall, "--seeds", "1", "--static-roadmap-lazy", v, "--list"}, &out, &err), 0) << v << ": " << err;
  }
  std::string err;
  EXPECT_EQ(runCli({"bench", wall, "--static-roadmap-lazy", "yes", "--list"}, nullptr, &err), 2);
  EXPECT_NE(err.find("--static-roadmap-lazy: expects true, false, 1 or 0, got 'yes'"), std::string::npos) << err;
}

// Two Wall runs: the one real planner campaign of the suite (a few seconds each).
TEST(BenchCli, WallTwoSeedsWritesCsvJsonAndOmplLog) {
  const std::string dir = freshDir("bench_wall");
  std::string out, err;
  ASSERT_EQ(runCli({"bench", sourcePath("scenes/wall/scene.yaml"), "--seeds", "2", "--time-limit", "60", "--out", dir}, &out, &err), 0)
      << out << err;
  EXPECT_NE(out.find("summary"), std::string::npos);
  EXPECT_NE(out.find("Wall  alpha 0.9: "), std::string::npos) << out;
  EXPECT_NE(out.find("collision_checks"), std::string::npos);
  EXPECT_TRUE(err.empty()) << "no progress bar when stderr is not a terminal: " << err;

  // CSV: a header naming every required column, then one row per run.
  const auto csv = lines(readFile(dir + "/runs.csv"));
  ASSERT_EQ(csv.size(), 3u);
  const auto header = splitCsv(csv[0]);
  for (const auto& k : kRequired) {
    EXPECT_NE(std::find(header.begin(), header.end(), k), header.end()) << k;
  }
  auto col = [&](const std::vector<std::string>& row, const std::string& name) {
    return row.at(static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin()));
  };
  for (int r = 0; r < 2; ++r) {
    const auto row = splitCsv(csv[static_cast<std::size_t>(r) + 1]);
    ASSERT_EQ(row.size(), header.size()) << csv[static_cast<std::size_t>(r) + 1];
    EXPECT_EQ(col(row, "run"), std::to_string(r));
    EXPECT_EQ(col(row, "seed"), std::to_string(r + 1));
    EXPECT_EQ(col(row, "alpha"), "0.9");
    // The verdict agrees with the outcome: a solved run has a path the validator accepted.
    if (col(row, "solved") == "1") {
      EXPECT_EQ(col(row, "status"), "solved");
      EXPECT_EQ(col(row, "valid"), "1");
      EXPECT_EQ(col(row, "validator"), "valid");
      EXPECT_GT(std::stod(col(row, "collision_checks")), 0.0);
    }
  }

  // JSON lines: one object per run with every required key.
  const auto jl = lines(readFile(dir + "/runs.jsonl"));
  ASSERT_EQ(jl.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    const auto j = nlohmann::json::parse(jl[static_cast<std::size_t>(r)]);
    for (const auto& k : kRequired) EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["run"], r);
    EXPECT_EQ(j["seed"], r + 1);
    EXPECT_EQ(j["solved"].get<bool>(), splitCsv(csv[static_cast<std::size_t>(r) + 1])[6] == "1");
  }

  // OMPL log: parses, one planner (alpha 0.9) with two runs, one value per property.
  const OmplLog log = parseOmplLog(readFile(dir + "/wall.ompl.log"));
  EXPECT_EQ(log.experiment, "wall");
  EXPECT_EQ(log.runsPerPlanner, 2);
  ASSERT_EQ(log.planners.size(), 1u);
  const auto& pl = log.planners[0];
  EXPECT_EQ(pl.name, "regrasp_alpha_0.9");
  std::set<std::string> names;
  for (const auto& [n, t] : pl.properties) names.insert(n);
  for (const char* k : {"time", "solved", "status", "solution_length", "valid", "collision_checks", "local_cgcp_paths",
                        "dynamic_updates", "manipulation_nodes", "manipulation_paths", "regrasps", "cgcp_time_s"})
    EXPECT_TRUE(names.count(k)) << k;
  ASSERT_EQ(pl.runs.size(), 2u);
  const auto statusAt = static_cast<std::size_t>(
      std::find_if(pl.properties.begin(), pl.properties.end(), [](const auto& p) { return p.first == "status"; }) - pl.properties.begin());
  for (const auto& run : pl.runs) {
    ASSERT_EQ(run.size(), pl.properties.size());
    const int status = std::stoi(run[statusAt]);
    ASSERT_GE(status, 0);
    ASSERT_LT(static_cast<std::size_t>(status), log.statuses.size());
  }
  EXPECT_EQ(log.statuses.front(), "solved");
}

// The second of two shards: its own file names, rows without the CSV header (so `cat` of the
// shards is one CSV), and the run index of the full list.
TEST(BenchCli, ShardFilesConcatenate) {
  const std::string dir = freshDir("bench_shard");
  const std::string wall = sourcePath("scenes/wall/scene.yaml");
  std::string out;
  ASSERT_EQ(runCli({"bench", wall, "--seeds", "2", "--shard", "2/2", "--out", dir}, &out), 0) << out;
  EXPECT_NE(out.find("1 of 2 runs (shard 2/2)"), std::string::npos) << out;
  const auto csv = lines(readFile(dir + "/runs.shard-2-of-2.csv"));
  ASSERT_EQ(csv.size(), 1u) << "no header in shard 2";
  EXPECT_EQ(splitCsv(csv[0])[0], "1");
  EXPECT_EQ(splitCsv(csv[0])[4], "2");
  const auto jl = lines(readFile(dir + "/runs.shard-2-of-2.jsonl"));
  ASSERT_EQ(jl.size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(jl[0])["run"], 1);
  EXPECT_EQ(parseOmplLog(readFile(dir + "/wall.shard-2-of-2.ompl.log")).planners.at(0).runs.size(), 1u);
  EXPECT_FALSE(exists(dir + "/runs.csv"));
}
