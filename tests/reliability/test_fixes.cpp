// Regression tests of the defects the reliability work found in the loaders (one test per
// fix, see docs/reliability.md "Found and fixed"): each input once crashed, hung, exhausted
// memory or escaped as an exception other than LoadError.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "regrasp/error.h"
#include "regrasp/manip/manipulation_path.h"
#include "regrasp/scene.h"
#include "regrasp/stop.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

// A sparse file of `bytes` (no blocks on disk); false when the file system cannot keep it so.
bool sparseFile(const std::string& path, off_t bytes) {
  writeFileAt(path, "");
  if (::truncate(path.c_str(), bytes) != 0) return false;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && st.st_blocks * 512 < (16 << 20);
}

const std::string kArmUrdf = "resources/robots/regrasp_arm.urdf";

}  // namespace

// Fix 1: a 1 GiB URDF was read whole (24 s, 2.1 GB resident) before tinyxml2 said "empty".
TEST(Fixes, HugeUrdfIsRefusedBeforeReading) {
  const std::string dir = testDir();
  if (!sparseFile(dir + "/huge.urdf", off_t{1} << 30)) GTEST_SKIP() << "no sparse files in " << dir;
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "huge.urdf"));
  const double before = peakRssMiB();
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/huge.urdf", "URDF file is 1024 MiB, above the 64 MiB limit")) << r.err;
  EXPECT_LT(peakRssMiB() - before, memoryBoundMiB(64.0));
}

// Fix 1 (same fix): /proc/self/pagemap stats as an empty regular file, then reads on for
// terabytes: the read stops at the limit.
TEST(Fixes, EndlessUrdfIsCutAtTheLimit) {
  if (!exists("/proc/self/pagemap")) GTEST_SKIP() << "no /proc/self/pagemap here";
  const std::string dir = testDir();
  const std::string scene =
      writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "/proc/self/pagemap"));
  const double before = peakRssMiB();
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, "/proc/self/pagemap", "URDF file is above the 64 MiB limit")) << r.err;
  EXPECT_LT(peakRssMiB() - before, memoryBoundMiB(256.0));
}

// Fix 2: a 1 GiB SRDF was read whole by tinyxml2 (15 s, 1 GB resident).
TEST(Fixes, HugeSrdfIsRefusedBeforeReading) {
  const std::string dir = testDir();
  if (!sparseFile(dir + "/huge.srdf", off_t{1} << 30)) GTEST_SKIP() << "no sparse files in " << dir;
  const std::string scene =
      writeFileAt(dir + "/scene.yaml", replaced(baseScene(), "  end_effector: tcp\n", "  end_effector: tcp\n  srdf: huge.srdf\n"));
  const double before = peakRssMiB();
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/huge.srdf", "SRDF file is 1024 MiB, above the 64 MiB limit")) << r.err;
  EXPECT_LT(peakRssMiB() - before, memoryBoundMiB(64.0));
}

// Fix 3: a scene file that fails to read (/proc/self/pagemap: an empty regular file to stat(),
// then EINVAL or terabytes) escaped loadScene as std::ios_base::failure, printed without its
// file name.
TEST(Fixes, UnreadableSceneFileIsALoadError) {
  if (!exists("/proc/self/pagemap")) GTEST_SKIP() << "no /proc/self/pagemap here";
  const double before = peakRssMiB();
  try {
    loadScene("/proc/self/pagemap");
    ADD_FAILURE() << "/proc/self/pagemap loaded as a scene";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "/proc/self/pagemap");
  }
  const CliRun r = runRegrasp({"info", "/proc/self/pagemap"});
  EXPECT_TRUE(isLoadErrorLine(r, "/proc/self/pagemap", "scene file larger than 16 MiB")) << r.err;
  EXPECT_LT(peakRssMiB() - before, memoryBoundMiB(64.0));
}

// Fix 4: a number beyond double range (1e999, valid JSON syntax) escaped readPlanResult as
// nlohmann's out_of_range, printed as `error: [json.exception.out_of_range.406] ...` without
// the file.
TEST(Fixes, ResultNumberOverflowIsALoadError) {
  auto scene = loadScene(sourcePath("scenes/wall/scene.yaml"));
  const std::string dir = testDir();
  const std::string good = readFile(sourcePath("fuzz/seeds/result/minimal-solved.json"));
  const std::string file = writeFileAt(dir + "/big.json", replaced(good, "[0.05]", "[1e999]"));
  EXPECT_THROW(readPlanResult(*scene, file), LoadError);
  const CliRun r = runRegrasp({"validate", sourcePath("scenes/wall/scene.yaml"), file});
  EXPECT_TRUE(isLoadErrorLine(r, file, "number overflow")) << r.err;
}

