// The live surface (local updates of the subdivided shell) against the reference path:
// Shell::buildMesh + subdivide(), after long random edit sequences with edge and corner
// contacts, mixed presets, intermediate factors, flat faces and colour changes, at levels 0-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/edit/editor.h"
#include "core/mesh/normals.h"
#include "core/subdiv/live_surface.h"
#include "core_test_util.h"

using namespace bl;
using bl::test::canonical;
using bl::test::Canonical;

namespace {

// The live surface keeps its finest level in floats: within two float steps of refine()'s
// doubles (its own rounding, and that of the face points its edge and vertex points read back).
bool withinFloatRounding(const glm::dvec3& live, const glm::dvec3& reference) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(live[a] - reference[a]) > std::ldexp(std::max(std::abs(reference[a]), 1.0), -22)) return false;
  return true;
}

void requireSameMesh(const PolyMesh& live, const PolyMesh& reference) {
  REQUIRE(live.faceCount() == reference.faceCount());
  REQUIRE(live.faceStart == reference.faceStart);
  REQUIRE(live.cornerOnBaseEdge == reference.cornerOnBaseEdge);
  const Canonical a = canonical(live), b = canonical(reference);
  REQUIRE(a.corners == b.corners);
  size_t off = 0;
  for (size_t v = 0; v < a.positions.size(); ++v) off += !withinFloatRounding(a.positions[v], b.positions[v]);
  CHECK(off == 0);
  for (size_t f = 0; f < live.faceCount(); ++f) {
    REQUIRE(live.faces[f].source == reference.faces[f].source);
    REQUIRE(live.faces[f].color == reference.faces[f].color);
    REQUIRE(live.faces[f].smooth == reference.faces[f].smooth);
  }
}

// Everything a view reads from a surface, compared to the bit between a local update and a build.
void requireSameSurface(const LiveSurface& updated, const LiveSurface& built) {
  REQUIRE(updated.level() == built.level());
  REQUIRE(updated.aliveFaceCount() == built.aliveFaceCount());
  const size_t slots = std::min(updated.faceSlots(), built.faceSlots());
  for (uint32_t f = 0; f < slots; ++f) {
    REQUIRE(updated.faceAlive(f) == built.faceAlive(f));
    if (!updated.faceAlive(f)) continue;
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t c = 4 * f + i;
      REQUIRE(updated.twin(c) == built.twin(c));
      if (!built.cornerOnBaseEdge(c)) REQUIRE(built.innerTwin(c) == built.twin(c));
      REQUIRE(updated.cornerPosition(c) == built.cornerPosition(c));
      REQUIRE(updated.cornerNormal(c) == built.cornerNormal(c));
    }
  }
  for (uint32_t f = uint32_t(slots); f < built.faceSlots(); ++f) REQUIRE_FALSE(built.faceAlive(f));
}

// The batch shading normals (what the GPU upload takes) equal cornerNormal() to the bit, for the
// whole layout in one call and in runs of random length that cut fans of shared vertices apart.
void requireBatchNormals(const LiveSurface& s, uint32_t seed) {
  std::mt19937 rng(seed);
  const uint32_t corners = uint32_t(4 * s.faceSlots());
  std::vector<glm::vec3> batch(corners, glm::vec3(-7.0f));
  s.cornerNormals(0, corners, batch.data());
  std::uniform_int_distribution<uint32_t> run(1, 4 * s.facesPerBaseSlot() * 3 + 5);
  std::vector<glm::vec3> pieces(corners, glm::vec3(-7.0f));
  for (uint32_t first = 0; first < corners;) {
    const uint32_t n = std::min(run(rng), corners - first);
    s.cornerNormals(first, n, pieces.data() + first);
    first += n;
  }
  for (uint32_t c = 0; c < corners; ++c) {
    if (!s.faceAlive(c >> 2)) {
      REQUIRE(batch[c] == glm::vec3(-7.0f));  // dead slots are left alone
      continue;
    }
    REQUIRE(batch[c] == s.cornerNormal(c));
    REQUIRE(pieces[c] == batch[c]);
  }
}

