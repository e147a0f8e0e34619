// Helpers shared by the core tests: building models and comparing meshes.
#pragma once
#include <algorithm>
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

inline PolyMesh shellMesh(const CubeGrid& g) {
  Shell s;
  s.rebuild(g);
  PolyMesh m;
  std::vector<Shell::FaceSource> src;
  s.buildMesh(g, m, src);
  return m;
}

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

// χ of the shell surface predicted from the cubes alone: the solid, with edge and corner
// contacts kept apart, is the cubical complex cubes - face contacts + full edges - full points,
// and a closed surface bounding a 3-manifold has twice its Euler characteristic.
inline long predictedSurfaceEuler(const CubeGrid& g) {
  long cubes = long(g.size()), faces = 0, edges = 0, points = 0;
  for (const Cube& c : g.cubes()) {
    for (int a = 0; a < 3; ++a) {
      glm::ivec3 n = c.cell;
      n[a] += 1;
      faces += g.occupied(n);
    }
    // Edges along axis a at the cell's max corner in the other two axes, counted once per edge
    // from the cell with the lowest coordinates of the four around it.
    for (int a = 0; a < 3; ++a) {
      int b = (a + 1) % 3, d = (a + 2) % 3;
      bool full = true;
      for (int u = 0; u < 2 && full; ++u)
        for (int v = 0; v < 2 && full; ++v) {
          glm::ivec3 n = c.cell;
          n[b] += u;
          n[d] += v;
          full = g.occupied(n);
        }
      edges += full;
    }
    bool full = true;
    for (int o = 0; o < 8 && full; ++o) full = g.occupied(c.cell + glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1));
    points += full;
  }
  return 2 * (cubes - faces + edges - points);
}

}  // namespace bl::test
