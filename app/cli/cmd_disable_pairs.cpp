// regrasp disable-pairs SCENE: which self-collision pairs of the robot need no checking, found the
// way MoveIt's setup assistant finds them (sampling), written as an SRDF the scene can name.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <random>
#include <sstream>

#include "cli.h"
#include "regrasp/collision.h"
#include "regrasp/scene.h"

namespace regrasp::cli {

namespace {

// Why a pair is disabled (MoveIt's reasons), or that it must stay checked.
enum class PairVerdict { Checked, Adjacent, Default, Always, Never };

const char* reasonName(PairVerdict v) {
  switch (v) {
    case PairVerdict::Adjacent: return "Adjacent";
    case PairVerdict::Default: return "Default";
    case PairVerdict::Always: return "Always";
    case PairVerdict::Never: return "Never";
    case PairVerdict::Checked: return "checked";
  }
  return "?";
}

struct PairReport {
  int a = -1, b = -1;  // link indices, a < b
  PairVerdict verdict = PairVerdict::Checked;
  long long hits = 0;  // samples in collision
};

// A pair colliding in at least this share of the samples is taken to always collide (MoveIt: 95 %).
constexpr double kAlwaysShare = 0.95;

// Uniform configuration within the (task-narrowed) variable bounds.
VectorX uniformConfiguration(const RobotModel& m, std::mt19937_64& rng) {
  VectorX q(m.dof());
  for (int v = 0; v < m.dof(); ++v) {
    const Variable& var = m.variables()[static_cast<std::size_t>(v)];
    q[v] = std::uniform_real_distribution<double>(var.lower, var.upper)(rng);
  }
  return q;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Robot-alone validity checks per second over `n` uniform configurations (seeded): what the
// disabled pairs buy. A figure for the user, not a test.
double robotChecksPerSecond(const std::shared_ptr<const Scene>& scene, int n, std::uint64_t seed) {
  CollisionWorld world(scene);
  CollisionContext ctx(world);
  std::mt19937_64 rng(seed);
  std::vector<VectorX> qs;
  for (int k = 0; k < n; ++k) qs.push_back(uniformConfiguration(scene->robot, rng));
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& q : qs) ctx.robotValid(q);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s > 0 ? n / s : 0.0;
}

}  // namespace

int cmdDisablePairs(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  Args args(argv, {"samples", "seed", "out"});
  if (args.positional().size() != 1) throw UsageError("expected one scene file");
  const long long samples = args.getInt("samples").value_or(10000);
  if (samples < 1 || samples > 100000000) throw UsageError("option --samples: expected 1 to 100000000");
  const long long seed = args.getInt("seed").value_or(1);
  SceneLoadOptions lo;
  lo.loadVisualMeshes = false;
  auto loaded = loadScene(args.positional()[0], lo);
  // Judge every pair afresh: the scene's own declared pairs (its SRDF, perhaps an older output of
  // this command) must not hide a pair from the sampling.
  auto scene = std::make_shared<Scene>(*loaded);
  scene->disabledPairs.clear();
  const RobotModel& m = scene->robot;
  CollisionWorld world(scene);
  CollisionContext ctx(world);

  std::vector<PairReport> pairs;
  std::vector<std::pair<int, int>> sampled;  // pairs neither adjacent nor colliding by default
  VectorX home = VectorX::Zero(m.dof());     // MoveIt's default state: all zeros, within bounds
  m.enforceBounds(home);
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < static_cast<int>(m.links().size()); ++a)
    for (int b = a + 1; b < static_cast<int>(m.links().size()); ++b)
      if (world.linkHasBodies[static_cast<std::size_t>(a)] && world.linkHasBodies[static_cast<std::size_t>(b)])
        candidates.emplace_back(a, b);
  const auto atHome = ctx.collidingLinkPairs(home, candidates);
  for (const auto& [a, b] : candidates) {
    PairReport r{a, b};
    if (m.adjacent(a, b)) r.verdict = PairVerdict::Adjacent;
    else if (std::find(atHome.begin(), atHome.end(), std::make_pair(a, b)) != atHome.end()) r.verdict = PairVerdict::Default;
    else sampled.emplace_back(a, b);
    pairs.push_back(r);
  }

  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::map<std::pair<int, int>, long long> hits;
  for (long long k = 0; k < samples && !sampled.empty(); ++k)
    for (const auto& p : ctx.collidingLinkPairs(uniformConfiguration(m, rng), sampled)) ++hits[p];
  for (auto& r : pairs) {
    if (r.verdict != PairVerdict::Checked) continue;
    r.hits = hits[{r.a, r.b}];
    if (r.hits == 0) r.verdict = PairVerdict::Never;
    else if (static_cast<double>(r.hits) >= kAlwaysShare * static_cast<double>(samples)) r.verdict = PairVerdict::Always;
  }

  const auto& links = m.links();
  int disabled = 0, checked = 0;
  out << "self-collision pairs of " << m.name() << " (" << samples << " samples, seed " << seed << "):\n";
  for (const auto& r : pairs) {
    const std::string pair = links[static_cast<std::size_t>(r.a)].name + " - " + links[static_cast<std::size_t>(r.b)].name;
    out << "  " << std::left << std::setw(32) << pair << std::setw(9) << reasonName(r.verdict);
    if (r.verdict == PairVerdict::Checked || r.verdict == PairVerdict::Always || r.verdict == PairVerdict::Never)
      out << " in collision in " << r.hits << " samples";
    out << "\n";
    (r.verdict == PairVerdict::Checked ? checked : disabled) += 1;
  }
  out << disabled << " pairs disabled, " << checked << " still checked\n";
  {
    auto withNew = std::make_shared<Scene>(*scene);
    for (const auto& r : pairs)
      if (r.verdict != PairVerdict::Checked) withNew->disabledPairs.emplace_back(r.a, r.b);
    const int n = static_cast<int>(std::min<long long>(samples, 2000));
    out << std::fixed << std::setprecision(0) << "robot-alone checks/s (" << n << " uniform samples): "
        << robotChecksPerSecond(loaded, n, static_cast<std::uint64_t>(seed) + 1) << " with the scene's pairs, "
        << robotChecksPerSecond(withNew, n, static_cast<std::uint64_t>(seed) + 1) << " with these disabled\n";
  }

  if (auto file = args.get("out")) {
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\"?>\n"
        << "<!-- Self-collision pairs that need no check, written by\n"
        << "     regrasp disable-pairs --samples " << samples << " --seed " << seed << "\n"
        << "     (Adjacent: joined by a joint; Default: in collision at the zero configuration;\n"
        << "     Always / Never: in collision in at least " << kAlwaysShare * 100 << " % / none of the samples). -->\n"
        << "<robot name=\"" << xmlEscape(m.name()) << "\">\n";
    for (const auto& r : pairs)
      if (r.verdict != PairVerdict::Checked)
        xml << "  <disable_collisions link1=\"" << xmlEscape(links[static_cast<std::size_t>(r.a)].name) << "\" link2=\""
            << xmlEscape(links[static_cast<std::size_t>(r.b)].name) << "\" reason=\"" << reasonName(r.verdict) << "\"/>\n";
    xml << "</robot>\n";
    std::ofstream f(*file);
    if (!(f << xml.str())) {
      err << "error: cannot write " << *file << "\n";
      return kFailed;
    }
    out << "wrote " << *file << "\n";
  }
  return kOk;
}

}  // namespace regrasp::cli