// What a view keeps of a surface, per shell slot: liveness, colour, and every corner's position
// and shading normal. Rewritten for `slots` only (as the GPU upload does after an update).
struct SlotCopy {
  std::vector<uint8_t> alive;
  std::vector<Rgba> color;
  std::vector<glm::vec3> pos;
  std::vector<glm::vec3> normal;
};
void copySlots(const LiveSurface& s, SlotCopy& copy, const std::vector<uint32_t>* slots) {
  const uint32_t per = 4 * s.facesPerBaseSlot();
  if (!slots || copy.alive.size() != s.baseSlots()) {
    copy.alive.assign(s.baseSlots(), 0);
    copy.color.assign(s.baseSlots(), Rgba());
    copy.pos.assign(s.baseSlots() * per, glm::vec3(0.0f));
    copy.normal.assign(s.baseSlots() * per, glm::vec3(0.0f));
    slots = nullptr;
  }
  auto write = [&](uint32_t slot) {
    copy.alive[slot] = s.baseAlive(slot);
    copy.color[slot] = s.baseAlive(slot) ? s.faceData(slot * s.facesPerBaseSlot()).color : Rgba();
    for (uint32_t c = slot * per; c < (slot + 1) * per; ++c) {
      copy.pos[c] = s.baseAlive(slot) ? s.cornerPosition(c) : glm::vec3(0.0f);
      copy.normal[c] = s.baseAlive(slot) ? s.cornerNormal(c) : glm::vec3(0.0f);
    }
  };
  if (slots)
    for (uint32_t slot : *slots) write(slot);
  else
    for (uint32_t slot = 0; slot < s.baseSlots(); ++slot) write(slot);
}

Cube randomCube(std::mt19937& rng, const glm::ivec3& cell) {
  std::uniform_int_distribution<int> pick(0, 9);
  Cube c = test::cubeWith(cell, Preset::Block);
  for (FaceAttr& f : c.faces) {
    switch (pick(rng)) {
      case 0: case 1: case 2: f.factors = presetFactors(Preset::Block); break;
      case 3: case 4: f.factors = presetFactors(Preset::Sphere); break;
      case 5: f.factors = presetFactors(Preset::Octahedron); break;
      case 6: f.factors = {0.25f, 0.25f, 0.25f}; break;
      case 7: f.factors = {0.75f, 0.4f, 0.6f}; break;
      default: f.factors = {1.0f, 0.5f, 1.0f / 3.0f}; break;
    }
    f.smooth = pick(rng) != 0;
    f.color = {float(pick(rng)) / 9.0f, 0.5f, 0.5f, pick(rng) == 0 ? 0.5f : 1.0f};
  }
  return c;
}

}  // namespace

TEST_CASE("the live surface equals the shell subdivided by refine() at levels 0-3", "[subdiv][live]") {
  std::mt19937 rng(7);
  CubeGrid grid;
  std::uniform_int_distribution<int> coord(0, 4);
  for (int i = 0; i < 40; ++i) {
    const glm::ivec3 cell(coord(rng), coord(rng), coord(rng));
    grid.put(randomCube(rng, cell));
  }
  Shell shell;
  shell.rebuild(grid);
  const PolyMesh base = test::shellMesh(grid);
  for (int level = 0; level <= 3; ++level) {
    LiveSurface live;
    live.build(shell, grid, level);
    PolyMesh out;
    live.toPolyMesh(out);
    const PolyMesh reference = subdivide(base, level);
    requireSameMesh(out, reference);
    // What exports, the CLI and post-processing take: the same through a surface of its own.
    requireSameMesh(subdividedSurface(grid, level), reference);
  }
}

