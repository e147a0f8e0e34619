// The one editor API. Every edit - from a menu, a shortcut, the JS API, the CLI or a test -
// is a command run here: the Editor checks it against the current model, applies it whole or
// not at all, records what undo needs, and reports what changed. Queries (meshes, stats,
// picking) read the current state and never change it.
#pragma once
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/edit/history.h"
#include "core/edit/selection.h"
#include "core/edit/symmetry.h"
#include "core/grid/cube_grid.h"
#include "core/mesh/poly_mesh.h"
#include "core/result.h"
#include "core/shell/shell.h"
#include "core/subdiv/live_surface.h"

namespace bl {

using Json = nlohmann::json;

// How Editor::commitCubeChanges commits a change list (see there).
struct CommitOptions {
  bool mirrored = false;
  bool mergeWithLast = false;
};

class Editor {
 public:
  Editor();

  // Runs one command, e.g. {"op": "addCube", "x": 0, "y": 0, "z": 0}. The result is
  // {"ok": true, ...} or {"ok": false, "error": "..."}; a failed command changes nothing.
  // The commands, their arguments and help texts are listed by commands() (commands.h).
  Json run(const Json& command);

  // Replace the whole model (New, Open, Import), its look too (a file's texture and materials;
  // none by default). Undoable like every edit.
  void replaceWithCubes(CubeGrid grid, const std::string& label, ModelLook look = {});
  void replaceWithMesh(PolyMesh mesh, const std::string& label);

  bool undo();
  bool redo();
  // In post-processing: how many undo steps lead back to the cubes it began from (the entry
  // that entered it, or opened a mesh into it, has the cubes on its other side); none when
  // that entry has left the history (trimmed) or no cubes came before.
  std::optional<size_t> stepsBackToModelling() const;
  bool canUndo() const { return history_.canUndo(); }
  bool canRedo() const { return history_.canRedo(); }
  std::string undoLabel() const;
  std::string redoLabel() const;
  History& history() { return history_; }

  // ---- state ----
  Phase phase() const { return phase_; }
  const CubeGrid& grid() const { return grid_; }
  const PolyMesh& postMesh() const { return *postMesh_; }
  // The same mesh shared: a view that reads it over several frames holds it (the editor changes
  // it in place only by local edits, which that view is told of; a new mesh replaces the pointer).
  std::shared_ptr<const PolyMesh> postMeshShared() const { return postMesh_; }
  const Selection& selection() const { return selection_; }
  SelectMode selectMode() const { return selectMode_; }
  int subdivLevel() const { return subdivLevel_; }
  // The mirror planes of symmetry mode (a view setting like the level: not undoable, not saved).
  const Symmetry& symmetry() const { return symmetry_; }
  // Attributes given to the next cube (the preview window). Its colour is also the paint
  // colour: one current colour, as in MagicaVoxel and Goxel, so what is painted is what gets
  // built next, the preview shows it, and the eyedropper and palette set both at once.
  const FaceAttr& newCubeAttr() const { return newCubeAttr_; }
  // Colours painted, filled or picked with the eyedropper last, the newest first, each once
  // (by colorKey); kept for the palette, not part of the model or its history.
  const std::vector<Rgba>& recentColors() const { return recentColors_; }
  static constexpr size_t kRecentColors = 12;
  // Bumps on every change of the model (not of selection or view settings).
  uint64_t revision() const { return revision_; }
  uint64_t selectionRevision() const { return selectionRevision_; }
  // What changed in the post-processing mesh since model revision `since`, for a view that
  // follows it locally: the vertices that moved and the faces whose data (colour, smooth flag)
  // changed, each once, ascending; or everything (a new mesh, a topology change, a phase
  // change, or changes too long ago to be kept).
  struct MeshEdits {
    bool everything = false;
    std::vector<uint32_t> vertices, faces;
  };
  MeshEdits postEditsSince(uint64_t since) const;

  // ---- derived meshes (cached, rebuilt lazily) ----
  // Level 0: the shell of the cube model, or the post-processing mesh.
  const PolyMesh& baseMesh() const;
  // In the modelling phase, base face i is face sources()[i] of a cube.
  const std::vector<Shell::FaceSource>& faceSources() const;
  // What is shown: the base mesh subdivided to subdivLevel() (modelling phase) or the
  // post-processing mesh as it is. A compact copy of surface() in the modelling phase.
  const PolyMesh& displayMesh() const;
  // Modelling phase: the shell subdivided to subdivLevel(), in shell slots, updated locally by
  // every cube edit; views draw and pick it and follow its changedBaseSlots().
  const LiveSurface& surface() const;
  // The shell of the cubes (a rebuild under way is finished first).
  const Shell& shell() const;
  // A big model's new surface (a level change, a load, a big batch or its undo) can be built
  // over several frames: stepSurface() works on it for about budgetMs and returns true once
  // surface() is up to date. A load or big batch rebuilds the shell first, in the same steps.
  // Meanwhile the last surface stays whole (views keep drawing what they uploaded, and pick
  // nothing: the shell may no longer match it); surface(), shell() or a cube edit finishes the
  // build at once, a load or level change starts it anew.
  bool stepSurface(double budgetMs) const;
  bool surfaceReady() const {
    return !shell_.rebuilding() && !surfaceStale_ && surface_.built() && surface_.level() == subdivLevel_;
  }
  bool surfaceBuilding() const { return pending_ != nullptr || shell_.rebuilding(); }
  bool shellBuilding() const { return shell_.rebuilding(); }
  double surfaceBuildProgress() const;
  int shownLevel() const { return surface_.built() ? surface_.level() : 0; }  // of the last whole surface
  // The fields of `bricklayer-cli info`.
  Json stats() const;

