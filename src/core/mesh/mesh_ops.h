// Operations of the post-processing phase on the free mesh (thesis 4.2.4, 4.3, 6.2.3).
// Each works on a copy the caller owns; none changes topology except the subdivisions.
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "core/mesh/poly_mesh.h"

namespace bl {

// relative: move by the value; absolute: every vertex to the value (flattens);
// centre: translate so that the selection's centre lands on the value (thesis "relative position").
enum class MoveMode { Relative, Absolute, Centre };
void moveVertices(PolyMesh& mesh, const std::vector<uint32_t>& verts, MoveMode mode,
                  const std::array<std::optional<double>, 3>& value);

// Scales about the centre of the selected vertices (the mean of their positions).
void scaleVertices(PolyMesh& mesh, const std::vector<uint32_t>& verts, const glm::dvec3& factors);

// Where moveVertices and scaleVertices would put `verts` (in that order), the mesh unchanged;
// and where they are now.
std::vector<glm::dvec3> movedPositions(const PolyMesh& mesh, const std::vector<uint32_t>& verts, MoveMode mode,
                                       const std::array<std::optional<double>, 3>& value);
std::vector<glm::dvec3> scaledPositions(const PolyMesh& mesh, const std::vector<uint32_t>& verts, const glm::dvec3& factors);
std::vector<glm::dvec3> positionsOf(const PolyMesh& mesh, const std::vector<uint32_t>& verts);

// The free mesh made from a modelling-phase mesh: cube structure gone, colours and smooth flags
// kept, smooth faces follow textbook Catmull-Clark from here on.
PolyMesh toPostProcessing(const PolyMesh& mesh);

// Subdivides only the faces marked in `selected`, keeping the mesh closed: a neighbour that
// shares a split edge gets the edge point as an extra corner. Inside the selected region smooth
// faces follow Catmull-Clark; its border (edges and vertices touching unselected faces) stays in place.
PolyMesh subdivideSelectedFaces(const PolyMesh& mesh, const std::vector<uint8_t>& selected);

// The faces listed (in that order) as a mesh of their own, with only the vertices they use;
// open where the rest of the mesh was cut away.
PolyMesh facesOnly(const PolyMesh& mesh, const std::vector<uint32_t>& faces);

glm::dvec3 centreOf(const PolyMesh& mesh, const std::vector<uint32_t>& verts);

}  // namespace bl
