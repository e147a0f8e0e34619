// The editor's model as a view draws and picks it. GPU buffers and the picking BVH follow the
// model, the selection tint follows selectionRevision(); hover is an overlay.
//  - Modelling: the view reads the editor's live surface and, after an edit, rewrites only the
//    shell slots the surface reports changed (buffers, picking boxes, tint). Display faces are
//    surface faces: face f belongs to shell slot f / 4^level.
//  - Post-processing: the free mesh. A new one is uploaded and indexed whole; an edit that keeps
//    the topology rewrites only what it touched and refits the picking tree (Editor::postEditsSince).
#pragma once
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/edit/editor.h"
#include "render/picking.h"
#include "render/renderer.h"

namespace bl::render {

// Elements to highlight, in world space (faces are display faces, see above).
struct Highlight {
  std::vector<uint32_t> faces;
  std::vector<std::pair<glm::vec3, glm::vec3>> lines;
  std::vector<glm::vec3> points;
  bool operator==(const Highlight& o) const { return faces == o.faces && lines == o.lines && points == o.points; }
  bool empty() const { return faces.empty() && lines.empty() && points.empty(); }
};

// Where the last sync that did anything spent its time (the frame-time overlay), in ms.
struct SyncTimes {
  double mesh = 0;       // the displayed surface brought up to date (a build after a level change)
  double buffers = 0;    // GPU buffers written (positions, normals, colours, edges)
  double picking = 0;    // picking boxes refitted or rebuilt
  double selection = 0;  // selection tint and overlays
  bool modelChanged = false;
  size_t slotsRedone = 0;  // shell slots rewritten (all of them after a build)
  size_t bytesUploaded = 0;
};

class SceneView {
 public:
  // Brings buffers and picking up to date with the editor; cheap when nothing changed.
  // A new surface goes to the GPU over several syncs, about uploadBudgetMs each (a big model's
  // upload would hold one frame for a second; 0: no step this time), then its picking tree
  // likewise; meanwhile the view draws what is written and picks nothing. A change to the model
  // finishes both first.
  void sync(const Editor& editor, double uploadBudgetMs = kUploadStepMs);
  static constexpr double kUploadStepMs = 25.0;
  // The upload of a new surface: its vertices, then its picking tree (a fifth of the bar); in
  // post-processing the picking tree of a new mesh (drawn at once, picked once it is whole).
  bool uploading() const { return buffers_.surfaceUploading() || treePending_ || surfaceBvh_.building() || bvh_.building(); }
  double uploadProgress() const {
    if (bvh_.building()) return bvh_.buildProgress();
    if (buffers_.surfaceUploading()) return 0.8 * buffers_.surfaceUploadProgress();
    return 0.8 + 0.2 * (treePending_ ? 0.0 : surfaceBvh_.buildProgress());
  }
  void setHover(const Highlight& hover);
  Scene scene();

  bool hasGeometry() const { return liveFaceCount() > 0; }
  glm::vec3 bboxMin() const { return buffers_.bboxMin(); }
  glm::vec3 bboxMax() const { return buffers_.bboxMax(); }
  // Bounds of what is selected (faces as drawn, vertices, edges); false when nothing is.
  bool selectionBounds(glm::vec3& lo, glm::vec3& hi) const;
  // Bumps whenever the drawn model changed (for callers caching model-derived data).
  uint64_t meshGeneration() const { return meshGeneration_; }
  const SyncTimes& lastSyncTimes() const { return times_; }
  // Tests: post-processing's GPU vertices that differ from a whole upload of the mesh and tint
  // (read back from the GPU; more than its corners when the view holds no such mesh).
  size_t mismatchedGpuVertices(const Editor& editor) const;

  // ---- display faces ----
  bool modelling() const { return surface_ != nullptr; }
  const LiveSurface* surface() const { return surface_; }
  const PolyMesh& mesh() const { return *mesh_; }  // post-processing: the mesh as drawn
  size_t faceSlots() const;                        // ids run over [0, faceSlots())
  size_t liveFaceCount() const;
  bool faceAlive(uint32_t f) const;
  uint32_t faceSize(uint32_t f) const;
  glm::vec3 faceCorner(uint32_t f, uint32_t i) const;
  glm::vec3 faceCentroid(uint32_t f) const;
  // Modelling: the shell slot of display face f, and the faces of a slot.
  uint32_t baseSlotOf(uint32_t f) const { return surface_->baseSlotOf(f); }
  std::vector<uint32_t> facesOfSlot(uint32_t slot) const;

  std::optional<RayHit> raycast(const glm::vec3& origin, const glm::vec3& dir,
                                float tMax = std::numeric_limits<float>::infinity()) const;
  bool visible(const glm::vec3& eye, const glm::vec3& point, float slack = 1e-3f) const;

 private:
  void syncSurface(const Editor& editor, bool selectionChanged, double uploadBudgetMs);
  // The next piece of a whole upload, then the picking tree once it is all written.
  void stepUpload(double budgetMs);
  // since: the model revision this view last drew of the same mesh (none: take it whole).
  void syncPostMesh(const Editor& editor, bool modelChanged, std::optional<uint64_t> since, double uploadBudgetMs);
  void rebuildSelectionOverlay(const Editor& editor);
  void growSelectionBounds(const glm::vec3& p);

  MeshBuffers buffers_;
  MeshBvh bvh_;         // post-processing
  const Editor* atlasEditor_ = nullptr;  // the atlas uploaded: whose, at which look revision
  uint64_t atlasRevision_ = 0;
  SurfaceBvh surfaceBvh_;   // modelling
  // A new surface's picking tree is still to begin: once its vertices are all written (at once
  // when there are none to write, as for an empty model).
  bool treePending_ = false;
  ColorBatch selectedPoints_, hoverTriangles_, hoverPoints_;
  ThickLines selectedLines_, hoverLines_;
  Highlight hover_;
  std::vector<glm::vec3> selectedPointPositions_;  // selected vertices and edge ends
  bool haveSelectionBounds_ = false;
  glm::vec3 selectionLo_{0.0f}, selectionHi_{0.0f};
  const PolyMesh* mesh_ = nullptr;
  const LiveSurface* surface_ = nullptr;
  uint64_t surfaceSerial_ = 0;
  std::vector<uint8_t> slotTint_;  // per shell slot, as uploaded
  const Editor* editor_ = nullptr;
  uint64_t revision_ = 0, selectionRevision_ = 0, meshGeneration_ = 0;
  int level_ = -1;
  Phase phase_ = Phase::Modelling;
  SyncTimes times_;
};

// Per display face of a post-processing mesh: is it selected?
std::vector<uint8_t> selectedFaceTint(const Editor& editor, const PolyMesh& display);
// Per shell slot of the live surface: is its cube face (or its cube) selected?
std::vector<uint8_t> selectedSlotTint(const Editor& editor, const LiveSurface& surface);

}  // namespace bl::render
