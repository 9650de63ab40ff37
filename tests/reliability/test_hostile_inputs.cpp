// Hostile files named by a scene: the scene itself as its URDF or mesh, a URDF naming itself as
// a mesh, a 1 GiB mesh, meshes with NaN or infinite vertices, device files. Each must end in
// one clear `error: FILE[:LINE]: what` (exit 2) with bounded memory. (Inputs that needed a fix
// are in test_fixes.cpp.)
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "regrasp/error.h"
#include "regrasp/manip/manipulation_path.h"
#include "regrasp/scene.h"
#include "reliability_support.h"

using namespace regrasp;
using namespace regrasp::test;

namespace {

// The base scene with the object's box replaced by a mesh file.
std::string withObjectMesh(const std::string& file) {
  return replaced(baseScene(), "shape: {type: box, size: [0.30, 0.04, 0.04]}", "shape: {type: mesh, file: " + file + "}");
}

// A binary STL of one triangle; `bad` replaces the first vertex's x.
std::string binaryStl(float bad) {
  std::string s(80, '\0');
  const std::uint32_t n = 1;
  s.append(reinterpret_cast<const char*>(&n), 4);
  const float tri[12] = {0, 0, 1, bad, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  s.append(reinterpret_cast<const char*>(tri), sizeof tri);
  s.append(2, '\0');
  return s;
}

}  // namespace

TEST(HostileFiles, SceneNamingItselfAsItsUrdf) {
  const std::string dir = testDir();
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath("resources/robots/regrasp_arm.urdf"), "scene.yaml"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/scene.yaml", "XML syntax error")) << r.err;
}

TEST(HostileFiles, SceneNamingItselfAsAMesh) {
  const std::string dir = testDir();
  const std::string scene = writeFileAt(dir + "/scene.yaml", withObjectMesh("scene.yaml"));
  const CliRun r = runRegrasp({"info", scene});
  // Reported at the `file:` key of the scene, with the mesh that failed in brackets.
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "'object.shape.file': cannot read mesh")) << r.err;
}

TEST(HostileFiles, UrdfNamingItselfAsACollisionMesh) {
  const std::string dir = testDir();
  std::string urdf = readFile(sourcePath("resources/robots/regrasp_arm.urdf"));
  const std::string from = "<collision><origin xyz=\"0 0 0.0175\"/><geometry><cylinder radius=\"0.075\" length=\"0.035\"/></geometry></collision>";
  urdf = replaced(urdf, from, "<collision><geometry><mesh filename=\"robot.urdf\"/></geometry></collision>");
  writeFileAt(dir + "/robot.urdf", urdf);
  const std::string scene = writeFileAt(dir + "/scene.yaml", replaced(baseScene(), sourcePath("resources/robots/regrasp_arm.urdf"), "robot.urdf"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, dir + "/robot.urdf", "collision mesh of link 'base_link': ")) << r.err;
}

TEST(HostileFiles, GigabyteMeshIsRefusedBeforeReading) {
  const std::string dir = testDir();
  const std::string mesh = dir + "/huge.stl";
  writeFileAt(mesh, "");
  // Sparse: 1 GiB long, no blocks on disk.
  ASSERT_EQ(::truncate(mesh.c_str(), off_t{1} << 30), 0) << std::strerror(errno);
  struct stat st {};
  ASSERT_EQ(::stat(mesh.c_str(), &st), 0);
  if (st.st_blocks * 512 > (16 << 20)) GTEST_SKIP() << "the temp file system does not keep sparse files sparse";
  const std::string scene = writeFileAt(dir + "/scene.yaml", withObjectMesh("huge.stl"));
  const double before = peakRssMiB();
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "mesh file is 1024 MiB, above the 256 MiB limit")) << r.err;
  // Nothing of the file was read: the peak resident set did not grow by anything near its size.
  EXPECT_LT(peakRssMiB() - before, 64.0);
}

TEST(HostileFiles, MeshWithANanVertex) {
  const std::string dir = testDir();
  writeFileAt(dir + "/nan.stl", binaryStl(std::numeric_limits<float>::quiet_NaN()));
  const std::string scene = writeFileAt(dir + "/scene.yaml", withObjectMesh("nan.stl"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "non-finite vertex")) << r.err;
}

TEST(HostileFiles, MeshWithAnInfiniteVertex) {
  const std::string dir = testDir();
  writeFileAt(dir + "/inf.stl", binaryStl(std::numeric_limits<float>::infinity()));
  const std::string scene = writeFileAt(dir + "/scene.yaml", withObjectMesh("inf.stl"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "non-finite vertex")) << r.err;
}

TEST(HostileFiles, AsciiObjWithNanVertex) {
  const std::string dir = testDir();
  writeFileAt(dir + "/nan.obj", "v 0 0 0\nv nan 0 0\nv 0 0.1 0\nf 1 2 3\n");
  const std::string scene = writeFileAt(dir + "/scene.yaml", withObjectMesh("nan.obj"));
  const CliRun r = runRegrasp({"info", scene});
  EXPECT_TRUE(isLoadErrorLine(r, scene + ":", "non-finite vertex")) << r.err;
}

TEST(HostileFiles, DeviceFilesAreNotRead) {
  const std::string dir = testDir();
  const std::string asUrdf =
      writeFileAt(dir + "/urdf.yaml", replaced(baseScene(), sourcePath("resources/robots/regrasp_arm.urdf"), "/dev/zero"));
  CliRun r = runRegrasp({"info", asUrdf});
  EXPECT_TRUE(isLoadErrorLine(r, asUrdf + ":", "'robot.urdf': file not found: '/dev/zero'")) << r.err;
  const std::string asMesh = writeFileAt(dir + "/mesh.yaml", withObjectMesh("/dev/zero"));
  r = runRegrasp({"info", asMesh});
  EXPECT_TRUE(isLoadErrorLine(r, asMesh + ":", "'object.shape.file': file not found: '/dev/zero'")) << r.err;
}
