#include <catch2/catch.hpp>

#include "core/edit/commands.h"
#include "core/edit/editor.h"
#include "core_test_util.h"

using namespace bl;
using namespace bl::test;

static Json run(Editor& e, const Json& cmd) {
  Json r = e.run(cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  return r;
}
static void ok(Editor& e, const Json& cmd) {
  Json r = run(e, cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == true);
}
static std::string failure(Editor& e, const Json& cmd) {
  Json r = run(e, cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == false);
  REQUIRE(!r["error"].get<std::string>().empty());
  return r["error"];
}

static void requireSoundModel(const Editor& e) {
  Json s = e.stats();
  REQUIRE(s["closed"] == true);
  REQUIRE(s["manifold"] == true);
  REQUIRE(s["oriented"] == true);
}

TEST_CASE("every command is in the registry with a label and help", "[editor]") {
  for (const CommandInfo& c : commands()) {
    CHECK(std::string(c.label).size() > 0);
    CHECK(std::string(c.help).size() > 0);
    CHECK(findCommand(c.name) == &c);
  }
  Editor e;
  CHECK(failure(e, {{"op", "noSuchThing"}}).find("unknown command") != std::string::npos);
  CHECK(failure(e, Json::array()).find("JSON object") != std::string::npos);
}

// `bricklayer-cli help commands` and the JS API's documentation print `args`: a command added
// without it (the field defaults to "") fails here. One without arguments says "none".
TEST_CASE("every registered command describes its arguments", "[editor]") {
  for (const CommandInfo& c : commands()) {
    INFO(c.name);
    CHECK(std::string(c.args).size() > 0);
  }
  CHECK(std::string(findCommand("undo")->args) == "none");
  CHECK(std::string(findCommand("addCube")->args).find("nx=1") != std::string::npos);
}

TEST_CASE("add, batch add and the errors that change nothing", "[editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  ok(e, {{"op", "addCube"}, {"x", 1}, {"y", 0}, {"z", 0}, {"nx", 3}, {"ny", 2}, {"nz", 2}});
  CHECK(e.grid().size() == 13);
  CHECK(e.stats()["volume"].get<double>() == Approx(13));
  requireSoundModel(e);
  uint64_t revision = e.revision();
  CHECK(failure(e, {{"op", "addCube"}, {"x", 2}, {"y", 1}, {"z", 1}}).find("occupied") != std::string::npos);
  // A batch that overlaps anywhere adds nothing.
  CHECK(failure(e, {{"op", "addCube"}, {"x", -2}, {"y", 0}, {"z", 0}, {"nx", 3}}).find("(0, 0, 0)") != std::string::npos);
  CHECK(failure(e, {{"op", "addCube"}, {"x", CubeGrid::kCoordLimit}, {"y", 0}, {"z", 0}}).find("outside") != std::string::npos);
  CHECK(failure(e, {{"op", "addCube"}, {"x", 0.5}, {"y", 0}, {"z", 0}}).find("integer") != std::string::npos);
  CHECK(failure(e, {{"op", "addCube"}, {"y", 0}, {"z", 0}}).find("missing") != std::string::npos);
  CHECK(e.grid().size() == 13);
  CHECK(e.revision() == revision);
}

TEST_CASE("extrude from selected faces, repeatedly, and from a clicked face", "[editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  CHECK(failure(e, {{"op", "extrude"}}).find("select") != std::string::npos);
  ok(e, {{"op", "select"}, {"faces", {{0, 0, 0, "top"}, {0, 0, 0, "right"}}}});
  ok(e, {{"op", "extrude"}});
  CHECK(e.grid().occupied({0, 1, 0}));
  CHECK(e.grid().occupied({1, 0, 0}));
  // The selection follows the new faces, so E again continues the rows.
  ok(e, {{"op", "extrude"}});
  CHECK(e.grid().occupied({0, 2, 0}));
  CHECK(e.grid().occupied({2, 0, 0}));
  ok(e, {{"op", "extrude"}, {"faces", {{0, 0, 0, "front"}}}});
  CHECK(e.grid().occupied({0, 0, 1}));
  CHECK(e.grid().size() == 6);
  CHECK(failure(e, {{"op", "extrude"}, {"faces", {{0, 0, 0, "top"}}}}).find("occupied") != std::string::npos);
  // In Body mode, extrude grows the selected cubes through every open face.
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "select"}, {"cubes", {{0, 2, 0}}}});
  ok(e, {{"op", "extrude"}});
  CHECK(e.grid().size() == 11);
  CHECK(e.grid().occupied({0, 3, 0}));
  CHECK(e.grid().occupied({-1, 2, 0}));
  CHECK(failure(e, {{"op", "select"}, {"faces", {{0, 0, 0, "top"}}}}).find("inside") != std::string::npos);
  requireSoundModel(e);
}

TEST_CASE("mirror attaches the copy to the selection's own side by default", "[editor]") {
  // The walk that found it: a cube at x = 3 mirrored about the world plane landed detached at x = -4.
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 3}, {"y", 0}, {"z", 0}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "select"}, {"cubes", {{3, 0, 0}}}});
  Json r = run(e, {{"op", "mirror"}, {"axis", "x"}});
  REQUIRE(r["ok"] == true);
  CHECK(r["plane"] == 4);
  CHECK(r["message"] == "Mirrored 1 cube about x = 4");
  CHECK(e.grid().occupied({4, 0, 0}));
  CHECK(e.stats()["shells"] == 1);
  // The near side: the copy lands at x = 2; y and z work alike; the world plane stays available.
  r = run(e, {{"op", "mirror"}, {"axis", "x"}, {"side", "-"}});
  CHECK(r["plane"] == 3);
  CHECK(e.grid().occupied({2, 0, 0}));
  ok(e, {{"op", "mirror"}, {"axis", "y"}});
  CHECK(e.grid().occupied({3, 1, 0}));
  ok(e, {{"op", "mirror"}, {"axis", "z"}, {"plane", -2}});
  CHECK(e.grid().occupied({3, 0, -5}));
  // Selected faces count with their cubes; a cube next to the origin cell no longer collides with it.
  Editor f;
  ok(f, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  ok(f, {{"op", "select"}, {"faces", {{1, 0, 0, "top"}}}});
  ok(f, {{"op", "mirror"}, {"axis", "x"}});
  CHECK(f.grid().occupied({2, 0, 0}));
  CHECK(f.grid().size() == 3);
  CHECK(failure(f, {{"op", "mirror"}, {"axis", "x"}, {"side", "+"}, {"plane", 1}}).find("either") != std::string::npos);
  CHECK(failure(f, {{"op", "mirror"}, {"axis", "x"}, {"side", "up"}}).find("side") != std::string::npos);
  requireSoundModel(e);
  requireSoundModel(f);
}

