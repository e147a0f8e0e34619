// The cube model's shell subdivided to the current level, kept up to date locally.
//
// Every shell face is a quad and the shell is closed and manifold, so each level is stored as
// halfedge-style flat arrays whose indices follow from the level above by arithmetic (the
// refinement rule of Dupuy and Vanhoey, "A Halfedge Refinement Rule for Parallel Catmull-Clark
// Subdivision", HPG 2021), in the same slot layout as the shell:
//   - corner i of face f is corner 4 f + i; corner c's child quad is face c of the next level,
//     so the level-L faces of shell face slot s are the contiguous block [s 4^L, (s + 1) 4^L);
//   - the vertices of level k + 1 are [vertex points | edge points (indexed by the lower corner
//     of the edge) | face points], each placed by its parent's index;
//   - twin(c) is the corner of the neighbouring face along c's edge, in the other direction.
// Positions: level 0's are the shell's lattice points, read from it; the levels between keep
// doubles (the next level is computed from them, as refine() does); the top level keeps floats,
// within a float's rounding of refine() (its own edge and vertex points read its face points
// back as floats). Every view draws and picks in floats, and it is the largest array: a
// 100k-cube sponge at level 1 touches 22 instead of 44 MB of fresh memory there, which on these
// VMs costs 2.4 ms a MB.
// An edit marks the shell slots it changed; each level then recomputes the faces those reach
// (one ring further per level) and nothing else. The positions, rules and arithmetic are those
// of refine() (refine.cpp), so both give the same mesh; tests compare them after random edits.
#pragma once
#include <algorithm>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "core/grid/cube_grid.h"
#include "core/mesh/poly_mesh.h"
#include "core/shell/shell.h"
#include "core/subdiv/rules.h"

namespace bl {

class LiveSurface {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  // Everything from scratch at `level` (load, level change, or when the shell outgrew the layout).
  void build(const Shell& shell, const CubeGrid& grid, int level);
  // The same build spread over several calls (a big model's level change, a frame's share at a
  // time): beginBuild() lays it out, each continueBuild() works about budgetMs and returns
  // true when the surface is whole. The shell and grid must stay the same in between; nothing
  // else may be asked of the surface until it is whole.
  void beginBuild(const Shell& shell, int level);
  bool continueBuild(const Shell& shell, const CubeGrid& grid, double budgetMs);
  bool building() const { return job_.stage != BuildJob::kNone; }
  double buildProgress() const;  // 0..1
  // After shell.update(): redo what shell.changedFaceSlots() reaches. Falls back to build()
  // when the shell has more slots than the layout holds.
  void update(const Shell& shell, const CubeGrid& grid);

  int level() const { return level_; }
  bool built() const { return !levels_.empty(); }
  // ---- the surface at level(): quads in slots (dead slots belong to no shell face) ----
  size_t faceSlots() const { return top().faceCap; }
  uint32_t facesPerBaseSlot() const { return 1u << (2 * level_); }
  uint32_t baseSlotOf(uint32_t face) const { return face >> (2 * level_); }
  bool faceAlive(uint32_t face) const { return baseAlive_[baseSlotOf(face)] != 0; }
  size_t baseSlots() const { return baseAlive_.size(); }
  bool baseAlive(uint32_t slot) const { return baseAlive_[slot] != 0; }
  const FaceData& faceData(uint32_t face) const { return baseData_[baseSlotOf(face)]; }
  // A shell slot's corners in its tile coordinates (Shell::tileFrame), for views that draw tiles.
  const TileFrame& tileFrame(uint32_t slot) const { return baseFrame_[slot]; }
  uint32_t cornerVertex(uint32_t corner) const { return vertAt(level_, corner); }
  const glm::vec3& position(uint32_t vertex) const { return top().posF[vertex]; }
  const glm::vec3& cornerPosition(uint32_t corner) const { return top().posF[vertAt(level_, corner)]; }
  // The corner along the same edge in the neighbouring face (meaningless in dead slots).
  uint32_t twin(uint32_t corner) const { return twinAt(level_, corner); }
  // The twin of a corner whose edge lies inside its shell face (!cornerOnBaseEdge): it follows
  // from the layout alone, so it holds for dead slots too.
  uint32_t innerTwin(uint32_t corner) const;
  // The shading normal at a corner (unit; crease angle kCreaseDegrees, flat faces their own
  // normal), as cornerNormals() (normals.cpp) gives it. Computed when asked: only the GPU
  // upload needs it, once per changed corner.
  glm::vec3 cornerNormal(uint32_t corner) const;
  // The same for the corners [first, first + count) (those of dead slots are left as they are),
  // a vertex at a time: the faces around a vertex are walked once for all its corners in the
  // range, not twice per corner (the upload of a big surface spent most of its time there).
  void cornerNormals(uint32_t first, uint32_t count, glm::vec3* out) const;
  // Whether corner c's edge lies on an edge of the shell (a cube edge, drawn black).
  bool cornerOnBaseEdge(uint32_t corner) const;
  size_t aliveFaceCount() const { return size_t(aliveBase_) << (2 * level_); }

