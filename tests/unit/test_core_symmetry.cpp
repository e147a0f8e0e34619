#include <catch2/catch.hpp>

#include <random>

#include "core/edit/commands.h"
#include "core/edit/editor.h"
#include "core/edit/symmetry.h"
#include "core_test_util.h"
#include "editor_test_util.h"

using namespace bl;
using namespace bl::test;

namespace {

void requireSoundModel(const Editor& e) {
  Json s = e.stats();
  REQUIRE(s["closed"] == true);
  REQUIRE(s["manifold"] == true);
  REQUIRE(s["oriented"] == true);
}
Json addAt(int x, int y, int z) { return {{"op", "addCube"}, {"x", x}, {"y", y}, {"z", z}}; }
const Rgba kRed{1, 0, 0, 1}, kBlue{0, 0, 1, 1};

// Every cube's image under every combination of the symmetry's reflections is in the model,
// with its faces on the reflected sides.
void requireSymmetric(const Editor& e) {
  const Symmetry& s = e.symmetry();
  int enabled = 0;
  for (int axis = 0; axis < 3; ++axis)
    if (s.twicePlane[axis]) enabled |= 1 << axis;
  for (const Cube& cube : e.grid().cubes())
    for (int axes = 1; axes < 8; ++axes) {
      if ((axes & enabled) != axes) continue;
      const Cube image = mirrorCube(cube, axes, s);
      const Cube* there = e.grid().find(image.cell);
      INFO("cube " << cube.cell.x << " " << cube.cell.y << " " << cube.cell.z << ", reflections " << axes);
      REQUIRE(there != nullptr);
      REQUIRE(*there == image);
    }
}

}  // namespace

TEST_CASE("mirror cells and faces: planes between cells and through their centres", "[symmetry]") {
  Symmetry s;
  s.twicePlane[0] = 0;  // x = 0: between cells -1 and 0
  s.twicePlane[2] = 1;  // z = 0.5: through the centres of cells z = 0
  CHECK(mirrorCell({0, 3, 0}, 1, s) == glm::ivec3(-1, 3, 0));
  CHECK(mirrorCell({2, 3, 0}, 1, s) == glm::ivec3(-3, 3, 0));
  CHECK(mirrorCell({2, 3, 0}, 4, s) == glm::ivec3(2, 3, 0));
  CHECK(mirrorCell({2, 3, 2}, 5, s) == glm::ivec3(-3, 3, -2));
  CHECK(mirrorDir(Right, 1) == Left);
  CHECK(mirrorDir(Left, 1) == Right);
  CHECK(mirrorDir(Top, 1) == Top);
  CHECK(mirrorDir(Front, 4) == Back);
  CHECK(mirrorDir(Front, 5) == Back);
  CHECK(mirrorDir(Right, 5) == Left);
  CHECK(symmetryText(s) == "x = 0, z = 0.5");
  s.twicePlane[0] = -1;
  s.twicePlane[2] = -3;
  CHECK(symmetryText(s) == "x = -0.5, z = -1.5");
  CHECK(symmetryText(Symmetry{}) == "off");

  // Each face attribute goes to the reflected side of the mirrored cell.
  Cube cube = cubeWith({2, 0, 0}, Preset::Block);
  cube.faces[Right].color = kRed;
  cube.faces[Front].color = kBlue;
  const Cube image = mirrorCube(cube, 1, s);
  CHECK(image.cell == glm::ivec3(-4, 0, 0));  // about x = -0.5: the centre 2.5 goes to -3.5
  CHECK(image.faces[Left].color == kRed);
  CHECK(image.faces[Right].color == cube.faces[Left].color);
  CHECK(image.faces[Front].color == kBlue);
}

TEST_CASE("a mirrored add makes two cubes with mirrored faces; one undo removes both", "[symmetry]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  Json r = ok(e, addAt(2, 0, 0));
  CHECK(r["mirrored"] == 1);
  CHECK(r["message"].get<std::string>().find("1 mirrored cube") != std::string::npos);
  CHECK(e.grid().size() == 2);
  CHECK(e.grid().occupied({-3, 0, 0}));
  requireSoundModel(e);
  // A face change on the +x side is made on the mirror's -x side.
  ok(e, {{"op", "setFaces"}, {"faces", {{2, 0, 0, "right"}}}, {"color", {1, 0, 0}}});
  CHECK(e.grid().find({2, 0, 0})->faces[Right].color == kRed);
  CHECK(e.grid().find({-3, 0, 0})->faces[Left].color == kRed);
  CHECK(e.grid().find({-3, 0, 0})->faces[Right].color != kRed);
  requireSymmetric(e);

  CHECK(e.undoLabel() == "Set faces (mirrored)");
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().find({-3, 0, 0})->faces[Left].color != kRed);
  CHECK(e.grid().find({2, 0, 0})->faces[Right].color != kRed);
  CHECK(e.undoLabel() == "Add cube (mirrored)");
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().empty());
  CHECK(!e.canUndo());
  ok(e, {{"op", "redo"}});
  CHECK(e.grid().size() == 2);
  CHECK(e.grid().occupied({-3, 0, 0}));
  requireSoundModel(e);
}