TEST_CASE("every command says what it did", "[editor]") {
  Editor e;
  auto message = [&](const Json& cmd) {
    Json r = run(e, cmd);
    REQUIRE(r["ok"] == true);
    return r.value("message", std::string());
  };
  CHECK(message({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}}) == "Added a cube at (0, 0, 0)");
  CHECK(message({{"op", "addCube"}, {"x", 0}, {"y", 1}, {"z", 0}, {"nx", 2}, {"ny", 1}, {"nz", 3}}) ==
        "Added 6 cubes (2 x 1 x 3) from (0, 1, 0)");
  CHECK(message({{"op", "select"}, {"faces", {{0, 0, 0, "front"}, {0, 0, 0, "right"}}}}) == "2 selected");
  CHECK(message({{"op", "extrude"}}) == "Extruded 2 faces: 2 cubes added");
  CHECK(message({{"op", "setFaces"}, {"color", {1, 0, 0, 1}}}) == "Changed the colour of 2 faces");
  CHECK(message({{"op", "setFaces"}, {"preset", "sphere"}, {"smooth", true}}) == "Changed the shape, smooth flag of 2 faces");
  CHECK(message({{"op", "setSelectMode"}, {"mode", "body"}}) == "Select mode: Body");
  CHECK(message({{"op", "select"}, {"cubes", {{0, 1, 0}, {1, 1, 0}, {0, 1, 1}}}}) == "3 selected");
  CHECK(message({{"op", "move"}, {"direction", "+y"}, {"distance", 2}}) == "Moved 3 cubes +y by 2");
  CHECK(message({{"op", "undo"}}) == "Undo: Move");
  CHECK(message({{"op", "redo"}}) == "Redo: Move");
  ok(e, {{"op", "select"}, {"cubes", {{0, 3, 0}, {1, 3, 0}, {0, 3, 1}}}});
  CHECK(message({{"op", "delete"}}) == "Deleted 3 cubes");
  CHECK(message({{"op", "setSubdivLevel"}, {"level", 1}}) == "Subdivision level 1");
  CHECK(message({{"op", "selectNone"}}) == "Selection cleared");
  CHECK(message({{"op", "enterPostProcessing"}, {"level", 0}}).rfind("Post-processing at level 0: ", 0) == 0);
  ok(e, {{"op", "setSelectMode"}, {"mode", "face"}});
  CHECK(message({{"op", "selectAll"}}).rfind("Selected all: ", 0) == 0);
  CHECK(message({{"op", "ppMove"}, {"x", 1}}).rfind("Moved ", 0) == 0);
  CHECK(message({{"op", "ppScale"}, {"x", 2}}).rfind("Scaled ", 0) == 0);
  CHECK(message({{"op", "ppColor"}, {"color", {0, 1, 0, 1}}}).rfind("Coloured ", 0) == 0);
  CHECK(message({{"op", "ppSmooth"}, {"smooth", false}}).rfind("Smooth off for ", 0) == 0);
  CHECK(message({{"op", "ppSubdivideSelected"}}).rfind("Subdivided ", 0) == 0);
  CHECK(message({{"op", "ppSubdivide"}}).rfind("Subdivided the mesh: ", 0) == 0);
  CHECK(message({{"op", "new"}}) == "New model");
}

TEST_CASE("delete, move and mirror the selected cubes", "[editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "select"}, {"cubes", {{1, 0, 0}, {2, 0, 0}}}});
  // Moving into an unselected cube is refused; moving into cells the selection frees is fine.
  CHECK(failure(e, {{"op", "move"}, {"direction", "-x"}, {"distance", 1}}).find("occupied") != std::string::npos);
  ok(e, {{"op", "move"}, {"direction", "+x"}, {"distance", 1}});
  CHECK(e.grid().occupied({0, 0, 0}));
  CHECK(!e.grid().occupied({1, 0, 0}));
  CHECK(e.grid().occupied({2, 0, 0}));
  CHECK(e.grid().occupied({3, 0, 0}));
  CHECK(e.selection().cubes.count(CubeGrid::key({3, 0, 0})));
  ok(e, {{"op", "move"}, {"direction", "+y"}, {"distance", 2}});
  CHECK(e.grid().occupied({2, 2, 0}));
  CHECK(e.stats()["shells"] == 2);

  // Mirror about the plane x = 0 copies (2,2,0) and (3,2,0) to (-3,2,0) and (-4,2,0), swapping left and right faces.
  Editor m;
  ok(m, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"color", {1, 0, 0, 1}}});
  ok(m, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(m, {{"op", "select"}, {"cubes", {{0, 0, 0}, {1, 0, 0}}}});
  ok(m, {{"op", "setFaces"}, {"dir", "right"}, {"color", {0, 0, 1, 1}}});
  ok(m, {{"op", "mirror"}, {"axis", "x"}, {"plane", 0}});
  CHECK(m.grid().size() == 4);
  REQUIRE(m.grid().find({-1, 0, 0}));
  REQUIRE(m.grid().find({-2, 0, 0}));
  CHECK(m.grid().find({-1, 0, 0})->faces[Left].color == Rgba{0, 0, 1, 1});
  CHECK(m.grid().find({-1, 0, 0})->faces[Right].color == Rgba{1, 0, 0, 1});
  CHECK(failure(m, {{"op", "mirror"}, {"axis", "x"}, {"plane", 0}}).find("occupied") != std::string::npos);
  CHECK(failure(m, {{"op", "mirror"}, {"axis", "w"}}).find("axis") != std::string::npos);
  requireSoundModel(m);
  CHECK(m.stats()["volume"].get<double>() == Approx(4));

  ok(m, {{"op", "delete"}});
  CHECK(m.grid().size() == 2);
  CHECK(failure(m, {{"op", "delete"}}).find("selected") != std::string::npos);
}