  // Shell slots whose faces at level() changed in the last build() or update() (positions,
  // normals, attributes, or the slot died), each once, ascending; and whether it was a build.
  const std::vector<uint32_t>& changedBaseSlots() const { return changedBase_; }
  bool lastWasBuild() const { return lastWasBuild_; }

  // What changed since a view last looked (several edits may come between two frames):
  // the shell slots to redo, or everything (a build since, or too long ago).
  struct Changes {
    bool everything = false;
    std::vector<uint32_t> slots;  // ascending, each once
    bool empty() const { return !everything && slots.empty(); }
  };
  uint64_t serial() const { return serial_; }  // new on every build() and update(), unique across surfaces
  Changes changesSince(uint64_t serial) const;

  // The figures of analyze(toPolyMesh()) without building that mesh: counts follow from the
  // shell's by Euler's formula (every level is a closed quad mesh of the same topology), the
  // sidedness checks run on the shell's twins, volume and bounds are kept per shell slot and
  // updated with the slots an edit changes. O(shell faces), not O(shown faces).
  MeshStats stats() const;
  // Only stats()'s bounds (zero without live faces), from the same per-slot figures: no walk over
  // the shell's vertices (a view frames a new surface with it before its picking tree exists).
  void bounds(glm::dvec3& lo, glm::dvec3& hi) const;
  // The bounds of one slot's faces at level() (zero in a dead slot): kept with its figures, so a
  // picking tree takes them instead of walking the slot's corners again.
  void slotBounds(uint32_t slot, glm::vec3& lo, glm::vec3& hi) const {
    lo = slotFigures_[slot].lo;
    hi = slotFigures_[slot].hi;
  }

  // The live faces as a compact PolyMesh (the display mesh for exports, stats and commands).
  // Faces come in slot order, so base face i is the i-th live shell slot (as Shell::buildMesh).
  void toPolyMesh(PolyMesh& out) const;

  static constexpr double kCreaseDegrees = 60.0;
  // Bytes held by all levels (the benchmark's bytes per output quad).
  size_t memoryBytes() const;

 private:
  struct Level {
    uint32_t faceCap = 0, vertCap = 0;
    std::vector<uint32_t> cornerVert;  // 4 per face slot; empty at the top level (see vertAt)
    std::vector<uint32_t> twin;        // 4 per face slot (kNone in dead slots); empty at the top level
    std::vector<uint32_t> vertCorner;  // per vertex: one live corner starting there; empty at the top level
    std::vector<glm::dvec3> pos;       // per vertex, between level 0 (the shell's points) and the top
    std::vector<glm::vec3> posF;       // per vertex, at the top level only: pos rounded to floats
    std::vector<uint32_t> faceMark, vertMark;  // visit stamps of local updates
  };
  // A run of face (or slot) indices.
  struct FaceSpan {
    const uint32_t* first;
    const uint32_t* last;
    FaceSpan(const uint32_t* a, const uint32_t* b) : first(a), last(b) {}
    FaceSpan(const std::vector<uint32_t>& v) : first(v.data()), last(v.data() + v.size()) {}  // NOLINT: implicit on purpose
    const uint32_t* begin() const { return first; }
    const uint32_t* end() const { return last; }
  };
  // Where a resumable build stands (beginBuild / continueBuild).
  struct BuildJob {
    enum Stage { kNone, kBaseFaces, kTwins, kRefine, kNormals, kFigures } stage = kNone;
    int level = 0, pass = 0;  // kRefine: the level being refined and its pass
    size_t cursor = 0;        // the next item of the stage
    std::vector<uint32_t> faces;  // the live faces of the level at hand
    double done = 0, total = 1;   // work items, for the progress
    void next(Stage s) {
      stage = s;
      cursor = 0;
    }
  };
  enum class RefinePass { FacePoints, EdgePoints, VertexPoints, Topology };
  const Level& top() const { return levels_.back(); }
  static uint32_t next(uint32_t c) { return (c & ~3u) | ((c + 1) & 3u); }
  static uint32_t prev(uint32_t c) { return (c & ~3u) | ((c + 3) & 3u); }
  // Corner c's vertex and twin at level k. Stored, except at the top level above 0: there
  // they follow from level k - 1 by the child rules of refineFaces() (corner c's quad is
  // (V'_c, E_c, F, E_prev(c))), which saves a third of the finest level's memory.
  uint32_t vertAt(int k, uint32_t c) const {
    const Level& l = levels_[size_t(k)];
    if (!l.cornerVert.empty()) return l.cornerVert[c];
    const Level& p = levels_[size_t(k) - 1];
    const uint32_t pc = c >> 2;
    switch (c & 3u) {
      case 0: return p.cornerVert[pc];
      case 1: return p.vertCap + std::min(pc, p.twin[pc]);
      case 2: return p.vertCap + 4 * p.faceCap + (pc >> 2);
      default: return p.vertCap + std::min(prev(pc), p.twin[prev(pc)]);
    }
  }
  // A live corner starting at vertex v of level k: stored, except at the top level above 0,
  // where it follows from the child rules as vertAt does (refineFaces() writes the same).
  uint32_t vertCornerAt(int k, uint32_t v) const {
    const Level& l = levels_[size_t(k)];
    if (!l.vertCorner.empty()) return l.vertCorner[v];
    const Level& p = levels_[size_t(k) - 1];
    if (v < p.vertCap) return 4 * p.vertCorner[v];                      // a vertex point
    if (v < p.vertCap + 4 * p.faceCap) return 4 * (v - p.vertCap) + 1;  // an edge point
    return 4 * (4 * (v - p.vertCap - 4 * p.faceCap)) + 2;                // a face point
  }
  uint32_t twinAt(int k, uint32_t c) const {
    const Level& l = levels_[size_t(k)];
    if (!l.twin.empty()) return l.twin[c];
    const Level& p = levels_[size_t(k) - 1];
    const uint32_t pc = c >> 2;
    switch (c & 3u) {
      case 0: return 4 * next(p.twin[pc]) + 3;
      case 1: return 4 * next(pc) + 2;
      case 2: return 4 * prev(pc) + 1;
      default: return 4 * p.twin[prev(pc)];
    }
  }
  // The rule of a level-k face at step k + 1, from its base face's data: a few comparisons, where
  // storing the rules of both kinds took 112 bytes per base face (a fifth of the level-1 surface).
  FaceRule ruleOf(uint32_t face, int k) const { return faceRule(baseData_[face >> (2 * k)], k == 0 ? 1 : 2); }
  void allocate(const Shell& shell, int level);
  void setBaseFace(const Shell& shell, const CubeGrid& grid, uint32_t slot);
  // Recompute level k + 1 from level k for `faces` (live level-k faces, each once); in an update,
  // `recomputed` receives the level-(k + 1) vertices it wrote (nullptr in a build).
  void refineFaces(const Shell& shell, int k, const std::vector<uint32_t>& faces, std::vector<uint32_t>* recomputed);
  // One of the four passes of that over some of the faces (each pass reads what the passes
  // before it wrote for every face, so a build runs each pass over all faces in turn).
  void refineFaces(const Shell& shell, int k, FaceSpan faces, RefinePass pass, std::vector<uint32_t>* recomputed);
  uint32_t lowestCornerAround(int k, uint32_t corner) const;
  // Live faces of level k with a vertex among `verts`, added to `faces` (stamped, each once).
  void addRingFaces(int k, const std::vector<uint32_t>& verts, std::vector<uint32_t>& faces);
  void computeFaceNormals(FaceSpan faces);
  void markChangedSlots(const std::vector<uint32_t>& topFaces, const std::vector<uint32_t>& deadSlots);