// Fix 5: a result nested a million levels deep (2 MB of brackets in `stats`) overflowed the
// stack: the reader copied `stats`, a recursive copy. Depth is now refused while parsing.
TEST(Fixes, DeeplyNestedResultIsRefused) {
  auto scene = loadScene(sourcePath("scenes/wall/scene.yaml"));
  const std::string dir = testDir();
  const std::string good = readFile(sourcePath("fuzz/seeds/result/minimal-solved.json"));
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  const std::string file =
      writeFileAt(dir + "/deep.json", replaced(good, "\"stats\": {", "\"stats\": {\"deep\": " + deep + ", "));
  try {
    readPlanResult(*scene, file);
    ADD_FAILURE() << "a result nested a million levels deep was accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), file);
  }
  const CliRun r = runRegrasp({"validate", sourcePath("scenes/wall/scene.yaml"), file});
  EXPECT_TRUE(isLoadErrorLine(r, file, "JSON nested more than 64 levels deep")) << r.err;
  // Ordinary nesting (the planner's own results: 4 levels) still reads.
  EXPECT_NO_THROW(readPlanResult(*scene, writeFileAt(dir + "/good.json", good)));
}

namespace {

// The bundled arm with one more joint, written in a test directory with a scene naming it.
std::string sceneWithExtraJoint(const std::string& dir, const std::string& parent, const std::string& child) {
  std::string urdf = readFile(sourcePath(kArmUrdf));
  urdf = replaced(urdf, "</robot>",
                  "  <joint name=\"loop_joint\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" + child +
                      "\"/></joint>\n</robot>");
  writeFileAt(dir + "/robot.urdf", urdf);
  return writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "robot.urdf"));
}

}  // namespace

// Fix 6: a joint from a lower link back to an upper one (a loop below the root) made the model
// walk recurse for ever: a stack overflow (segfault). Found by fuzz_scene's neighbourhood: its
// first leak report was a joint whose parent and child are the same link, which urdfdom accepts.
TEST(Fixes, UrdfJointLoopIsRefused) {
  const std::string dir = testDir();
  const std::string scene = sceneWithExtraJoint(dir, "wrist_1_link", "upper_arm_link");
  const CliRun r = runRegrasp({"info", scene});
  // Since fix 10 the XML check names both joints, at the second one's line.
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/robot.urdf:",
                              "link 'upper_arm_link' is the child of two joints, 'shoulder_lift_joint' and 'loop_joint'"))
      << r.err;
}

TEST(Fixes, UrdfLinkThatIsItsOwnParentIsRefused) {
  // Found by fuzz_scene (fuzz/regressions/scene/urdf-self-parent): wrist_2_joint's parent became
  // wrist_2_link itself; the arm below wrist_1 was silently dropped and the scene then failed on
  // "unknown joint variable 'wrist_2_joint'". It also leaked (the link owned itself).
  const std::string dir = testDir();
  std::string urdf = readFile(sourcePath(kArmUrdf));
  urdf = replaced(urdf, "<parent link=\"wrist_1_link\"/><child link=\"wrist_2_link\"/>",
                  "<parent link=\"wrist_2_link\"/><child link=\"wrist_2_link\"/>");
  writeFileAt(dir + "/robot.urdf", urdf);
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "robot.urdf"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/robot.urdf:", "joint 'wrist_2_joint': link 'wrist_2_link' is its own parent"))
      << r.err;
}

// Fix 7: StopCondition::timeout(1e300) or (infinity) converted the span to nanoseconds with
// overflow (undefined behaviour; on x86 a deadline in the past: it stopped at once).
TEST(Fixes, HugeTimeoutsNeverExpire) {
  EXPECT_FALSE(StopCondition::timeout(1e300)());
  EXPECT_FALSE(StopCondition::timeout(std::numeric_limits<double>::infinity())());
  EXPECT_FALSE(StopCondition().withTimeout(1e12)());
  EXPECT_FALSE(StopCondition::timeout(3600.0)());
  EXPECT_TRUE(StopCondition::timeout(0.0)());
  EXPECT_TRUE(StopCondition::timeout(-5.0)());
  EXPECT_TRUE(StopCondition::timeout(std::numeric_limits<double>::quiet_NaN())());
  // terminate() still reaches a condition without a deadline.
  StopCondition never = StopCondition::timeout(std::numeric_limits<double>::infinity());
  StopCondition copy = never;
  copy.terminate();
  EXPECT_TRUE(never());
}