TEST_CASE("set colour, factors, preset and smooth on faces and cubes", "[editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  ok(e, {{"op", "select"}, {"faces", {{0, 0, 0, "top"}}}});
  ok(e, {{"op", "setFaces"}, {"preset", "sphere"}, {"color", {0.2, 0.4, 0.6, 0.5}}});
  const Cube* c = e.grid().find({0, 0, 0});
  CHECK(c->faces[Top].factors == presetFactors(Preset::Sphere));
  CHECK(c->faces[Top].color == Rgba{0.2f, 0.4f, 0.6f, 0.5f});
  CHECK(c->faces[Bottom].factors == presetFactors(Preset::Block));
  ok(e, {{"op", "setFaces"}, {"factors", {{"edge", 0.25}}}, {"smooth", false}});
  CHECK(e.grid().find({0, 0, 0})->faces[Top].factors.edge == 0.25f);
  CHECK(e.grid().find({0, 0, 0})->faces[Top].factors.vertex == presetFactors(Preset::Sphere).vertex);
  CHECK(!e.grid().find({0, 0, 0})->faces[Top].smooth);
  CHECK(failure(e, {{"op", "setFaces"}, {"factors", {{"edge", 1.5}}}}).find("between 0 and 1") != std::string::npos);
  CHECK(failure(e, {{"op", "setFaces"}, {"preset", "torus"}}).find("unknown preset") != std::string::npos);
  ok(e, {{"op", "setNewCube"}, {"preset", "octahedron"}});
  ok(e, {{"op", "addCube"}, {"x", 5}, {"y", 0}, {"z", 0}});
  CHECK(e.grid().find({5, 0, 0})->faces[Front].factors == presetFactors(Preset::Octahedron));
}