TEST_CASE("a build spread over many small steps equals a build in one go, to the bit", "[subdiv][live]") {
  // Half of a 9^3 block at random: edge and corner contacts everywhere, several thousand
  // shell faces, so every stage takes several steps.
  std::mt19937 rng(11);
  CubeGrid grid;
  for (int z = 0; z < 9; ++z)
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 9; ++x)
        if (rng() % 2) grid.put(randomCube(rng, {x, y, z}));
  Shell shell;
  shell.rebuild(grid);
  for (int level = 0; level <= 3; ++level) {
    LiveSurface whole, stepped;
    whole.build(shell, grid, level);
    stepped.beginBuild(shell, level);
    int steps = 0;
    double progress = 0;
    while (!stepped.continueBuild(shell, grid, 0.0)) {  // no time at all: one chunk per call
      ++steps;
      REQUIRE(stepped.building());
      REQUIRE(stepped.buildProgress() >= progress);
      REQUIRE(stepped.buildProgress() < 1.0);
      progress = stepped.buildProgress();
    }
    INFO("level " << level << ", " << steps << " steps");
    CHECK(steps >= 2 + 4 * level);
    CHECK(progress > 0.5);
    CHECK_FALSE(stepped.building());
    CHECK(stepped.buildProgress() == 1.0);
    requireSameSurface(stepped, whole);
    CHECK(stepped.stats().volume == whole.stats().volume);
    // And both equal refine(), which knows nothing of chunks.
    PolyMesh out;
    stepped.toPolyMesh(out);
    requireSameMesh(out, subdivide(test::shellMesh(grid), level));
    CHECK(stepped.changesSince(0).everything);
    // Both go on the same way: a local update after the stepped build equals one after the whole.
    grid.put(randomCube(rng, {9, 4, 4}));
    shell.update(grid, {{9, 4, 4}});
    stepped.update(shell, grid);
    whole.update(shell, grid);
    requireSameSurface(stepped, whole);
    grid.remove({9, 4, 4});
    shell.update(grid, {{9, 4, 4}});
  }
}

TEST_CASE("local updates of the live surface equal a build after random edits, undo-like removals and recolouring",
          "[subdiv][live][random]") {
  for (int level = 0; level <= 3; ++level) {
    std::mt19937 rng(100 + level);
    std::uniform_int_distribution<int> coord(0, 5), action(0, 9);
    CubeGrid grid;
    Shell shell;
    shell.rebuild(grid);
    LiveSurface live;
    live.build(shell, grid, level);
    SlotCopy view;  // follows changedBaseSlots() alone: it must end up as a fresh build's
    copySlots(live, view, nullptr);
    const int steps = level == 3 ? 60 : 150;
    int localSteps = 0;
    for (int step = 0; step < steps; ++step) {
      std::vector<glm::ivec3> changed;
      const int batch = action(rng) == 0 ? 6 : 1;  // sometimes several cells in one command
      for (int b = 0; b < batch; ++b) {
        const glm::ivec3 cell(coord(rng), coord(rng), coord(rng));
        const int a = action(rng);
        if (a < 5)
          grid.put(randomCube(rng, cell));
        else if (a < 8)
          grid.remove(cell);
        else if (const Cube* c = grid.find(cell)) {
          Cube recoloured = *c;
          recoloured.faces[size_t(action(rng)) % kDirCount].color = {0.1f, 0.9f, 0.2f, 1.0f};
          recoloured.faces[size_t(action(rng)) % kDirCount].factors = {0.25f, 0.25f, 0.25f};
          grid.put(recoloured);
        }
        changed.push_back(cell);
      }
      shell.update(grid, changed);
      live.update(shell, grid);
      localSteps += !live.lastWasBuild();
      LiveSurface fresh;
      fresh.build(shell, grid, level);
      requireSameSurface(live, fresh);
      requireBatchNormals(live, uint32_t(step));
      copySlots(live, view, live.lastWasBuild() ? nullptr : &live.changedBaseSlots());
      SlotCopy rebuilt;
      copySlots(live, rebuilt, nullptr);
      REQUIRE(view.alive == rebuilt.alive);
      REQUIRE(view.color == rebuilt.color);
      REQUIRE(view.pos == rebuilt.pos);
      REQUIRE(view.normal == rebuilt.normal);
      if (step % 10 == 9 || step == steps - 1) {
        PolyMesh out;
        live.toPolyMesh(out);
        PolyMesh base;
        std::vector<Shell::FaceSource> sources;
        shell.buildMesh(grid, base, sources);  // in the same slot order as the live surface
        REQUIRE(analyze(base).closed);
        requireSameMesh(out, subdivide(base, level));
        // Shading normals are those of cornerNormals() on the same mesh.
        const std::vector<glm::vec3> reference = cornerNormals(out, LiveSurface::kCreaseDegrees);
        uint32_t corner = 0;
        double worst = 0;
        for (uint32_t f = 0; f < live.faceSlots(); ++f)
          if (live.faceAlive(f))
            for (uint32_t i = 0; i < 4; ++i)
              worst = std::max(worst, double(glm::length(live.cornerNormal(4 * f + i) - reference[corner++])));
        CHECK(worst < 1e-5);
      }
    }
    CHECK(localSteps > steps * 3 / 4);  // the local path is what was tested
  }
}

