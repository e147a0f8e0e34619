// Session: load through the readers (a bad file leaves the editor untouched) and export the
// right model for the phase and subdivision level. Its own binary (bl_session_tests).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>

#include "session/session.h"

using namespace bl;

static io::Bytes readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return io::Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
static std::string textOf(const io::Bytes& b) { return std::string(b.begin(), b.end()); }

static std::vector<io::OutputFile> exportOk(Session& s, const std::string& format, int subdiv = -1) {
  ExportRequest r;
  r.format = format;
  r.subdiv = subdiv;
  auto files = s.exportFiles(r);
  INFO(format << " subdiv " << subdiv << ": " << files.error());
  REQUIRE(files.ok());
  return *files;
}

TEST_CASE("Session loads a BRL cube model and exports it", "[session]") {
  Session s;
  io::Bytes ship = readFile(std::string(BL_EXAMPLES_DIR) + "/spaceship.brl");
  Json r = s.load(ship, "spaceship.brl");
  INFO(r.dump());
  REQUIRE(r["ok"] == true);
  REQUIRE(r["kind"] == "cubes");
  REQUIRE(s.editor.phase() == Phase::Modelling);
  REQUIRE(s.editor.grid().size() == 188);
  REQUIRE(s.documentName == "spaceship");
  REQUIRE(s.editor.canUndo());

  // Level 0 BRL: type 1, the same model.
  auto brl = exportOk(s, "brl");
  REQUIRE(brl[0].name == "spaceship.brl");
  REQUIRE(textOf(brl[0].bytes).find("type 1\n") != std::string::npos);
  auto back = io::readBrl(brl[0].bytes);
  REQUIRE(back.ok());
  REQUIRE(back->cubes->sameModel(s.editor.grid()));

  // Subdivided BRL is type 2; the shown level is used when subdiv is -1.
  REQUIRE(textOf(exportOk(s, "brl", 1)[0].bytes).find("type 2\n") != std::string::npos);
  REQUIRE(s.editor.run({{"op", "setSubdivLevel"}, {"level", 2}})["ok"] == true);
  auto shown = io::readBrl(exportOk(s, "brl")[0].bytes);
  REQUIRE(shown.ok());
  REQUIRE(shown->mesh->faceCount() == s.editor.displayMesh().faceCount());
  auto l1 = io::readBrl(exportOk(s, "brl", 1)[0].bytes);
  REQUIRE(l1->mesh->faceCount() * 4 == shown->mesh->faceCount());
  REQUIRE(textOf(exportOk(s, "brl", 0)[0].bytes).find("type 1\n") != std::string::npos);

  auto obj = exportOk(s, "obj");
  REQUIRE(obj.size() == 2);
  REQUIRE(obj[1].name == "spaceship.mtl");
  for (const char* f : {"stl", "stl-ascii", "glb", "gltf", "fbx"}) REQUIRE(!exportOk(s, f, 1)[0].bytes.empty());

  ExportRequest named;
  named.format = "glb";
  named.baseName = "other";
  REQUIRE(s.exportFiles(named)->at(0).name == "other.glb");
  ExportRequest bad;
  bad.format = "3ds";
  REQUIRE_FALSE(s.exportFiles(bad).ok());
  bad.format = "glb";
  bad.subdiv = 7;
  REQUIRE_FALSE(s.exportFiles(bad).ok());
  bad.subdiv = 0;
  bad.scale = -1;
  REQUIRE_FALSE(s.exportFiles(bad).ok());
}

TEST_CASE("Session rejects a broken file and leaves the open model alone", "[session]") {
  Session s;
  REQUIRE(s.load(readFile(std::string(BL_EXAMPLES_DIR) + "/chair.brl"), "chair.brl")["ok"] == true);
  const size_t undo = s.editor.history().size();
  const uint64_t rev = s.editor.revision();
  for (auto [text, name] : std::vector<std::pair<std::string, std::string>>{
           {"type 1\ncube 0 0 0 1\n", "bad.brl"},
           {"v 0 0 0\nf 1 2 3\n", "bad.obj"},
           {"solid x\n", "x.stl"},
           {"whatever", "x.fbx"}}) {
    Json r = s.load(io::Bytes(text.begin(), text.end()), name);
    INFO(r.dump());
    REQUIRE(r["ok"] == false);
    REQUIRE_FALSE(r["error"].get<std::string>().empty());
  }
  Json r = s.load(io::Bytes{'t', 'y', 'p', 'e', ' ', '1', '\n', 'x'}, "t.brl");
  REQUIRE(r["error"].get<std::string>().find("line 2") == 0);
  REQUIRE(s.editor.history().size() == undo);
  REQUIRE(s.editor.revision() == rev);
  REQUIRE(s.editor.grid().size() == 48);
  REQUIRE(s.documentName == "chair");
}

