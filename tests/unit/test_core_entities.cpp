// Entity cubes (thesis 6.2.3): one box of whole units drawn and subdivided as one big cube, its
// sides split into rectangles where other cubes touch it, and Merge / Split / Scale of Cube.
#include <catch2/catch.hpp>

#include <random>

#include "core/edit/commands.h"
#include "core/edit/editor.h"
#include "core/edit/entities.h"
#include "core/subdiv/live_surface.h"
#include "core_test_util.h"
#include "editor_test_util.h"

using namespace bl;
using namespace bl::test;

namespace {


// A w x h x d box of cubes at `lo`, merged into one entity.
CubeGrid entityBox(const glm::ivec3& lo, const glm::ivec3& n, Preset preset, uint32_t id = 1) {
  CubeGrid g;
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        Cube c = cubeWith(lo + glm::ivec3(x, y, z), preset);
        c.entity = id;
        g.put(c);
      }
  return g;
}

void requireSound(const PolyMesh& m, size_t cells) {
  const MeshStats s = analyze(m);
  REQUIRE(s.closed);
  REQUIRE(s.manifold);
  REQUIRE(s.oriented);
  REQUIRE(s.volume == Approx(double(cells)).margin(1e-9));
}

// The shell the editor keeps (updated locally) against one built from scratch.
void requireShellLikeRebuild(const Editor& e) {
  PolyMesh kept, fresh;
  std::vector<Shell::FaceSource> ks, fs;
  e.shell().buildMesh(e.grid(), kept, ks);
  Shell rebuilt;
  rebuilt.rebuild(e.grid());
  rebuilt.buildMesh(e.grid(), fresh, fs);
  REQUIRE(kept.faceCount() == fresh.faceCount());
  REQUIRE(kept.vertexCount() == fresh.vertexCount());
  REQUIRE(sortedPositions(kept.positions) == sortedPositions(fresh.positions));
  requireSound(kept, e.grid().size());
}

}  // namespace

TEST_CASE("a lone entity cube is one box of 6 quads and 8 vertices", "[entity][shell]") {
  const CubeGrid g = entityBox({0, 0, 0}, {3, 2, 4}, Preset::Block);
  const PolyMesh m = shellMeshOf(g);
  const MeshStats s = analyze(m);
  CHECK(s.faces == 6);
  CHECK(s.vertices == 8);
  CHECK(s.edges == 12);
  requireSound(m, 24);
}

TEST_CASE("a 2 x 2 x 2 sphere entity cube subdivides as the unit cube scaled by two", "[entity][subdiv]") {
  const CubeGrid big = entityBox({0, 0, 0}, {2, 2, 2}, Preset::Sphere);
  const CubeGrid unit = gridOf({{0, 0, 0}}, Preset::Sphere);
  // The eight unit cubes of the same box keep their creases: a different surface.
  const CubeGrid eight = gridOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}}, Preset::Sphere);
  // Also with a face factor below 1, whose face points are pulled toward the cube's centre (4.13):
  // the entity's own centre, not that of one of its cells.
  auto withFactors = [](CubeGrid g, const FaceFactors& f) {
    CubeGrid out;
    for (Cube c : g.cubes()) {
      for (FaceAttr& a : c.faces) a.factors = f;
      out.put(c);
    }
    return out;
  };
  const FaceFactors pulled{0.4f, 0.7f, 0.2f};
  for (int level = 1; level <= 3; ++level)
    for (bool pull : {false, true}) {
    INFO("level " << level << (pull ? ", face factor 0.4" : ", sphere"));
    const PolyMesh a = subdivide(shellMeshOf(pull ? withFactors(big, pulled) : big), level),
                   b = subdivide(shellMeshOf(pull ? withFactors(unit, pulled) : unit), level);
    REQUIRE(a.faceCount() == b.faceCount());
    REQUIRE(a.faceStart == b.faceStart);
    REQUIRE(a.corners == b.corners);  // same topology, same numbering
    double worst = 0;
    for (size_t v = 0; v < a.positions.size(); ++v) worst = std::max(worst, glm::length(a.positions[v] - 2.0 * b.positions[v]));
    CHECK(worst < 1e-9);
    CHECK(subdivide(shellMeshOf(eight), level).faceCount() > a.faceCount());
  }
  // And the live surface (what the editor shows) agrees.
  Shell shell;
  shell.rebuild(big);
  LiveSurface live;
  live.build(shell, big, 2);
  PolyMesh shown;
  live.toPolyMesh(shown);
  const PolyMesh reference = subdivide(shellMeshOf(big), 2);
  REQUIRE(sortedPositions(shown.positions).size() == sortedPositions(reference.positions).size());
  const auto p = sortedPositions(shown.positions), q = sortedPositions(reference.positions);
  for (size_t i = 0; i < p.size(); ++i) REQUIRE(glm::length(p[i] - q[i]) < 1e-6);  // its finest level is in floats
}

