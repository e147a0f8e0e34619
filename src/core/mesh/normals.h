// Shading normals, one per face corner, shared by the renderer and every exporter so that what
// is exported looks as it is drawn. A face that is not smooth is flat. A smooth face takes, at each
// corner, the area-weighted mean normal of the smooth faces around that vertex that meet it at
// less than the crease angle — so a smooth block stays crisp at its 90-degree edges while a
// subdivided sphere is smooth all over.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "core/mesh/poly_mesh.h"

namespace bl {

constexpr double kDefaultCreaseDegrees = 60.0;

// The corners at each vertex, as lists one after another (CSR): vertex v's corners are
// around[start[v] .. start[v + 1]), in corner order.
struct VertexCorners {
  std::vector<uint32_t> start, around;
};
VertexCorners vertexCorners(const PolyMesh& mesh);

std::vector<glm::vec3> cornerNormals(const PolyMesh& mesh, double creaseDegrees = kDefaultCreaseDegrees);
// The same, given vertexCorners(mesh) (for a caller that needs it as well).
std::vector<glm::vec3> cornerNormals(const PolyMesh& mesh, const VertexCorners& vc, double creaseDegrees = kDefaultCreaseDegrees);

}  // namespace bl
