#include "core/mesh/normals.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace bl {

VertexCorners vertexCorners(const PolyMesh& m) {
  VertexCorners vc;
  const size_t nv = m.vertexCount(), nc = m.corners.size();
  vc.start.assign(nv + 1, 0);
  vc.around.resize(nc);
  for (uint32_t v : m.corners) ++vc.start[v + 1];
  for (size_t v = 0; v < nv; ++v) vc.start[v + 1] += vc.start[v];
  std::vector<uint32_t> fill(vc.start.begin(), vc.start.end() - 1);
  for (uint32_t c = 0; c < nc; ++c) vc.around[fill[m.corners[c]]++] = c;
  return vc;
}

std::vector<glm::vec3> cornerNormals(const PolyMesh& m, double creaseDegrees) {
  return cornerNormals(m, vertexCorners(m), creaseDegrees);
}

std::vector<glm::vec3> cornerNormals(const PolyMesh& m, const VertexCorners& vc, double creaseDegrees) {
  const size_t nf = m.faceCount(), nc = m.corners.size();
  // Area-weighted face normals (Newell's method gives twice the area vector).
  std::vector<glm::dvec3> area(nf);
  std::vector<glm::dvec3> unit(nf);
  // The smooth flags on their own: the loop below reads them for every face around every
  // vertex, and whole FaceData records would fill the cache.
  std::vector<uint8_t> smooth(nf);
  for (size_t f = 0; f < nf; ++f) {
    glm::dvec3 n(0.0);
    uint32_t k = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    for (uint32_t i = 0; i < k; ++i) n += glm::cross(m.positions[v[i]], m.positions[v[i + 1 < k ? i + 1 : 0]]);
    area[f] = 0.5 * n;
    double len = glm::length(n);
    unit[f] = len > 0 ? n / len : glm::dvec3(0.0);
    smooth[f] = m.faces[f].smooth;
  }
  std::vector<uint32_t> cornerFace(nc);
  for (size_t f = 0; f < nf; ++f)
    for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) cornerFace[c] = uint32_t(f);
  const std::vector<uint32_t>& start = vc.start;
  const std::vector<uint32_t>& around = vc.around;

  const double cosCrease = std::cos(creaseDegrees * M_PI / 180.0);
  std::vector<glm::vec3> out(nc);
  for (uint32_t c = 0; c < nc; ++c) {
    uint32_t f = cornerFace[c];
    if (!smooth[f]) {
      out[c] = glm::vec3(unit[f]);
      continue;
    }
    glm::dvec3 sum(0.0);
    uint32_t v = m.corners[c];
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      uint32_t g = cornerFace[around[i]];
      if (smooth[g] && glm::dot(unit[f], unit[g]) >= cosCrease) sum += area[g];
    }
    double len = glm::length(sum);
    out[c] = glm::vec3(len > 0 ? sum / len : unit[f]);
  }
  return out;
}

}  // namespace bl
