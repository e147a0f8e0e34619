// The live surface's GPU vertices (render/slot_grid.h): a vertex per point of a slot's grid,
// shared by the corners there, with the normal rule for corners that disagree.
#include <catch2/catch.hpp>

#include <cmath>

#include <glm/geometric.hpp>

#include "core/subdiv/live_surface.h"
#include "core_test_util.h"
#include "render/slot_grid.h"

using namespace bl;
using render::SlotGrid;

namespace {

glm::vec3 unpack(uint32_t p) {
  auto q = [](uint32_t v) { return float(int32_t(v << 22) >> 22) / 511.0f; };
  return {q(p & 0x3FF), q((p >> 10) & 0x3FF), q((p >> 20) & 0x3FF)};
}

struct SlotCounts {
  int shared = 0, averaged = 0, faceted = 0;
};

// Every live slot's vertex normals against its corners' (from LiveSurface::cornerNormals, as the
// upload takes them). A slot counts as shared when its corners agree at every point.
SlotCounts checkNormals(const LiveSurface& s, const SlotGrid& grid, bool (*creased)(const glm::vec3*, const SlotGrid&)) {
  SlotCounts counts;
  const uint32_t n = grid.corners();
  std::vector<glm::vec3> normals(n);
  std::vector<uint32_t> packed(grid.vertices());
  static const float cosApart = float(std::cos(SlotGrid::kMeanNormalsDegrees * M_PI / 180.0));
  for (uint32_t slot = 0; slot < s.baseSlots(); ++slot) {
    if (!s.baseAlive(slot)) continue;
    s.cornerNormals(slot * n, n, normals.data());
    bool agree = true;
    for (uint32_t c = 0; c < n; ++c)
      agree &= render::packNormal(normals[c]) == render::packNormal(normals[grid.vertexCorner[grid.cornerVertex[c]]]);
    const bool smooth = s.faceData(slot * (n / 4)).smooth;
    const bool faceted = grid.vertexNormals(normals.data(), smooth, packed.data());
    if (agree) {
      // Nothing to decide: each point has its corners' normal, to the bit.
      CHECK_FALSE(faceted);
      for (uint32_t c = 0; c < n; ++c) REQUIRE(packed[grid.cornerVertex[c]] == render::packNormal(normals[c]));
      ++counts.shared;
    } else if (faceted) {
      // Flat-shaded and bent, or a crease inside a smooth face: zero normals.
      CHECK((!smooth || creased(normals.data(), grid)));
      for (uint32_t p : packed) REQUIRE(p == 0);
      ++counts.faceted;
    } else {
      // Smooth, corners a few degrees apart: the point's normal lies between them, closer to
      // each than they are to each other.
      CHECK(smooth);
      CHECK_FALSE(creased(normals.data(), grid));
      for (uint32_t c = 0; c < n; ++c) {
        const glm::vec3 v = unpack(packed[grid.cornerVertex[c]]);
        REQUIRE(std::abs(glm::length(v) - 1.0f) < 0.01f);
        REQUIRE(glm::dot(v, normals[c]) >= cosApart - 0.01f);
      }
      ++counts.averaged;
    }
  }
  return counts;
}

bool creasedInside(const glm::vec3* normals, const SlotGrid& grid) {
  static const float cosApart = float(std::cos(SlotGrid::kMeanNormalsDegrees * M_PI / 180.0));
  for (uint32_t c = 0; c < grid.corners(); ++c)
    if (glm::dot(normals[c], normals[grid.vertexCorner[grid.cornerVertex[c]]]) < cosApart) return true;
  return false;
}

LiveSurface surfaceOf(const CubeGrid& grid, int level) {
  Shell shell;
  shell.rebuild(grid);
  LiveSurface s;
  s.build(shell, grid, level);
  return s;
}

}  // namespace

TEST_CASE("slot grid: a vertex per point of the slot's grid, shared by exactly the corners there", "[view][slotgrid]") {
  const CubeGrid grid = test::gridOf({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 1}, {2, 1, 1}}, Preset::Sphere);
  for (int level = 0; level <= 3; ++level) {
    const LiveSurface s = surfaceOf(grid, level);
    const SlotGrid g(s);
    const uint32_t side = (1u << level) + 1;
    REQUIRE(g.corners() == 4 * s.facesPerBaseSlot());
    REQUIRE(g.vertices() == side * side);
    for (uint32_t k = 0; k < g.vertices(); ++k) REQUIRE(g.cornerVertex[g.vertexCorner[k]] == k);
    // In every live slot: corners on one point have the same vertex of the surface, corners on
    // different points different ones.
    for (uint32_t slot = 0; slot < s.baseSlots(); ++slot) {
      if (!s.baseAlive(slot)) continue;
      const uint32_t c0 = slot * g.corners();
      for (uint32_t a = 0; a < g.corners(); ++a)
        for (uint32_t b = a + 1; b < g.corners(); ++b)
          REQUIRE((g.cornerVertex[a] == g.cornerVertex[b]) == (s.cornerVertex(c0 + a) == s.cornerVertex(c0 + b)));
    }
  }
}

