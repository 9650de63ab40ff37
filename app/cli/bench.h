#pragma once
// The run list of `regrasp bench`: every (scene, alpha, seed), and its slicing into shards.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace regrasp::cli {

/// One planner run of a benchmark campaign; `index` is its place in the full run list, so rows
/// of different shards stay identifiable once concatenated.
struct BenchRun {
  std::size_t index = 0;
  std::size_t scene = 0;  // position of the scene on the command line
  double alpha = 0.9;
  std::uint64_t seed = 1;
};

/// Scene-major, then alpha, then seed: seeds firstSeed .. firstSeed + seeds - 1.
std::vector<BenchRun> benchRunList(std::size_t scenes, const std::vector<double>& alphas, int seeds,
                                   std::uint64_t firstSeed);

/// The k-th (1-based) of n contiguous slices of [0, total): [begin, end). Slice sizes differ by at
/// most one, so concatenating shards 1..n in order gives back the whole list.
std::pair<std::size_t, std::size_t> shardRange(std::size_t total, int k, int n);

/// Parses "K/N" (1 <= K <= N); throws UsageError naming --shard otherwise.
std::pair<int, int> parseShard(const std::string& text);

/// Parses a comma-separated alpha list, each in [0, 1]; throws UsageError naming --alpha.
std::vector<double> parseAlphaList(const std::string& text);

}  // namespace regrasp::cli
