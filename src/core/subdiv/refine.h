// One uniform refinement step: topology of the child mesh (every n-gon -> n quads) and
// interpolation of positions with the per-face rules. Children inherit their parent face's data.
#pragma once
#include "core/mesh/poly_mesh.h"
#include "core/subdiv/topology.h"

namespace bl {

// Child vertices are laid out as [vertex points | edge points | face points].
PolyMesh refine(const PolyMesh& mesh, const Topology& topo, int step);

// `levels` uniform steps (0 returns a copy). Levels beyond kMaxSubdivLevel are refused by callers.
constexpr int kMaxSubdivLevel = 4;
PolyMesh subdivide(const PolyMesh& mesh, int levels);

}  // namespace bl
