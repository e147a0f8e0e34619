#include <catch2/catch.hpp>

#include <map>

#include "core/subdiv/rules.h"
#include "core_test_util.h"

#ifdef BL_HAVE_OPENSUBDIV
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#endif

using namespace bl;
using namespace bl::test;

// The level-1 vertex of `mesh` nearest to `p` (the child layout is [vertex | edge | face points]).
static glm::dvec3 nearest(const PolyMesh& mesh, const glm::dvec3& p) {
  glm::dvec3 best = mesh.positions[0];
  for (const auto& q : mesh.positions)
    if (glm::length(q - p) < glm::length(best - p)) best = q;
  return best;
}

static void checkVec(const glm::dvec3& a, const glm::dvec3& b) {
  CHECK(a.x == Approx(b.x).margin(1e-9));
  CHECK(a.y == Approx(b.y).margin(1e-9));
  CHECK(a.z == Approx(b.z).margin(1e-9));
}

// Lone unit cube [0,1]^3, one level: corner (1,1,1), edge (1,1,0)-(1,1,1), face x = 1
// (../shared/docs/subdivision.md).
TEST_CASE("one level on a lone cube gives the documented points for every preset", "[subdiv]") {
  struct Expect {
    Preset preset;
    glm::dvec3 corner, edge, face;
  };
  const Expect table[] = {
      {Preset::Block, {1, 1, 1}, {1, 1, 0.5}, {1, 0.5, 0.5}},
      {Preset::Sphere, {7.0 / 9, 7.0 / 9, 7.0 / 9}, {0.875, 0.875, 0.5}, {1, 0.5, 0.5}},
      {Preset::Octahedron, {2.0 / 3, 2.0 / 3, 2.0 / 3}, {0.75, 0.75, 0.5}, {1, 0.5, 0.5}},
  };
  for (const Expect& e : table) {
    INFO(presetName(e.preset));
    PolyMesh base = shellMesh(gridOf({{0, 0, 0}}, e.preset));
    PolyMesh l1 = subdivide(base, 1);
    REQUIRE(l1.vertexCount() == 8 + 12 + 6);
    REQUIRE(l1.faceCount() == 24);
    // The vertex point of corner (1,1,1) is child vertex of the same index.
    uint32_t corner = 0;
    for (uint32_t v = 0; v < base.vertexCount(); ++v)
      if (base.positions[v] == glm::dvec3(1, 1, 1)) corner = v;
    checkVec(l1.positions[corner], e.corner);
    checkVec(nearest(l1, e.edge), e.edge);
    checkVec(nearest(l1, e.face), e.face);
  }
}

TEST_CASE("the vertex factor is the thesis's linear formula on a lone cube, for every value", "[subdiv]") {
  for (double fV : {0.0, 0.1, 0.3, 1.0 / 3.0, 0.5, 0.8, 1.0}) {
    CubeGrid g;
    Cube c = cubeWith({0, 0, 0}, Preset::Sphere);
    for (FaceAttr& f : c.faces) f.factors.vertex = float(fV);
    g.put(c);
    PolyMesh base = shellMesh(g);
    PolyMesh l1 = subdivide(base, 1);
    uint32_t corner = 0;
    for (uint32_t v = 0; v < base.vertexCount(); ++v)
      if (base.positions[v] == glm::dvec3(1, 1, 1)) corner = v;
    // V' = fV V + (1 - fV) F with F = (2/3, 2/3, 2/3) (4.12).
    double expect = double(float(fV)) * 1.0 + (1.0 - double(float(fV))) * 2.0 / 3.0;
    INFO("fV = " << fV);
    CHECK(l1.positions[corner].x == Approx(expect).margin(1e-6));
  }
}