TEST_CASE("cubes touching an entity cube split its sides into rectangles that conform", "[entity][shell]") {
  CubeGrid g = entityBox({0, 0, 0}, {4, 3, 4}, Preset::Block);
  SECTION("a cube on top") {
    g.put(cubeWith({1, 3, 2}, Preset::Block));
    const PolyMesh m = shellMeshOf(g);
    requireSound(m, 49);
    // The top is cut at x = 1, 2 and z = 2, 3: 3 x 3 blocks, the middle one covered.
    size_t top = 0;
    for (size_t f = 0; f < m.faceCount(); ++f)
      if (m.normal(f).y > 0.9 && m.centroid(f).y < 3.5) ++top;
    CHECK(top == 8);
  }
  SECTION("cubes touching only along an edge or at a corner") {
    g.put(cubeWith({4, 3, 1}, Preset::Block));   // along the top-right edge
    g.put(cubeWith({-1, -1, -1}, Preset::Block));  // at a corner
    g.put(cubeWith({2, -1, 4}, Preset::Block));  // along the bottom-front edge
    const PolyMesh m = shellMeshOf(g);
    requireSound(m, 51);
    CHECK(analyze(m).shells == 4);
  }
  SECTION("a hole and a notch") {
    g.remove({1, 1, 1});  // inside: a hidden inner shell
    g.remove({3, 2, 3});  // a corner notch
    const PolyMesh m = shellMeshOf(g);
    requireSound(m, 46);
    CHECK(analyze(m).shells == 2);
  }
  SECTION("another entity cube beside it") {
    CubeGrid other = entityBox({4, 1, 1}, {2, 2, 2}, Preset::Block, 2);
    for (const Cube& c : other.cubes()) g.put(c);
    requireSound(shellMeshOf(g), 56);
  }
}

TEST_CASE("a mostly deleted entity's box is cut around its cells only, and stays sound", "[entity][shell]") {
  // Two corners left of a 40^3 entity, a cube beside one and one inside the empty box: the box is
  // hollow, so the cuts come from around the two cells (not from its 64,000 cells of volume).
  CubeGrid g;
  for (const glm::ivec3& cell : {glm::ivec3(0), glm::ivec3(39, 39, 39)}) {
    Cube c = cubeWith(cell, Preset::Sphere);
    c.entity = 5;
    g.put(c);
  }
  g.put(cubeWith({1, 0, 0}, Preset::Block));
  g.put(cubeWith({20, 20, 20}, Preset::Block));
  Shell shell;
  shell.rebuild(g);
  PolyMesh m;
  std::vector<Shell::FaceSource> sources;
  shell.buildMesh(g, m, sources);
  requireSound(m, 4);
  CHECK(analyze(m).faces == 5 + 6 + 5 + 6);
  // The same through the editor, updated locally as cells come and go near it.
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 6}, {"ny", 6}, {"nz", 6}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "selectAll"}});
  ok(e, {{"op", "mergeCubes"}});
  Json inside = Json::array();
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x)
        if (glm::ivec3(x, y, z) != glm::ivec3(0) && glm::ivec3(x, y, z) != glm::ivec3(5)) inside.push_back({x, y, z});
  ok(e, {{"op", "delete"}, {"cubes", inside}});
  CHECK(e.grid().size() == 2);
  requireShellLikeRebuild(e);
  ok(e, {{"op", "addCube"}, {"x", 1}, {"y", 1}, {"z", 0}});
  requireShellLikeRebuild(e);
  ok(e, {{"op", "addCube"}, {"x", 3}, {"y", 3}, {"z", 3}});
  requireShellLikeRebuild(e);
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().size() == 216);
  CHECK(e.shell().faceCount() == 6);
}

