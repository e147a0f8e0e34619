#include <catch2/catch.hpp>

#include "core_test_util.h"

using namespace bl;
using namespace bl::test;

static void requireSound(const PolyMesh& m, size_t cubes) {
  MeshStats s = analyze(m);
  REQUIRE(s.closed);
  REQUIRE(s.manifold);
  REQUIRE(s.oriented);
  REQUIRE(s.volume == Approx(double(cubes)).margin(1e-9));
}

TEST_CASE("a lone cube is a closed box of 8 vertices, 12 edges, 6 outward quads", "[shell]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}}));
  MeshStats s = analyze(m);
  CHECK(s.vertices == 8);
  CHECK(s.edges == 12);
  CHECK(s.faces == 6);
  CHECK(s.shells == 1);
  CHECK(s.eulerCharacteristic() == 2);
  requireSound(m, 1);
  // Every face normal points away from the cube centre.
  for (size_t f = 0; f < m.faceCount(); ++f) CHECK(glm::dot(m.normal(f), m.centroid(f) - glm::dvec3(0.5)) > 0.4);
}

TEST_CASE("the shared face of two cubes vanishes", "[shell]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}, {1, 0, 0}}));
  MeshStats s = analyze(m);
  CHECK(s.faces == 10);
  CHECK(s.vertices == 12);
  CHECK(s.edges == 20);
  requireSound(m, 2);
}

TEST_CASE("cubes touching along an edge are split there: two shells, no non-manifold edge", "[shell]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}, {1, 1, 0}}));
  MeshStats s = analyze(m);
  CHECK(s.faces == 12);
  CHECK(s.vertices == 16);  // the 2 + 2 coincident corners on the shared edge stay separate
  CHECK(s.edges == 24);
  CHECK(s.shells == 2);
  requireSound(m, 2);
}

TEST_CASE("cubes touching at a corner are split there", "[shell]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}, {1, 1, 1}}));
  MeshStats s = analyze(m);
  CHECK(s.vertices == 16);
  CHECK(s.shells == 2);
  requireSound(m, 2);
}

TEST_CASE("an L of three cubes around an edge joins into one shell", "[shell]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  MeshStats s = analyze(m);
  CHECK(s.shells == 1);
  CHECK(s.eulerCharacteristic() == 2);
  requireSound(m, 3);
}

TEST_CASE("a ring of cubes is a torus (Euler characteristic 0)", "[shell]") {
  std::vector<glm::ivec3> cells;
  for (int x = 0; x < 3; ++x)
    for (int z = 0; z < 3; ++z)
      if (x != 1 || z != 1) cells.push_back({x, 0, z});
  PolyMesh m = shellMesh(gridOf(cells));
  MeshStats s = analyze(m);
  CHECK(s.shells == 1);
  CHECK(s.eulerCharacteristic() == 0);
  requireSound(m, 8);
}

TEST_CASE("a hollow box has an inner shell facing inwards", "[shell]") {
  std::vector<glm::ivec3> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (x != 1 || y != 1 || z != 1) cells.push_back({x, y, z});
  PolyMesh m = shellMesh(gridOf(cells));
  MeshStats s = analyze(m);
  CHECK(s.shells == 2);
  CHECK(s.eulerCharacteristic() == 4);
  requireSound(m, 26);
}

TEST_CASE("the local shell update equals a rebuild after long random edit sequences", "[shell][random]") {
  std::mt19937 rng(GENERATE(1u, 2u, 3u, 4u));
  CubeGrid grid;
  Shell incremental;
  incremental.rebuild(grid);
  std::uniform_int_distribution<int> coord(-3, 3), op(0, 9);
  for (int step = 0; step < 400; ++step) {
    std::vector<glm::ivec3> changed;
    int kind = op(rng);
    glm::ivec3 cell{coord(rng), coord(rng), coord(rng)};
    if (kind < 6) {
      grid.put(cubeWith(cell, Preset::Sphere));
      changed.push_back(cell);
    } else if (!grid.empty()) {
      glm::ivec3 victim = grid.cubes()[size_t(rng() % grid.size())].cell;
      grid.remove(victim);
      changed.push_back(victim);
    }
    incremental.update(grid, changed);
    if (step % 20 != 19) continue;
    PolyMesh a, b;
    std::vector<Shell::FaceSource> sa, sb;
    incremental.buildMesh(grid, a, sa);
    Shell fresh;
    fresh.rebuild(grid);
    fresh.buildMesh(grid, b, sb);
    MeshStats s = analyze(a);
    REQUIRE(s.faces == analyze(b).faces);
    REQUIRE(s.vertices == analyze(b).vertices);
    REQUIRE(s.closed);
    REQUIRE(s.manifold);
    REQUIRE(s.oriented);
    REQUIRE(s.volume == Approx(double(grid.size())).margin(1e-9));
    for (long chi : shellEulerCharacteristics(a)) {
      REQUIRE(chi <= 2);
      REQUIRE(chi % 2 == 0);
    }
    REQUIRE(sortedPositions(a.positions) == sortedPositions(b.positions));
  }
}