TEST_CASE("the face factor pulls the face point toward the cube centre (4.13)", "[subdiv]") {
  CubeGrid g;
  Cube c = cubeWith({0, 0, 0}, Preset::Block);
  for (FaceAttr& f : c.faces) f.factors.face = 0.5f;
  g.put(c);
  PolyMesh l1 = subdivide(shellMesh(g), 1);
  // Face x = 1: centroid (1, .5, .5), centre (.5, .5, .5): halfway is (.75, .5, .5).
  checkVec(nearest(l1, {0.75, 0.5, 0.5}), {0.75, 0.5, 0.5});
}

TEST_CASE("faces that are not smooth are subdivided simply whatever their factors", "[subdiv]") {
  CubeGrid g;
  Cube c = cubeWith({0, 0, 0}, Preset::Sphere);
  for (FaceAttr& f : c.faces) f.smooth = false;
  g.put(c);
  PolyMesh l2 = subdivide(shellMesh(g), 2);
  for (const auto& p : l2.positions) {
    bool onSurface = p.x == Approx(0) || p.x == Approx(1) || p.y == Approx(0) || p.y == Approx(1) || p.z == Approx(0) || p.z == Approx(1);
    CHECK(onSurface);
  }
}

TEST_CASE("an edge between faces of different shapes takes the mean of their contributions (6.1)", "[subdiv]") {
  // One cube: the top face is block, the front face octahedron; their shared edge (0,1,1)-(1,1,1).
  CubeGrid g;
  Cube c = cubeWith({0, 0, 0}, Preset::Block);
  c.faces[Front].factors = presetFactors(Preset::Octahedron);
  g.put(c);
  PolyMesh l1 = subdivide(shellMesh(g), 1);
  // fE mean = 0.5: 0.5 * midpoint (0.5, 1, 1) + 0.5 * mean of face points ((.5,1,.5) + (.5,.5,1))/2.
  glm::dvec3 expect = 0.5 * glm::dvec3(0.5, 1, 1) + 0.5 * glm::dvec3(0.5, 0.75, 0.75);
  checkVec(nearest(l1, expect), expect);
}

TEST_CASE("octahedron stops changing after the first level; block never changes", "[subdiv]") {
  PolyMesh base = shellMesh(gridOf({{0, 0, 0}}, Preset::Octahedron));
  PolyMesh l1 = subdivide(base, 1), l2 = subdivide(base, 2);
  // Level 2 subdivides the octahedron simply: every level-1 position stays.
  for (uint32_t v = 0; v < l1.vertexCount(); ++v) checkVec(l2.positions[v], l1.positions[v]);
  MeshStats s1 = analyze(l1), s2 = analyze(l2);
  CHECK(s2.volume == Approx(s1.volume).margin(1e-9));
  PolyMesh block = subdivide(shellMesh(gridOf({{0, 0, 0}})), 3);
  CHECK(analyze(block).volume == Approx(1.0).margin(1e-9));
}

TEST_CASE("subdivision keeps the shell closed, manifold and oriented", "[subdiv]") {
  PolyMesh base = shellMesh(gridOf({{0, 0, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 1}}, Preset::Sphere));
  for (int level = 1; level <= 3; ++level) {
    MeshStats s = analyze(subdivide(base, level));
    CHECK(s.closed);
    CHECK(s.manifold);
    CHECK(s.oriented);
    CHECK(s.volume > 0);
    CHECK(s.faces == base.faceCount() * (size_t(1) << (2 * level)));
  }
}

TEST_CASE("two cubes in a row, sphere preset: the four valence-4 vertices by hand", "[subdiv]") {
  // Vertex V = (1,0,0) of the former shared face x = 1: n = 4 edges (to (0,0,0), (2,0,0), (1,1,0), (1,0,1)),
  // 4 faces: bottom and back of both cubes. Face points (centroids): bottoms (0.5,0,0.5), (1.5,0,0.5);
  // backs (0.5,0.5,0), (1.5,0.5,0). F = (1, 0.25, 0.25). Edge midpoints: (0.5,0,0), (1.5,0,0), (1,0.5,0),
  // (1,0,0.5): R = (1, 0.125, 0.125). CC = (F + 2R + V)/4 = (1, 0.125, 0.125).
  PolyMesh base = shellMesh(gridOf({{0, 0, 0}, {1, 0, 0}}, Preset::Sphere));
  PolyMesh l1 = subdivide(base, 1);
  for (uint32_t v = 0; v < base.vertexCount(); ++v)
    if (base.positions[v] == glm::dvec3(1, 0, 0)) checkVec(l1.positions[v], {1, 0.125, 0.125});
}