TEST_CASE("a stepped rebuild takes the entity cubes one at a time, and gives the slots of a rebuild in one go", "[entity][shell]") {
  CubeGrid g;
  for (uint32_t id = 1; id <= 3; ++id) {
    const CubeGrid one = entityBox({int(id) * 5, 0, 0}, {3, 2, 2}, Preset::Sphere, id);
    for (const Cube& c : one.cubes()) g.put(c);
  }
  g.put(cubeWith({-1, 0, 0}, Preset::Block));
  Shell whole, stepped;
  whole.rebuild(g);
  stepped.beginRebuild(g);
  int steps = 0;
  while (!stepped.continueRebuild(g, 0.0)) ++steps;
  CHECK(steps == 2);  // the cubes and the first entity, then one entity a call
  REQUIRE(stepped.faceSlotCount() == whole.faceSlotCount());
  for (uint32_t s = 0; s < whole.faceSlotCount(); ++s) {
    REQUIRE(stepped.faceVerts(s) == whole.faceVerts(s));
    REQUIRE(stepped.faceEntity(s) == whole.faceEntity(s));
  }
  CHECK(whole.faceCount() == 3 * 6 + 6);
  CHECK(whole.entityFaceSlots(2).size() == 6);
}

TEST_CASE("entity ids stay within what BRL can write, and a full id range still merges", "[entity][editor]") {
  CubeGrid g;
  CHECK(g.freeEntityId() == 1);
  Cube c = cubeWith({0, 0, 0}, Preset::Block);
  c.entity = CubeGrid::kMaxEntityId;
  g.put(c);
  CHECK(g.freeEntityId() == 1);  // the highest is taken: the lowest free one
  c.cell = {1, 0, 0};
  c.entity = 1;
  g.put(c);
  CHECK(g.freeEntityId() == 2);
  CHECK(g.checkEntities().empty());
}

TEST_CASE("Merge, Split and Scale of Cube: changes, messages, undo", "[entity][editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"ny", 2}, {"nz", 2}, {"preset", "sphere"}});
  ok(e, {{"op", "setFaces"}, {"faces", {{0, 0, 0, "top"}, {0, 1, 0, "top"}}}, {"color", {1, 0, 0}}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "selectAll"}});
  const size_t facesBefore = e.shell().faceCount();
  Json r = run(e, {{"op", "mergeCubes"}});
  REQUIRE(r["ok"] == true);
  CHECK(r["message"] == "Merged 8 cubes into one 2 x 2 x 2 entity cube");
  CHECK(e.grid().entityIds().size() == 1);
  CHECK(e.shell().faceCount() == 6);
  CHECK(facesBefore == 24);
  // Every side takes the minimum cube's: the top of (0, 0, 0) was red, so the whole top is.
  for (const Cube& c : e.grid().cubes()) CHECK(c.faces[Top].color == Rgba{1, 0, 0, 1});
  requireShellLikeRebuild(e);

  // One face of the entity changes its whole side.
  ok(e, {{"op", "setFaces"}, {"faces", {{1, 1, 1, "front"}}}, {"color", {0, 0, 1}}});
  for (const Cube& c : e.grid().cubes()) CHECK(c.faces[Front].color == Rgba{0, 0, 1, 1});
  ok(e, {{"op", "undo"}});
  for (const Cube& c : e.grid().cubes()) CHECK(c.faces[Front].color != Rgba{0, 0, 1, 1});

  // Scale of Cube, both ways, with its refusals.
  r = run(e, {{"op", "scaleCube"}, {"axis", "x"}, {"by", 2}});
  REQUIRE(r["ok"] == true);
  CHECK(r["size"] == Json::array({4, 2, 2}));
  CHECK(e.grid().size() == 16);
  CHECK(e.shell().faceCount() == 6);
  requireShellLikeRebuild(e);
  CHECK(failure(e, {{"op", "scaleCube"}, {"axis", "y"}, {"by", -2}}).find("shrink by 1 at most") != std::string::npos);
  ok(e, {{"op", "scaleCube"}, {"axis", "y"}, {"by", -1}, {"side", "-"}});
  CHECK(e.grid().entityBox(e.grid().entityIds()[0])->lo.y == 1);
  CHECK(e.grid().size() == 8);
  requireShellLikeRebuild(e);

  // Split gives unit cubes back; undo merges again.
  r = run(e, {{"op", "splitCube"}});
  REQUIRE(r["ok"] == true);
  CHECK(r["message"] == "Split 1 entity cube into 8 cubes");
  CHECK_FALSE(e.grid().hasEntities());
  CHECK(e.shell().faceCount() == 2 * 8 + 2 * 4 + 2 * 2);  // 4 x 1 x 2 unit cubes: top and bottom 8, front and back 4, the ends 2
  requireShellLikeRebuild(e);
  ok(e, {{"op", "undo"}});
  CHECK(e.grid().hasEntities());
  CHECK(e.shell().faceCount() == 6);

  // Merge refuses what does not fill a box, and cubes already in an entity; nothing changes.
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 4}, {"z", 0}});
  ok(e, {{"op", "addCube"}, {"x", 2}, {"y", 4}, {"z", 0}});
  const uint64_t rev = e.revision();
  CHECK(failure(e, {{"op", "mergeCubes"}, {"cubes", {{0, 4, 0}, {2, 4, 0}}}}).find("do not fill a box") != std::string::npos);
  CHECK(failure(e, {{"op", "mergeCubes"}, {"cubes", {{0, 1, 0}, {0, 4, 0}}}}).find("already belongs") != std::string::npos);
  CHECK(failure(e, {{"op", "splitCube"}, {"cubes", {{0, 4, 0}}}}).find("entity cube") != std::string::npos);
  CHECK(e.revision() == rev);
}

