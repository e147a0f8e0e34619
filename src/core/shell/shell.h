// Cubes -> one closed, consistently oriented polygon mesh (thesis 4.2.3, 5.1).
// A cube face is part of the shell when the cell behind it is empty. Cubes that touch
// only along an edge or at a corner are kept apart: a shell vertex is a lattice point
// *and* one fan of faces around it, so every vertex has exactly one fan and every edge
// two faces. The shell is updated locally: only faces around changed cells are redone.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <unordered_set>
#include <memory>
#include <vector>

#include "core/flat_map.h"
#include "core/grid/cube_grid.h"
#include "core/look/atlas.h"
#include "core/mesh/poly_mesh.h"

namespace bl {

// Which cells hold a cube, as the fan rules ask it (shell.cpp).
class Occupancy {
 public:
  // dense: a bit per cell of the model's box when that is not too big (for a rebuild).
  Occupancy(const CubeGrid& grid, bool dense);
  bool operator()(const glm::ivec3& cell) const;

 private:
  size_t index(const glm::ivec3& cell) const {
    const glm::ivec3 d = cell - lo_;
    return (size_t(d.z) * size_t(size_.y) + size_t(d.y)) * size_t(size_.x) + size_t(d.x);
  }
  const CubeGrid* grid_;
  glm::ivec3 lo_{0}, size_{0};
  std::vector<uint64_t> bits_;
};

class Shell {
 public:
  // Rebuild from scratch (used on load and by tests as the reference).
  void rebuild(const CubeGrid& grid);
  // The same over several calls, a big model's share per frame: beginRebuild() empties the shell,
  // continueRebuild() adds the faces of the next cubes for about budgetMs and returns true once
  // every cube is in. The grid must not change meanwhile; update() needs the rebuild done.
  void beginRebuild(const CubeGrid& grid);
  bool continueRebuild(const CubeGrid& grid, double budgetMs);
  bool rebuilding() const { return rebuildOccupancy_ != nullptr; }
  double rebuildProgress() const;  // 0..1; 1 when not rebuilding
  // Recompute the faces around the given cells after they were added, removed or changed.
  // A face whose corners stay the same keeps its slot.
  void update(const CubeGrid& grid, const std::vector<glm::ivec3>& changedCells);

  size_t faceCount() const { return faceSlotOf_.size(); }
  size_t vertexCount() const { return vertexSlotOf_.size(); }

  // ---- slot layout (what the live subdivision reads) ----
  // Faces and vertices live in slots that keep their index while they exist; freed slots are reused.
  // Corner i of face slot s is corner 4 * s + i.
  size_t faceSlotCount() const { return faces_.size(); }
  size_t vertexSlotCount() const { return verts_.size(); }
  bool faceAlive(uint32_t slot) const { return faces_[slot].dir >= 0; }
  const std::array<uint32_t, 4>& faceVerts(uint32_t slot) const { return faces_[slot].verts; }
  glm::ivec3 vertexPoint(uint32_t slot) const { return verts_[slot].point; }
  bool vertexAlive(uint32_t slot) const { return verts_[slot].refs > 0; }
  // The slot of the shell face of `cell` facing `dir`, or kNone. For a unit face inside an entity
  // cube's rectangle, that rectangle's slot.
  static constexpr uint32_t kNone = UINT32_MAX;
  uint32_t faceSlot(const glm::ivec3& cell, int dir) const;
  // Entity cubes: each exposed side of an entity is split into rectangles along the cut lines
  // of everything that touches it (entityCuts and groupRects in shell.cpp). A rectangle's source cell is its
  // anchor, the unit face at its minimum corner; its span is its size in cells (1 across it).
  uint32_t faceEntity(uint32_t slot) const { return faces_[slot].entity; }
  glm::ivec3 faceSpan(uint32_t slot) const { return faces_[slot].span; }
  // The face slots of entity id (empty if it has none).
  const std::vector<uint32_t>& entityFaceSlots(uint32_t id) const;
  // The corner whose edge runs from vertex slot a to vertex slot b, or kNone.
  uint32_t cornerFromTo(uint32_t a, uint32_t b) const;
  // Face slots added, removed, redone or whose cube changed by the last rebuild() or update(),
  // each once. After rebuild() it lists every live slot.
  const std::vector<uint32_t>& changedFaceSlots() const { return changed_; }

  // The shell as a compact mesh (level 0): faces carry their cube face's attributes,
  // FaceData::source indexes faceSources().
  struct FaceSource {
    glm::ivec3 cell;
    int dir;
  };
  FaceSource faceSource(uint32_t slot) const { return {faces_[slot].cell, faces_[slot].dir}; }
  // What the face in `slot` carries into subdivision: its cube face's attributes and centre.
  FaceData faceData(const CubeGrid& grid, uint32_t slot) const;
  // Where the face's corners are in its own tile coordinates (core/look/atlas.h).
  TileFrame tileFrame(uint32_t slot) const;
  void buildMesh(const CubeGrid& grid, PolyMesh& out, std::vector<FaceSource>& sources) const;

