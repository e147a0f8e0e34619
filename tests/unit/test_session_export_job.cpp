// Export jobs (session/export_job.h): a job carried through its bytes writes the same model as
// Session::exportFiles, in both phases, for the whole model and the selection; its progress
// moves forward; bytes that are not a whole job are refused with a message.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "core/subdiv/refine.h"
#include "io/format.h"
#include "session/session.h"

using namespace bl;

namespace {

// A model's faces independent of their order and numbering: per face its corner positions
// (rotated to start at the smallest, rounded to 1e-6) and its colour.
using FaceKey = std::tuple<std::vector<std::array<long long, 3>>, std::array<int, 4>>;
std::vector<FaceKey> faceKeys(const PolyMesh& m) {
  std::vector<FaceKey> out;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    std::vector<std::array<long long, 3>> ps;
    for (uint32_t i = 0; i < m.faceSize(f); ++i) {
      const glm::dvec3 p = m.positions[m.faceCorners(f)[i]];
      ps.push_back({std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)});
    }
    std::rotate(ps.begin(), std::min_element(ps.begin(), ps.end()), ps.end());
    const Rgba& c = m.faces[f].color;
    out.emplace_back(ps, std::array<int, 4>{int(std::lround(c.r * 1000)), int(std::lround(c.g * 1000)),
                                            int(std::lround(c.b * 1000)), int(std::lround(c.a * 1000))});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// What a file holds, read back by our own readers (whose independence the export tests check).
io::LoadedModel readBack(const std::vector<io::OutputFile>& files) {
  REQUIRE(!files.empty());
  Result<io::LoadedModel> r = files.size() == 2 ? io::readObjWithMtl(files[0].bytes, files[1].bytes)
                                                : io::readModel(files[0].bytes, files[0].name);
  REQUIRE(r.ok());
  return std::move(*r);
}

std::vector<io::OutputFile> throughJob(Session& s, const ExportRequest& req) {
  Result<ExportJob> job = s.exportJob(req);
  REQUIRE(job.ok());
  Result<ExportJob> carried = unpackExportJob(packExportJob(*job));
  REQUIRE(carried.ok());
  Result<std::vector<io::OutputFile>> files = runExportJob(*carried);
  REQUIRE(files.ok());
  return std::move(*files);
}

void checkSame(Session& s, const ExportRequest& req) {
  INFO("format " << req.format << ", subdiv " << req.subdiv << (req.selectionOnly ? ", selection" : ""));
  Result<std::vector<io::OutputFile>> direct = s.exportFiles(req);
  REQUIRE(direct.ok());
  const std::vector<io::OutputFile> job = throughJob(s, req);
  REQUIRE(job.size() == direct->size());
  for (size_t i = 0; i < job.size(); ++i) CHECK(job[i].name == (*direct)[i].name);
  io::LoadedModel a = readBack(*direct), b = readBack(job);
  if (a.cubes) {
    REQUIRE(b.cubes);
    CHECK(a.cubes->sameModel(*b.cubes));
  } else {
    REQUIRE(a.mesh);
    REQUIRE(b.mesh);
    CHECK(a.mesh->faceCount() == b.mesh->faceCount());
    CHECK(faceKeys(*a.mesh) == faceKeys(*b.mesh));
  }
}

// Cubes with edge and corner contacts and a few colours, partly edited (the editor's surface then
// has its slots in edit order, not a fresh build's).
void randomModel(Session& s) {
  s.newModel();
  std::mt19937 rng(7);
  for (int i = 0; i < 60; ++i) {
    const int x = int(rng() % 5), y = int(rng() % 4), z = int(rng() % 5);
    const float r = float(rng() % 3) / 2.0f;
    s.run({{"op", "addCube"}, {"x", x}, {"y", y}, {"z", z}, {"color", {r, 0.5, 1.0 - r, 1.0}},
           {"preset", (i % 3 == 0) ? "block" : "sphere"}});
  }
  s.run({{"op", "delete"}, {"cubes", {{2, 1, 2}}}});
}

}  // namespace

