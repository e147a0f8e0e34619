#include <catch2/catch.hpp>

#include <random>

#include <glm/geometric.hpp>

#include "core_test_util.h"
#include "render/picking.h"
#include "render/view.h"

using namespace bl;
using namespace bl::test;

// Nearest hit by testing every fan triangle (Möller-Trumbore), the reference for the BVH.
static std::optional<std::pair<uint32_t, float>> bruteForce(const PolyMesh& m, glm::vec3 o, glm::vec3 d) {
  std::optional<std::pair<uint32_t, float>> best;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const uint32_t* v = m.faceCorners(f);
    for (uint32_t i = 1; i + 1 < m.faceSize(f); ++i) {
      glm::vec3 a(m.positions[v[0]]), b(m.positions[v[i]]), c(m.positions[v[i + 1]]);
      glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
      float det = glm::dot(e1, p);
      if (std::abs(det) < 1e-12f) continue;
      glm::vec3 s = o - a;
      float u = glm::dot(s, p) / det;
      glm::vec3 q = glm::cross(s, e1);
      float w = glm::dot(d, q) / det;
      float t = glm::dot(e2, q) / det;
      if (u < 0 || w < 0 || u + w > 1 || t <= 0) continue;
      if (!best || t < best->second) best = std::make_pair(uint32_t(f), t);
    }
  }
  return best;
}

TEST_CASE("picking: the BVH finds the same nearest face as testing every triangle", "[view]") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coord(0, 4);
  std::vector<glm::ivec3> cells;
  for (int i = 0; i < 40; ++i) cells.push_back({coord(rng), coord(rng), coord(rng)});
  PolyMesh m = subdivide(shellMesh(gridOf(cells, Preset::Sphere)), 2);
  render::MeshBvh bvh;
  bvh.build(m);
  REQUIRE(bvh.triangleCount() == analyze(m).triangles);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    glm::vec3 origin = glm::vec3(2.5f) + 12.0f * glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)));
    glm::vec3 aim = glm::vec3(2.5f) + 2.5f * glm::vec3(unit(rng), unit(rng), unit(rng));
    glm::vec3 dir = glm::normalize(aim - origin);
    auto expect = bruteForce(m, origin, dir);
    auto got = bvh.raycast(origin, dir);
    REQUIRE(bool(expect) == bool(got));
    if (!got) continue;
    ++hits;
    CHECK(got->t == Approx(expect->second).margin(1e-4));
    // The same face, or one at the same distance (a ray through a shared edge).
    if (got->face != expect->first) CHECK(std::abs(got->t - expect->second) < 1e-4f);
  }
  CHECK(hits > 150);
}

TEST_CASE("picking: a tree refitted after vertices moved answers as one built anew", "[view][post]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coord(0, 4);
  std::vector<glm::ivec3> cells;
  for (int i = 0; i < 40; ++i) cells.push_back({coord(rng), coord(rng), coord(rng)});
  PolyMesh m = subdivide(shellMesh(gridOf(cells, Preset::Sphere)), 1);
  render::MeshBvh refitted;
  refitted.build(m);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int round = 0; round < 5; ++round) {
    // Some vertices pulled far out (the boxes up to the root must grow), the faces around them refitted.
    std::vector<uint8_t> touched(m.faceCount(), 0);
    for (int i = 0; i < 20; ++i) {
      const uint32_t v = uint32_t(rng() % m.vertexCount());
      m.positions[v] += glm::dvec3(3.0 * unit(rng), 3.0 * unit(rng), 3.0 * unit(rng));
      for (size_t f = 0; f < m.faceCount(); ++f)
        for (uint32_t k = 0; k < m.faceSize(f); ++k) touched[f] |= m.faceCorners(f)[k] == v;
    }
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < touched.size(); ++f)
      if (touched[f]) faces.push_back(f);
    refitted.refit(m, faces);
    render::MeshBvh fresh;
    fresh.build(m);
    CHECK(refitted.lo() == fresh.lo());
    CHECK(refitted.hi() == fresh.hi());
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 origin = glm::vec3(2.5f) + 14.0f * glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)));
      const glm::vec3 dir = glm::normalize(glm::vec3(2.5f) + 4.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - origin);
      const auto a = refitted.raycast(origin, dir), b = fresh.raycast(origin, dir);
      const auto c = bruteForce(m, origin, dir);
      REQUIRE(bool(a) == bool(b));
      REQUIRE(bool(a) == bool(c));
      if (a) CHECK(a->t == Approx(c->second).margin(1e-4));
    }
  }
}