TEST_CASE("a delete that shrinks an entity's box moves the centre all its faces are pulled toward", "[entity][subdiv]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 4}, {"ny", 3}, {"nz", 3}, {"factors", {{"face", 0.4}, {"edge", 0.7}, {"vertex", 0.2}}}});
  ok(e, {{"op", "setSelectMode"}, {"mode", "body"}});
  ok(e, {{"op", "selectAll"}});
  ok(e, {{"op", "mergeCubes"}});
  ok(e, {{"op", "setSubdivLevel"}, {"level", 2}});
  (void)e.surface();
  // The slab x = 3 goes: the box is 3 x 3 x 3 now; the left side (x = 0) keeps its rectangle.
  Json slab = Json::array();
  for (int y = 0; y < 3; ++y)
    for (int z = 0; z < 3; ++z) slab.push_back({3, y, z});
  ok(e, {{"op", "delete"}, {"cubes", slab}});
  LiveSurface fresh;
  fresh.build(e.shell(), e.grid(), 2);
  PolyMesh shown, built;
  e.surface().toPolyMesh(shown);
  fresh.toPolyMesh(built);
  REQUIRE(sortedPositions(shown.positions) == sortedPositions(built.positions));
}

TEST_CASE("an entity cube moves whole, a mirror copy is a new entity, part of one moved becomes unit cubes", "[entity][editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"ny", 1}, {"nz", 2}});
  ok(e, {{"op", "mergeCubes"}, {"cubes", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}}}});
  ok(e, {{"op", "move"}, {"direction", "+y"}, {"distance", 3}, {"cubes", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}}}});
  CHECK(e.grid().entityIds().size() == 1);
  CHECK(e.shell().faceCount() == 6);
  ok(e, {{"op", "mirror"}, {"axis", "x"}, {"cubes", {{0, 3, 0}, {1, 3, 0}, {0, 3, 1}, {1, 3, 1}}}});
  CHECK(e.grid().entityIds().size() == 2);
  // Side by side, touching entities share their cuts: each keeps one rectangle a side (5 each).
  CHECK(e.shell().faceCount() == 10);
  requireShellLikeRebuild(e);
  ok(e, {{"op", "move"}, {"direction", "+z"}, {"distance", 5}, {"cubes", {{0, 3, 0}}}});
  CHECK(e.grid().find({0, 3, 5})->entity == 0);
  requireShellLikeRebuild(e);
}

