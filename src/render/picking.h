// Ray casting against the mesh as it is drawn (CPU, no GL): a bounding volume hierarchy over
// the fan triangles of a PolyMesh, so picking stays interactive for 100k+ triangles.
#pragma once
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "core/mesh/poly_mesh.h"

namespace bl::render {

struct RayHit {
  uint32_t face = 0;  // face of the mesh the BVH was built from
  float t = 0.0f;     // distance along the (unit) ray
  glm::vec3 point{0.0f};
};

class TriangleBvh {
 public:
  void build(const PolyMesh& mesh);
  void clear() { *this = TriangleBvh(); }
  bool empty() const { return tris_.empty(); }
  size_t triangleCount() const { return tris_.size(); }

  // Nearest hit along origin + t*dir, t in (0, tMax). Both sides of a triangle count.
  std::optional<RayHit> raycast(const glm::vec3& origin, const glm::vec3& dir,
                                float tMax = std::numeric_limits<float>::infinity()) const;
  // Whether `point` is seen from `eye`: nothing is hit before it, except within `slack`.
  bool visible(const glm::vec3& eye, const glm::vec3& point, float slack = 1e-3f) const;

 private:
  struct Triangle {
    glm::vec3 a, b, c;
    uint32_t face;
  };
  struct Node {
    glm::vec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: triangles [first, first + count)
    uint32_t left = 0, right = 0;   // inner node (count == 0): children
  };
  // boxes: per triangle its min and max corner.
  uint32_t buildNode(uint32_t begin, uint32_t end, std::vector<uint32_t>& ids, const std::vector<glm::vec3>& centroids,
                     const std::vector<glm::vec3>& boxes);

  std::vector<Triangle> tris_;
  std::vector<Node> nodes_;
};

}  // namespace bl::render