TEST_CASE("Session loads a free mesh into post-processing and exports it", "[session]") {
  Session s;
  Json r = s.load(readFile(std::string(BL_TEST_DATA_DIR) + "/chair.obj"), "chair.obj");
  INFO(r.dump());
  REQUIRE(r["ok"] == true);
  REQUIRE(r["kind"] == "mesh");
  REQUIRE(s.editor.phase() == Phase::PostProcessing);
  REQUIRE(s.editor.postMesh().faceCount() == 146);
  auto brl = exportOk(s, "brl");
  REQUIRE(textOf(brl[0].bytes).find("type 2\n") != std::string::npos);
  auto l1 = io::readBrl(exportOk(s, "brl", 1)[0].bytes);
  REQUIRE(l1.ok());
  REQUIRE(l1->mesh->faceCount() == 4 * 146);
  // New model is undoable.
  s.newModel();
  REQUIRE(s.editor.phase() == Phase::Modelling);
  REQUIRE(s.editor.grid().empty());
  REQUIRE(s.editor.undo());
  REQUIRE(s.editor.postMesh().faceCount() == 146);
  // "new" run as a command (the JS API's way) names the document too.
  s.documentName = "chair";
  REQUIRE(s.run({{"op", "new"}})["ok"] == true);
  CHECK(s.documentName == "untitled");
  CHECK(s.run({{"op", 5}})["ok"] == false);
}

TEST_CASE("export options from JSON", "[session]") {
  auto r = exportRequestFromJson("glb", {{"scale", 2.5}, {"subdiv", 1}, {"baseName", "ship"}});
  REQUIRE(r.ok());
  REQUIRE(r->format == "glb");
  REQUIRE(r->scale == 2.5);
  REQUIRE(r->subdiv == 1);
  REQUIRE(r->baseName == "ship");
  REQUIRE(exportRequestFromJson("obj", Json()).ok());
  REQUIRE(exportRequestFromJson("stl", Json::object())->subdiv == -1);
  REQUIRE_FALSE(exportRequestFromJson("3ds", Json::object()).ok());
  REQUIRE_FALSE(exportRequestFromJson("glb", {{"subdiv", 9}}).ok());
  REQUIRE_FALSE(exportRequestFromJson("glb", {{"subdiv", 1.5}}).ok());
  REQUIRE_FALSE(exportRequestFromJson("glb", {{"scale", 0}}).ok());
  REQUIRE_FALSE(exportRequestFromJson("glb", {{"scale", "big"}}).ok());
  REQUIRE_FALSE(exportRequestFromJson("glb", {{"baseName", "../x"}}).ok());
  auto o = exportRequestFromJson("obj", {{"scale", 10}, {"unit", "mm"}, {"up", "z"}, {"linearColours", true}, {"selection", true}});
  REQUIRE(o.ok());
  CHECK(o->unit == io::LengthUnit::Millimetre);
  CHECK(o->up == io::UpAxis::Z);
  CHECK(o->linearColours);
  CHECK(o->selectionOnly);
  CHECK(exportRequestFromJson("fbx", {{"mtlLinear", true}})->linearColours);  // the option's first name
  CHECK_FALSE(exportRequestFromJson("fbx", {{"linearColours", false}})->linearColours);
  CHECK(exportRequestFromJson("obj", {{"unit", "cm"}, {"up", "y"}})->unit == io::LengthUnit::Centimetre);
  auto error = [](const Json& opts) {
    auto r = exportRequestFromJson("stl", opts);
    REQUIRE_FALSE(r.ok());
    return r.error();
  };
  CHECK(error({{"unit", "inch"}}) == "unit must be \"mm\", \"cm\" or \"m\"");
  CHECK(error({{"unit", 1}}) == "unit must be \"mm\", \"cm\" or \"m\"");
  CHECK(error({{"up", "x"}}) == "up must be \"y\" or \"z\"");
  CHECK(error({{"mtlLinear", 1}}) == "mtlLinear must be true or false");
  CHECK(error({{"linearColours", "yes"}}) == "linearColours must be true or false");
  CHECK(error({{"selection", "yes"}}) == "selection must be true or false");
  CHECK(error({{"colour", 1}}) == "unknown export option 'colour' (scale, unit, up, linearColours, selection, subdiv, baseName)");
  REQUIRE_FALSE(exportRequestFromJson("glb", Json::array()).ok());
}

