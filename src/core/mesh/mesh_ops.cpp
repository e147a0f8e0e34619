#include "core/mesh/mesh_ops.h"

#include <algorithm>
#include <cstdint>

#include "core/subdiv/refine.h"
#include "core/subdiv/topology.h"

namespace bl {

glm::dvec3 centreOf(const PolyMesh& m, const std::vector<uint32_t>& verts) {
  glm::dvec3 c(0.0);
  for (uint32_t v : verts) c += m.positions[v];
  return verts.empty() ? c : c / double(verts.size());
}

std::vector<glm::dvec3> positionsOf(const PolyMesh& m, const std::vector<uint32_t>& verts) {
  std::vector<glm::dvec3> out;
  out.reserve(verts.size());
  for (uint32_t v : verts) out.push_back(m.positions[v]);
  return out;
}

std::vector<glm::dvec3> movedPositions(const PolyMesh& m, const std::vector<uint32_t>& verts, MoveMode mode,
                                       const std::array<std::optional<double>, 3>& value) {
  const glm::dvec3 centre = centreOf(m, verts);
  std::vector<glm::dvec3> out = positionsOf(m, verts);
  for (int axis = 0; axis < 3; ++axis) {
    if (!value[axis]) continue;
    const double x = *value[axis];
    for (glm::dvec3& p : out) {
      switch (mode) {
        case MoveMode::Relative: p[axis] += x; break;
        case MoveMode::Absolute: p[axis] = x; break;
        case MoveMode::Centre: p[axis] += x - centre[axis]; break;
      }
    }
  }
  return out;
}

std::vector<glm::dvec3> scaledPositions(const PolyMesh& m, const std::vector<uint32_t>& verts, const glm::dvec3& factors) {
  const glm::dvec3 centre = centreOf(m, verts);
  std::vector<glm::dvec3> out = positionsOf(m, verts);
  for (glm::dvec3& p : out) p = centre + (p - centre) * factors;
  return out;
}

void moveVertices(PolyMesh& m, const std::vector<uint32_t>& verts, MoveMode mode,
                  const std::array<std::optional<double>, 3>& value) {
  const std::vector<glm::dvec3> to = movedPositions(m, verts, mode, value);
  for (size_t i = 0; i < verts.size(); ++i) m.positions[verts[i]] = to[i];
}

void scaleVertices(PolyMesh& m, const std::vector<uint32_t>& verts, const glm::dvec3& factors) {
  const std::vector<glm::dvec3> to = scaledPositions(m, verts, factors);
  for (size_t i = 0; i < verts.size(); ++i) m.positions[verts[i]] = to[i];
}

PolyMesh toPostProcessing(const PolyMesh& mesh) {
  PolyMesh out = mesh;
  for (FaceData& f : out.faces) {
    f.hasCube = false;
    f.factors = presetFactors(f.smooth ? Preset::Sphere : Preset::Block);
  }
  return out;
}

PolyMesh subdivideSelectedFaces(const PolyMesh& m, const std::vector<uint8_t>& selected) {
  Topology t = Topology::build(m);
  const size_t nv = m.vertexCount(), ne = t.edgeCount(), nf = m.faceCount();
  auto isSel = [&](uint32_t f) { return f < selected.size() && selected[f]; };

  std::vector<glm::dvec3> facePoint(nf);
  for (size_t f = 0; f < nf; ++f) facePoint[f] = m.centroid(f);

  PolyMesh out;
  out.positions = m.positions;
  // Edge points for every edge of a selected face.
  std::vector<int64_t> edgePointOf(ne, -1);
  for (uint32_t e = 0; e < ne; ++e) {
    bool touches = false, inside = t.edgeInterior(e);
    for (uint32_t i = t.edgeCornerStart[e]; i < t.edgeCornerStart[e + 1]; ++i) {
      uint32_t f = t.cornerFace[t.edgeCorners[i]];
      touches |= isSel(f);
      inside &= isSel(f) && m.faces[f].smooth;
    }
    if (!touches) continue;
    const auto& ev = t.edgeVerts[e];
    glm::dvec3 mid = 0.5 * (m.positions[ev[0]] + m.positions[ev[1]]);
    if (inside) {
      uint32_t f0 = t.cornerFace[t.edgeCorners[t.edgeCornerStart[e]]];
      uint32_t f1 = t.cornerFace[t.edgeCorners[t.edgeCornerStart[e] + 1]];
      mid = 0.5 * (mid + 0.5 * (facePoint[f0] + facePoint[f1]));
    }
    edgePointOf[e] = out.addVertex(mid);
  }
  // Vertices inside the smooth selected region move by Catmull-Clark; the rest stay.
  for (uint32_t v = 0; v < nv; ++v) {
    uint32_t c0 = t.vertCornerStart[v], c1 = t.vertCornerStart[v + 1];
    uint32_t e0 = t.vertEdgeStart[v], e1 = t.vertEdgeStart[v + 1];
    if (c0 == c1) continue;
    bool inside = true;
    for (uint32_t i = c0; i < c1; ++i) {
      uint32_t f = t.cornerFace[t.vertCorners[i]];
      inside &= isSel(f) && m.faces[f].smooth;
    }
    for (uint32_t i = e0; i < e1; ++i) inside &= t.edgeInterior(t.vertEdges[i]);
    if (!inside) continue;
    out.positions[v] = catmullClarkVertex(m, t, facePoint.data(), v).CC;
  }
  for (size_t f = 0; f < nf; ++f) {
    uint32_t base = m.faceStart[f], n = m.faceSize(f);
    if (isSel(uint32_t(f))) {
      uint32_t fp = out.addVertex(facePoint[f]);
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t prev = base + (i + n - 1) % n;
        uint32_t quad[4] = {m.corners[base + i], uint32_t(edgePointOf[t.cornerEdge[base + i]]), fp,
                            uint32_t(edgePointOf[t.cornerEdge[prev]])};
        out.corners.insert(out.corners.end(), quad, quad + 4);
        uint8_t onBase[4] = {m.cornerOnBaseEdge[base + i], 0, 0, m.cornerOnBaseEdge[prev]};
        out.cornerOnBaseEdge.insert(out.cornerOnBaseEdge.end(), onBase, onBase + 4);
        out.faceStart.push_back(uint32_t(out.corners.size()));
        out.faces.push_back(m.faces[f]);
      }
    } else {
      // An unselected neighbour takes the edge points of its split edges as extra corners.
      for (uint32_t i = 0; i < n; ++i) {
        out.corners.push_back(m.corners[base + i]);
        out.cornerOnBaseEdge.push_back(m.cornerOnBaseEdge[base + i]);
        int64_t ep = edgePointOf[t.cornerEdge[base + i]];
        if (ep >= 0) {
          out.corners.push_back(uint32_t(ep));
          out.cornerOnBaseEdge.push_back(m.cornerOnBaseEdge[base + i]);
        }
      }
      out.faceStart.push_back(uint32_t(out.corners.size()));
      out.faces.push_back(m.faces[f]);
    }
  }
  return out;
}

PolyMesh facesOnly(const PolyMesh& mesh, const std::vector<uint32_t>& faces) {
  PolyMesh out;
  std::vector<uint32_t> newIndex(mesh.vertexCount(), UINT32_MAX);
  std::vector<uint32_t> verts;
  for (uint32_t f : faces) {
    verts.clear();
    for (uint32_t c = mesh.faceStart[f]; c < mesh.faceStart[f + 1]; ++c) {
      uint32_t& v = newIndex[mesh.corners[c]];
      if (v == UINT32_MAX) v = out.addVertex(mesh.positions[mesh.corners[c]]);
      verts.push_back(v);
    }
    out.addFace(verts.data(), uint32_t(verts.size()), mesh.faces[f]);
    std::copy(mesh.cornerOnBaseEdge.begin() + mesh.faceStart[f], mesh.cornerOnBaseEdge.begin() + mesh.faceStart[f + 1],
              out.cornerOnBaseEdge.end() - long(verts.size()));
  }
  return out;
}

}  // namespace bl
