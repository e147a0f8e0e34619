// Painting: the paint, fill and pickColor commands, strokes as one undo step, the palette's colours.
#include <catch2/catch.hpp>

#include "core/edit/commands.h"
#include "core/edit/editor.h"
#include "core/edit/paint.h"
#include "core_test_util.h"

using namespace bl;
using namespace bl::test;

namespace {

const Json kRed = {1, 0, 0, 1}, kBlue = {0, 0, 1, 1}, kGreen = {0, 1, 0, 1};
const Rgba kRedRgba{1, 0, 0, 1}, kBlueRgba{0, 0, 1, 1}, kGrey{0.72f, 0.74f, 0.78f, 1.0f};

Json run(Editor& e, const Json& cmd) {
  Json r = e.run(cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  return r;
}
Json ok(Editor& e, const Json& cmd) {
  Json r = run(e, cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == true);
  return r;
}

Rgba colorOf(const Editor& e, const glm::ivec3& cell, int dir) { return e.grid().find(cell)->faces[dir].color; }

// A failing command leaves the model, its history and the current colour as they were.
void failsChangingNothing(Editor& e, const Json& cmd, const std::string& errorPart) {
  const CubeGrid before = e.grid();
  const uint64_t revision = e.revision();
  const size_t entries = e.history().size();
  const Rgba current = e.newCubeAttr().color;
  const Json r = run(e, cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == false);
  CHECK(r["error"].get<std::string>().find(errorPart) != std::string::npos);
  CHECK(e.grid().sameModel(before));
  CHECK(e.revision() == revision);
  CHECK(e.history().size() == entries);
  CHECK(e.newCubeAttr().color == current);
}

// The exposed faces of the model whose colour is `c`.
size_t facesOfColor(const Editor& e, const Rgba& c) {
  size_t n = 0;
  for (const Cube& cube : e.grid().cubes())
    for (int d = 0; d < kDirCount; ++d)
      if (!e.grid().occupied(cube.cell + dirNormal(d)) && cube.faces[d].color == c) ++n;
  return n;
}

}  // namespace

TEST_CASE("paint colours exactly the faces given; one undo restores the model exactly", "[editor][paint]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});
  const CubeGrid before = e.grid();
  const Json r = ok(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}, {1, 0, 0, "top"}, {2, 0, 0, "+x"}}}, {"color", kRed}});
  CHECK(r["painted"] == 3);
  CHECK(r["message"] == "Painted 3 faces #FF0000");
  CHECK(colorOf(e, {0, 0, 0}, Top) == kRedRgba);
  CHECK(colorOf(e, {1, 0, 0}, Top) == kRedRgba);
  CHECK(colorOf(e, {2, 0, 0}, Right) == kRedRgba);
  CHECK(facesOfColor(e, kRedRgba) == 3);  // nothing else
  CHECK(colorOf(e, {2, 0, 0}, Top) == kGrey);
  CHECK(e.undoLabel() == "Paint 3 faces");
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().sameModel(before));
  ok(e, {{"op", "redo"}});
  CHECK(facesOfColor(e, kRedRgba) == 3);

  SECTION("without a colour it paints with the current (next cube's) colour") {
    ok(e, {{"op", "setNewCube"}, {"color", kBlue}});
    ok(e, {{"op", "paint"}, {"faces", {{1, 0, 0, "front"}}}});
    CHECK(colorOf(e, {1, 0, 0}, Front) == kBlueRgba);
  }
  SECTION("faces that have the colour already change nothing and leave no undo step") {
    const size_t entries = e.history().size();
    const Json same = ok(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", kRed}});
    CHECK(same["painted"] == 0);
    CHECK(e.history().size() == entries);
  }
}

