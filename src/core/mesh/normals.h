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
// A face's area vector (half Newell's), unit normal and smooth flag: what the corner normals blend.
struct FaceNormal {
  glm::dvec3 area{0.0}, unit{0.0};
  bool smooth = false;
};
std::vector<FaceNormal> faceNormals(const PolyMesh& mesh);
// cornerNormals() a piece at a time: corners [first, first + count) into out, given faceNormals()
// and the face of each corner (the renderer's upload, without a normal array for all corners).
void cornerNormalsRange(const PolyMesh& mesh, const VertexCorners& vc, const std::vector<uint32_t>& cornerFace,
                        const std::vector<FaceNormal>& normals, uint32_t first, uint32_t count, glm::vec3* out,
                        double creaseDegrees = kDefaultCreaseDegrees);
// The same normals at the listed corners only (a view's local update after a few vertices moved):
// out[i] is corner corners[i]'s. cornerFace: the face of each corner of the mesh.
std::vector<glm::vec3> cornerNormalsAt(const PolyMesh& mesh, const VertexCorners& vc, const std::vector<uint32_t>& cornerFace,
                                       const std::vector<uint32_t>& corners, double creaseDegrees = kDefaultCreaseDegrees);

}  // namespace bl
