// Ray casting against the mesh as it is drawn (CPU, no GL): a bounding volume hierarchy over the
// faces of a PolyMesh (a leaf tests its faces' fan triangles, as drawn), so picking stays
// interactive for 100k+ faces.
#pragma once
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "core/mesh/poly_mesh.h"
#include "core/subdiv/live_surface.h"

namespace bl::render {

struct RayHit {
  uint32_t face = 0;  // face of the mesh the BVH was built from
  float t = 0.0f;     // distance along the (unit) ray
  glm::vec3 point{0.0f};
};

class MeshBvh {
 public:
  void build(const PolyMesh& mesh);
  // The same build over several calls (a big mesh's share per frame: at 400k faces the whole
  // build held the frame after a Subdivide for 0.2 s in the browser): beginBuild() only holds
  // the mesh; each continueBuild() works for about budgetMs (copying its positions and faces,
  // then splitting nodes) and returns true once the tree is whole, when the mesh is let go.
  // Meanwhile raycasts hit nothing. The mesh may change in place between calls (a local edit:
  // refit() after the build has finished takes the faces it moved). Gives the same tree as build().
  void beginBuild(std::shared_ptr<const PolyMesh> mesh);
  bool continueBuild(double budgetMs);
  bool building() const { return source_ != nullptr || !jobs_.empty(); }
  double buildProgress() const;
  // After vertices moved (the topology as built): `faces` (the faces around them) take their
  // new positions and the boxes above them grow or shrink to fit. The tree keeps its shape.
  void refit(const PolyMesh& mesh, const std::vector<uint32_t>& faces);
  void clear() { *this = MeshBvh(); }
  bool empty() const { return order_.empty(); }
  size_t triangleCount() const { return building() ? 0 : corners_.size() - 2 * order_.size(); }
  glm::vec3 lo() const { return nodes_.empty() ? glm::vec3(0.0f) : nodes_[0].lo; }
  glm::vec3 hi() const { return nodes_.empty() ? glm::vec3(0.0f) : nodes_[0].hi; }

  // Nearest hit along origin + t*dir, t in (0, tMax). Both sides of a triangle count.
  std::optional<RayHit> raycast(const glm::vec3& origin, const glm::vec3& dir,
                                float tMax = std::numeric_limits<float>::infinity()) const;
  // Whether `point` is seen from `eye`: nothing is hit before it, except within `slack`.
  bool visible(const glm::vec3& eye, const glm::vec3& point, float slack = 1e-3f) const;

 private:
  struct Node {
    glm::vec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: faces order_[first, first + count)
    uint32_t left = 0, right = 0;   // inner node (count == 0): children
  };
  // One node of a build under way: its faces order_[begin, end), split further or made a leaf.
  struct Job {
    uint32_t node, begin, end;
  };
  void buildNode(const Job& job);
  void faceBox(uint32_t f, glm::vec3& lo, glm::vec3& hi) const;

  // The mesh as drawn: its vertices in floats and its faces (a copy: the editor's mesh may be
  // replaced or freed before the view syncs again, and picking in between must stay safe).
  // While the copy is made, the mesh is held (source_) and copied_ counts its vertices, then
  // its faces, done.
  std::vector<glm::vec3> pos_;
  std::vector<uint32_t> faceStart_, corners_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;           // faces in leaf order
  std::vector<uint32_t> leafOf_, parent_;  // per face its leaf, per node its parent (for refit)
  // A build under way: nodes still to split, and per face its box centre and box (2 per face).
  std::vector<Job> jobs_;
  std::vector<glm::vec3> centroids_, boxes_;
  size_t placed_ = 0;  // faces in finished leaves
  std::shared_ptr<const PolyMesh> source_;
  size_t copied_ = 0;
};

// Ray casting against the live surface: a BVH over its shell slots (each leaf tests the quads
// of its slots, two triangles each, as drawn). An edit refits the boxes of the slots it changed
// and their ancestors; the tree is rebuilt when the layout changes or after many refits.
class SurfaceBvh {
 public:
  void build(const LiveSurface& surface);
  // The same build over several calls (a big surface's share per frame: at level 1 of 100k
  // cubes the whole build holds a frame for a quarter of a second): beginBuild(), then
  // continueBuild() until it returns true. The tree is empty (answers nothing) until then, and
  // the surface must not change in between. Gives the same tree as build().
  void beginBuild(const LiveSurface& surface);
  bool continueBuild(double budgetMs);
  bool building() const { return job_.active; }
  double buildProgress() const;  // 0..1
  void refit(const LiveSurface& surface, const std::vector<uint32_t>& slots);
  void clear() { *this = SurfaceBvh(); }
  bool empty() const { return job_.active || nodes_.empty() || !(nodes_[0].lo.x <= nodes_[0].hi.x); }
  // Bounds of every live face (zero when there are none).
  glm::vec3 lo() const { return empty() ? glm::vec3(0.0f) : nodes_[0].lo; }
  glm::vec3 hi() const { return empty() ? glm::vec3(0.0f) : nodes_[0].hi; }
  size_t refitsSinceBuild() const { return refitted_; }

  // As MeshBvh; RayHit::face is a face of the surface.
  std::optional<RayHit> raycast(const glm::vec3& origin, const glm::vec3& dir,
                                float tMax = std::numeric_limits<float>::infinity()) const;
  bool visible(const glm::vec3& eye, const glm::vec3& point, float slack = 1e-3f) const;

 private:
  static constexpr uint32_t kNone = UINT32_MAX;
  // A leaf holds up to four slots (each with its own box, tested before its triangles): half the
  // nodes of two-slot leaves, and a ray meets about as many triangles.
  static constexpr uint32_t kLeafSlots = 4;
  struct Node {
    glm::vec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: slots order_[first, first + count)
    uint32_t left = 0, right = 0, parent = kNone;
  };
  // A slot's box: the surface's bounds of its faces, in floats rounded outward (empty when
  // dead). Read from the surface each time rather than copied (24 bytes per slot).
  void slotBox(uint32_t slot, glm::vec3& lo, glm::vec3& hi) const;
  void fitNode(uint32_t node);
  // A build under way: the slots sorted along the curve (nextSlot: all of them once done), then
  // the ranges still to split (a stack, so that nodes are numbered depth-first, left first, as
  // a recursion would number them).
  struct Range {
    uint32_t begin, end, parent;
    bool left;
  };
  struct BuildJob {
    bool active = false;
    uint32_t nextSlot = 0;
    std::vector<Range> ranges;
    size_t rangesDone = 0;
  } job_;
  void sortSlotsAlongCurve();
  void splitRange(const Range& r);

  const LiveSurface* surface_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_, leafOf_;  // slots in leaf order; per slot its leaf
  size_t refitted_ = 0;
};

}  // namespace bl::render