TEST_CASE("slot grid normals: shared where corners agree, averaged where they differ a little, faceted at creases and bent flat faces",
          "[view][slotgrid][normals]") {
  SECTION("sphere cubes in a row and a step: smooth, none faceted; at level 1 some points averaged") {
    const CubeGrid grid = test::gridOf({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}}, Preset::Sphere);
    for (int level = 1; level <= 3; ++level) {
      const LiveSurface s = surfaceOf(grid, level);
      const SlotCounts n = checkNormals(s, SlotGrid(s), creasedInside);
      INFO("level " << level << ": " << n.shared << " slots shared, " << n.averaged << " averaged, " << n.faceted << " faceted");
      CHECK(n.faceted == 0);
      CHECK(n.shared > 0);
      if (level == 1) CHECK(n.averaged > 0);  // (finer levels' corners agree)
    }
  }
  SECTION("a block: flat faces, every point shared") {
    const CubeGrid grid = test::gridOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, Preset::Block);
    const LiveSurface s = surfaceOf(grid, 2);
    const SlotCounts n = checkNormals(s, SlotGrid(s), creasedInside);
    CHECK(n.shared == int(s.aliveFaceCount() / s.facesPerBaseSlot()));
  }
  SECTION("an octahedron: its edges cross the shell faces, those slots are faceted") {
    const CubeGrid grid = test::gridOf({{0, 0, 0}}, Preset::Octahedron);
    for (int level = 1; level <= 2; ++level) {
      const LiveSurface s = surfaceOf(grid, level);
      const SlotCounts n = checkNormals(s, SlotGrid(s), creasedInside);
      CHECK(n.faceted > 0);
    }
  }
  SECTION("flat-shaded faces among sphere cubes: bent by their neighbours, faceted") {
    CubeGrid grid;
    for (int x = 0; x < 3; ++x) {
      Cube c = test::cubeWith({x, 0, 0}, Preset::Sphere);
      if (x == 1)
        for (FaceAttr& f : c.faces) f.smooth = false;
      grid.put(c);
    }
    const LiveSurface s = surfaceOf(grid, 2);
    const SlotCounts n = checkNormals(s, SlotGrid(s), creasedInside);
    CHECK(n.faceted > 0);
  }
}

TEST_CASE("slot grid: each point's place in its face, and the tile coordinates it takes", "[view][look]") {
  // Block faces subdivide linearly: every corner of a slot lies where its place puts it between
  // the slot's four level-0 corners (bilinear), at every level.
  CubeGrid g = test::gridOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, Preset::Block);
  Shell shell;
  shell.rebuild(g);
  for (int level = 0; level <= 3; ++level) {
    INFO("level " << level);
    LiveSurface s;
    s.build(shell, g, level);
    const SlotGrid grid(s);
    REQUIRE(grid.vertexPlace.size() == grid.vertices());
    const uint32_t n = grid.corners();
    size_t checked = 0;
    for (uint32_t slot = 0; slot < s.baseSlots(); ++slot) {
      if (!s.baseAlive(slot)) continue;
      const auto& verts = shell.faceVerts(slot);
      glm::vec3 base[4];
      for (int i = 0; i < 4; ++i) base[i] = glm::vec3(shell.vertexPoint(verts[i]));
      for (uint32_t c = 0; c < n; ++c) {
        const glm::vec2 p = grid.vertexPlace[grid.cornerVertex[c]];
        const glm::vec3 expected = base[0] + p.x * (base[1] - base[0]) + p.y * (base[3] - base[0]);
        CHECK(glm::length(s.cornerPosition(slot * n + c) - expected) < 1e-5f);
        ++checked;
      }
      // The tile frame: the face's corners 0 and 2 in its own (s, t), one cell apart.
      const TileFrame f = s.tileFrame(slot);
      CHECK(std::abs(f.s2 - f.s0) == 1);
      CHECK(std::abs(f.t2 - f.t0) == 1);
      float s0, t0, s1, t1;
      cubeFaceCoords(shell.faceSource(slot).dir, base[0] - glm::vec3(shell.faceSource(slot).cell), s0, t0);
      cubeFaceCoords(shell.faceSource(slot).dir, base[1] - glm::vec3(shell.faceSource(slot).cell), s1, t1);
      CHECK(f.s0 == int(std::lround(s0)));
      CHECK(f.sAlongFirstEdge == (std::lround(s1) != std::lround(s0)));
    }
    CHECK(checked > 0);
  }
}
