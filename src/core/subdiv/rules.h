// The per-face weights of the thesis's Catmull-Clark variants (4.4-4.13, 6.1), read as
// ../shared/docs/subdivision.md fixes them. Rules know nothing of topology: a FaceRule is
// what one face contributes to its face point, its edges' points and its vertices' points.
#pragma once
#include <glm/vec3.hpp>

#include "core/mesh/poly_mesh.h"

namespace bl {

struct FaceRule {
  double face = 1.0;    // fF: face point = fF * centroid + (1 - fF) * centre
  double edge = 1.0;    // fE: edge contribution = fE * midpoint + (1 - fE) * mean of the two face points
  double vertex = 1.0;  // fV: F at 0, Catmull-Clark vertex point at 1/3, V at 1, linear in between
  bool useCentre = false;
  glm::dvec3 centre{0.0};
};

// The rule of a face at refinement step `step` (1 = the first subdivision of the level-0 mesh).
//  - A face that is not smooth is subdivided simply (block rule) at every step.
//  - Step 1 uses the face's own factors.
//  - From step 2 on, the shape is kept where the first step sharpened it: factors on the sharp side of
//    the sphere preset are mirrored back (fE < 1/2 -> 1 - fE, fV < 1/3 -> 1 - 2 fV), and the face point
//    is the centroid. This leaves block and sphere unchanged and turns octahedron into block (4.6, 4.7),
//    so the sphere preset is exact Catmull-Clark at every level.
FaceRule faceRule(const FaceData& face, int step);

// Weights of the vertex contribution of one face: V' = wF * F + wCC * CC + wV * V.
struct VertexWeights {
  double F = 0.0, CC = 0.0, V = 1.0;
};
VertexWeights vertexWeights(double fV);

}  // namespace bl