TEST_CASE("a cube on a centre plane is not doubled, and its sides take each other's changes", "[symmetry]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", 0.5}});
  Json r = ok(e, addAt(0, 0, 0));
  CHECK(!r.contains("mirrored"));
  CHECK(e.grid().size() == 1);
  ok(e, addAt(1, 0, 0));
  CHECK(e.grid().size() == 3);
  CHECK(e.grid().occupied({-1, 0, 0}));
  ok(e, {{"op", "setFaces"}, {"faces", {{0, 0, 0, "front"}}}, {"color", {1, 0, 0}}});
  CHECK(e.grid().find({0, 0, 0})->faces[Front].color == kRed);
  // Its +x face is its own -x face's mirror: both take the colour, in the one cell changed.
  r = ok(e, {{"op", "setFaces"}, {"faces", {{0, 0, 0, "right"}}}, {"color", {0, 1, 0}}});
  CHECK(r["cubes"] == 1);
  CHECK(!r.contains("mirrored"));
  CHECK(e.grid().find({0, 0, 0})->faces[Right].color == Rgba{0, 1, 0, 1});
  CHECK(e.grid().find({0, 0, 0})->faces[Left].color == Rgba{0, 1, 0, 1});
  ok(e, {{"op", "setFaces"}, {"faces", {{1, 0, 0, "right"}}}, {"color", {0, 0, 1}}});
  CHECK(e.grid().find({-1, 0, 0})->faces[Left].color == kBlue);
  requireSymmetric(e);
  // Deleting the middle cube deletes it once.
  r = ok(e, {{"op", "delete"}, {"cubes", {{0, 0, 0}}}});
  CHECK(r["deleted"] == 1);
  CHECK(!r.contains("mirrored"));
  CHECK(e.grid().size() == 2);

  // The original wins face by face: a cube on the plane whose +x and -x faces are both set.
  ok(e, {{"op", "setSymmetry"}});
  ok(e, addAt(0, 0, 0));
  ok(e, {{"op", "setSymmetry"}, {"x", 0.5}});
  ok(e, {{"op", "setFaces"}, {"faces", {{0, 0, 0, "top"}}}, {"color", {1, 0, 0}}});
  // Top mirrors to itself in x: set once, and nothing else changed.
  const Cube& c = *e.grid().find({0, 0, 0});
  CHECK(c.faces[Top].color == kRed);
  CHECK(c.faces[Left].color != kRed);
  CHECK(c.faces[Right].color != kRed);
}

TEST_CASE("extrude and delete are mirrored; the selection stays on the original side", "[symmetry]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  ok(e, addAt(1, 0, 0));
  REQUIRE(e.grid().occupied({-2, 0, 0}));
  ok(e, {{"op", "select"}, {"faces", {{1, 0, 0, "top"}, {1, 0, 0, "right"}}}});
  Json r = ok(e, {{"op", "extrude"}});
  CHECK(r["added"] == 2);
  CHECK(r["mirrored"] == 2);
  for (glm::ivec3 cell : {glm::ivec3(1, 1, 0), glm::ivec3(2, 0, 0), glm::ivec3(-2, 1, 0), glm::ivec3(-3, 0, 0)})
    CHECK(e.grid().occupied(cell));
  CHECK(e.grid().size() == 6);
  CHECK(e.selection().faces.size() == 2);
  for (uint64_t f : e.selection().faces) CHECK(faceSelCell(f).x > 0);
  requireSymmetric(e);
  requireSoundModel(e);
  // An extrude whose mirrored cell is taken keeps the cube there.
  ok(e, {{"op", "setSymmetry"}});
  ok(e, addAt(-2, 0, 1));
  ok(e, {{"op", "setNewCube"}, {"color", {0, 0, 1}}});
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  r = ok(e, {{"op", "extrude"}, {"faces", {{1, 0, 0, "front"}}}});
  CHECK(!r.contains("mirrored"));
  CHECK(e.grid().find({-2, 0, 1})->faces[Top].color != kBlue);
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "setSymmetry"}});
  ok(e, {{"op", "delete"}, {"cubes", {{-2, 0, 1}}}});
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  requireSymmetric(e);

  r = ok(e, {{"op", "delete"}, {"cubes", {{2, 0, 0}, {1, 1, 0}}}});
  CHECK(r["deleted"] == 2);
  CHECK(r["mirrored"] == 2);
  CHECK(e.grid().size() == 2);
  CHECK(!e.grid().occupied({-3, 0, 0}));
  CHECK(!e.grid().occupied({-2, 1, 0}));
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().size() == 6);
  requireSymmetric(e);
}

