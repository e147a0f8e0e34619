// Helpers shared by the core tests: building models and comparing meshes.
#pragma once
#include <algorithm>
#include <map>
#include <set>
#include <random>

#include <glm/geometric.hpp>
#include <vector>

#include "core/grid/cube_grid.h"
#include "core/mesh/poly_mesh.h"
#include "core/shell/shell.h"
#include "core/subdiv/refine.h"

namespace bl::test {

inline Cube cubeWith(const glm::ivec3& cell, Preset preset, Rgba color = {}) {
  Cube c;
  c.cell = cell;
  for (FaceAttr& f : c.faces) {
    f.factors = presetFactors(preset);
    f.color = color;
    f.smooth = true;
  }
  return c;
}

inline CubeGrid gridOf(const std::vector<glm::ivec3>& cells, Preset preset = Preset::Block) {
  CubeGrid g;
  for (const auto& c : cells) g.put(cubeWith(c, preset));
  return g;
}

inline PolyMesh shellMesh(const CubeGrid& g) { return shellMeshOf(g); }

// Positions sorted lexicographically: compares two meshes' vertex sets independently of numbering.
inline std::vector<glm::dvec3> sortedPositions(const std::vector<glm::dvec3>& p) {
  std::vector<glm::dvec3> s = p;
  std::sort(s.begin(), s.end(), [](const glm::dvec3& a, const glm::dvec3& b) {
    const double eps = 1e-9;
    if (std::abs(a.x - b.x) > eps) return a.x < b.x;
    if (std::abs(a.y - b.y) > eps) return a.y < b.y;
    return a.z < b.z - eps;
  });
  return s;
}

// Euler characteristic V - E + F of each connected shell. A closed orientable surface has
// 2 - 2 * genus: even and at most 2.
inline std::vector<long> shellEulerCharacteristics(const PolyMesh& m) {
  std::vector<uint32_t> parent(m.vertexCount());
  for (uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t f = 0; f < m.faceCount(); ++f)
    for (uint32_t i = 1; i < m.faceSize(f); ++i) parent[find(m.faceCorners(f)[i])] = find(m.faceCorners(f)[0]);
  std::map<uint32_t, long> chi;
  std::set<uint64_t> edges;
  std::vector<uint8_t> used(m.vertexCount(), 0);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    chi[find(v[0])] += 1;
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t a = v[i], b = v[(i + 1) % n];
      if (edges.insert(a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a).second) chi[find(a)] -= 1;
      if (!used[a]) {
        used[a] = 1;
        chi[find(a)] += 1;
      }
    }
  }
  std::vector<long> out;
  for (auto& [root, x] : chi) out.push_back(x);
  return out;
}

// Vertices renumbered in order of first use, so meshes with the same faces in the same order
// compare equal whatever their vertex numbering.
struct Canonical {
  std::vector<uint32_t> corners;
  std::vector<glm::dvec3> positions;
};
inline Canonical canonical(const PolyMesh& m) {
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

}  // namespace bl::test