// Fix 8: a mapping key that is not a name (`? ~`, `? [a]: 1`) escaped loadScene as
// YAML::TypedBadConversion ("bad conversion", no file). Found by fuzz_scene
// (fuzz/regressions/scene/null-key).
TEST(Fixes, NonNameKeysAreLoadErrors) {
  const std::string dir = testDir();
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"name: reliability base\n", "? ~\n: 1\nname: reliability base\n"},
      {"name: reliability base\n", "? [a, b]\n: 1\nname: reliability base\n"},
      {"    shoulder_lift_joint: [-pi, 0]\n", "    ? {a: 1}\n    : [-pi, 0]\n"},
      {"  seed: 1\n", "  ? ~\n  : 1\n"},
  };
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string scene =
        writeFileAt(dir + "/scene" + std::to_string(i) + ".yaml", replaced(baseScene(), variants[i].first, variants[i].second));
    const CliRun r = runRegrasp({"info", scene});
    EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "expected a name as key")) << r.err;
  }
}

// Fix 9: YAML aliases multiply shapes for free: a 58 KB scene of 1000 obstacles naming one list
// of 1000 boxes built a million geometries (10 s, 1.1 GB); at 16 MiB, ~10^11. The loader now
// counts the shapes (and mesh triangles) it builds.
TEST(Fixes, AliasedShapeListsAreBounded) {
  const std::string dir = testDir();
  std::string list = "    shapes: &L [&b {type: box, size: [0.01, 0.01, 0.01]}";
  for (int i = 1; i < 1000; ++i) list += ", *b";
  std::string obstacles = "obstacles:\n  - name: o0\n    pose: {xyz: [3, 3, 3]}\n" + list + "]\n";
  for (int i = 1; i < 1000; ++i) obstacles += "  - {name: o" + std::to_string(i) + ", pose: {xyz: [3, 3, 3]}, shapes: *L}\n";
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), "obstacles:\n", obstacles));
  const double before = peakRssMiB();
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "the scene has more than 100000 shapes")) << r.err;
  EXPECT_LT(peakRssMiB() - before, memoryBoundMiB(200.0));
}

namespace {

// A URDF of `n` links in one chain of fixed joints.
std::string chainUrdf(int n) {
  std::string u = "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n";
  for (int i = 0; i < n; ++i) u += "<link name=\"l" + std::to_string(i) + "\"/>\n";
  for (int i = 1; i < n; ++i)
    u += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"l" + std::to_string(i - 1) +
         "\"/><child link=\"l" + std::to_string(i) + "\"/></joint>\n";
  return u + "</robot>\n";
}

}  // namespace

// Fix 10: a chain of 10,000 links (1 MB of URDF) overflowed the stack in the recursive model
// walk (segfault in Release; 100,000 links in 10 MB likewise). At most 1000 links now, checked
// on the XML; the joint graph (one parent per link, no loops) is checked there too, before
// urdfdom builds a tree that loops and leaks (found by fuzz_scene:
// fuzz/regressions/scene/urdf-self-loop-leak).
TEST(Fixes, DeepUrdfChainIsRefused) {
  const std::string dir = testDir();
  writeFileAt(dir + "/chain.urdf", chainUrdf(100000));
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "chain.urdf"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/chain.urdf:", "more than 1000 links")) << r.err;
  // The longest chain allowed loads (and the scene fails later, on its arm's joint names).
  writeFileAt(dir + "/chain.urdf", chainUrdf(1000));
  const CliRun ok = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(ok, scene + ":", "unknown joint variable 'shoulder_lift_joint'")) << ok.err;
}

TEST(Fixes, UrdfJointLoopOffTheTreeIsRefused) {
  const std::string dir = testDir();
  std::string urdf = readFile(sourcePath(kArmUrdf));
  urdf = replaced(urdf, "</robot>",
                  "  <link name=\"a\"/><link name=\"b\"/>\n"
                  "  <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
                  "  <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>");
  writeFileAt(dir + "/robot.urdf", urdf);
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "robot.urdf"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/robot.urdf", "form a loop")) << r.err;
}

// Fix 11: joints mimicking each other in a loop loaded, and forward kinematics then threw
// std::runtime_error ("error: mimic joints form a cycle", without the file) from `info` and
// `plan`. Now a LoadError at the joint's line.
TEST(Fixes, MimicLoopIsALoadError) {
  const std::string dir = testDir();
  std::string urdf = readFile(sourcePath(kArmUrdf));
  urdf = replaced(urdf, "<joint name=\"elbow_joint\" type=\"revolute\">",
                  "<joint name=\"elbow_joint\" type=\"revolute\"><mimic joint=\"wrist_1_joint\"/>");
  urdf = replaced(urdf, "<joint name=\"wrist_1_joint\" type=\"revolute\">",
                  "<joint name=\"wrist_1_joint\" type=\"revolute\"><mimic joint=\"elbow_joint\"/>");
  writeFileAt(dir + "/robot.urdf", urdf);
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath(kArmUrdf), "robot.urdf"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/robot.urdf:", "mimics itself through a loop of mimic joints")) << r.err;
}