TEST_CASE("two axes at once make four copies; off adds one cube as before", "[symmetry]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", 0}, {"z", 0}});
  Json r = ok(e, addAt(1, 0, 2));
  CHECK(r["mirrored"] == 3);
  for (glm::ivec3 cell : {glm::ivec3(1, 0, 2), glm::ivec3(-2, 0, 2), glm::ivec3(1, 0, -3), glm::ivec3(-2, 0, -3)})
    CHECK(e.grid().occupied(cell));
  requireSymmetric(e);
  // On one of the planes (z = 0.5 through cells z = 0) the copies pair up.
  ok(e, {{"op", "setSymmetry"}, {"x", 0}, {"z", 0.5}});
  r = ok(e, addAt(3, 0, 0));
  CHECK(r["mirrored"] == 1);
  CHECK(e.grid().occupied({-4, 0, 0}));

  r = ok(e, {{"op", "setSymmetry"}});
  CHECK(r["symmetry"] == Json::object());
  CHECK(!e.symmetry().on());
  const size_t before = e.grid().size();
  r = ok(e, addAt(5, 0, 5));
  CHECK(!r.contains("mirrored"));
  CHECK(e.grid().size() == before + 1);
  CHECK(e.undoLabel() == "Add cube");
}

TEST_CASE("move and mirror commands are not mirrored", "[symmetry]") {
  Editor e;
  ok(e, addAt(2, 0, 0));
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  ok(e, {{"op", "move"}, {"cubes", {{2, 0, 0}}}, {"direction", "+y"}});
  CHECK(e.grid().size() == 1);
  CHECK(e.grid().occupied({2, 1, 0}));
  ok(e, {{"op", "mirror"}, {"cubes", {{2, 1, 0}}}, {"axis", "z"}, {"plane", 0}});
  CHECK(e.grid().size() == 2);
  CHECK(e.grid().occupied({2, 1, -1}));
}

TEST_CASE("setSymmetry: the centre of the selection or model, and bad arguments change nothing", "[symmetry]") {
  Editor e;
  CHECK(failure(e, {{"op", "setSymmetry"}, {"x", "centre"}}).find("no cubes") != std::string::npos);
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}, {"nz", 3}});
  Json r = ok(e, {{"op", "setSymmetry"}, {"x", "centre"}, {"z", "center"}});
  CHECK(r["symmetry"]["x"] == 2.0);
  CHECK(r["symmetry"]["z"] == 1.5);
  CHECK(r["message"] == "Symmetry on: x = 2, z = 1.5");
  ok(e, {{"op", "select"}, {"cubes", {{3, 0, 0}}}});
  r = ok(e, {{"op", "setSymmetry"}, {"x", "centre"}});
  CHECK(r["symmetry"]["x"] == 3.5);
  CHECK(!r["symmetry"].contains("z"));

  const Symmetry kept = e.symmetry();
  const uint64_t revision = e.revision();
  const size_t undoSteps = e.history().size();
  CHECK(failure(e, {{"op", "setSymmetry"}, {"x", 0.25}}).find("half number") != std::string::npos);
  CHECK(failure(e, {{"op", "setSymmetry"}, {"y", "left"}}).find("must be a number") != std::string::npos);
  CHECK(failure(e, {{"op", "setSymmetry"}, {"z", true}}).find("must be a number") != std::string::npos);
  CHECK(failure(e, {{"op", "setSymmetry"}, {"x", 1e9}}).find("outside") != std::string::npos);
  CHECK(failure(e, {{"op", "setSymmetry"}, {"x", 0}, {"z", {1}}}).find("must be a number") != std::string::npos);
  CHECK(failure(e, {{"op", "setSymmetry"}, {"axis", "x"}, {"plane", 0}}).find("e.g.") != std::string::npos);
  CHECK(e.symmetry() == kept);
  CHECK(e.revision() == revision);
  CHECK(e.history().size() == undoSteps);
  CHECK(!findCommand("setSymmetry")->undoable);
}

TEST_CASE("a mirror image outside the grid fails the whole edit", "[symmetry]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", -CubeGrid::kCoordLimit}});
  CHECK(failure(e, addAt(CubeGrid::kCoordLimit - 1, 0, 0)).find("outside the grid") != std::string::npos);
  CHECK(e.grid().empty());
  CHECK(!e.canUndo());
}