namespace {
// refine() step by step: the reference subdivide() must equal.
PolyMesh refineSteps(const PolyMesh& base, int levels) {
  PolyMesh m = base;
  for (int step = 1; step <= levels; ++step) m = refine(m, Topology::build(m), step);
  return m;
}

void requireSameAsRefine(const PolyMesh& base, int levels) {
  INFO("level " << levels);
  const PolyMesh fast = subdivide(base, levels), reference = refineSteps(base, levels);
  REQUIRE(validateMesh(fast).ok());
  REQUIRE(fast.vertexCount() == reference.vertexCount());
  REQUIRE(fast.faceStart == reference.faceStart);
  REQUIRE(fast.cornerOnBaseEdge == reference.cornerOnBaseEdge);
  const Canonical a = canonical(fast), b = canonical(reference);
  REQUIRE(a.corners == b.corners);
  size_t off = 0;
  for (size_t v = 0; v < a.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) off += std::abs(a.positions[v][k] - b.positions[v][k]) > 1e-12 * std::max(1.0, std::abs(b.positions[v][k]));
  CHECK(off == 0);
  for (size_t f = 0; f < fast.faceCount(); ++f) {
    REQUIRE(fast.faces[f].source == reference.faces[f].source);
    REQUIRE(fast.faces[f].color == reference.faces[f].color);
    REQUIRE(fast.faces[f].smooth == reference.faces[f].smooth);
  }
}

FaceData randomFace(std::mt19937& rng, int32_t source) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  FaceData d;
  d.smooth = unit(rng) < 0.8f;
  d.factors = {unit(rng), unit(rng), unit(rng)};
  d.color = {unit(rng), unit(rng), unit(rng), 1.0f};
  d.source = source;
  return d;
}
}  // namespace

TEST_CASE("subdivide() is refine() step by step on cube shells of mixed shapes", "[subdiv]") {
  std::mt19937 rng(GENERATE(21u, 22u, 23u));
  std::uniform_int_distribution<int> coord(0, 3), preset(0, 2);
  CubeGrid g;
  for (int i = 0; i < 20; ++i) {
    Cube c = cubeWith({coord(rng), coord(rng), coord(rng)}, Preset(preset(rng)));
    c.faces[size_t(preset(rng))].smooth = preset(rng) != 0;
    c.faces[size_t(preset(rng))].factors = {0.3f, 0.7f, 0.2f};
    g.put(c);
  }
  const PolyMesh base = shellMesh(g);
  for (int level = 1; level <= 3; ++level) requireSameAsRefine(base, level);
}