TEST_CASE("a local update reports only the shell slots it reached", "[subdiv][live]") {
  CubeGrid grid;
  for (int x = 0; x < 20; ++x)
    for (int z = 0; z < 20; ++z) grid.put(test::cubeWith({x, 0, z}, Preset::Sphere));
  Shell shell;
  shell.rebuild(grid);
  LiveSurface live;
  live.build(shell, grid, 2);
  REQUIRE(live.lastWasBuild());
  grid.put(test::cubeWith({10, 1, 10}, Preset::Sphere));
  shell.update(grid, {{10, 1, 10}});
  live.update(shell, grid);
  REQUIRE_FALSE(live.lastWasBuild());
  const size_t reached = live.changedBaseSlots().size();
  CHECK(reached > 5);
  CHECK(reached < 60);  // of about 1680 shell faces
  for (uint32_t s : live.changedBaseSlots()) REQUIRE(s < live.baseSlots());
}

// Pinned before the live surface replaced refine() in the editor (values of refine() then): an L
// of three cubes, every face with one shape, at levels 2 and 3. Volume, the bounding box's upper
// corner, and where the lattice point (0, 0, 0) ends up. Octahedron keeps its level-1 shape
// from level 2 on (the block rule), the other factors keep smoothing.
TEST_CASE("reference positions for every preset and intermediate factors at levels 2 and 3", "[subdiv][live][reference]") {
  struct Reference {
    const char* name;
    FaceFactors factors;
    int level;
    double volume;
    glm::dvec3 corner, bboxMax;
  };
  const FaceFactors block = presetFactors(Preset::Block), sphere = presetFactors(Preset::Sphere),
                    octahedron = presetFactors(Preset::Octahedron), quarter{0.25f, 0.25f, 0.25f}, mixed{0.75f, 0.4f, 0.6f};
  const Reference references[] = {
      {"block", block, 2, 3, {0, 0, 0}, {2, 2, 1}},
      {"block", block, 3, 3, {0, 0, 0}, {2, 2, 1}},
      {"sphere", sphere, 2, 1.7858856928179554, glm::dvec3(0.24537037037037035), {1.96875, 1.9392361111111112, 0.97999999999999998}},
      {"sphere", sphere, 3, 1.7428571212826265, glm::dvec3(0.24922839506172839), {1.9609375, 1.9245876736111112, 0.97754177517361107}},
      {"octahedron", octahedron, 2, 1.3, glm::dvec3(1.0 / 3.0), {2, 2, 1}},
      {"octahedron", octahedron, 3, 1.3, glm::dvec3(1.0 / 3.0), {2, 2, 1}},
      {"0.25", quarter, 2, 0.42830577132509351, glm::dvec3(0.34895833333333331), {1.728759765625, 1.66650390625, 0.75921875000000005}},
      {"0.25", quarter, 3, 0.42492748342052372, glm::dvec3(0.35465494791666663), {1.7202720642089844, 1.6641400655110676, 0.74907409667968761}},
      {"0.75 0.4 0.6", mixed, 2, 1.4535090933801598, glm::dvec3(0.19833332409461324), {1.9141015643347055, 1.8603125016111881, 0.92157500160224726}},
      {"0.75 0.4 0.6", mixed, 3, 1.4294349731753335, glm::dvec3(0.21466665845612659), {1.909479982523044, 1.8554335957370931, 0.91782486873917879}},
  };
  for (const Reference& r : references) {
    INFO(r.name << " at level " << r.level);
    CubeGrid grid;
    for (glm::ivec3 cell : {glm::ivec3(0, 0, 0), glm::ivec3(1, 0, 0), glm::ivec3(1, 1, 0)}) {
      Cube cube = test::cubeWith(cell, Preset::Block);
      for (FaceAttr& f : cube.faces) f.factors = r.factors;
      grid.put(cube);
    }
    Shell shell;
    shell.rebuild(grid);
    LiveSurface live;
    live.build(shell, grid, r.level);
    PolyMesh shown;
    live.toPolyMesh(shown);
    const MeshStats reference = analyze(subdivide(test::shellMesh(grid), r.level));
    CHECK(reference.volume == Approx(r.volume).epsilon(0).margin(1e-12));
    CHECK(glm::length(reference.bboxMax - r.bboxMax) < 1e-12);
    // The shown surface, in floats: within their rounding.
    const MeshStats s = analyze(shown);
    CHECK(s.volume == Approx(r.volume).epsilon(1e-6).margin(0));
    CHECK(withinFloatRounding(s.bboxMax, r.bboxMax));
    // The lattice point (0, 0, 0) is one shell vertex; vertex points keep its index.
    uint32_t origin = UINT32_MAX;
    for (uint32_t v = 0; v < shell.vertexSlotCount(); ++v)
      if (shell.vertexAlive(v) && shell.vertexPoint(v) == glm::ivec3(0)) origin = v;
    REQUIRE(origin != UINT32_MAX);
    CHECK(withinFloatRounding(live.position(origin), r.corner));
  }
}