TEST_CASE("a stroke painted over several commands is one undo step", "[editor][paint]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}});
  const CubeGrid before = e.grid();
  const size_t entries = e.history().size();
  ok(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", kRed}});
  ok(e, {{"op", "paint"}, {"faces", {{1, 0, 0, "top"}, {1, 0, 0, "front"}}}, {"color", kRed}, {"continue", true}});
  // (1, 0, 0) again, in a later command: the step keeps the cube as it was before the stroke.
  const Json last = ok(e, {{"op", "paint"}, {"faces", {{2, 0, 0, "top"}, {1, 0, 0, "back"}}}, {"color", kRed}, {"continue", true}});
  CHECK(last["stroke"] == 5);
  CHECK(e.history().size() == entries + 1);
  CHECK(e.undoLabel() == "Paint 5 faces");
  CHECK(facesOfColor(e, kRedRgba) == 5);
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().sameModel(before));
  ok(e, {{"op", "redo"}});
  CHECK(facesOfColor(e, kRedRgba) == 5);

  SECTION("a paint without continue starts a new stroke") {
    ok(e, {{"op", "paint"}, {"faces", {{3, 0, 0, "top"}}}, {"color", kBlue}});
    CHECK(e.history().size() == entries + 2);
    CHECK(e.undoLabel() == "Paint 1 face");
  }
  SECTION("another edit in between ends the stroke: continue then starts a new one") {
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 1}, {"z", 0}});
    ok(e, {{"op", "paint"}, {"faces", {{3, 0, 0, "top"}}}, {"color", kBlue}, {"continue", true}});
    CHECK(e.history().size() == entries + 3);
    CHECK(e.undoLabel() == "Paint 1 face");
    ok(e, {{"op", "undo"}});
    CHECK(e.grid().occupied({0, 1, 0}));  // the cube stays: only the new stroke was undone
  }
  SECTION("after an undo, continue does not add to the undone stroke") {
    ok(e, {{"op", "undo"}});
    ok(e, {{"op", "paint"}, {"faces", {{3, 0, 0, "top"}}}, {"color", kBlue}, {"continue", true}});
    CHECK(e.undoLabel() == "Paint 1 face");
    ok(e, {{"op", "undo"}});
    CHECK(e.grid().sameModel(before));
  }
  SECTION("a first command that changed nothing does not join the previous stroke") {
    ok(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", kRed}});  // already red
    ok(e, {{"op", "paint"}, {"faces", {{3, 0, 0, "top"}}}, {"color", kRed}, {"continue", true}});
    CHECK(e.history().size() == entries + 2);
    CHECK(e.undoLabel() == "Paint 1 face");
  }
}

TEST_CASE("paint: bad arguments change nothing and say why", "[editor][paint]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  failsChangingNothing(e, {{"op", "paint"}, {"color", kRed}}, "faces must be a list");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", Json::array()}, {"color", kRed}}, "give the faces");
  // One bad face among good ones: none is painted.
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}, {5, 0, 0, "top"}}}, {"color", kRed}}, "no cube at (5, 0, 0)");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}, {0, 0, 0, "right"}}}, {"color", kRed}},
                       "right face of (0, 0, 0) is inside the model");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "sideways"}}}, {"color", kRed}}, "unknown face direction");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0}}}, {"color", kRed}}, "a face is [x, y, z, dir]");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", {1.5, 0, 0, 1}}}, "color.r must be between 0 and 1");
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", "red"}}, "color must be");
  ok(e, {{"op", "enterPostProcessing"}, {"level", 0}});
  failsChangingNothing(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", kRed}}, "not available in post-processing");
}

TEST_CASE("fill colours the connected faces of the tapped face's colour and stops at other colours", "[editor][paint]") {
  Editor e;
  SECTION("across the edges between cubes and round convex and concave edges") {
    // An L of three cubes: 14 exposed faces, all one colour, joined across flat, convex and
    // concave edges.
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 1}, {"z", 0}});
    const CubeGrid before = e.grid();
    const size_t entries = e.history().size();
    const Json r = ok(e, {{"op", "fill"}, {"face", {1, 0, 0, "top"}}, {"color", kBlue}});
    CHECK(r["filled"] == 14);
    CHECK(facesOfColor(e, kBlueRgba) == 14);
    CHECK(e.history().size() == entries + 1);
    CHECK(e.undoLabel() == "Fill 14 faces");
    ok(e, {{"op", "undo"}});
    CHECK(e.grid().sameModel(before));
  }
  SECTION("a band of another colour stops it") {
    // A row of three cubes whose middle one is red all round: the two ends are apart.
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});
    ok(e, {{"op", "paint"}, {"faces", {{1, 0, 0, "top"}, {1, 0, 0, "bottom"}, {1, 0, 0, "front"}, {1, 0, 0, "back"}}}, {"color", kRed}});
    const Json r = ok(e, {{"op", "fill"}, {"face", {0, 0, 0, "top"}}, {"color", kBlue}});
    CHECK(r["filled"] == 5);
    for (int d : {Bottom, Front, Back, Left, Top}) CHECK(colorOf(e, {0, 0, 0}, d) == kBlueRgba);
    CHECK(facesOfColor(e, kRedRgba) == 4);
    CHECK(facesOfColor(e, kGrey) == 5);  // the far end
    // Filling the red band reaches only the band.
    CHECK(ok(e, {{"op", "fill"}, {"face", {1, 0, 0, "front"}}, {"color", kGreen}})["filled"] == 4);
  }
  SECTION("cubes that touch only along an edge are apart on the shell") {
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
    ok(e, {{"op", "addCube"}, {"x", 1}, {"y", 1}, {"z", 0}});
    CHECK(ok(e, {{"op", "fill"}, {"face", {0, 0, 0, "top"}}, {"color", kBlue}})["filled"] == 6);
    CHECK(colorOf(e, {1, 1, 0}, Left) == kGrey);
  }
  SECTION("the tapped face's colour already: nothing changes") {
    ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
    const size_t entries = e.history().size();
    const Json r = ok(e, {{"op", "fill"}, {"face", {0, 0, 0, "top"}}, {"color", {kGrey.r, kGrey.g, kGrey.b, kGrey.a}}});
    CHECK(r["filled"] == 0);
    CHECK(e.history().size() == entries);
  }
}