TEST_CASE("undo and redo of random edit sequences give back exactly every earlier state", "[editor][random]") {
  std::mt19937 rng(GENERATE(7u, 8u, 9u));
  Editor e;
  std::vector<CubeGrid> states{e.grid()};
  std::uniform_int_distribution<int> coord(-3, 3), op(0, 7);
  const char* dirs[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const char* presets[] = {"block", "sphere", "octahedron"};
  int committed = 0;
  for (int step = 0; step < 300 && committed < 120; ++step) {
    Json cmd;
    switch (op(rng)) {
      case 0:
      case 1: cmd = {{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}}; break;
      case 2: cmd = {{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}, {"nx", 2}, {"ny", 1}, {"nz", 2}}; break;
      default: {
        if (e.grid().empty()) continue;
        const Cube& pick = e.grid().cubes()[rng() % e.grid().size()];
        e.run({{"op", "setSelectMode"}, {"mode", "body"}});
        e.run({{"op", "select"}, {"cubes", {{pick.cell.x, pick.cell.y, pick.cell.z}}}});
        int k = op(rng);
        if (k < 2) cmd = {{"op", "delete"}};
        else if (k < 4) cmd = {{"op", "move"}, {"direction", dirs[rng() % 6]}, {"distance", 1 + int(rng() % 2)}};
        else if (k < 5) cmd = {{"op", "mirror"}, {"axis", std::string(1, "xyz"[rng() % 3])}, {"plane", coord(rng)}};
        else if (k < 6) cmd = {{"op", "extrude"}, {"faces", {{pick.cell.x, pick.cell.y, pick.cell.z, dirs[rng() % 6]}}}};
        else cmd = {{"op", "setFaces"}, {"preset", presets[rng() % 3]}, {"color", {double(rng() % 5) / 4, 0.5, 0.5, 1}}};
      }
    }
    uint64_t before = e.history().cursor();
    Json r = e.run(cmd);
    if (r["ok"] == true && e.history().cursor() != before) {
      states.push_back(e.grid());
      ++committed;
    } else if (r["ok"] == false) {
      REQUIRE(e.grid().sameModel(states.back()));
    }
    requireSoundModel(e);
  }
  REQUIRE(committed > 30);
  for (size_t i = states.size() - 1; i-- > 0;) {
    REQUIRE(e.undo());
    REQUIRE(e.grid().sameModel(states[i]));
  }
  REQUIRE(!e.undo());
  for (size_t i = 1; i < states.size(); ++i) {
    REQUIRE(e.redo());
    REQUIRE(e.grid().sameModel(states[i]));
    requireSoundModel(e);
  }
  // The shell after undo/redo equals a shell built from scratch.
  CHECK(analyze(e.baseMesh()).faces == analyze(shellMesh(e.grid())).faces);
}

// Opens move their cubes between the editor and the history instead of copying them: every
// state must still come back whole, whichever way the history is walked (back, forth, and back
// again after new edits cut the redo branch), with cube edits and phase changes in between.
TEST_CASE("undo and redo across opens, edits and post-processing give back every state", "[editor][random]") {
  std::mt19937 rng(GENERATE(3u, 4u, 5u));
  Editor e;
  std::uniform_int_distribution<int> coord(-3, 3);
  auto randomGrid = [&](int n) {
    CubeGrid g;
    for (int i = 0; i < n; ++i) {
      Cube c;
      c.cell = {coord(rng), coord(rng), coord(rng)};
      for (FaceAttr& f : c.faces) f.color = {float(rng() % 4) / 3.0f, 0.5f, 0.5f, 1.0f};
      g.put(c);
    }
    return g;
  };
  struct State {
    CubeGrid grid;
    Phase phase;
    PolyMesh post;
  };
  const auto now = [&] { return State{e.grid(), e.phase(), e.phase() == Phase::PostProcessing ? e.postMesh() : PolyMesh()}; };
  // Post-processing edits change the mesh in place and share it with the history's snapshots:
  // every state must come back exactly.
  const auto same = [&](const State& s) {
    REQUIRE(e.phase() == s.phase);
    REQUIRE(e.grid().sameModel(s.grid));
    if (s.phase != Phase::PostProcessing) return;
    const PolyMesh& m = e.postMesh();
    REQUIRE(m.corners == s.post.corners);
    REQUIRE(m.positions == s.post.positions);
    for (size_t f = 0; f < m.faceCount(); ++f) {
      REQUIRE(m.faces[f].color == s.post.faces[f].color);
      REQUIRE(m.faces[f].smooth == s.post.faces[f].smooth);
    }
  };
  std::vector<State> states{now()};  // states[i]: the model at history cursor i
  size_t cursor = 0, opens = 0, undos = 0, redos = 0, postEdits = 0;
  for (int step = 0; step < 600; ++step) {
    const size_t before = e.history().cursor();
    const bool post = e.phase() == Phase::PostProcessing;
    switch (rng() % 15) {
      case 0: e.replaceWithCubes(randomGrid(1 + int(rng() % 30)), "open"); ++opens; break;
      case 1: e.run({{"op", "new"}}); break;
      case 2: e.run({{"op", "enterPostProcessing"}}); break;
      case 3: e.replaceWithMesh(shellMesh(randomGrid(5)), "import"); break;
      case 4:
      case 5: e.run({{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}}); break;
      case 6:
        if (!e.grid().empty() && e.phase() == Phase::Modelling) {
          const Cube& pick = e.grid().cubes()[rng() % e.grid().size()];
          e.run({{"op", "select"}, {"cubes", {{pick.cell.x, pick.cell.y, pick.cell.z}}}});
          e.run({{"op", "delete"}});
        }
        break;
      case 7:
      case 8:
      case 9:
        if (e.undo()) {
          same(states[--cursor]);
          ++undos;
        }
        continue;
      case 12:  // move or scale a few vertices
        if (post && e.postMesh().vertexCount() > 0) {
          Json verts = Json::array();
          for (int i = 0; i < 3; ++i) verts.push_back(rng() % e.postMesh().vertexCount());
          e.run({{"op", "setSelectMode"}, {"mode", "vertex"}});
          e.run({{"op", "select"}, {"vertices", verts}});
          if (rng() % 2) e.run({{"op", "ppMove"}, {"x", 0.25 * double(rng() % 5)}, {"y", -0.5}});
          else e.run({{"op", "ppScale"}, {"x", 1.5}, {"z", 0.5}});
          postEdits += e.history().cursor() != before;
        }
        break;
      case 13:  // colour or smooth a few faces
        if (post && e.postMesh().faceCount() > 0) {
          Json faces = Json::array();
          for (int i = 0; i < 3; ++i) faces.push_back(rng() % e.postMesh().faceCount());
          e.run({{"op", "setSelectMode"}, {"mode", "face"}});
          e.run({{"op", "select"}, {"faces", faces}});
          if (rng() % 2) e.run({{"op", "ppColor"}, {"color", {float(rng() % 4) / 3.0f, 0.25, 1.0}}});
          else e.run({{"op", "ppSmooth"}, {"smooth", rng() % 2 == 0}});
          postEdits += e.history().cursor() != before;
        }
        break;
      case 14:  // a topology change between them
        if (post && e.postMesh().faceCount() < 3000) e.run({{"op", "ppSubdivide"}});
        break;
      default:
        if (e.redo()) {
          same(states[++cursor]);
          ++redos;
        }
        continue;
    }
    if (e.history().cursor() == before) continue;  // refused: nothing changed
    REQUIRE(e.history().cursor() == cursor + 1);
    states.resize(cursor + 1);
    states.push_back(now());
    ++cursor;
  }
  CHECK(opens > 20);
  CHECK(postEdits > 20);
  CHECK(undos > 20);
  CHECK(redos > 10);
  while (e.undo()) same(states[--cursor]);
  CHECK(cursor == 0);
  while (e.redo()) same(states[++cursor]);
  CHECK(cursor == states.size() - 1);
  if (e.phase() == Phase::Modelling) CHECK(analyze(e.baseMesh()).faces == analyze(shellMesh(e.grid())).faces);
}

TEST_CASE("post-processing: enter, move, scale, colour, subdivide, undo back to cubes", "[editor][post]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"preset", "sphere"}});
  CHECK(failure(e, {{"op", "ppMove"}, {"x", 1}}).find("post-processing only") != std::string::npos);
  ok(e, {{"op", "setSubdivLevel"}, {"level", 1}});
  ok(e, {{"op", "enterPostProcessing"}});
  CHECK(e.phase() == Phase::PostProcessing);
  CHECK(e.postMesh().faceCount() == 40);
  CHECK(failure(e, {{"op", "addCube"}, {"x", 5}, {"y", 0}, {"z", 0}}).find("not available in post-processing") != std::string::npos);
  CHECK(failure(e, {{"op", "ppMove"}, {"x", 1}}).find("selected") != std::string::npos);

  ok(e, {{"op", "setSelectMode"}, {"mode", "vertex"}});
  ok(e, {{"op", "select"}, {"vertices", {0, 1}}});
  glm::dvec3 p0 = e.postMesh().positions[0], p1 = e.postMesh().positions[1];
  ok(e, {{"op", "ppMove"}, {"mode", "relative"}, {"x", 0.5}});
  CHECK(e.postMesh().positions[0].x == Approx(p0.x + 0.5));
  ok(e, {{"op", "ppMove"}, {"mode", "absolute"}, {"y", 3}});
  CHECK(e.postMesh().positions[0].y == Approx(3));
  CHECK(e.postMesh().positions[1].y == Approx(3));
  ok(e, {{"op", "ppMove"}, {"mode", "centre"}, {"z", 10}});
  CHECK((e.postMesh().positions[0].z + e.postMesh().positions[1].z) / 2 == Approx(10));
  double gap = e.postMesh().positions[0].z - e.postMesh().positions[1].z;
  ok(e, {{"op", "ppScale"}, {"z", 2}});
  CHECK(e.postMesh().positions[0].z - e.postMesh().positions[1].z == Approx(2 * gap));
  CHECK((e.postMesh().positions[0].z + e.postMesh().positions[1].z) / 2 == Approx(10));
  (void)p1;

  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  CHECK(e.postMesh().positions[0] == p0);

  ok(e, {{"op", "setSelectMode"}, {"mode", "face"}});
  ok(e, {{"op", "select"}, {"faces", {3}}});
  ok(e, {{"op", "ppColor"}, {"color", {1, 0, 0, 1}}});
  CHECK(e.postMesh().faces[3].color == Rgba{1, 0, 0, 1});
  ok(e, {{"op", "ppSubdivideSelected"}});
  CHECK(e.postMesh().faceCount() == 43);
  requireSoundModel(e);
  ok(e, {{"op", "ppSubdivide"}});
  requireSoundModel(e);
  CHECK(e.stats()["faces"].get<int>() > 160);

  // Undo all the way gives back the cube model.
  while (e.phase() == Phase::PostProcessing) REQUIRE(e.undo());
  CHECK(e.grid().size() == 2);
  CHECK(e.stats()["closed"] == true);
}

TEST_CASE("post-processing edits that keep the topology store what they changed, and say so to views", "[editor][post]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 8}, {"ny", 8}, {"nz", 8}});
  ok(e, {{"op", "setSubdivLevel"}, {"level", 2}});
  ok(e, {{"op", "enterPostProcessing"}});
  const PolyMesh start = e.postMesh();
  const PolyMesh* object = &e.postMesh();
  const uint64_t entered = e.revision();
  CHECK(e.postEditsSince(entered).vertices.empty());
  CHECK_FALSE(e.postEditsSince(entered).everything);
  CHECK(e.postEditsSince(entered - 1).everything);  // entering was a whole change

  ok(e, {{"op", "setSelectMode"}, {"mode", "vertex"}});
  ok(e, {{"op", "select"}, {"vertices", {7, 3}}});
  ok(e, {{"op", "ppMove"}, {"y", 0.5}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "face"}});
  ok(e, {{"op", "select"}, {"faces", {9, 2}}});
  ok(e, {{"op", "ppColor"}, {"color", {1, 0, 0}}});
  CHECK(&e.postMesh() == object);  // changed in place, not copied
  // Undo stores the change alone: a few hundred bytes where the mesh takes hundreds of kilobytes.
  CHECK(e.history().undoEntry()->isMeshChange());
  CHECK(e.history().undoEntry()->bytes < 1000);
  CHECK(start.faceCount() * sizeof(FaceData) > 250000);

  Editor::MeshEdits both = e.postEditsSince(entered);
  CHECK_FALSE(both.everything);
  CHECK(both.vertices == std::vector<uint32_t>{3, 7});
  CHECK(both.faces == std::vector<uint32_t>{2, 9});
  Editor::MeshEdits last = e.postEditsSince(e.revision() - 1);
  CHECK(last.vertices.empty());
  CHECK(last.faces == std::vector<uint32_t>{2, 9});
  CHECK(e.postEditsSince(e.revision()).faces.empty());

  REQUIRE(e.undo());
  REQUIRE(e.undo());
  CHECK(e.postMesh().positions == start.positions);
  CHECK(e.postMesh().faces[9].color == start.faces[9].color);
  Editor::MeshEdits undone = e.postEditsSince(entered);  // four changes back and forth
  CHECK(undone.vertices == std::vector<uint32_t>{3, 7});
  CHECK(undone.faces == std::vector<uint32_t>{2, 9});

  // A topology change is a whole change; so is anything older than the journal keeps.
  ok(e, {{"op", "ppSubdivide"}});
  CHECK(e.postEditsSince(entered).everything);
  const uint64_t subdivided = e.revision();
  ok(e, {{"op", "setSelectMode"}, {"mode", "vertex"}});
  ok(e, {{"op", "select"}, {"vertices", {1}}});
  for (int i = 0; i < 100; ++i) ok(e, {{"op", "ppMove"}, {"x", 0.01}});
  CHECK(e.postEditsSince(subdivided).everything);
  CHECK(e.postEditsSince(e.revision() - 10).vertices == std::vector<uint32_t>{1});
}