// What the renderer uploads in the modelling phase: LiveSurface::cornerNormal.
TEST_CASE("shading normals of the live surface: smooth where faces meet within 60 degrees, crisp beyond", "[normals][live]") {
  auto corners = [](const LiveSurface& s) {
    // Normals of all corners at each vertex.
    std::map<uint32_t, std::vector<glm::vec3>> at;
    for (uint32_t f = 0; f < s.faceSlots(); ++f)
      if (s.faceAlive(f))
        for (uint32_t i = 0; i < 4; ++i) at[s.cornerVertex(4 * f + i)].push_back(s.cornerNormal(4 * f + i));
    return at;
  };
  {
    // A sphere-preset cube at level 2: neighbouring quads meet at 20-30 degrees, so every
    // vertex has one normal (a crease angle of 18 degrees would split them).
    CubeGrid grid = test::gridOf({{0, 0, 0}}, Preset::Sphere);
    Shell shell;
    shell.rebuild(grid);
    LiveSurface live;
    live.build(shell, grid, 2);
    double worst = 0;
    for (const auto& [v, normals] : corners(live))
      for (const glm::vec3& n : normals) worst = std::max(worst, double(glm::length(n - normals[0])));
    CHECK(worst < 1e-6);
  }
  {
    // Smooth block faces at level 1: the cube's 90-degree edges stay crisp. At a cube corner
    // the three faces keep their own normals.
    CubeGrid grid = test::gridOf({{0, 0, 0}}, Preset::Block);
    Shell shell;
    shell.rebuild(grid);
    LiveSurface live;
    live.build(shell, grid, 1);
    for (uint32_t f = 0; f < live.faceSlots(); ++f) {
      if (!live.faceAlive(f)) continue;
      const glm::vec3 a = live.cornerPosition(4 * f), b = live.cornerPosition(4 * f + 1), c = live.cornerPosition(4 * f + 2);
      const glm::vec3 own(glm::normalize(glm::cross(b - a, c - a)));
      for (uint32_t i = 0; i < 4; ++i) CHECK(glm::length(live.cornerNormal(4 * f + i) - own) < 1e-6);
    }
  }
}