TEST_CASE("random add, delete, merge, split, scale, paint, undo and redo keep the shell closed and local", "[entity][editor][random]") {
  const unsigned seed = GENERATE(7u, 11u, 2027u, 120u);  // 120: touching entities whose groups once came out different by member
  INFO("seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(0, 6), size(1, 3), pick(0, 99);
  Editor e;
  std::map<std::string, int> succeeded;
  auto someCell = [&] {
    const auto& cubes = e.grid().cubes();
    const glm::ivec3 c = cubes.empty() ? glm::ivec3(0) : cubes[size_t(pick(rng)) % cubes.size()].cell;
    return Json::array({c.x, c.y, c.z});
  };
  auto someEntityCell = [&] {  // a cell of an entity cube if there is one
    const std::vector<uint32_t> ids = e.grid().entityIds();
    if (ids.empty()) return someCell();
    const glm::ivec3 c = e.grid().entityBox(ids[size_t(pick(rng)) % ids.size()])->lo;
    return e.grid().occupied(c) ? Json::array({c.x, c.y, c.z}) : someCell();
  };
  std::string last;
  for (int step = 0; step < 250; ++step) {
    const int a = pick(rng);
    std::vector<Json> cmds;
    if (last == "undo" && a < 50) {
      cmds.push_back({{"op", "redo"}});
    } else if (a < 25) {
      // A box of cubes, often merged at once (so that merges happen among edge and corner contacts).
      const glm::ivec3 lo(coord(rng), coord(rng), coord(rng)), n(size(rng), size(rng), size(rng));
      cmds.push_back({{"op", "addCube"}, {"x", lo.x}, {"y", lo.y}, {"z", lo.z}, {"nx", n.x}, {"ny", n.y}, {"nz", n.z},
                      {"preset", pick(rng) % 2 ? "sphere" : "block"}});
      if (pick(rng) < 70) {
        Json cells = Json::array();
        for (int z = 0; z < n.z; ++z)
          for (int y = 0; y < n.y; ++y)
            for (int x = 0; x < n.x; ++x) cells.push_back({lo.x + x, lo.y + y, lo.z + z});
        cmds.push_back({{"op", "mergeCubes"}, {"cubes", cells}});
      }
    } else if (a < 40) {
      cmds.push_back({{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}});
    } else if (a < 52) {
      cmds.push_back({{"op", "delete"}, {"cubes", {someCell()}}});
    } else if (a < 58) {
      cmds.push_back({{"op", "splitCube"}, {"cubes", {someEntityCell()}}});
    } else if (a < 66) {
      cmds.push_back({{"op", "scaleCube"}, {"cubes", {someEntityCell()}}, {"axis", std::string(1, "xyz"[pick(rng) % 3])},
                      {"by", pick(rng) % 2 ? 1 : -1}, {"side", pick(rng) % 2 ? "+" : "-"}});
    } else if (a < 72) {
      const Json c = someCell();
      cmds.push_back({{"op", "setFaces"}, {"faces", {{c[0], c[1], c[2], "top"}}}, {"color", {double(pick(rng)) / 99.0, 0.9, 0.1}}});
    } else if (a < 76) {
      cmds.push_back({{"op", "move"}, {"cubes", {someCell()}}, {"direction", "+x"}, {"distance", 1}});
    } else if (a < 86) {
      cmds.push_back({{"op", "undo"}});
    } else if (a < 95) {
      cmds.push_back({{"op", "redo"}});
    } else {
      cmds.push_back({{"op", "setSubdivLevel"}, {"level", pick(rng) % 4}});
    }
    for (const Json& cmd : cmds) {
      const Json r = e.run(cmd);
      if (r.value("ok", false)) ++succeeded[cmd["op"].get<std::string>()];
      last = cmd["op"].get<std::string>();
      INFO("step " << step << ": " << cmd.dump() << " -> " << r.dump());
      requireShellLikeRebuild(e);
      // An entity's sides carry one set of attributes in all its cells.
      for (uint32_t id : e.grid().entityIds()) {
        const std::vector<glm::ivec3>& cells = e.grid().entityCells(id);
        for (const glm::ivec3& c : cells) REQUIRE(e.grid().find(c)->faces == e.grid().find(cells.front())->faces);
      }
      // The shown surface, updated locally, equals one built afresh on the same shell.
      LiveSurface fresh;
      fresh.build(e.shell(), e.grid(), e.subdivLevel());
      PolyMesh shown, built;
      e.surface().toPolyMesh(shown);
      fresh.toPolyMesh(built);
      REQUIRE(shown.faceCount() == built.faceCount());
      REQUIRE(sortedPositions(shown.positions) == sortedPositions(built.positions));
      const MeshStats s = analyze(e.displayMesh());
      REQUIRE(s.closed);
      REQUIRE(s.manifold);
      REQUIRE(s.oriented);
    }
  }
  for (const char* op : {"addCube", "mergeCubes", "splitCube", "scaleCube", "delete", "setFaces", "undo", "redo"}) {
    INFO(op);
    CHECK(succeeded[op] >= 3);
  }
}