TEST_CASE("post-processing selection: edges must exist, indices in range", "[editor][post]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 0}});
  const PolyMesh& m = e.postMesh();
  uint32_t a = m.faceCorners(0)[0], b = m.faceCorners(0)[1];
  ok(e, {{"op", "setSelectMode"}, {"mode", "edge"}});
  ok(e, {{"op", "select"}, {"edges", {{a, b}}}});
  CHECK(e.selectedPostVertices().size() == 2);
  CHECK(failure(e, {{"op", "select"}, {"faces", {99}}}).find("out of range") != std::string::npos);
  CHECK(failure(e, {{"op", "setSelectMode"}, {"mode", "body"}}).find("not available") != std::string::npos);
  ok(e, {{"op", "selectAll"}});
  CHECK(e.selection().edges.size() == 12);
}

TEST_CASE("the history keeps to its memory bound and always keeps the last edit", "[editor]") {
  Editor e;
  e.history().setLimit(4096);
  for (int i = 0; i < 200; ++i) ok(e, {{"op", "addCube"}, {"x", i}, {"y", 0}, {"z", 0}});
  CHECK(e.history().bytes() <= 4096 + e.history().undoEntry()->bytes);
  CHECK(e.history().size() < 200);
  REQUIRE(e.undo());
  CHECK(e.grid().size() == 199);
}

TEST_CASE("a batch past a sixteenth of the model (shell and surface built anew) shows what a fresh editor shows", "[editor]") {
  // A diagonal staircase (edge contacts everywhere), then a 10 x 6 x 10 batch against it:
  // 600 changed cells against about 700 cubes, so the editor rebuilds instead of updating.
  Editor e;
  ok(e, {{"op", "setSubdivLevel"}, {"level", 1}});
  for (int i = 0; i < 100; ++i) ok(e, {{"op", "addCube"}, {"x", i % 10}, {"y", i / 10}, {"z", (i % 10) + (i / 10)}});
  const Json before = e.stats();
  ok(e, {{"op", "addCube"}, {"x", 10}, {"y", 0}, {"z", 5}, {"nx", 10}, {"ny", 6}, {"nz", 10}});
  REQUIRE(e.stats()["shells"].get<int>() < before["shells"].get<int>() + 1);  // it joined the staircase
  Editor fresh;
  fresh.replaceWithCubes(e.grid(), "copy");
  ok(fresh, {{"op", "setSubdivLevel"}, {"level", 1}});
  const Json after = e.stats(), expected = fresh.stats();
  for (const char* key : {"faces", "vertices", "edges", "shells", "closed", "manifold", "oriented"}) CHECK(after[key] == expected[key]);
  CHECK(after["volume"].get<double>() == Approx(expected["volume"].get<double>()).epsilon(1e-12));
  REQUIRE(e.undo());
  const Json undone = e.stats();
  for (const char* key : {"faces", "vertices", "edges", "shells", "cubes"}) CHECK(undone[key] == before[key]);
  CHECK(undone["volume"].get<double>() == Approx(before["volume"].get<double>()).epsilon(1e-12));
  // A small edit after the rebuild goes the local way again and still agrees.
  ok(e, {{"op", "addCube"}, {"x", 30}, {"y", 0}, {"z", 0}});
  fresh.replaceWithCubes(e.grid(), "copy");
  ok(fresh, {{"op", "setSubdivLevel"}, {"level", 1}});
  CHECK(e.stats()["faces"] == fresh.stats()["faces"]);
  CHECK(e.stats()["volume"].get<double>() == Approx(fresh.stats()["volume"].get<double>()).epsilon(1e-12));
}

