// Opens and exports that would not fit in memory are refused before they start, saying the size
// and the limit, and leave the model as it is (issue 28); a cube model too big for the level set
// opens at the highest level that fits.
#include <catch2/catch.hpp>

#include "core_test_util.h"
#include "io/format.h"
#include "session/session.h"

using namespace bl;
using namespace bl::test;

namespace {
CubeGrid block(int n) {
  CubeGrid g;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) g.put(cubeWith({x, y, z}, Preset::Sphere, Rgba{}));
  return g;
}
io::Bytes fileOf(const std::string& format, const CubeGrid& g) {
  const PolyMesh m = shellMesh(g);
  io::ExportInput in;
  in.mesh = &m;
  in.cubes = format == "brl" ? &g : nullptr;
  auto files = io::formatById(format)->write(in, io::ExportOptions());
  REQUIRE(files.ok());
  return files->front().bytes;
}
}  // namespace

TEST_CASE("an open too big for memory is refused before it changes anything", "[memory][session]") {
  Session s;
  s.editor.setFaceLimits(1000, 100000);
  REQUIRE(s.editor.run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}})["ok"]);
  const uint64_t revision = s.editor.revision();
  const CubeGrid big = block(16);  // 1536 faces
  for (const char* format : {"obj", "stl", "stl-ascii", "glb"}) {
    const std::string name = std::string("big.") + (std::string(format) == "stl-ascii" ? "stl" : format);
    const io::Bytes bytes = fileOf(format, big);
    if (std::string(format) != "glb") CHECK(io::countFaces(bytes, name) == (std::string(format) == "obj" ? 1536u : 3072u));
    const Json r = s.load(bytes, name);
    INFO(format << ": " << r.dump());
    REQUIRE_FALSE(r["ok"].get<bool>());
    CHECK(r["error"].get<std::string>().find("Opening " + name + " would give") == 0);
    CHECK(r["error"].get<std::string>().find("the limit here is 1000 faces") != std::string::npos);
    CHECK(s.editor.revision() == revision);
    CHECK(s.editor.grid().size() == 1);
  }
  // What fits opens.
  CHECK(s.load(fileOf("obj", block(8)), "small.obj")["ok"].get<bool>());
  CHECK(s.editor.postMesh().faceCount() == 384);
}

TEST_CASE("cubes too many for the level set open at the highest level that fits, and say so", "[memory][session]") {
  Session s;
  s.editor.setFaceLimits(100000, 10000);
  REQUIRE(s.editor.run({{"op", "setSubdivLevel"}, {"level", 2}})["ok"]);
  const Json r = s.load(fileOf("brl", block(16)), "big.brl");  // 1536 shell faces: 24,576 at level 2, 6144 at level 1
  REQUIRE(r["ok"].get<bool>());
  CHECK(s.editor.subdivLevel() == 1);
  CHECK(r["message"].get<std::string>() == "Opened big.brl at level 1: level 2 would give 24576 faces; the limit here is 10000 faces");
  CHECK(s.editor.grid().size() == 4096);
}

TEST_CASE("an export too big for memory is refused with the size and the limit", "[memory][session]") {
  Session s;
  s.editor.setFaceLimitsForHeap(4000 * Editor::kExportBytesPerFace / 0.75);  // exports up to 4000 faces
  REQUIRE(s.editor.exportFaceLimit() == 4000);
  REQUIRE(s.editor.run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 8}, {"ny", 8}, {"nz", 8}})["ok"]);  // 384 faces
  ExportRequest glb;
  glb.format = "glb";
  glb.subdiv = 1;
  CHECK(s.exportFiles(glb).ok());
  glb.subdiv = 2;  // 6144 faces
  auto refused = s.exportFiles(glb);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error() == "Exporting would give 6144 faces; the limit here is 4000 faces");
  CHECK_FALSE(s.exportJob(glb).ok());
  ExportRequest brl;
  brl.format = "brl";
  brl.subdiv = 0;
  CHECK(s.exportFiles(brl).ok());  // the cubes themselves, whatever their surface
}