TEST_CASE("export job: the same files as exportFiles, modelling and post-processing, whole and selection",
          "[session][export]") {
  Session s;
  randomModel(s);
  REQUIRE(s.editor.grid().size() > 30);
  s.run({{"op", "setSubdivLevel"}, {"level", 1}});
  for (const char* format : {"obj", "stl", "glb", "brl"})  // (3MF and FBX have no reader of ours)
    for (int subdiv : {-1, 0, 2}) {
      ExportRequest req;
      req.format = format;
      req.subdiv = subdiv;
      checkSame(s, req);
    }
  ExportRequest scaled;
  scaled.format = "stl";
  scaled.scale = 10;
  scaled.unit = io::LengthUnit::Millimetre;
  scaled.up = io::UpAxis::Z;
  checkSame(s, scaled);
  ExportRequest linear;
  linear.format = "obj";
  linear.linearColours = true;
  linear.baseName = "ship";
  checkSame(s, linear);

  // The selection: the cubes of two faces and one cube.
  ExportRequest sel;
  sel.format = "glb";
  sel.selectionOnly = true;
  ExportRequest none = sel;
  s.run({{"op", "clearSelection"}});
  CHECK(!s.exportJob(none).ok());
  const Cube& first = s.editor.grid().cubes().front();
  REQUIRE(s.run({{"op", "select"}, {"cubes", {{first.cell.x, first.cell.y, first.cell.z}}}})["ok"] == true);
  checkSame(s, sel);
  sel.format = "brl";
  sel.subdiv = 0;
  checkSame(s, sel);

  // Post-processing: a moved vertex, the mesh as it is and subdivided, whole and selected faces.
  REQUIRE(s.run({{"op", "enterPostProcessing"}})["ok"] == true);
  REQUIRE(s.run({{"op", "select"}, {"vertices", {0, 1}}})["ok"] == true);
  REQUIRE(s.run({{"op", "ppMove"}, {"x", 0.25}})["ok"] == true);
  for (int subdiv : {-1, 1}) {
    ExportRequest req;
    req.format = "obj";
    req.subdiv = subdiv;
    checkSame(s, req);
  }
  ExportRequest faces;
  faces.format = "stl-ascii";
  faces.selectionOnly = true;
  CHECK(!s.exportJob(faces).ok());  // vertices are selected, no faces
  REQUIRE(s.run({{"op", "select"}, {"faces", {0, 3, 5}}})["ok"] == true);
  checkSame(s, faces);
}

TEST_CASE("export estimate: exportFaces says what the job's outputFaces says, in both phases", "[session][export]") {
  Session s;
  randomModel(s);
  s.run({{"op", "setSubdivLevel"}, {"level", 1}});
  const auto same = [&](const ExportRequest& req) {
    INFO("format " << req.format << ", subdiv " << req.subdiv << (req.selectionOnly ? ", selection" : ""));
    Result<ExportJob> job = s.exportJob(req);
    REQUIRE(job.ok());
    CHECK(s.exportFaces(req) == job->outputFaces());
    return s.exportFaces(req);
  };
  // The whole model: the file's own faces, the shell's times 4 per level.
  const size_t shellFaces = s.editor.shell().faceCount();
  for (int subdiv : {-1, 0, 2}) {
    ExportRequest req;
    req.format = "glb";
    req.subdiv = subdiv;
    CHECK(same(req) == shellFaces << (2 * (subdiv < 0 ? 1 : subdiv)));
  }
  // The selection: six faces a cube at most; nothing selected estimates nothing.
  ExportRequest sel;
  sel.format = "stl";
  sel.selectionOnly = true;
  s.run({{"op", "clearSelection"}});
  CHECK(s.exportFaces(sel) == 0);
  const Cube& first = s.editor.grid().cubes().front();
  const Cube& last = s.editor.grid().cubes().back();
  REQUIRE(s.run({{"op", "select"}, {"cubes", {{first.cell.x, first.cell.y, first.cell.z}, {last.cell.x, last.cell.y, last.cell.z}}}})["ok"] == true);
  CHECK(same(sel) == 2 * 6 * 4);
  // A request no export meets estimates nothing (exportFiles then says why).
  ExportRequest bad;
  bad.format = "glb";
  bad.subdiv = kMaxSubdivLevel + 1;
  CHECK(s.exportFaces(bad) == 0);
  bad.format = "dxf";
  bad.subdiv = -1;
  CHECK(s.exportFaces(bad) == 0);

  // A model just opened, its shell still to be built: the bound, and the build is not finished
  // for it.
  CubeGrid grid = s.editor.grid();
  s.editor.replaceWithCubes(std::move(grid), "Open");
  REQUIRE(s.editor.shellBuilding());
  ExportRequest whole;
  whole.format = "obj";
  CHECK(s.exportFaces(whole) == s.editor.grid().size() * 6 * 4);
  CHECK(s.editor.shellBuilding());
  CHECK(same(whole) == s.editor.grid().size() * 6 * 4);

  // Post-processing: the mesh's faces, times 4 per step; the selected faces.
  REQUIRE(s.run({{"op", "enterPostProcessing"}})["ok"] == true);
  const size_t postFaces = s.editor.postMesh().faceCount();
  ExportRequest post;
  post.format = "obj";
  CHECK(same(post) == postFaces);
  post.subdiv = 2;
  CHECK(same(post) == postFaces * 16);
  post.selectionOnly = true;
  CHECK(s.exportFaces(post) == 0);  // no faces selected
  REQUIRE(s.run({{"op", "select"}, {"faces", {0, 3, 5}}})["ok"] == true);
  CHECK(same(post) == 3 * 16);
}