namespace {
CubeGrid halfBlock(int side, unsigned seed) {  // half the cells of a block: edge and corner contacts
  std::mt19937 rng(seed);
  CubeGrid g;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        if (rng() % 2) g.put(cubeWith({x, y, z}, rng() % 2 ? Preset::Sphere : Preset::Block));
  return g;
}
Json freshStats(const CubeGrid& grid, int level) {
  Editor fresh;
  fresh.replaceWithCubes(grid, "copy");
  fresh.run({{"op", "setSubdivLevel"}, {"level", level}});
  return fresh.stats();
}
void requireSameStats(const Json& a, const Json& b) {
  for (const char* key : {"cubes", "faces", "vertices", "edges", "shells", "closed", "manifold", "oriented", "subdivLevel"})
    REQUIRE(a[key] == b[key]);
  // Slots differ after local edits (new faces take free slots), so sums may differ in the last bit.
  REQUIRE(a["volume"].get<double>() == Approx(b["volume"].get<double>()).epsilon(1e-12));
}
}  // namespace

TEST_CASE("a big model's shell is built over steps too, before its surface", "[editor][live]") {
  Editor e;
  ok(e, {{"op", "setSubdivLevel"}, {"level", 1}});
  const LiveSurface* shown = &e.surface();
  const CubeGrid big = halfBlock(24, 5);  // about 6,900 cubes: the shell takes two steps
  e.replaceWithCubes(big, "open");
  CHECK(e.shellBuilding());
  CHECK(e.surfaceBuilding());
  CHECK_FALSE(e.surfaceReady());

  SECTION("stepped to the end: shell, then surface, the progress rising throughout") {
    int shellSteps = 0, steps = 0;
    double progress = 0;
    while (!e.stepSurface(0.0)) {
      ++steps;
      if (e.shellBuilding()) ++shellSteps;
      REQUIRE(e.surfaceBuildProgress() >= progress);
      REQUIRE(e.surfaceBuildProgress() < 1.0);
      progress = e.surfaceBuildProgress();
      REQUIRE(shown->aliveFaceCount() == 0);  // the view's surface (of the empty start) is untouched
    }
    CHECK(shellSteps == 1);
    CHECK(steps > shellSteps + 3);
    CHECK(e.surfaceBuildProgress() == 1.0);
    requireSameStats(e.stats(), freshStats(big, 1));
  }
  SECTION("asking for the shell finishes it") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    REQUIRE(e.shellBuilding());
    CHECK(e.shell().faceCount() > 0);
    CHECK_FALSE(e.shellBuilding());
    CHECK_FALSE(e.surfaceReady());  // the surface is still to come, in steps
    while (!e.stepSurface(0.0)) {
    }
    requireSameStats(e.stats(), freshStats(big, 1));
  }
  SECTION("a cube edit on the way finishes shell and surface, then edits locally") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    ok(e, {{"op", "addCube"}, {"x", 30}, {"y", 0}, {"z", 0}});
    CHECK_FALSE(e.surfaceBuilding());
    requireSameStats(e.stats(), freshStats(e.grid(), 1));
  }
  SECTION("undoing the open on the way starts the build of the old model") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    REQUIRE(e.undo());
    while (!e.stepSurface(0.0)) {
    }
    CHECK(e.stats()["cubes"] == 0);
    CHECK(e.stats()["faces"] == 0);
  }
}

TEST_CASE("a level change built over several steps: the last surface stays whole until the new one is", "[editor][live]") {
  Editor e;
  e.replaceWithCubes(halfBlock(9, 3), "half block");
  const LiveSurface* shown = &e.surface();  // what a view holds
  const size_t level0Faces = shown->aliveFaceCount();
  ok(e, {{"op", "setSubdivLevel"}, {"level", 2}});
  CHECK_FALSE(e.surfaceReady());

  SECTION("stepped to the end") {
    int steps = 0;
    double progress = 0;
    while (!e.stepSurface(0.0)) {
      ++steps;
      REQUIRE(e.surfaceBuilding());
      REQUIRE(e.surfaceBuildProgress() >= progress);
      progress = e.surfaceBuildProgress();
      REQUIRE(e.shownLevel() == 0);
      REQUIRE(shown->level() == 0);
      REQUIRE(shown->aliveFaceCount() == level0Faces);
    }
    CHECK(steps > 5);
    CHECK(e.surfaceReady());
    CHECK_FALSE(e.surfaceBuilding());
    CHECK(&e.surface() == shown);
    CHECK(e.shownLevel() == 2);
    requireSameStats(e.stats(), freshStats(e.grid(), 2));
  }
  SECTION("a cube edit on the way finishes the build, then edits it locally") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    REQUIRE_FALSE(e.stepSurface(0.0));
    ok(e, {{"op", "addCube"}, {"x", 9}, {"y", 0}, {"z", 0}});
    CHECK_FALSE(e.surfaceBuilding());
    CHECK(e.surfaceReady());
    requireSameStats(e.stats(), freshStats(e.grid(), 2));
    REQUIRE(e.undo());
    requireSameStats(e.stats(), freshStats(e.grid(), 2));
  }
  SECTION("going back to the shown level (cancel) drops the build at once") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    ok(e, {{"op", "setSubdivLevel"}, {"level", e.shownLevel()}});
    CHECK_FALSE(e.surfaceBuilding());  // dropped by the command itself: its memory is free
    CHECK(e.surfaceReady());
    CHECK(e.stepSurface(0.0));
    CHECK_FALSE(e.surfaceBuilding());
    CHECK(e.surface().aliveFaceCount() == level0Faces);
  }
  SECTION("a new model on the way starts the build anew") {
    REQUIRE_FALSE(e.stepSurface(0.0));
    const CubeGrid other = halfBlock(7, 4);
    e.replaceWithCubes(other, "other");
    while (!e.stepSurface(0.0)) {
    }
    requireSameStats(e.stats(), freshStats(other, e.subdivLevel()));
  }
}

