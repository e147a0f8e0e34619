#include "core/mesh/poly_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

namespace bl {

void PolyMesh::addFace(const uint32_t* verts, uint32_t n, const FaceData& data, bool onBaseEdges) {
  corners.insert(corners.end(), verts, verts + n);
  cornerOnBaseEdge.insert(cornerOnBaseEdge.end(), n, onBaseEdges ? 1 : 0);
  faceStart.push_back(uint32_t(corners.size()));
  faces.push_back(data);
}

void PolyMesh::reserve(size_t nv, size_t nf, size_t nc) {
  positions.reserve(nv);
  faces.reserve(nf);
  faceStart.reserve(nf + 1);
  corners.reserve(nc);
  cornerOnBaseEdge.reserve(nc);
}

glm::dvec3 PolyMesh::centroid(size_t f) const {
  glm::dvec3 c(0.0);
  uint32_t n = faceSize(f);
  const uint32_t* v = faceCorners(f);
  for (uint32_t i = 0; i < n; ++i) c += positions[v[i]];
  return n ? c / double(n) : c;
}

glm::dvec3 PolyMesh::normal(size_t f) const {
  glm::dvec3 nrm(0.0);
  uint32_t n = faceSize(f);
  const uint32_t* v = faceCorners(f);
  for (uint32_t i = 0; i < n; ++i) {
    const glm::dvec3& a = positions[v[i]];
    const glm::dvec3& b = positions[v[(i + 1) % n]];
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  double len = glm::length(nrm);
  return len > 0 ? nrm / len : glm::dvec3(0.0);
}

namespace {
struct HalfEdge {
  uint64_t key;  // (min, max) vertex pair
  uint32_t from, to;
  bool operator<(const HalfEdge& o) const { return key < o.key; }
};

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}
}  // namespace

MeshStats analyze(const PolyMesh& m) {
  MeshStats s;
  s.vertices = m.vertexCount();
  s.faces = m.faceCount();
  std::vector<HalfEdge> hes;
  hes.reserve(m.corners.size());
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    s.triangles += n >= 3 ? n - 2 : 0;
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t a = v[i], b = v[(i + 1) % n];
      uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      hes.push_back({key, a, b});
    }
  }
  std::sort(hes.begin(), hes.end());
  bool closed = true, edgesManifold = true, oriented = true;
  // Per vertex: number of incident edges, and a union-find of its incident corners to count fans.
  for (size_t i = 0; i < hes.size();) {
    size_t j = i;
    while (j < hes.size() && hes[j].key == hes[i].key) ++j;
    size_t count = j - i;
    ++s.edges;
    if (count != 2) closed = false;
    if (count > 2) edgesManifold = false;
    if (count == 2 && hes[i].from == hes[i + 1].from) oriented = false;
    if (count > 2) oriented = false;
    i = j;
  }
  // Vertex fans: faces around a vertex connected through shared edges incident to it.
  // Count fans = (#incident faces-corners) - (#interior incident edges with 2 faces) for a manifold
  // disk/fan structure; compare with edge-connected components via union-find over corners.
  bool vertsManifold = edgesManifold;
  if (edgesManifold) {
    // Map each corner to (vertex, face). Join the corners of a vertex whose faces share an edge at it.
    std::vector<uint32_t> parent(m.corners.size());
    std::iota(parent.begin(), parent.end(), 0u);
    // For each half-edge (a->b) in face f at corner c (vertex a) and next corner c' (vertex b):
    // the corner of vertex a and the corner of vertex b in the twin face must be joined.
    struct Dir { uint64_t key; uint32_t cornerFrom, cornerTo, vFrom; };
    std::vector<Dir> dirs;
    dirs.reserve(m.corners.size());
    for (size_t f = 0; f < m.faceCount(); ++f) {
      uint32_t n = m.faceSize(f), base = m.faceStart[f];
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t a = m.corners[base + i], b = m.corners[base + (i + 1) % n];
        uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        dirs.push_back({key, base + i, base + (i + 1) % n, a});
      }
    }
    std::sort(dirs.begin(), dirs.end(), [](const Dir& x, const Dir& y) { return x.key < y.key; });
    for (size_t i = 0; i + 1 < dirs.size(); ++i) {
      if (dirs[i].key != dirs[i + 1].key) continue;
      const Dir &x = dirs[i], &y = dirs[i + 1];
      // Join the corners at the same vertex.
      uint32_t xa = x.cornerFrom, xb = x.cornerTo, ya = y.cornerFrom, yb = y.cornerTo;
      uint32_t pairs[2][2];
      if (m.corners[xa] == m.corners[ya]) {
        pairs[0][0] = xa; pairs[0][1] = ya; pairs[1][0] = xb; pairs[1][1] = yb;
      } else {
        pairs[0][0] = xa; pairs[0][1] = yb; pairs[1][0] = xb; pairs[1][1] = ya;
      }
      for (auto& p : pairs) parent[findRoot(parent, p[0])] = findRoot(parent, p[1]);
    }
    std::vector<uint32_t> fansPerVertex(m.vertexCount(), 0);
    for (uint32_t c = 0; c < m.corners.size(); ++c)
      if (findRoot(parent, c) == c) ++fansPerVertex[m.corners[c]];
    for (uint32_t k : fansPerVertex)
      if (k > 1) vertsManifold = false;
  }
  s.closed = closed;
  s.manifold = vertsManifold;
  s.oriented = oriented;

  // Shells: connected components of faces through shared vertices.
  {
    std::vector<uint32_t> parent(m.vertexCount());
    std::iota(parent.begin(), parent.end(), 0u);
    for (size_t f = 0; f < m.faceCount(); ++f) {
      uint32_t n = m.faceSize(f);
      const uint32_t* v = m.faceCorners(f);
      for (uint32_t i = 1; i < n; ++i) parent[findRoot(parent, v[i])] = findRoot(parent, v[0]);
    }
    std::vector<uint8_t> used(m.vertexCount(), 0);
    for (uint32_t c : m.corners) used[c] = 1;
    for (uint32_t v = 0; v < m.vertexCount(); ++v)
      if (used[v] && findRoot(parent, v) == v) ++s.shells;
  }

  // Volume by the divergence theorem over a fan triangulation of each face.
  double vol = 0.0;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    for (uint32_t i = 1; i + 1 < n; ++i)
      vol += glm::dot(m.positions[v[0]], glm::cross(m.positions[v[i]], m.positions[v[i + 1]]));
  }
  s.volume = vol / 6.0;

  if (!m.positions.empty()) {
    s.bboxMin = s.bboxMax = m.positions[0];
    for (const auto& p : m.positions) {
      s.bboxMin = glm::min(s.bboxMin, p);
      s.bboxMax = glm::max(s.bboxMax, p);
    }
  }
  return s;
}

Status validateMesh(const PolyMesh& m) {
  if (m.faceStart.empty() || m.faceStart.size() != m.faces.size() + 1) return Status::fail("mesh: face table size mismatch");
  if (m.faceStart.back() != m.corners.size() || m.cornerOnBaseEdge.size() != m.corners.size() ||
      (!m.cornerTile.empty() && m.cornerTile.size() != m.corners.size()))
    return Status::fail("mesh: corner table size mismatch");
  for (size_t f = 0; f < m.faceCount(); ++f) {
    if (m.faceStart[f + 1] < m.faceStart[f] + 3) return Status::fail("mesh: face " + std::to_string(f) + " has fewer than 3 corners");
  }
  for (uint32_t c : m.corners)
    if (c >= m.vertexCount()) return Status::fail("mesh: vertex index out of range");
  for (const auto& p : m.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return Status::fail("mesh: position is not finite");
  return Status::success();
}

}  // namespace bl
