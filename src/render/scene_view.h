// The editor's model as a view draws and picks it. GPU buffers and the picking BVH follow
// editor.revision(), the selection tint follows selectionRevision(); hover is an overlay.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/edit/editor.h"
#include "render/picking.h"
#include "render/renderer.h"

namespace bl::render {

// Elements to highlight, in world space (faces are faces of the display mesh).
struct Highlight {
  std::vector<uint32_t> faces;
  std::vector<std::pair<glm::vec3, glm::vec3>> lines;
  std::vector<glm::vec3> points;
  bool operator==(const Highlight& o) const { return faces == o.faces && lines == o.lines && points == o.points; }
  bool empty() const { return faces.empty() && lines.empty() && points.empty(); }
};

// Where the last sync that did anything spent its time (the frame-time overlay), in ms.
struct SyncTimes {
  double mesh = 0;       // the display mesh: shell and subdivision (Editor::displayMesh)
  double buffers = 0;    // GPU buffers (positions, normals, colours) uploaded
  double picking = 0;    // the picking BVH rebuilt
  double selection = 0;  // selection tint and overlays
  bool modelChanged = false;
};

class SceneView {
 public:
  // Re-uploads whatever changed since the last call; cheap when nothing did.
  void sync(const Editor& editor);
  void setHover(const Highlight& hover);
  Scene scene();

  const PolyMesh& mesh() const { return *mesh_; }  // the display mesh as drawn and picked
  const TriangleBvh& bvh() const { return bvh_; }
  bool hasGeometry() const { return mesh_ && mesh_->faceCount() > 0; }
  glm::vec3 bboxMin() const { return buffers_.bboxMin(); }
  glm::vec3 bboxMax() const { return buffers_.bboxMax(); }
  // Bounds of what is selected (faces as drawn, vertices, edges); false when nothing is.
  bool selectionBounds(glm::vec3& lo, glm::vec3& hi) const;
  // Bumps whenever the drawn mesh was replaced (for callers caching mesh-derived data).
  uint64_t meshGeneration() const { return meshGeneration_; }
  const SyncTimes& lastSyncTimes() const { return times_; }

 private:
  void rebuildSelectionOverlay(const Editor& editor);
  MeshBuffers buffers_;
  TriangleBvh bvh_;
  ColorBatch selectedPoints_, hoverTriangles_, hoverPoints_;
  ThickLines selectedLines_, hoverLines_;
  Highlight hover_;
  std::vector<glm::vec3> selectedPointPositions_;  // selected vertices and edge ends
  bool haveSelectionBounds_ = false;
  glm::vec3 selectionLo_{0.0f}, selectionHi_{0.0f};
  const PolyMesh* mesh_ = nullptr;
  const Editor* editor_ = nullptr;
  uint64_t revision_ = 0, selectionRevision_ = 0, meshGeneration_ = 0;
  int level_ = -1;
  Phase phase_ = Phase::Modelling;
  SyncTimes times_;
};

// Per display face: is it selected? (modelling: its cube face or its cube; post-processing: itself)
std::vector<uint8_t> selectedFaceTint(const Editor& editor, const PolyMesh& display);

}  // namespace bl::render