TEST_CASE("Back to modelling: the cubes post-processing began from, its edits kept for Redo", "[editor][post]") {
  Editor e;
  CHECK(failure(e, {{"op", "backToModelling"}}).find("not in post-processing") != std::string::npos);
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 0}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "vertex"}});
  ok(e, {{"op", "selectAll"}});
  ok(e, {{"op", "ppMove"}, {"mode", "relative"}, {"x", 2}});
  ok(e, {{"op", "ppScale"}, {"y", 3}});
  const Json moved = e.stats();
  REQUIRE(e.stepsBackToModelling() == std::optional<size_t>(3));

  Json back = run(e, {{"op", "backToModelling"}});
  REQUIRE(back["ok"] == true);
  CHECK(back["steps"] == 3);
  CHECK(back["message"].get<std::string>().find("Redo returns to its 2 edits") != std::string::npos);
  CHECK(e.phase() == Phase::Modelling);
  CHECK(e.grid().size() == 3);
  CHECK(e.stats()["bbox"]["min"] == Json::array({0.0, 0.0, 0.0}));
  requireSoundModel(e);
  // Redo returns to post-processing, then to each of its edits.
  ok(e, {{"op", "redo"}});
  CHECK(e.phase() == Phase::PostProcessing);
  ok(e, {{"op", "redo"}});
  ok(e, {{"op", "redo"}});
  CHECK(e.stats()["bbox"] == moved["bbox"]);
  CHECK(!e.canRedo());
}

TEST_CASE("Back to modelling changes nothing where no cubes came before", "[editor][post]") {
  Editor e;
  e.history().setLimit(1);  // the step that entered post-processing leaves the history at once
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 0}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "vertex"}});
  ok(e, {{"op", "selectAll"}});
  ok(e, {{"op", "ppMove"}, {"mode", "relative"}, {"x", 2}});
  const Json before = e.stats();
  REQUIRE(!e.stepsBackToModelling());
  CHECK(failure(e, {{"op", "backToModelling"}}).find("no cubes to go back to") != std::string::npos);
  CHECK(e.phase() == Phase::PostProcessing);
  CHECK(e.stats() == before);
}

TEST_CASE("What would pass the face limit is refused before it starts, saying the size and the limit", "[editor][memory]") {
  Editor e;
  e.setFaceLimits(2000, 2000);
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});  // a 3 x 1 x 1 bar: 14 faces
  const Json before = e.stats();
  // Level 3: 14 x 64 = 896 faces fit; level 4: 14 x 256 = 3584 do not.
  ok(e, {{"op", "setSubdivLevel"}, {"level", 3}});
  std::string error = failure(e, {{"op", "setSubdivLevel"}, {"level", 4}});
  CHECK(error == "Level 4 would give 3584 faces; the limit here is 2000 faces");
  CHECK(e.subdivLevel() == 3);
  // A batch whose box could show more than the limit at the level shown.
  error = failure(e, {{"op", "addCube"}, {"x", 0}, {"y", 5}, {"z", 0}, {"nx", 2}, {"ny", 2}, {"nz", 2}});
  CHECK(error.find("Adding 8 cubes at level 3 would give") == 0);
  CHECK(e.grid().size() == 3);
  ok(e, {{"op", "setSubdivLevel"}, {"level", 0}});
  error = failure(e, {{"op", "enterPostProcessing"}, {"level", 4}});
  CHECK(error == "Post-processing at level 4 would give 3584 faces; the limit here is 2000 faces");
  CHECK(e.phase() == Phase::Modelling);
  // In post-processing: Apply subdivision gives four faces a quad (its corners), each level.
  ok(e, {{"op", "enterPostProcessing"}, {"level", 1}});  // 56 quads
  ok(e, {{"op", "ppSubdivide"}, {"level", 2}});          // 56 x 16 = 896
  const Json mesh = e.stats();
  error = failure(e, {{"op", "ppSubdivide"}});            // 896 x 4 = 3584
  CHECK(error == "Subdividing would give 3584 faces; the limit here is 2000 faces");
  CHECK(e.stats() == mesh);
  ok(e, {{"op", "setSelectMode"}, {"mode", "face"}});
  ok(e, {{"op", "selectAll"}});
  error = failure(e, {{"op", "ppSubdivideSelected"}});
  CHECK(error == "Subdividing the selected faces would give 3584 faces; the limit here is 2000 faces");
  CHECK(e.stats() == mesh);
  // A refusal changes nothing: the next edit works, and undo goes back past it as before.
  ok(e, {{"op", "ppColor"}, {"color", {1, 0, 0, 1}}});
  ok(e, {{"op", "undo"}});
  CHECK(e.stats() == mesh);
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  CHECK(e.phase() == Phase::Modelling);
  CHECK(e.stats()["faces"] == before["faces"]);
  // The live surface and the mesh have limits of their own (a face of the mesh costs seven
  // times the heap); millions are said as such.
  e.setFaceLimits(100, 1'000'000);
  ok(e, {{"op", "setSubdivLevel"}, {"level", 2}});  // 224 faces of surface: over the mesh's limit, within the surface's
  CHECK(failure(e, {{"op", "enterPostProcessing"}, {"level", 2}}) == "Post-processing at level 2 would give 224 faces; the limit here is 100 faces");
  ok(e, {{"op", "setSubdivLevel"}, {"level", 0}});
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 2}, {"nx", 1000}, {"ny", 1}, {"nz", 1}});  // 4002 more faces
  error = failure(e, {{"op", "setSubdivLevel"}, {"level", 4}});
  CHECK(error == "Level 4 would give 1.03 million faces; the limit here is 1 million faces");
  // A heap of 2 GB: about 2.2 million faces of mesh, 15 million of live surface.
  e.setFaceLimitsForHeap(2.0 * (1u << 30));
  CHECK(e.meshFaceLimit() / 100'000 == 21);
  CHECK(e.surfaceFaceLimit() / 1'000'000 == 15);
}

