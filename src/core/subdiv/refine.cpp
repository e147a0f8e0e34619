#include "core/subdiv/refine.h"

#include <glm/geometric.hpp>

#include "core/subdiv/rules.h"

namespace bl {

VertexStencil catmullClarkVertex(const PolyMesh& m, const Topology& t, const glm::dvec3* facePoint, uint32_t v) {
  uint32_t e0 = t.vertEdgeStart[v], e1 = t.vertEdgeStart[v + 1];
  uint32_t c0 = t.vertCornerStart[v], c1 = t.vertCornerStart[v + 1];
  double n = double(e1 - e0);
  glm::dvec3 F(0.0), R(0.0);
  for (uint32_t i = c0; i < c1; ++i) F += facePoint[t.cornerFace[t.vertCorners[i]]];
  F /= double(c1 - c0);
  for (uint32_t i = e0; i < e1; ++i) {
    const auto& ev = t.edgeVerts[t.vertEdges[i]];
    R += 0.5 * (m.positions[ev[0]] + m.positions[ev[1]]);
  }
  R /= n;
  return {F, (F + 2.0 * R + (n - 3.0) * m.positions[v]) / n};
}

PolyMesh refine(const PolyMesh& m, const Topology& t, int step) {
  const size_t nv = m.vertexCount(), ne = t.edgeCount(), nf = m.faceCount();
  std::vector<FaceRule> rules(nf);
  for (size_t f = 0; f < nf; ++f) rules[f] = faceRule(m.faces[f], step);

  PolyMesh out;
  out.positions.resize(nv + ne + nf);
  glm::dvec3* vertexPoint = out.positions.data();
  glm::dvec3* edgePoint = vertexPoint + nv;
  glm::dvec3* facePoint = edgePoint + ne;

  // Face points (4.13).
  for (size_t f = 0; f < nf; ++f) {
    glm::dvec3 c = m.centroid(f);
    const FaceRule& r = rules[f];
    facePoint[f] = r.useCentre ? r.face * c + (1.0 - r.face) * r.centre : c;
  }

  // Edge points (4.11, averaged over the edge's faces as in 6.1). Boundary and
  // non-manifold edges (imported meshes only) keep their midpoint.
  for (uint32_t e = 0; e < ne; ++e) {
    const auto& ev = t.edgeVerts[e];
    glm::dvec3 mid = 0.5 * (m.positions[ev[0]] + m.positions[ev[1]]);
    if (!t.edgeInterior(e)) {
      edgePoint[e] = mid;
      continue;
    }
    uint32_t f0 = t.cornerFace[t.edgeCorners[t.edgeCornerStart[e]]];
    uint32_t f1 = t.cornerFace[t.edgeCorners[t.edgeCornerStart[e] + 1]];
    glm::dvec3 faceMean = 0.5 * (facePoint[f0] + facePoint[f1]);
    double fE = 0.5 * (rules[f0].edge + rules[f1].edge);
    edgePoint[e] = fE * mid + (1.0 - fE) * faceMean;
  }

  // Vertex points: the mean over the faces around V of each face's contribution, which lies on
  // F -> CC -> V by that face's vertex factor. CC is textbook Catmull-Clark (4.3).
  for (uint32_t v = 0; v < nv; ++v) {
    const glm::dvec3& V = m.positions[v];
    uint32_t e0 = t.vertEdgeStart[v], e1 = t.vertEdgeStart[v + 1];
    uint32_t c0 = t.vertCornerStart[v], c1 = t.vertCornerStart[v + 1];
    if (c0 == c1) {
      vertexPoint[v] = V;  // isolated vertex
      continue;
    }
    bool boundary = false;
    for (uint32_t i = e0; i < e1; ++i) boundary |= !t.edgeInterior(t.vertEdges[i]);
    bool allSmooth = true;
    for (uint32_t i = c0; i < c1; ++i) allSmooth &= m.faces[t.cornerFace[t.vertCorners[i]]].smooth;
    if (boundary) {
      // Open meshes (imports only): the boundary curve rule for smooth surroundings, else fixed.
      glm::dvec3 sum(0.0);
      int count = 0;
      for (uint32_t i = e0; i < e1; ++i) {
        uint32_t e = t.vertEdges[i];
        if (t.edgeFaceCount(e) != 1) continue;
        const auto& ev = t.edgeVerts[e];
        sum += m.positions[ev[0] == v ? ev[1] : ev[0]];
        ++count;
      }
      vertexPoint[v] = (allSmooth && count == 2) ? (6.0 * V + sum) / 8.0 : V;
      continue;
    }
    VertexStencil cc = catmullClarkVertex(m, t, facePoint, v);
    VertexWeights w;
    w.V = 0.0;
    for (uint32_t i = c0; i < c1; ++i) {
      VertexWeights fw = vertexWeights(rules[t.cornerFace[t.vertCorners[i]]].vertex);
      w.F += fw.F;
      w.CC += fw.CC;
      w.V += fw.V;
    }
    double k = 1.0 / double(c1 - c0);
    vertexPoint[v] = k * (w.F * cc.F + w.CC * cc.CC + w.V * V);
  }

  // Child faces: corner i of an n-gon becomes the quad (V'_i, E_i, F, E_{i-1}), counter-clockwise as the parent.
  out.reserve(0, m.corners.size(), m.corners.size() * 4);
  for (size_t f = 0; f < nf; ++f) {
    uint32_t base = m.faceStart[f], n = m.faceSize(f);
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t prev = base + (i + n - 1) % n;
      uint32_t quad[4] = {m.corners[base + i], uint32_t(nv + t.cornerEdge[base + i]), uint32_t(nv + ne + f),
                          uint32_t(nv + t.cornerEdge[prev])};
      out.corners.insert(out.corners.end(), quad, quad + 4);
      uint8_t onBase[4] = {m.cornerOnBaseEdge[base + i], 0, 0, m.cornerOnBaseEdge[prev]};
      out.cornerOnBaseEdge.insert(out.cornerOnBaseEdge.end(), onBase, onBase + 4);
      out.faceStart.push_back(uint32_t(out.corners.size()));
      out.faces.push_back(m.faces[f]);
    }
  }
  return out;
}

}  // namespace bl
