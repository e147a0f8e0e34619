#include "core/mesh/normals.h"

#include <cmath>
#include <unordered_map>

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

namespace {

FaceNormal faceNormal(const PolyMesh& m, size_t f) {
  glm::dvec3 n(0.0);
  const uint32_t k = m.faceSize(f);
  const uint32_t* v = m.faceCorners(f);
  for (uint32_t i = 0; i < k; ++i) n += glm::cross(m.positions[v[i]], m.positions[v[i + 1 < k ? i + 1 : 0]]);
  const double len = glm::length(n);
  return {0.5 * n, len > 0 ? n / len : glm::dvec3(0.0), m.faces[f].smooth};
}

// Corner c's normal: flat on a face that is not smooth, else the area-weighted mean of the smooth
// faces around its vertex within the crease angle. faceOf(g) gives face g's FaceNormal.
template <class FaceOf>
glm::vec3 blendCorner(const PolyMesh& m, const VertexCorners& vc, const std::vector<uint32_t>& cornerFace, uint32_t c,
                      double cosCrease, const FaceOf& faceOf) {
  const FaceNormal& f = faceOf(cornerFace[c]);
  if (!f.smooth) return glm::vec3(f.unit);
  glm::dvec3 sum(0.0);
  const uint32_t v = m.corners[c];
  for (uint32_t i = vc.start[v]; i < vc.start[v + 1]; ++i) {
    const FaceNormal& g = faceOf(cornerFace[vc.around[i]]);
    if (g.smooth && glm::dot(f.unit, g.unit) >= cosCrease) sum += g.area;
  }
  const double len = glm::length(sum);
  return glm::vec3(len > 0 ? sum / len : f.unit);
}

}  // namespace

std::vector<FaceNormal> faceNormals(const PolyMesh& m) {
  std::vector<FaceNormal> normal(m.faceCount());
  for (size_t f = 0; f < normal.size(); ++f) normal[f] = faceNormal(m, f);
  return normal;
}

void cornerNormalsRange(const PolyMesh& m, const VertexCorners& vc, const std::vector<uint32_t>& cornerFace,
                        const std::vector<FaceNormal>& normals, uint32_t first, uint32_t count, glm::vec3* out,
                        double creaseDegrees) {
  const double cosCrease = std::cos(creaseDegrees * M_PI / 180.0);
  for (uint32_t c = first; c < first + count; ++c)
    out[c - first] = blendCorner(m, vc, cornerFace, c, cosCrease, [&](uint32_t f) -> const FaceNormal& { return normals[f]; });
}

std::vector<glm::vec3> cornerNormals(const PolyMesh& m, const VertexCorners& vc, double creaseDegrees) {
  const size_t nf = m.faceCount(), nc = m.corners.size();
  // Per face once: the loop reads them for every face around every vertex.
  const std::vector<FaceNormal> normals = faceNormals(m);
  std::vector<uint32_t> cornerFace(nc);
  for (size_t f = 0; f < nf; ++f)
    for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) cornerFace[c] = uint32_t(f);
  std::vector<glm::vec3> out(nc);
  cornerNormalsRange(m, vc, cornerFace, normals, 0, uint32_t(nc), out.data(), creaseDegrees);
  return out;
}

std::vector<glm::vec3> cornerNormalsAt(const PolyMesh& m, const VertexCorners& vc, const std::vector<uint32_t>& cornerFace,
                                       const std::vector<uint32_t>& corners, double creaseDegrees) {
  // The normals of the faces these corners see, each computed once.
  std::unordered_map<uint32_t, FaceNormal> normal;
  auto faceOf = [&](uint32_t f) -> const FaceNormal& {
    auto it = normal.find(f);
    if (it == normal.end()) it = normal.emplace(f, faceNormal(m, f)).first;
    return it->second;
  };
  const double cosCrease = std::cos(creaseDegrees * M_PI / 180.0);
  std::vector<glm::vec3> out;
  out.reserve(corners.size());
  for (uint32_t c : corners) out.push_back(blendCorner(m, vc, cornerFace, c, cosCrease, faceOf));
  return out;
}

}  // namespace bl