  // The most faces the editor lets what it holds grow to: the post-processing mesh (a free
  // polygon mesh, about 740 bytes of heap a face with its history, buffers and picking: measured
  // in Chromium) and the modelling phase's live surface (about 105 bytes a face). A command that
  // would pass one is refused before it starts, with the size and the limit in its message. The
  // web build sets them from the wasm heap's ceiling (App::init); natively both are kMaxEditorFaces.
  static constexpr double kMeshBytesPerFace = 740, kSurfaceBytesPerFace = 105;
  size_t meshFaceLimit() const { return meshFaceLimit_; }
  size_t surfaceFaceLimit() const { return surfaceFaceLimit_; }
  void setFaceLimits(size_t mesh, size_t surface) {
    meshFaceLimit_ = mesh;
    surfaceFaceLimit_ = surface;
  }
  // The limits for a heap of `bytes` (three quarters of it: a command holds its input and its
  // result at once).
  void setFaceLimitsForHeap(double bytes) {
    setFaceLimits(size_t(0.75 * bytes / kMeshBytesPerFace), size_t(0.75 * bytes / kSurfaceBytesPerFace));
    setMemoryBudget(size_t(0.75 * bytes));
  }
  // The bytes the model, its history and what a command builds may take together (0: no
  // budget). Before a command that grows the model would pass it, the history gives way
  // first: its oldest undo steps are dropped, and the command's message says so.
  void setMemoryBudget(size_t bytes) { memoryBudget_ = bytes; }
  size_t memoryBudget() const { return memoryBudget_; }
  // An export writes the mesh at its level and the file's bytes at once: about 400 bytes a face.
  static constexpr double kExportBytesPerFace = 400;
  size_t exportFaceLimit() const { return memoryBudget_ ? size_t(double(memoryBudget_) / kExportBytesPerFace) : kMaxEditorFaces; }
  // The refusal of what would pass a limit ("Opening big.obj would give 6.3 million faces; the
  // limit here is 2.18 million faces"), or "" when `faces` is within it.
  static std::string roomRefusal(size_t faces, size_t limit, const std::string& doing);
  static std::string facesText(size_t n);  // "6.3 million faces", "420 faces"
  // Right before something that fits its limit builds a result of about `resultBytes`: the
  // history's oldest undo steps are dropped until the result, the model as it is and the history
  // fit the memory budget together. Returns how many.
  size_t makeRoom(double resultBytes);
  // What the model held takes, with its buffers and picking (estimated per face, as the limits):
  // the post-processing mesh and the live surface (kept built in post-processing).
  double modelBytes() const;
  // The refusal of a result of `resultBytes` that would not fit the memory budget beside the model
  // shown, even with the history empty ("Level 4 would need about 1.61 GB beside the model shown
  // (0.35 GB); the limit here is 1.5 GB"), or "". A result smaller than the model (a lower level)
  // is never refused: it frees memory.
  std::string memoryRefusal(double resultBytes, const std::string& doing) const;

  // ---- the look: texture atlas and materials (core/look/) ----
  // The atlas (null: none) and material library; lookRevision() changes with either (a view
  // uploads the atlas again), atlasPixelsSince() says which pixels a stroke changed.
  const TextureAtlas* atlas() const { return look_.atlas.get(); }
  const MaterialLibrary& materials() const { return look_.materials; }
  uint64_t lookRevision() const { return lookRevision_; }
  // The rows of the atlas changed since lookRevision `since` by pixel strokes alone ([first,
  // last), rows from the top), or nullopt when the atlas was replaced (upload it whole).
  std::optional<std::pair<int, int>> atlasRowsSince(uint64_t since) const;

  // Post-processing: vertices the selection moves (from selected vertices, edges and faces).
  std::vector<uint32_t> selectedPostVertices() const;
  // Modelling: the cells of the selected cubes and of the cubes of selected faces.
  std::set<CellKey> selectedCubeCells() const;