TEST_CASE("subdivide() is refine() step by step on imported meshes: n-gons, open borders, fins, bow ties", "[subdiv]") {
  std::mt19937 rng(GENERATE(31u, 32u, 33u));
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  PolyMesh m;
  // An open 5 x 4 patch of quads, some split into triangles, one pair merged into a hexagon.
  const int w = 5, h = 4;
  for (int y = 0; y <= h; ++y)
    for (int x = 0; x <= w; ++x) m.addVertex({x + jitter(rng), y + jitter(rng), jitter(rng)});
  auto at = [&](int x, int y) { return uint32_t(y * (w + 1) + x); };
  int32_t source = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x == 1 && y == 1) {  // a hexagon over two cells
        const uint32_t hex[6] = {at(1, 1), at(2, 1), at(3, 1), at(3, 2), at(2, 2), at(1, 2)};
        m.addFace(hex, 6, randomFace(rng, source++));
        continue;
      }
      if (x == 2 && y == 1) continue;
      const uint32_t q[4] = {at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1)};
      if ((x + y + int(rng() % 3)) % 3 == 0) {
        const uint32_t t0[3] = {q[0], q[1], q[2]}, t1[3] = {q[0], q[2], q[3]};
        m.addFace(t0, 3, randomFace(rng, source++));
        m.addFace(t1, 3, randomFace(rng, source++));
      } else {
        m.addFace(q, 4, randomFace(rng, source++));
      }
    }
  // A fin: a third face on the inner edge (4,1)-(4,2) (non-manifold), a bow tie at (5,4),
  // and a vertex no face uses.
  const uint32_t top = m.addVertex({4.0, 1.5, 1.0});
  const uint32_t fin[3] = {at(4, 1), at(4, 2), top};
  m.addFace(fin, 3, randomFace(rng, source++));
  const uint32_t b0 = m.addVertex({6, 4, 0}), b1 = m.addVertex({6, 5, 0.3});
  const uint32_t tie[3] = {at(w, h), b0, b1};
  m.addFace(tie, 3, randomFace(rng, source++));
  m.addVertex({9, 9, 9});
  REQUIRE(validateMesh(m).ok());
  for (int level = 1; level <= 3; ++level) requireSameAsRefine(m, level);
}

#ifdef BL_HAVE_OPENSUBDIV
// Textbook Catmull-Clark by OpenSubdiv (Far), the independent implementation.
namespace {
struct OsdVertex {
  double p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdVertex& src, float w) {
    for (int i = 0; i < 3; ++i) p[i] += double(w) * src.p[i];
  }
};

std::vector<glm::dvec3> openSubdiv(const PolyMesh& m, int levels) {
  using namespace OpenSubdiv;
  std::vector<int> counts, indices;
  for (size_t f = 0; f < m.faceCount(); ++f) counts.push_back(int(m.faceSize(f)));
  for (uint32_t c : m.corners) indices.push_back(int(c));
  Far::TopologyDescriptor desc;
  desc.numVertices = int(m.vertexCount());
  desc.numFaces = int(m.faceCount());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  Sdc::Options options;
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, options)));
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  std::vector<OsdVertex> verts(refiner->GetNumVerticesTotal());
  for (size_t v = 0; v < m.vertexCount(); ++v)
    for (int i = 0; i < 3; ++i) verts[v].p[i] = m.positions[v][i];
  Far::PrimvarRefiner primvar(*refiner);
  OsdVertex* src = verts.data();
  for (int level = 1; level <= levels; ++level) {
    OsdVertex* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  std::vector<glm::dvec3> out;
  for (int v = 0; v < refiner->GetLevel(levels).GetNumVertices(); ++v) out.push_back({src[v].p[0], src[v].p[1], src[v].p[2]});
  return out;
}

void requireSamePoints(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b, double tol) {
  REQUIRE(a.size() == b.size());
  // Each point of one set must have a point of the other within tol, and vice versa
  // (a matching by position; the two implementations number vertices differently).
  double worst = 0;
  auto farthest = [](const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    std::vector<glm::dvec3> sorted = to;
    std::sort(sorted.begin(), sorted.end(), [](const glm::dvec3& p, const glm::dvec3& q) { return p.x < q.x; });
    double far = 0;
    for (const glm::dvec3& p : from) {
      double best = 1e30;
      auto it = std::lower_bound(sorted.begin(), sorted.end(), p.x - 1e-3, [](const glm::dvec3& q, double x) { return q.x < x; });
      for (; it != sorted.end() && it->x <= p.x + 1e-3; ++it) best = std::min(best, glm::length(*it - p));
      far = std::max(far, best);
    }
    return far;
  };
  worst = std::max(farthest(a, b), farthest(b, a));
  INFO("largest difference " << worst);
  REQUIRE(worst < tol);
}
}  // namespace

TEST_CASE("sphere preset equals OpenSubdiv's Catmull-Clark: two cubes in a row", "[subdiv][opensubdiv]") {
  PolyMesh base = shellMesh(gridOf({{0, 0, 0}, {1, 0, 0}}, Preset::Sphere));
  for (int level = 1; level <= 4; ++level) requireSamePoints(subdivide(base, level).positions, openSubdiv(base, level), 1e-6);
}