TEST_CASE("export job: progress moves forward through its stages and ends with the writing", "[session][export]") {
  Session s;
  randomModel(s);
  ExportRequest req;
  req.format = "glb";
  req.subdiv = 3;
  Result<ExportJob> job = s.exportJob(req);
  REQUIRE(job.ok());
  CHECK(job->outputFaces() == s.editor.shell().faceCount() * 64);  // the file's faces at level 3
  std::vector<std::pair<std::string, double>> seen;
  REQUIRE(runExportJob(*job, [&](const std::string& stage, double f) { seen.emplace_back(stage, f); }).ok());
  REQUIRE(seen.size() >= 3);
  CHECK(seen.front().first == "Building the shell");
  CHECK(std::any_of(seen.begin(), seen.end(), [](const auto& p) { return p.first == "Subdividing to level 3"; }));
  CHECK(seen.back().first == "Writing GLB");
  for (size_t i = 1; i < seen.size(); ++i)
    if (seen[i].first == seen[i - 1].first) CHECK(seen[i].second >= seen[i - 1].second);
  for (const auto& p : seen) CHECK((p.second >= 0.0 && p.second <= 1.0));
}

TEST_CASE("export job: bytes that are not a whole job are refused with a message", "[session][export]") {
  Session s;
  randomModel(s);
  ExportRequest req;
  req.format = "obj";
  const io::Bytes good = packExportJob(*s.exportJob(req));
  REQUIRE(unpackExportJob(good).ok());
  // Every cut: the magic, the header, the cubes.
  for (size_t n : {size_t(0), size_t(3), size_t(8), size_t(20), good.size() / 2, good.size() - 1}) {
    Result<ExportJob> r = unpackExportJob(io::Bytes(good.begin(), good.begin() + long(n)));
    CHECK(!r.ok());
    CHECK(r.error().rfind("export job: ", 0) == 0);
  }
  io::Bytes longer = good;
  longer.push_back(0);
  CHECK(!unpackExportJob(longer).ok());
  io::Bytes foreign = good;
  foreign[0] = 'X';
  CHECK(!unpackExportJob(foreign).ok());

  // A cube job whose entity spans a box of billions of cells (two cells far apart with one id).
  {
    ExportJob job = *s.exportJob(req);
    CubeGrid far;
    for (const glm::ivec3& cell : {glm::ivec3(0), glm::ivec3(4000, 4000, 4000)}) {
      Cube c;
      c.cell = cell;
      c.entity = 3;
      far.put(c);
    }
    job.cubes = far;
    Result<ExportJob> r = unpackExportJob(packExportJob(job));
    CHECK(!r.ok());
    CHECK(r.error().find("entity 3 spans") != std::string::npos);
  }

  // A mesh job whose corners point past its vertices.
  REQUIRE(s.run({{"op", "enterPostProcessing"}})["ok"] == true);
  Result<ExportJob> meshJob = s.exportJob(req);
  REQUIRE(meshJob.ok());
  meshJob->mesh->corners[2] = uint32_t(meshJob->mesh->vertexCount());
  Result<ExportJob> bad = unpackExportJob(packExportJob(*meshJob));
  CHECK(!bad.ok());
  CHECK(bad.error().find("vertex index") != std::string::npos);
}