TEST_CASE("Session reports what the last command or load did, whoever ran it", "[session]") {
  Session s;
  const uint64_t start = s.lastReport().serial;
  s.run({{"op", "addCube"}, {"x", 1}, {"y", 2}, {"z", 3}});
  CHECK(s.lastReport().text == "Added a cube at (1, 2, 3)");
  CHECK(!s.lastReport().isError);
  CHECK(s.lastReport().serial == start + 1);
  s.run({{"op", "addCube"}, {"x", 1}, {"y", 2}, {"z", 3}});
  CHECK(s.lastReport().isError);
  CHECK(s.lastReport().text.rfind("addCube: cell (1, 2, 3) is already occupied", 0) == 0);
  s.run({{"op", "undo"}});
  CHECK(s.lastReport().text == "Undo: Add cube");
  const std::string broken = "type 1\ncube 0 0\n";
  s.load(io::Bytes(broken.begin(), broken.end()), "broken.brl");
  CHECK(s.lastReport().isError);
  CHECK(s.lastReport().text.rfind("Open broken.brl: ", 0) == 0);
  CHECK(s.lastReport().serial == start + 4);
}

TEST_CASE("Session exports the selection only: the selected cubes as their own closed shell", "[session]") {
  Session s;
  s.run({{"op", "new"}});
  for (int x = 0; x < 3; ++x) REQUIRE(s.run({{"op", "addCube"}, {"x", x}, {"y", 0}, {"z", 0}})["ok"] == true);
  ExportRequest r;
  r.format = "brl";
  r.selectionOnly = true;
  auto none = s.exportFiles(r);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().find("nothing is selected") != std::string::npos);
  // One cube selected as a cube, another through one of its faces.
  REQUIRE(s.run({{"op", "select"}, {"cubes", {{0, 0, 0}}}, {"faces", {{2, 0, 0, "top"}}}})["ok"] == true);
  for (int level : {0, 1, 2}) {
    INFO("level " << level);
    r.subdiv = level;
    r.format = "brl";
    auto files = s.exportFiles(r);
    REQUIRE(files.ok());
    auto back = io::readBrl(files->front().bytes);
    REQUIRE(back.ok());
    if (level == 0) {
      REQUIRE(back->cubes);
      CHECK(back->cubes->size() == 2);
      CHECK(back->cubes->find({0, 0, 0}) != nullptr);
      CHECK(back->cubes->find({2, 0, 0}) != nullptr);
    }
    r.format = "obj";
    auto obj = s.exportFiles(r);
    REQUIRE(obj.ok());
    auto mesh = io::readObj(obj->front().bytes);
    REQUIRE(mesh.ok());
    MeshStats st = analyze(*mesh->mesh);
    CHECK(st.closed);
    CHECK(st.oriented);
    CHECK(st.shells == 2);  // cubes 0 and 2 do not touch
    CHECK(st.volume == Approx(2.0));  // new cubes are blocks: sharp at every level
    // Subdivided as two lone cubes, not cut out of the three-cube surface.
    CHECK(mesh->mesh->faceCount() == 2 * 6 * (size_t(1) << (2 * level)));
  }
  // The whole model still exports whole.
  r.selectionOnly = false;
  r.subdiv = 0;
  r.format = "obj";
  CHECK(analyze(*io::readObj(s.exportFiles(r)->front().bytes)->mesh).volume == Approx(3.0));
}

TEST_CASE("Session exports the selected faces of a post-processing mesh (open)", "[session]") {
  Session s;
  s.run({{"op", "new"}});
  for (int x = 0; x < 2; ++x) REQUIRE(s.run({{"op", "addCube"}, {"x", x}, {"y", 0}, {"z", 0}})["ok"] == true);
  REQUIRE(s.run({{"op", "enterPostProcessing"}, {"level", 0}})["ok"] == true);
  ExportRequest r;
  r.format = "obj";
  r.selectionOnly = true;
  auto none = s.exportFiles(r);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().find("no faces are selected") != std::string::npos);
  REQUIRE(s.run({{"op", "select"}, {"faces", {0, 1, 2}}})["ok"] == true);
  auto files = s.exportFiles(r);
  REQUIRE(files.ok());
  auto back = io::readObj(files->front().bytes);
  REQUIRE(back.ok());
  CHECK(back->mesh->faceCount() == 3);
  CHECK_FALSE(analyze(*back->mesh).closed);
  r.subdiv = 1;
  CHECK(io::readObj(s.exportFiles(r)->front().bytes)->mesh->faceCount() == 12);
}