TEST_CASE("separate boxes are genus-0 shells: Euler characteristic 2 per shell", "[shell][random]") {
  std::mt19937 rng(GENERATE(21u, 22u, 23u));
  CubeGrid grid;
  int shells = 0;
  // Boxes on a coarse lattice with gaps between them, each of random size.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      if (rng() % 3 == 0) continue;
      glm::ivec3 size{1 + int(rng() % 3), 1 + int(rng() % 3), 1 + int(rng() % 3)};
      for (int x = 0; x < size.x; ++x)
        for (int y = 0; y < size.y; ++y)
          for (int z = 0; z < size.z; ++z) grid.put(cubeWith({i * 5 + x, y, j * 5 + z}, Preset::Block));
      ++shells;
    }
  PolyMesh m = shellMesh(grid);
  MeshStats s = analyze(m);
  CHECK(s.shells == size_t(shells));
  CHECK(s.eulerCharacteristic() == 2 * shells);
  requireSound(m, grid.size());
}

TEST_CASE("every small dense cube arrangement gives a closed, manifold, oriented shell", "[shell][random]") {
  // Random fillings of a 5x4x4 block: edge and corner contacts in every combination.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<glm::ivec3> cells;
    int density = 20 + int(rng() % 60);
    for (int x = 0; x < 5; ++x)
      for (int y = 0; y < 4; ++y)
        for (int z = 0; z < 4; ++z)
          if (int(rng() % 100) < density) cells.push_back({x, y, z});
    CubeGrid grid = gridOf(cells);
    PolyMesh m = shellMesh(grid);
    MeshStats s = analyze(m);
    INFO("trial " << trial);
    REQUIRE(s.closed);
    REQUIRE(s.manifold);
    REQUIRE(s.oriented);
    REQUIRE(s.volume == Approx(double(grid.size())).margin(1e-9));
    for (long chi : shellEulerCharacteristics(m)) REQUIRE((chi <= 2 && chi % 2 == 0));
  }
}

TEST_CASE("two cubes touching along an edge but joined around both its ends", "[shell]") {
  // Found by fuzzing: (1,0,1) and (1,1,2) touch along the x-edge (1..2, 1, 2), and the other cubes
  // connect them around both ends. Splitting there would give two edges between the same two
  // vertices, so the edge is joined instead.
  CubeGrid grid = gridOf({{0, 0, 1}, {0, 1, 1}, {0, 1, 2}, {1, 0, 1}, {1, 1, 2}, {2, 0, 1}, {2, 1, 1}, {2, 1, 2}});
  requireSound(shellMesh(grid), 8);
}

TEST_CASE("a model spread over a huge box (the rebuild's sparse lookups) has the shells of its parts", "[shell]") {
  // The same cluster with edge and corner contacts, once near the origin and once far away:
  // a box of about 10^16 cells, too big for the rebuild's bit per cell.
  const std::vector<glm::ivec3> cluster{{0, 0, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 0}, {2, 2, 2}, {3, 2, 2}};
  CubeGrid one, both;
  for (const glm::ivec3& c : cluster) {
    one.put(cubeWith(c, Preset::Block));
    both.put(cubeWith(c, Preset::Block));
    both.put(cubeWith(c + glm::ivec3(200000, -200000, 100000), Preset::Block));
  }
  const MeshStats a = analyze(shellMesh(one)), b = analyze(shellMesh(both));
  CHECK(b.faces == 2 * a.faces);
  CHECK(b.vertices == 2 * a.vertices);
  CHECK(b.closed);
  CHECK(b.manifold);
  CHECK(b.volume == Approx(2.0 * double(cluster.size())));
}

TEST_CASE("a rebuild in steps gives the slots of a rebuild in one go", "[shell]") {
  std::mt19937 rng(7);
  CubeGrid grid;  // half the cells of a 24^3 block (about 6,900 cubes: two steps and a bit)
  for (int z = 0; z < 24; ++z)
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x)
        if (rng() % 2) grid.put(cubeWith({x, y, z}, Preset::Sphere));
  Shell whole, stepped;
  whole.rebuild(grid);
  stepped.beginRebuild(grid);
  int steps = 0;
  double progress = 0;
  while (!stepped.continueRebuild(grid, 0.0)) {
    ++steps;
    REQUIRE(stepped.rebuilding());
    REQUIRE(stepped.rebuildProgress() > progress);
    progress = stepped.rebuildProgress();
  }
  CHECK(steps == 1);  // 4,096 cubes between two looks at the clock
  CHECK_FALSE(stepped.rebuilding());
  CHECK(stepped.rebuildProgress() == 1.0);
  REQUIRE(stepped.faceSlotCount() == whole.faceSlotCount());
  REQUIRE(stepped.vertexSlotCount() == whole.vertexSlotCount());
  for (uint32_t s = 0; s < whole.faceSlotCount(); ++s) {
    REQUIRE(stepped.faceAlive(s) == whole.faceAlive(s));
    REQUIRE(stepped.faceVerts(s) == whole.faceVerts(s));
    REQUIRE(stepped.faceSource(s).cell == whole.faceSource(s).cell);
    REQUIRE(stepped.faceSource(s).dir == whole.faceSource(s).dir);
  }
  for (uint32_t v = 0; v < whole.vertexSlotCount(); ++v) REQUIRE(stepped.vertexPoint(v) == whole.vertexPoint(v));
  CHECK(stepped.changedFaceSlots() == whole.changedFaceSlots());

  SECTION("an update finishes a rebuild under way first") {
    Shell s;
    s.beginRebuild(grid);
    REQUIRE_FALSE(s.continueRebuild(grid, 0.0));
    grid.put(cubeWith({30, 0, 0}, Preset::Sphere));
    s.update(grid, {{30, 0, 0}});
    PolyMesh m;
    std::vector<Shell::FaceSource> sources;
    s.buildMesh(grid, m, sources);
    requireSound(m, grid.size());
  }
}