TEST_CASE("fill: bad arguments change nothing and say why", "[editor][paint]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  failsChangingNothing(e, {{"op", "fill"}, {"color", kRed}}, "give the face");
  failsChangingNothing(e, {{"op", "fill"}, {"face", {3, 0, 0, "top"}}, {"color", kRed}}, "no cube at (3, 0, 0)");
  failsChangingNothing(e, {{"op", "fill"}, {"face", {1, 0, 0, "left"}}, {"color", kRed}}, "inside the model");
  failsChangingNothing(e, {{"op", "fill"}, {"face", {0, 0, 0, "top"}}, {"color", {0, 0, -0.1, 1}}}, "color.b must be between 0 and 1");
  failsChangingNothing(e, {{"op", "fill"}, {"face", {0, 0, 0, "top"}}, {"color", {0, 0, 0, 2}}}, "color.a must be between 0 and 1");
}

TEST_CASE("the eyedropper takes a face's colour as the current one; recent colours follow", "[editor][paint]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  ok(e, {{"op", "paint"}, {"faces", {{1, 0, 0, "top"}}}, {"color", kRed}});
  ok(e, {{"op", "fill"}, {"face", {0, 0, 0, "front"}}, {"color", kBlue}});
  REQUIRE(e.recentColors().size() == 2);
  CHECK(e.recentColors()[0] == kBlueRgba);  // the newest first
  CHECK(e.recentColors()[1] == kRedRgba);
  const uint64_t revision = e.revision();
  const size_t entries = e.history().size();
  const Json r = ok(e, {{"op", "pickColor"}, {"face", {1, 0, 0, "top"}}});
  CHECK(r["message"] == "Colour #FF0000 from the top face of (1, 0, 0)");
  CHECK(e.newCubeAttr().color == kRedRgba);
  CHECK(e.revision() == revision);  // the model is untouched, and there is nothing to undo
  CHECK(e.history().size() == entries);
  REQUIRE(e.recentColors().size() == 2);  // each colour once
  CHECK(e.recentColors()[0] == kRedRgba);
  failsChangingNothing(e, {{"op", "pickColor"}, {"face", {4, 0, 0, "top"}}}, "no cube at (4, 0, 0)");
  failsChangingNothing(e, {{"op", "pickColor"}}, "give the face");
  // At most kRecentColors.
  for (int i = 0; i < 20; ++i) ok(e, {{"op", "paint"}, {"faces", {{0, 0, 0, "top"}}}, {"color", {i / 20.0, 0.5, 0.5, 1}}});
  CHECK(e.recentColors().size() == Editor::kRecentColors);
  CHECK(e.recentColors()[0] == Rgba{19 / 20.0f, 0.5f, 0.5f, 1.0f});
}

TEST_CASE("the model's colours: each once, in an order of the colours alone", "[editor][paint]") {
  const Rgba red{0.8f, 0.1f, 0.1f, 1}, green{0.1f, 0.8f, 0.2f, 1}, black{0, 0, 0, 1}, white{1, 1, 1, 1}, blue{0.1f, 0.2f, 0.9f, 1};
  CubeGrid a, b;
  const std::vector<std::pair<glm::ivec3, Rgba>> cubes = {
      {{0, 0, 0}, red}, {{1, 0, 0}, white}, {{2, 0, 0}, blue}, {{3, 0, 0}, black}, {{4, 0, 0}, green}, {{5, 0, 0}, red}};
  for (const auto& [cell, color] : cubes) a.put(cubeWith(cell, Preset::Block, color));
  for (auto it = cubes.rbegin(); it != cubes.rend(); ++it) b.put(cubeWith(it->first, Preset::Block, it->second));
  // A colour a hair away from red (the same 8-bit colour) is the same swatch.
  Cube almostRed = cubeWith({6, 0, 0}, Preset::Block, Rgba{0.8f + 1e-4f, 0.1f, 0.1f, 1});
  a.put(almostRed);
  b.put(almostRed);
  const std::vector<Rgba> colors = colorsInUse(a, 64);
  CHECK(colors == colorsInUse(b, 64));
  REQUIRE(colors.size() == 5);
  CHECK(colors[0] == black);  // greys by lightness first
  CHECK(colors[1] == white);
  CHECK(colors[2] == red);  // then by hue
  CHECK(colors[3] == green);
  CHECK(colors[4] == blue);
  CHECK(colorsInUse(a, 2).size() == 2);
}