TEST_CASE("sphere preset equals OpenSubdiv where cubes touch along edges, at corners, around holes", "[subdiv][opensubdiv]") {
  const std::vector<std::vector<glm::ivec3>> models = {
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},                       // L: valence 5 and 3
      {{0, 0, 0}, {1, 1, 0}},                                  // edge contact
      {{0, 0, 0}, {1, 1, 1}},                                  // corner contact
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {2, 0, 1}, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}},  // ring
  };
  for (size_t i = 0; i < models.size(); ++i) {
    INFO("model " << i);
    PolyMesh base = shellMesh(gridOf(models[i], Preset::Sphere));
    for (int level = 1; level <= 3; ++level) requireSamePoints(subdivide(base, level).positions, openSubdiv(base, level), 1e-6);
  }
}

TEST_CASE("sphere preset equals OpenSubdiv at every level and irregular valences", "[subdiv][opensubdiv]") {
  std::mt19937 rng(GENERATE(11u, 12u, 13u, 14u, 15u));
  std::uniform_int_distribution<int> coord(0, 3);
  std::vector<glm::ivec3> cells;
  for (int i = 0; i < 25; ++i) cells.push_back({coord(rng), coord(rng), coord(rng)});
  PolyMesh base = shellMesh(gridOf(cells, Preset::Sphere));
  for (int level = 1; level <= 3; ++level) requireSamePoints(subdivide(base, level).positions, openSubdiv(base, level), 1e-6);
}
#endif

#include "core/mesh/normals.h"

TEST_CASE("shading normals: flat faces flat, smooth blocks crisp at 90 degrees, spheres smooth", "[normals]") {
  PolyMesh block = shellMesh(gridOf({{0, 0, 0}}, Preset::Block));
  std::vector<glm::vec3> n = cornerNormals(block);
  for (size_t f = 0; f < block.faceCount(); ++f)
    for (uint32_t c = block.faceStart[f]; c < block.faceStart[f + 1]; ++c)
      CHECK(glm::length(glm::dvec3(n[c]) - block.normal(f)) < 1e-6);
  PolyMesh sphere = subdivide(shellMesh(gridOf({{0, 0, 0}}, Preset::Sphere)), 3);
  n = cornerNormals(sphere);
  // Corners that share a vertex share one normal, pointing away from the centre.
  for (uint32_t c = 0; c < sphere.corners.size(); ++c) {
    glm::dvec3 out = glm::normalize(sphere.positions[sphere.corners[c]] - glm::dvec3(0.5));
    CHECK(glm::dot(glm::dvec3(n[c]), out) > 0.95);
  }
  sphere.faces[0].smooth = false;
  n = cornerNormals(sphere);
  CHECK(glm::length(glm::dvec3(n[0]) - sphere.normal(0)) < 1e-6);
}

TEST_CASE("shading normals at some corners only are those of all corners, bit for bit", "[normals]") {
  PolyMesh m = subdivide(shellMesh(gridOf({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, Preset::Sphere)), 2);
  for (size_t f = 0; f < m.faceCount(); f += 7) m.faces[f].smooth = false;
  m.positions[5] += glm::dvec3(0.3, -0.2, 0.1);
  const VertexCorners vc = vertexCorners(m);
  std::vector<uint32_t> cornerFace(m.corners.size());
  for (uint32_t f = 0; f < m.faceCount(); ++f)
    for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) cornerFace[c] = f;
  std::vector<uint32_t> some;
  for (uint32_t c = 0; c < m.corners.size(); c += 3) some.push_back(c);
  const std::vector<glm::vec3> all = cornerNormals(m, vc), local = cornerNormalsAt(m, vc, cornerFace, some);
  REQUIRE(local.size() == some.size());
  for (size_t i = 0; i < some.size(); ++i) REQUIRE(local[i] == all[some[i]]);
}