 private:
  friend struct CommandContext;
  // Cube edits: validated change lists applied in one go.
  void applyCubeChanges(const std::vector<CubeChange>& changes, bool forward);
  // mirrored: the changes are first merged with their mirror images under symmetry()
  // (withMirroredChanges); that can fail, and then nothing is changed. mergeWithLast: the
  // changes join the newest history entry (one undo step for a paint stroke). Returns how many
  // mirrored changes were added.
  Result<size_t> commitCubeChanges(std::vector<CubeChange> changes, const std::string& label, CommitOptions options = CommitOptions());
  void noteRecentColor(const Rgba& color);
  // Goes to the state `to` from the state `from`, the two sides of one history entry.
  void applySnapshot(const ModelSnapshot& to, const ModelSnapshot& from);
  ModelSnapshot snapshotNow(bool withGrid) const;
  void commitSnapshot(ModelSnapshot before, ModelSnapshot after, const std::string& label,
                      std::optional<ModelLook> look = std::nullopt);
  void setPostMesh(std::shared_ptr<PolyMesh> mesh);
  // A post-processing edit that keeps the topology, changed in place (undo stores the change).
  void commitMeshChange(MeshChange change, const std::string& label);
  void applyMeshChange(const MeshChange& change, bool forward);
  // The look replaced (with cube changes in the same undo step, e.g. faces that used a deleted
  // material), or pixels painted (mergeWithLast: one stroke, one undo step).
  void commitLook(ModelLook after, std::vector<CubeChange> changes, const std::string& label);
  void commitPixels(PixelChange change, const std::string& label, bool mergeWithLast);
  void setLook(const ModelLook& look);
  void applyPixels(const PixelChange& change, bool forward);
  void pruneSelection();
  void touchModel();
  void touchSelection() { ++selectionRevision_; }
  // A build under way for another level is dropped at once (Cancel frees its memory).
  void setSubdivLevel(int level);
  void rebuildShell();

  Phase phase_ = Phase::Modelling;
  CubeGrid grid_;
  mutable Shell shell_;  // rebuilt in steps by the const stepSurface()
  std::shared_ptr<PolyMesh> postMesh_;
  // postEditsSince's record: the MeshChanges applied at model revisions (journalBase_, revision_],
  // one entry per revision (a revision without one was a whole change).
  struct MeshJournalEntry {
    uint64_t revision;
    std::vector<uint32_t> vertices, faces;
  };
  std::deque<MeshJournalEntry> meshJournal_;
  size_t meshJournalItems_ = 0;
  Selection selection_;
  SelectMode selectMode_ = SelectMode::Face;
  int subdivLevel_ = 0;
  size_t meshFaceLimit_ = kMaxEditorFaces, surfaceFaceLimit_ = kMaxEditorFaces;
  size_t memoryBudget_ = 0;
  Symmetry symmetry_;
  ModelLook look_;
  uint64_t lookRevision_ = 1;
  // Pixel strokes since the atlas was last replaced: per look revision the rows it changed.
  std::deque<std::pair<uint64_t, std::pair<int, int>>> pixelJournal_;
  uint64_t atlasReplaced_ = 1;  // the look revision of the last replacement
  FaceAttr newCubeAttr_;
  std::vector<Rgba> recentColors_;
  // The paint stroke a "continue" paint command adds to: the faces it coloured, and the model
  // revision and history size right after it. Anything else that changes the model or the
  // history (an edit, undo, redo) leaves them behind, and the next paint starts a new stroke.
  struct PaintStroke {
    uint64_t revision = 0;
    size_t historySize = 0;
    std::set<uint64_t> faces;
  } paintStroke_;
  // The same for pixel strokes (paintPixels with "continue"): the look revision after it.
  struct PixelStroke {
    uint64_t lookRevision = 0;
    size_t historySize = 0;
  } pixelStroke_;
  History history_;
  uint64_t revision_ = 1, selectionRevision_ = 1;

  mutable uint64_t baseRevision_ = 0, displayRevision_ = 0;
  mutable int displayLevel_ = -1;
  mutable PolyMesh base_, display_;
  mutable LiveSurface surface_;
  mutable bool surfaceStale_ = true;  // the shell was rebuilt: the next surface() builds
  mutable bool buildIncludesShell_ = false;  // the build under way began with the shell (progress)
  mutable std::unique_ptr<LiveSurface> pending_;  // the surface stepSurface() is building
  mutable std::vector<Shell::FaceSource> sources_;
};

// Keys used in selections and command arguments.
inline uint64_t faceSelKey(const glm::ivec3& cell, int dir) { return (CubeGrid::key(cell) << 3) | uint64_t(dir); }
inline glm::ivec3 faceSelCell(uint64_t k) { return CubeGrid::cellOf(k >> 3); }
inline int faceSelDir(uint64_t k) { return int(k & 7); }

}  // namespace bl