TEST_CASE("views learn what changed since they last looked, over several edits or a rebuild", "[subdiv][live]") {
  CubeGrid grid = test::gridOf({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {5, 0, 0}, {6, 0, 0}, {7, 0, 0}});
  Shell shell;
  shell.rebuild(grid);
  LiveSurface live;
  live.build(shell, grid, 1);
  const uint64_t seen = live.serial();
  CHECK(live.changesSince(seen).empty());
  grid.put(test::cubeWith({0, 1, 0}, Preset::Sphere));
  shell.update(grid, {{0, 1, 0}});
  live.update(shell, grid);
  const std::vector<uint32_t> first = live.changedBaseSlots();
  grid.put(test::cubeWith({7, 1, 0}, Preset::Sphere));
  shell.update(grid, {{7, 1, 0}});
  live.update(shell, grid);
  const LiveSurface::Changes both = live.changesSince(seen);
  REQUIRE_FALSE(both.everything);
  for (uint32_t s : first) CHECK(std::binary_search(both.slots.begin(), both.slots.end(), s));
  for (uint32_t s : live.changedBaseSlots()) CHECK(std::binary_search(both.slots.begin(), both.slots.end(), s));
  CHECK(std::is_sorted(both.slots.begin(), both.slots.end()));
  // Another surface updated in between (the preview's) takes serials too: still only what changed.
  {
    CubeGrid otherGrid = test::gridOf({{0, 0, 0}});
    Shell otherShell;
    otherShell.rebuild(otherGrid);
    LiveSurface other;
    other.build(otherShell, otherGrid, 1);
    const uint64_t before = live.serial();
    other.build(otherShell, otherGrid, 2);
    grid.remove({7, 1, 0});
    shell.update(grid, {{7, 1, 0}});
    live.update(shell, grid);
    const LiveSurface::Changes one = live.changesSince(before);
    CHECK_FALSE(one.everything);
    CHECK(one.slots == live.changedBaseSlots());
  }
  // A build (level change) means everything; and another surface's serial is never taken for ours.
  const uint64_t beforeBuild = live.serial();
  live.build(shell, grid, 2);
  CHECK(live.changesSince(beforeBuild).everything);
  LiveSurface other;
  other.build(shell, grid, 2);
  CHECK(other.serial() != live.serial());
  CHECK(other.changesSince(live.serial()).everything == (live.serial() < other.serial()));
}