  int level_ = 0;
  uint32_t aliveBase_ = 0, stamp_ = 0;
  std::vector<Level> levels_;
  std::vector<uint8_t> baseAlive_;
  std::vector<FaceData> baseData_;
  std::vector<TileFrame> baseFrame_;
  // baseData_'s smooth flags alone: the shading normals ask them of every face around every
  // vertex, and a whole FaceData per look missed the cache more often (7 % of their time).
  std::vector<uint8_t> baseSmooth_;
  std::vector<glm::vec3> faceArea_;  // top level: half the Newell vector per face
  struct SlotFigures {
    double volume = 0;  // six times the signed volume under the slot's faces
    glm::vec3 lo{0.0f}, hi{0.0f};  // of the top level's float positions: exact
  };
  std::vector<SlotFigures> slotFigures_;
  void updateSlotFigures(FaceSpan slots);
  std::vector<uint32_t> changedBase_;
  bool lastWasBuild_ = true;
  uint64_t serial_ = 0, buildSerial_ = 0;
  uint64_t journalFrom_ = 0;  // the journal holds every update after this serial
  std::deque<std::pair<uint64_t, std::vector<uint32_t>>> journal_;  // the last updates' slots
  size_t journalSlots_ = 0;
  BuildJob job_;
};

// Where corner `corner` (of the 4 * 4^level in a slot) lies in its shell face: (a, b) in [0, 1]^2,
// a along the face's edge from its corner 0 to corner 1, b from corner 0 to corner 3. Corner d's
// child quad is (V'_d, E_d, F, E_{d-1}): the quarter at the parent's corner d.
glm::vec2 slotCornerPlace(uint32_t corner, int level);

// A cube model's subdivided surface at `level` as a PolyMesh, through a LiveSurface built for it
// and freed before returning: about 100 bytes per output quad at its peak plus the mesh, where
// subdivide() on the shell mesh takes several hundred. Level 0 is the shell mesh. Exports, the
// CLI and entering post-processing use this for cube models; subdivide() stays for free meshes.
PolyMesh subdividedSurface(const Shell& shell, const CubeGrid& grid, int level);
PolyMesh subdividedSurface(const CubeGrid& grid, int level);

}  // namespace bl