TEST_CASE("picking: a mesh tree built over many steps answers as one built at once", "[view][post]") {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> coord(0, 5);
  std::vector<glm::ivec3> cells;
  for (int i = 0; i < 60; ++i) cells.push_back({coord(rng), coord(rng), coord(rng)});
  const PolyMesh m = subdivide(shellMesh(gridOf(cells, Preset::Sphere)), 2);
  render::MeshBvh whole, stepped;
  whole.build(m);
  auto held = std::make_shared<const PolyMesh>(m);
  stepped.beginBuild(held);
  CHECK(held.use_count() == 2);  // held while it is copied
  int steps = 0;
  while (!stepped.continueBuild(0.0)) {  // one piece of the copy, then one node, a step
    CHECK_FALSE(stepped.raycast(glm::vec3(3, 3, 20), glm::vec3(0, 0, -1)).has_value());  // nothing picked meanwhile
    ++steps;
  }
  CHECK(steps > 100);
  CHECK_FALSE(stepped.building());
  CHECK(held.use_count() == 1);  // and let go
  CHECK(stepped.lo() == whole.lo());
  CHECK(stepped.hi() == whole.hi());
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 origin = glm::vec3(3.0f) + 14.0f * glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)));
    const glm::vec3 dir = glm::normalize(glm::vec3(3.0f) + 3.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - origin);
    const auto a = whole.raycast(origin, dir), b = stepped.raycast(origin, dir);
    REQUIRE(bool(a) == bool(b));
    if (a) CHECK((a->face == b->face && a->t == b->t));
  }
}

TEST_CASE("picking: a mesh moved in place while its tree is under way, then refitted, answers as a fresh tree", "[view][post]") {
  std::mt19937 rng(10);
  std::uniform_int_distribution<int> coord(0, 4);
  std::vector<glm::ivec3> cells;
  for (int i = 0; i < 40; ++i) cells.push_back({coord(rng), coord(rng), coord(rng)});
  auto mesh = std::make_shared<PolyMesh>(subdivide(shellMesh(gridOf(cells, Preset::Sphere)), 2));
  render::MeshBvh tree;
  tree.beginBuild(mesh);
  for (int i = 0; i < 3; ++i) REQUIRE_FALSE(tree.continueBuild(0.0));  // part of the copy made
  // A local edit meanwhile (as a post-processing move): every vertex above y = 2 up by 0.7.
  std::vector<uint8_t> moved(mesh->vertexCount(), 0);
  for (size_t v = 0; v < mesh->vertexCount(); ++v)
    if (mesh->positions[v].y > 2.0) {
      mesh->positions[v].y += 0.7;
      moved[v] = 1;
    }
  std::vector<uint32_t> faces;
  for (uint32_t f = 0; f < mesh->faceCount(); ++f)
    for (uint32_t i = 0; i < mesh->faceSize(f); ++i)
      if (moved[mesh->faceCorners(f)[i]]) {
        faces.push_back(f);
        break;
      }
  REQUIRE(tree.continueBuild(std::numeric_limits<double>::infinity()));
  tree.refit(*mesh, faces);
  render::MeshBvh fresh;
  fresh.build(*mesh);
  CHECK(tree.lo() == fresh.lo());
  CHECK(tree.hi() == fresh.hi());
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  size_t hits = 0;
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 origin = glm::vec3(2.5f) + 14.0f * glm::normalize(glm::vec3(unit(rng), unit(rng), unit(rng)));
    const glm::vec3 dir = glm::normalize(glm::vec3(2.5f) + 3.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - origin);
    const auto a = tree.raycast(origin, dir), b = fresh.raycast(origin, dir);
    REQUIRE(bool(a) == bool(b));
    if (a) {
      CHECK(a->t == Approx(b->t).margin(1e-5));
      ++hits;
    }
  }
  CHECK(hits > 100);
}

TEST_CASE("picking: visibility of a point seen from the eye", "[view]") {
  PolyMesh m = shellMesh(gridOf({{0, 0, 0}}));
  render::MeshBvh bvh;
  bvh.build(m);
  glm::vec3 eye(0.5f, 0.5f, 5.0f);
  CHECK(bvh.visible(eye, {0.5f, 0.5f, 1.0f}));    // the front face's centre
  CHECK(!bvh.visible(eye, {0.5f, 0.5f, 0.0f}));   // the back face's centre, behind the cube
}