// The same through the editor's commands, as the UI and the JS API drive it: adds, batch adds,
// deletes, moves, mirrors, shape and colour changes, undo and redo, level changes.
TEST_CASE("the editor's shown surface equals a rebuild after random commands, undo and redo", "[subdiv][live][random][editor]") {
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> coord(0, 5), pick(0, 99);
  Editor editor;
  std::map<std::string, int> succeeded;
  auto someCube = [&] {  // an existing cube (a selection needs one)
    const auto& cubes = editor.grid().cubes();
    const glm::ivec3 c = cubes.empty() ? glm::ivec3(0) : cubes[size_t(pick(rng)) % cubes.size()].cell;
    return Json::array({c.x, c.y, c.z});
  };
  std::string last;
  for (int step = 0; step < 300; ++step) {
    const int a = pick(rng);
    Json cmd;
    if (last == "undo" && a < 40)
      cmd = {{"op", "redo"}};  // redo follows undo often enough to be tested
    else if (a < 30)
      cmd = {{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}};
    else if (a < 34)
      cmd = {{"op", "addCube"}, {"x", coord(rng)}, {"y", coord(rng)}, {"z", coord(rng)}, {"nx", 2}, {"ny", 1}, {"nz", 2}};
    else if (a < 48)
      cmd = {{"op", "select"}, {"cubes", Json::array({someCube(), someCube()})}};
    else if (a < 56)
      cmd = {{"op", "delete"}};
    else if (a < 62)
      cmd = {{"op", "move"}, {"direction", pick(rng) % 2 ? "+x" : "-z"}, {"distance", 1 + pick(rng) % 2}};
    else if (a < 65)
      cmd = {{"op", "mirror"}, {"axis", "x"}};
    else if (a < 72)
      cmd = {{"op", "setFaces"}, {"preset", pick(rng) % 2 ? "sphere" : "octahedron"}};
    else if (a < 76)
      cmd = {{"op", "setFaces"}, {"color", {0.1, 0.2, 0.9, pick(rng) % 2 ? 1.0 : 0.5}}};
    else if (a < 79)
      cmd = {{"op", "setFaces"}, {"smooth", pick(rng) % 2 == 0}};
    else if (a < 88)
      cmd = {{"op", "undo"}};
    else if (a < 95)
      cmd = {{"op", "redo"}};
    else
      cmd = {{"op", "setSubdivLevel"}, {"level", pick(rng) % 4}};
    const Json result = editor.run(cmd);
    last = cmd["op"].get<std::string>();
    if (result.value("ok", false)) ++succeeded[cmd["op"].get<std::string>()];  // some fail (occupied cell, nothing selected): a failed command changes nothing
    const int level = editor.subdivLevel();
    const LiveSurface& shown = editor.surface();
    LiveSurface fresh;
    fresh.build(editor.shell(), editor.grid(), level);
    requireSameSurface(shown, fresh);
    if (step % 15 == 14) {
      INFO("step " << step << " level " << level << " after " << cmd.dump());
      requireSameMesh(editor.displayMesh(), subdivide(editor.baseMesh(), level));
      const MeshStats s = analyze(editor.displayMesh()), kept = shown.stats();
      CHECK(s.closed);
      CHECK(s.manifold);
      CHECK(s.oriented);
      // stats() from the surface's own figures: the same as analysing the whole mesh.
      CHECK(kept.vertices == s.vertices);
      CHECK(kept.edges == s.edges);
      CHECK(kept.faces == s.faces);
      CHECK(kept.triangles == s.triangles);
      CHECK(kept.shells == s.shells);
      CHECK(kept.closed == s.closed);
      CHECK(kept.manifold == s.manifold);
      CHECK(kept.oriented == s.oriented);
      CHECK(kept.volume == Approx(s.volume).margin(1e-9));
      CHECK(glm::length(kept.bboxMin - s.bboxMin) < 1e-12);
      CHECK(glm::length(kept.bboxMax - s.bboxMax) < 1e-12);
      glm::dvec3 lo, hi;  // bounds(): stats()'s box alone
      shown.bounds(lo, hi);
      CHECK(lo == kept.bboxMin);
      CHECK(hi == kept.bboxMax);
    }
  }
  // Every kind of command took effect several times (the test is not passing on refusals).
  for (const char* op : {"addCube", "select", "delete", "move", "mirror", "setFaces", "undo", "redo", "setSubdivLevel"}) {
    INFO(op);
    CHECK(succeeded[op] >= 3);
  }
}
