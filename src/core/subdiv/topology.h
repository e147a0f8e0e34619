// Who connects to whom in a polygon mesh, as flat integer arrays (after OpenSubdiv's Vtr):
// edges, each corner's edge, edge -> corners, vertex -> edges and vertex -> faces.
// Knows nothing of positions or of subdivision rules.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/poly_mesh.h"

namespace bl {

struct Topology {
  std::vector<std::array<uint32_t, 2>> edgeVerts;
  std::vector<uint32_t> cornerEdge;                 // edge from corner c to the next corner of its face
  std::vector<uint32_t> cornerFace;                 // face of corner c
  std::vector<uint32_t> edgeCornerStart, edgeCorners;  // CSR: corners whose edge is e
  std::vector<uint32_t> vertEdgeStart, vertEdges;      // CSR: edges at vertex v
  std::vector<uint32_t> vertCornerStart, vertCorners;  // CSR: corners at vertex v (one per incident face corner)

  size_t edgeCount() const { return edgeVerts.size(); }
  uint32_t edgeFaceCount(uint32_t e) const { return edgeCornerStart[e + 1] - edgeCornerStart[e]; }
  bool edgeInterior(uint32_t e) const { return edgeFaceCount(e) == 2; }

  static Topology build(const PolyMesh& mesh);
};

}  // namespace bl