TEST_CASE("Under memory pressure the history gives way first: its oldest undo steps go, and the message says so", "[editor][memory]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}, {"ny", 4}, {"nz", 4}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 1}});  // 384 faces
  ok(e, {{"op", "setSelectMode"}, {"mode", "face"}});
  ok(e, {{"op", "selectAll"}});
  for (int i = 0; i < 4; ++i) ok(e, {{"op", "ppColor"}, {"color", {0.1 * i, 0.5, 0.5, 1}}});
  const size_t steps = e.history().size();
  const size_t historyBytes = e.history().bytes();
  REQUIRE(steps == 6);
  // A budget that holds the subdivided mesh (1536 faces) beside the one shown, and about half of
  // the history.
  const size_t budget = size_t((1536 + 384) * Editor::kMeshBytesPerFace) + historyBytes / 2;
  e.setMemoryBudget(budget);
  const Json r = run(e, {{"op", "ppSubdivide"}});
  REQUIRE(r["ok"] == true);
  CHECK(r["droppedUndoSteps"].get<size_t>() >= 1);
  CHECK(r["message"].get<std::string>().find("oldest undo step") != std::string::npos);
  CHECK(e.history().size() < steps + 1);
  CHECK(e.history().bytes() <= budget + e.history().at(e.history().size() - 1).bytes);
  // What is left still undoes: the subdivision first.
  ok(e, {{"op", "undo"}});
  CHECK(e.postMesh().faceCount() == 384);
  // A refusal drops nothing.
  e.setFaceLimits(1000, kMaxEditorFaces);
  const size_t left = e.history().size();
  failure(e, {{"op", "ppSubdivide"}});
  CHECK(e.history().size() == left);
}

TEST_CASE("post-processing's Apply subdivision of a cube model's mesh gives what the live surface shows", "[editor][post]") {
  // Sphere faces are textbook Catmull-Clark in both phases: entering post-processing at level 0 and
  // applying two levels gives the surface the modelling phase shows at level 2, vertex for vertex.
  Editor shown, post;
  for (Editor* e : {&shown, &post}) {
    ok(*e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}, {"ny", 2}, {"nz", 2}, {"preset", "sphere"}});
    ok(*e, {{"op", "addCube"}, {"x", 1}, {"y", 2}, {"z", 0}, {"preset", "sphere"}});
  }
  ok(shown, {{"op", "setSubdivLevel"}, {"level", 2}});
  ok(post, {{"op", "enterPostProcessing"}, {"level", 0}});
  ok(post, {{"op", "ppSubdivide"}, {"level", 2}});
  const PolyMesh& a = shown.displayMesh();
  const PolyMesh& b = post.postMesh();
  REQUIRE(a.faceCount() == b.faceCount());
  REQUIRE(a.vertexCount() == b.vertexCount());
  // The live surface's finest level is in floats: the same points within a float's rounding.
  // (Sorted by a key on a 1/1000 grid: distinct points here lie at least 1/16 apart.)
  auto sorted = [](const PolyMesh& m) {
    std::vector<std::pair<std::array<long long, 3>, glm::dvec3>> p;
    for (const glm::dvec3& v : m.positions) p.push_back({{std::llround(v.x * 1e3), std::llround(v.y * 1e3), std::llround(v.z * 1e3)}, v});
    std::sort(p.begin(), p.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    return p;
  };
  const auto pa = sorted(a), pb = sorted(b);
  size_t differ = 0;
  for (size_t i = 0; i < pa.size(); ++i) differ += glm::length(pa[i].second - pb[i].second) > 1e-5;
  CHECK(differ == 0);
}

TEST_CASE("The model shown counts when the history gives way", "[editor][memory]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}, {"ny", 4}, {"nz", 4}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 2}});  // 1536 faces
  ok(e, {{"op", "ppSubdivide"}});                        // 6144 faces; the 1536-face mesh stays in the history
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "redo"}});
  const size_t steps = e.history().size();
  CHECK(e.modelBytes() == Approx(6144 * Editor::kMeshBytesPerFace));
  // Room for a result of 100 faces and the whole history, but not for them and the model together.
  e.setMemoryBudget(size_t(100 * Editor::kMeshBytesPerFace) + e.history().bytes() + 1000);
  CHECK(e.makeRoom(100 * Editor::kMeshBytesPerFace) >= 1);
  CHECK(e.history().size() < steps);
  e.setMemoryBudget(0);  // no budget: nothing is dropped
  const size_t left = e.history().size();
  CHECK(e.makeRoom(1e12) == 0);
  CHECK(e.history().size() == left);
}

TEST_CASE("A result that would not fit beside the model shown is refused, whatever the history", "[editor][memory]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}, {"ny", 4}, {"nz", 4}});
  ok(e, {{"op", "enterPostProcessing"}, {"level", 1}});  // 384 faces
  e.setMemoryBudget(size_t(1000 * Editor::kMeshBytesPerFace));  // 1536 + 384 faces do not fit
  const std::string why = failure(e, {{"op", "ppSubdivide"}});
  CHECK(why.find("Subdividing would need about") == 0);
  CHECK(why.find("beside the model shown") != std::string::npos);
  CHECK(e.postMesh().faceCount() == 384);
}

TEST_CASE("A small batch on a big model needs room for what it adds only", "[editor][memory]") {
  Editor e;
  ok(e, {{"op", "setSubdivLevel"}, {"level", 2}});
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 30}, {"ny", 1}, {"nz", 30}});
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 5}, {"z", 0}});
  e.surface();
  const size_t steps = e.history().size();
  // Room for the model and a little more, not for a second model beside it.
  e.setMemoryBudget(size_t(1.2 * e.modelBytes()) + e.history().bytes());
  const Json r = run(e, {{"op", "addCube"}, {"x", 0}, {"y", 1}, {"z", 0}, {"nx", 2}});
  REQUIRE(r["ok"] == true);
  CHECK(r.value("droppedUndoSteps", size_t(0)) == 0);
  CHECK(e.history().size() == steps + 1);
  // A level change builds a whole surface beside the model: refused, nothing dropped.
  CHECK(failure(e, {{"op", "setSubdivLevel"}, {"level", 3}}).find("beside the model shown") != std::string::npos);
  CHECK(e.history().size() == steps + 1);
}