TEST_CASE("random mirrored edits keep the shell sound and the model symmetric", "[symmetry]") {
  const std::vector<std::pair<double, double>> planes = {{0, 0}, {0.5, 0}, {1.5, -0.5}, {0.5, 0.5}};
  for (auto [px, pz] : planes) {
    Editor e;
    ok(e, {{"op", "setSymmetry"}, {"x", px}, {"z", pz}});
    std::mt19937 rng(unsigned(17 + px * 10 + pz * 100));
    std::uniform_int_distribution<int> coord(-3, 3), height(0, 3), op(0, 9), colour(0, 3);
    const Rgba colours[4] = {kRed, kBlue, {0, 1, 0, 1}, {1, 1, 0, 1}};
    size_t steps = 0;
    for (int i = 0; i < 160; ++i) {
      const int kind = op(rng);
      Json r;
      auto randomExposedFace = [&](glm::ivec3& cell, int& dir) {
        const auto& cubes = e.grid().cubes();
        for (int tries = 0; tries < 20 && !cubes.empty(); ++tries) {
          cell = cubes[size_t(rng() % cubes.size())].cell;
          dir = int(rng() % kDirCount);
          if (!e.grid().occupied(cell + dirNormal(dir))) return true;
        }
        return false;
      };
      glm::ivec3 cell;
      int dir = 0;
      if (kind < 4 || e.grid().empty()) {
        r = run(e, addAt(coord(rng), height(rng), coord(rng)));
      } else if (kind < 6) {
        if (!randomExposedFace(cell, dir)) continue;
        r = run(e, {{"op", "extrude"}, {"faces", {{cell.x, cell.y, cell.z, dirName(dir)}}}});
      } else if (kind < 8) {
        if (!randomExposedFace(cell, dir)) continue;
        const Rgba c = colours[colour(rng)];
        r = run(e, {{"op", "setFaces"}, {"faces", {{cell.x, cell.y, cell.z, dirName(dir)}}}, {"color", {c.r, c.g, c.b}}});
      } else {
        cell = e.grid().cubes()[size_t(rng() % e.grid().size())].cell;
        r = run(e, {{"op", "delete"}, {"cubes", {{cell.x, cell.y, cell.z}}}});
      }
      if (r["ok"] == true) ++steps;
      requireSymmetric(e);
      if (i % 8 == 0) requireSoundModel(e);
    }
    requireSoundModel(e);
    CHECK(steps > 80);
    // Undoing every step undoes every mirror image too.
    const CubeGrid end = e.grid();
    while (e.canUndo()) REQUIRE(e.undo());
    CHECK(e.grid().empty());
    while (e.canRedo()) REQUIRE(e.redo());
    CHECK(e.grid().sameModel(end));
    requireSoundModel(e);
  }
}

TEST_CASE("paint strokes and fills are mirrored, a stroke with its mirror images one undo step", "[symmetry][paint]") {
  Editor e;
  ok(e, {{"op", "setSymmetry"}, {"x", 0}});
  ok(e, {{"op", "addCube"}, {"x", 1}, {"y", 0}, {"z", 0}, {"nx", 2}});  // cells 1, 2 and their images -2, -3
  REQUIRE(e.grid().size() == 4);
  const Rgba before = e.grid().find({-2, 0, 0})->faces[Top].color;
  const uint64_t historyBefore = e.history().size();
  ok(e, {{"op", "paint"}, {"faces", {{1, 0, 0, "top"}}}, {"color", {1, 0, 0, 1}}});
  Json second = ok(e, {{"op", "paint"}, {"faces", {{2, 0, 0, "+x"}}}, {"color", {1, 0, 0, 1}}, {"continue", true}});
  CHECK(second["mirrored"].get<int>() >= 1);
  CHECK(e.history().size() == historyBefore + 1);  // the stroke and its images: one step
  CHECK(e.grid().find({-2, 0, 0})->faces[Top].color == kRed);  // top stays top
  CHECK(e.grid().find({-3, 0, 0})->faces[Left].color == kRed);  // +x becomes -x
  requireSymmetric(e);
  requireSoundModel(e);
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().find({-2, 0, 0})->faces[Top].color == before);
  CHECK(e.grid().find({-3, 0, 0})->faces[Left].color == before);

  // A fill on one side fills the mirrored region too.
  ok(e, {{"op", "fill"}, {"face", {1, 0, 0, "top"}}, {"color", {0, 0, 1, 1}}});
  for (int x : {-3, -2, 1, 2}) CHECK(e.grid().find({x, 0, 0})->faces[Top].color == kBlue);
  requireSymmetric(e);
}