 private:
  struct FaceSlot {
    glm::ivec3 cell;  // a unit face's cube, or an entity rectangle's anchor cell
    int8_t dir = -1;  // -1: free slot
    std::array<uint32_t, 4> verts{};
    uint32_t entity = 0;       // 0: a unit cube's face
    glm::ivec3 span{1, 1, 1};  // the rectangle's size in cells (1 along dir's axis)
  };
  struct Rect {
    glm::ivec3 anchor;
    int dir;
    glm::ivec3 span;
  };
  struct VertexSlot {
    glm::ivec3 point;
    uint32_t refs = 0;  // 0: free slot
  };
  static uint64_t faceKey(const glm::ivec3& cell, int dir) { return (CubeGrid::key(cell) << 3) | uint64_t(dir); }
  static uint64_t vertexKey(const glm::ivec3& point, int fan) { return (CubeGrid::key(point) << 3) | uint64_t(fan); }

  void removeFace(uint64_t key);
  // The occupancy masks of a unit cube's corner points (shell.cpp), known to a rebuild per cube.
  using CornerMasks = std::array<uint8_t, 8>;
  static CornerMasks cubeCornerMasks(const Occupancy& occupied, const glm::ivec3& cell);
  uint32_t addFace(const Occupancy& occupied, const glm::ivec3& cell, int dir, uint32_t entity = 0,
                   const glm::ivec3& span = glm::ivec3(1), const CornerMasks* cornerMasks = nullptr);
  // The (point, fan) keys of the corners face (cell, dir, span) has in the current grid
  // (cornerMasks: its unit cube's, else looked up).
  std::array<uint64_t, 4> cornerKeys(const Occupancy& occupied, const glm::ivec3& cell, int dir,
                                     const glm::ivec3& span = glm::ivec3(1), const CornerMasks* masks = nullptr) const;
  // Entity cubes: the rectangles of a group of touching entities (sharing their cuts); the slots of an entity's old rectangles that
  // are not among them are freed (first half of a redo, before the unit faces around it), then
  // the new ones are added (second half). A kept rectangle counts as changed when its anchor
  // cell is in `edited`, or always when `edited` is null.
  void entityCuts(const CubeGrid& grid, uint32_t id, const std::vector<uint32_t>& group, std::vector<int> (&cuts)[3],
                  std::set<uint32_t>& touching) const;
  // The entity and every entity that touches it, directly or through others (ascending ids).
  std::vector<uint32_t> entityGroup(const CubeGrid& grid, uint32_t id) const;
  std::map<uint32_t, std::vector<Rect>> groupRects(const CubeGrid& grid, const Occupancy& occupied,
                                                  const std::vector<uint32_t>& group) const;
  void dropStaleEntityFaces(const Occupancy& occupied, uint32_t id, std::vector<Rect>& wanted,
                            const std::unordered_set<CellKey>* edited);
  void addEntityFaces(const Occupancy& occupied, uint32_t id, const std::vector<Rect>& rects);
  uint32_t acquireVertex(uint64_t key, const glm::ivec3& point);
  void releaseVertex(uint32_t slot);

  std::vector<FaceSlot> faces_;
  std::vector<uint32_t> freeFaces_;
  FlatMap64 faceSlotOf_;  // face key -> face slot
  std::vector<VertexSlot> verts_;
  std::vector<uint32_t> freeVerts_;
  FlatMap64 vertexSlotOf_;  // vertex key -> vertex slot
  std::vector<uint64_t> vertexKeys_;  // per vertex slot, its key
  // The corners starting at each vertex slot, a list through nextOut_ (per corner; kNone ends
  // it): a vertex has a handful, so finding the corner from a to b walks a's list. A map of
  // directed edges took 25 MB at 100k cubes (the shell's largest part), these take 6.
  std::vector<uint32_t> firstOut_, nextOut_;
  void linkCorners(uint32_t slot);
  void unlinkCorners(uint32_t slot);
  std::vector<uint32_t> changed_;
  // Entity rectangles: every unit face inside one except its anchor -> its slot; each entity's
  // slots, and the box it had when they were made (an edit near that box redoes them).
  FlatMap64 entityUnitFaces_;
  std::map<uint32_t, std::vector<uint32_t>> entityFaces_;
  std::map<uint32_t, CubeGrid::EntityBox> entityBoxes_;
  std::map<uint32_t, std::vector<uint32_t>> entityGroupOf_;  // entity -> its group when its faces were made
  // A rebuild under way: the occupancy bits it reads and the next cube (in storage order).
  std::unique_ptr<const Occupancy> rebuildOccupancy_;
  size_t rebuildNext_ = 0, rebuildCount_ = 0;
  std::vector<uint32_t> rebuildEntities_;  // the entities, done after the cubes
  size_t rebuildEntityNext_ = 0;
};

// The shell of a whole cube model as a mesh (for one-off uses: CLI, exports, tests).
PolyMesh shellMeshOf(const CubeGrid& grid);

// Corner offsets of a cube face, counter-clockwise seen from outside.
const std::array<glm::ivec3, 4>& faceCornerOffsets(int dir);

}  // namespace bl