TEST_CASE("camera: a projected point lies on the ray through its pixel", "[view]") {
  render::Camera cam;
  cam.viewport = {1280, 800};
  cam.target = {1, 2, 3};
  cam.orbit(0.3f, 0.2f);
  for (glm::vec3 p : {glm::vec3(1, 2, 3), glm::vec3(4, 0, -2), glm::vec3(-3, 5, 1)}) {
    glm::vec3 px = cam.project(p);
    glm::vec3 o, d;
    cam.ray({px.x, px.y}, o, d);
    glm::vec3 toP = p - o;
    float off = glm::length(toP - glm::dot(toP, d) * d);  // distance of p from the ray
    INFO("point " << p.x << " " << p.y << " " << p.z);
    CHECK(off < 1e-3f * glm::length(toP));
  }
}

TEST_CASE("picking the live surface: the slot BVH finds what testing every triangle finds, after local edits",
          "[view][live]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(0, 5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  CubeGrid grid;
  for (int i = 0; i < 60; ++i) grid.put(cubeWith({coord(rng), coord(rng), coord(rng)}, i % 2 ? Preset::Sphere : Preset::Block));
  Shell shell;
  shell.rebuild(grid);
  LiveSurface live;
  live.build(shell, grid, 2);
  render::SurfaceBvh bvh;
  bvh.build(live);
  for (int round = 0; round < 12; ++round) {
    // A local edit, then the boxes of the slots it changed are refitted (as the view does).
    const glm::ivec3 cell(coord(rng), coord(rng), coord(rng));
    if (grid.occupied(cell))
      grid.remove(cell);
    else
      grid.put(cubeWith(cell, Preset::Sphere));
    shell.update(grid, {cell});
    live.update(shell, grid);
    if (live.lastWasBuild())
      bvh.build(live);
    else
      bvh.refit(live, live.changedBaseSlots());
    PolyMesh shown;
    live.toPolyMesh(shown);
    // Surface faces in slot order are the compact mesh's faces in order.
    std::vector<uint32_t> compactOf(live.faceSlots(), UINT32_MAX);
    for (uint32_t f = 0, k = 0; f < live.faceSlots(); ++f)
      if (live.faceAlive(f)) compactOf[f] = k++;
    for (int ray = 0; ray < 40; ++ray) {
      const glm::vec3 origin(3.0f + 9.0f * unit(rng), 3.0f + 9.0f * unit(rng), 3.0f + 9.0f * unit(rng));
      const glm::vec3 dir = glm::normalize(glm::vec3(3.0f) + 2.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - origin);
      const auto expected = bruteForce(shown, origin, dir);
      const auto hit = bvh.raycast(origin, dir);
      REQUIRE(hit.has_value() == expected.has_value());
      if (!hit) continue;
      CHECK(hit->t == Approx(expected->second).margin(1e-4));
      CHECK(hit->t <= expected->second + 1e-6f);  // never a farther face than the nearest
      if (std::abs(hit->t - expected->second) < 1e-6f) CHECK(compactOf[hit->face] == expected->first);
    }
  }
  CHECK(bvh.refitsSinceBuild() > 0);
}

TEST_CASE("picking the live surface: a tree built over many steps answers as one built at once", "[view][live]") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coord(0, 9);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  CubeGrid grid;
  for (int i = 0; i < 400; ++i) grid.put(cubeWith({coord(rng), coord(rng), coord(rng)}, Preset::Sphere));
  Shell shell;
  shell.rebuild(grid);
  LiveSurface live;
  live.build(shell, grid, 1);
  render::SurfaceBvh whole, stepped;
  whole.build(live);
  stepped.beginBuild(live);
  int steps = 0;
  double progress = 0.0;
  while (!stepped.continueBuild(0.0)) {  // the least share per call: the slots' sort, or 256 splits
    ++steps;
    CHECK(stepped.building());
    CHECK(stepped.empty());  // answers nothing while under way
    CHECK(!stepped.raycast(glm::vec3(5.0f, 20.0f, 5.0f), glm::vec3(0.0f, -1.0f, 0.0f)));
    CHECK(stepped.buildProgress() >= progress);
    progress = stepped.buildProgress();
  }
  CHECK(steps > 3);
  CHECK(!stepped.building());
  CHECK(stepped.buildProgress() == 1.0);
  CHECK(stepped.lo() == whole.lo());
  CHECK(stepped.hi() == whole.hi());
  for (int ray = 0; ray < 200; ++ray) {
    const glm::vec3 origin(5.0f + 15.0f * unit(rng), 5.0f + 15.0f * unit(rng), 5.0f + 15.0f * unit(rng));
    const glm::vec3 dir = glm::normalize(glm::vec3(5.0f) + 4.0f * glm::vec3(unit(rng), unit(rng), unit(rng)) - origin);
    const auto a = whole.raycast(origin, dir), b = stepped.raycast(origin, dir);
    REQUIRE(a.has_value() == b.has_value());
    if (!a) continue;
    CHECK(a->face == b->face);
    CHECK(a->t == b->t);
  }
}
