// One uniform refinement step: topology of the child mesh (every n-gon -> n quads) and
// interpolation of positions with the per-face rules. Children inherit their parent face's data.
#pragma once
#include "core/mesh/poly_mesh.h"
#include "core/subdiv/topology.h"

namespace bl {

// Textbook Catmull-Clark at an interior vertex v (4.3): F is the mean of the face points around v,
// CC = (F + 2R + (n - 3) V) / n with R the mean of the midpoints of its n edges.
struct VertexStencil {
  glm::dvec3 F, CC;
};
VertexStencil catmullClarkVertex(const PolyMesh& mesh, const Topology& topo, const glm::dvec3* facePoints, uint32_t v);

// Child vertices are laid out as [vertex points | edge points | face points].
PolyMesh refine(const PolyMesh& mesh, const Topology& topo, int step);

// `levels` uniform steps (0 returns a copy). Levels beyond kMaxSubdivLevel are refused by callers.
// The same mesh as `levels` calls of refine() (faces, corners and face data exactly, points within
// a few ulps; vertices numbered otherwise), on flat halfedge arrays whose edges follow from level
// 0's by arithmetic: no sort or topology per level (subdivide.cpp).
constexpr int kMaxSubdivLevel = 4;
PolyMesh subdivide(const PolyMesh& mesh, int levels);

}  // namespace bl
