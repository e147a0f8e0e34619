// Undo/redo: every undoable command leaves one Entry that can be applied backwards and forwards.
// Cube edits store per-cell before/after states (small, exact); post-processing edits that keep
// the topology (move, scale, colour, smooth) the vertices and faces they changed, before and
// after; phase changes, opens and subdivisions snapshots of the whole model.
// The history is unlimited in steps and bounded in bytes: the oldest entries go first.
#pragma once
#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/grid/cube_grid.h"
#include "core/look/atlas.h"
#include "core/look/materials.h"
#include "core/mesh/poly_mesh.h"

namespace bl {

struct CubeChange {
  glm::ivec3 cell;
  std::optional<Cube> before, after;
};

enum class Phase { Modelling, PostProcessing };

// A whole model: used for New/Open/enter post-processing, and post-processing edits.
struct ModelSnapshot {
  Phase phase = Phase::Modelling;
  // Set (on both sides of the entry) when the change replaces the cube model. Cubes are moved,
  // never copied (Editor::applySnapshot): the editor holds the grid of the state it is in, and
  // a side holds its state's grid only while the editor is elsewhere and left that state
  // through this entry; otherwise the side's grid is empty.
  std::shared_ptr<CubeGrid> grid;
  size_t gridCubes = 0;  // the cubes of this side's model, wherever they are (for bytes)
  // The post-processing mesh (phase PostProcessing). Shared by the two entries on either side of
  // its state and by the editor while it is there; the editor changes it in place by MeshChanges
  // only while it holds it, so it always is the state where the editor last was with it (the
  // changes between are undone before any entry's side is used again).
  std::shared_ptr<PolyMesh> mesh;
};

// A post-processing edit that keeps the topology: the positions and face data it changed
// (indices ascending, each once), as they were and as they became.
struct MeshChange {
  std::vector<uint32_t> vertices;
  std::vector<glm::dvec3> positionsBefore, positionsAfter;
  std::vector<uint32_t> faces;
  std::vector<FaceData> facesBefore, facesAfter;
  bool empty() const { return vertices.empty() && faces.empty(); }
  void apply(PolyMesh& mesh, bool forward) const;
};

// The model's look: its texture atlas (null: none) and its material library. The atlas is shared
// as the mesh is: by the entries on either side of its state and the editor, which changes it
// in place by PixelChanges only while it holds it.
struct ModelLook {
  std::shared_ptr<TextureAtlas> atlas;
  MaterialLibrary materials;
};

// Pixels of the atlas an edit changed: indices y * width + x (each once) and their
// RGBA (packed r | g << 8 | b << 16 | a << 24), as they were and as they became (in the order
// painted: pixels need not be sorted, a stroke appends the new ones).
struct PixelChange {
  std::vector<uint32_t> pixels, before, after;
  bool empty() const { return pixels.empty(); }
  void apply(TextureAtlas& atlas, bool forward) const;
};

struct HistoryEntry {
  std::string label;
  std::vector<CubeChange> cubeChanges;  // cube edit, or
  MeshChange meshChange;                // post-processing edit, or
  std::optional<ModelSnapshot> before, after;  // snapshot edit
  // Beside any of these: the look replaced (a texture loaded, materials changed, a new model),
  // or pixels of the atlas painted.
  std::optional<ModelLook> lookBefore, lookAfter;
  PixelChange pixelChange;
  size_t bytes = 0;
  bool isSnapshot() const { return before.has_value(); }
  bool isMeshChange() const { return !before && !meshChange.empty(); }
  bool isCubeEdit() const { return !before && meshChange.empty(); }
};

class History {
 public:
  explicit History(size_t byteLimit = size_t(512) << 20) : limit_(byteLimit) {}
  void push(HistoryEntry entry);
  // Adds cube changes to the newest entry (a paint stroke drawn over several frames stays one
  // undo step): a cell it already changes keeps its first `before` and takes the new `after`.
  // Needs a cube-change entry at the cursor with nothing to redo.
  void amendLast(const std::vector<CubeChange>& changes, const std::string& label);
  // The same for a pixel stroke (a pixel-change entry at the cursor with nothing to redo).
  void amendLastPixels(const PixelChange& change, const std::string& label);
  bool canUndo() const { return cursor_ > 0; }
  bool canRedo() const { return cursor_ < entries_.size(); }
  const HistoryEntry* undoEntry() const { return canUndo() ? &entries_[cursor_ - 1] : nullptr; }
  const HistoryEntry* redoEntry() const { return canRedo() ? &entries_[cursor_] : nullptr; }
  const HistoryEntry& at(size_t i) const { return entries_[i]; }  // 0: the oldest kept
  void stepBack() { --cursor_; }
  void stepForward() { ++cursor_; }
  void clear() { entries_.clear(); cursor_ = 0; bytes_ = 0; }
  size_t size() const { return entries_.size(); }
  size_t cursor() const { return cursor_; }
  size_t bytes() const { return bytes_; }
  void setLimit(size_t bytes) { limit_ = bytes; trim(); }
  // Under memory pressure: drops the oldest undo steps (never a redo step) until the history
  // holds at most `bytes`, or nothing is left to undo. Returns how many it dropped.
  size_t makeRoom(size_t bytes);

  static size_t estimateBytes(const HistoryEntry& e);

 private:
  void trim();
  std::deque<HistoryEntry> entries_;
  size_t cursor_ = 0, bytes_ = 0, limit_;
};

}  // namespace bl
