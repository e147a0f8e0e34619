// The live surface (local updates of the subdivided shell) against the reference path:
// Shell::buildMesh + subdivide(), after long random edit sequences with edge and corner
// contacts, mixed presets, intermediate factors, flat faces and colour changes, at levels 0-3.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/mesh/normals.h"
#include "core/subdiv/live_surface.h"
#include "core_test_util.h"

using namespace bl;

namespace {

// Vertices renumbered in order of first use, so meshes with the same faces in the same order
// compare equal whatever their vertex numbering.
struct Canonical {
  std::vector<uint32_t> corners;
  std::vector<glm::dvec3> positions;
};
Canonical canonical(const PolyMesh& m) {
  Canonical c;
  std::vector<uint32_t> remap(m.vertexCount(), UINT32_MAX);
  for (uint32_t v : m.corners) {
    if (remap[v] == UINT32_MAX) {
      remap[v] = uint32_t(c.positions.size());
      c.positions.push_back(m.positions[v]);
    }
    c.corners.push_back(remap[v]);
  }
  return c;
}

void requireSameMesh(const PolyMesh& live, const PolyMesh& reference, double tolerance) {
  REQUIRE(live.faceCount() == reference.faceCount());
  REQUIRE(live.faceStart == reference.faceStart);
  REQUIRE(live.cornerOnBaseEdge == reference.cornerOnBaseEdge);
  const Canonical a = canonical(live), b = canonical(reference);
  REQUIRE(a.corners == b.corners);
  double worst = 0;
  for (size_t v = 0; v < a.positions.size(); ++v) worst = std::max(worst, glm::length(a.positions[v] - b.positions[v]));
  CHECK(worst <= tolerance);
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
      REQUIRE(updated.cornerPosition(c) == built.cornerPosition(c));
      REQUIRE(updated.cornerNormal(c) == built.cornerNormal(c));
    }
  }
  for (uint32_t f = uint32_t(slots); f < built.faceSlots(); ++f) REQUIRE_FALSE(built.faceAlive(f));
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
    requireSameMesh(out, subdivide(base, level), 1e-12);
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
      if (step % 10 == 9 || step == steps - 1) {
        PolyMesh out;
        live.toPolyMesh(out);
        PolyMesh base;
        std::vector<Shell::FaceSource> sources;
        shell.buildMesh(grid, base, sources);  // in the same slot order as the live surface
        REQUIRE(analyze(base).closed);
        requireSameMesh(out, subdivide(base, level), 1e-12);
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
