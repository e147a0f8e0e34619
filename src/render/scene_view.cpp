#include "render/scene_view.h"

#include <algorithm>
#include <limits>

#include "core/stopwatch.h"

namespace bl::render {

namespace {
const PolyMesh kNoMesh;
}  // namespace

std::vector<uint8_t> selectedFaceTint(const Editor& editor, const PolyMesh& display) {
  const Selection& sel = editor.selection();
  std::vector<uint8_t> tint(display.faceCount(), kTintNone);
  for (uint64_t f : sel.faces)
    if (f < tint.size()) tint[f] = kTintSelected;
  return tint;
}

std::vector<uint8_t> selectedSlotTint(const Editor& editor, const LiveSurface& surface) {
  const Selection& sel = editor.selection();
  std::vector<uint8_t> tint(surface.baseSlots(), kTintNone);
  if (sel.faces.empty() && sel.cubes.empty()) return tint;
  const Shell& shell = editor.shell();
  for (uint32_t s = 0; s < tint.size(); ++s) {
    if (!surface.baseAlive(s)) continue;
    const Shell::FaceSource src = shell.faceSource(s);
    if (sel.faces.count(faceSelKey(src.cell, src.dir)) || sel.cubes.count(CubeGrid::key(src.cell))) tint[s] = kTintSelected;
  }
  return tint;
}

void SceneView::sync(const Editor& editor, double uploadBudgetMs) {
  // The atlas: after a pixel stroke only the rows it changed, else (a new atlas, another
  // editor) whole.
  if (atlasEditor_ != &editor || atlasRevision_ != editor.lookRevision()) {
    const std::optional<std::pair<int, int>> rows =
        atlasEditor_ == &editor ? editor.atlasRowsSince(atlasRevision_) : std::nullopt;
    if (rows && editor.atlas())
      buffers_.updateAtlasRows(*editor.atlas(), rows->first, rows->second);
    else
      buffers_.setAtlas(editor.atlas());
    buffers_.setMaterials(editor.materials());
    atlasEditor_ = &editor;
    atlasRevision_ = editor.lookRevision();
  }
  // While the editor builds a new surface over several frames, the view keeps what it uploaded.
  if (editor.phase() == Phase::Modelling && editor.surfaceBuilding()) return;
  if (uploading() && surface_ && editor_ == &editor && editor.revision() == revision_ &&
      editor.subdivLevel() == level_ && editor.phase() == phase_ && uploadBudgetMs > 0)
    stepUpload(uploadBudgetMs);
  if (bvh_.building() && editor_ == &editor && editor.revision() == revision_ && editor.phase() == phase_ && uploadBudgetMs > 0) {
    Stopwatch step;  // a new post-processing mesh's picking tree, a frame's share at a time
    bvh_.continueBuild(uploadBudgetMs);
    times_.picking += step.elapsedMs();
  }
  const bool modelChanged = editor_ != &editor || editor.revision() != revision_ ||
                            editor.subdivLevel() != level_ || editor.phase() != phase_;
  const bool selectionChanged = modelChanged || editor.selectionRevision() != selectionRevision_;
  if (!selectionChanged) return;
  // The post-processing mesh follows locally what changed since this view last looked at the same
  // mesh; anything else (another editor, phase or mesh) is taken whole.
  const bool sameMesh = editor_ == &editor && phase_ == Phase::PostProcessing && editor.phase() == Phase::PostProcessing &&
                        mesh_ == &editor.displayMesh();
  const uint64_t since = revision_;
  editor_ = &editor;
  revision_ = editor.revision();
  selectionRevision_ = editor.selectionRevision();
  level_ = editor.subdivLevel();
  phase_ = editor.phase();
  times_ = SyncTimes();
  times_.modelChanged = modelChanged;
  if (editor.phase() == Phase::Modelling)
    syncSurface(editor, selectionChanged, uploadBudgetMs);
  else
    syncPostMesh(editor, modelChanged, sameMesh ? std::optional<uint64_t>(since) : std::nullopt, uploadBudgetMs);
  if (modelChanged) {
    ++meshGeneration_;
    // The hover's faces are the old mesh's: dropped (the next hover test sets it anew). Through
    // setHover it stayed drawn: an empty hover equal to the empty hover_ returned early.
    hover_ = Highlight();
    hoverTriangles_.set({});
    hoverLines_.set({});
    hoverPoints_.set({});
  }
}

void SceneView::syncSurface(const Editor& editor, bool selectionChanged, double uploadBudgetMs) {
  Stopwatch stage;
  const LiveSurface& s = editor.surface();
  times_.mesh = stage.lapMs();
  const bool fresh = surface_ != &s || !buffers_.holdsSurface();
  LiveSurface::Changes changes;
  if (fresh)
    changes.everything = true;
  else
    changes = s.changesSince(surfaceSerial_);
  surface_ = &s;
  mesh_ = &kNoMesh;
  bvh_.clear();  // the post-processing mesh's (its copy, or the mesh held while it is built)
  surfaceSerial_ = s.serial();
  if (changes.everything) {
    // The layout now, the vertices over this and the next syncs; the bounds (framing, the box
    // draw mode) from the surface's own figures, since the picking tree comes last (not its
    // whole stats(), whose checks of the shell held this frame for 0.15-0.3 s at 100k cubes).
    times_.bytesUploaded = buffers_.beginSurface(s);
    times_.slotsRedone = s.baseSlots();
    surfaceBvh_.clear();
    treePending_ = true;
    glm::dvec3 lo, hi;
    s.bounds(lo, hi);
    buffers_.setBounds(glm::vec3(lo), glm::vec3(hi));
    times_.buffers = stage.lapMs();
    if (uploadBudgetMs > 0) stepUpload(uploadBudgetMs);
    stage.lapMs();  // stepUpload timed itself into times_: this stage clock restarts after it
  } else if (!changes.empty()) {
    if (uploading()) stepUpload(std::numeric_limits<double>::infinity());  // written before the changes
    times_.bytesUploaded = buffers_.uploadSurface(s, changes);
    times_.slotsRedone = changes.slots.size();
    times_.buffers = stage.lapMs();
    // Refitting keeps the tree's shape; after many edits (slots reused far from where the tree
    // put them) a rebuild restores it.
    if (surfaceBvh_.refitsSinceBuild() > s.baseSlots() / 4 + 64)
      surfaceBvh_.build(s);
    else
      surfaceBvh_.refit(s, changes.slots);
    buffers_.setBounds(surfaceBvh_.lo(), surfaceBvh_.hi());
    times_.picking = stage.lapMs();
  }
  if (!selectionChanged) return;
  // The tint: only slots whose tint differs from what the buffer holds are rewritten.
  std::vector<uint8_t> tint = selectedSlotTint(editor, s);
  if (changes.everything) slotTint_.assign(tint.size(), kTintNone);  // the upload cleared it
  std::vector<uint32_t> rewrite;
  for (uint32_t slot = 0; slot < tint.size(); ++slot)
    if (tint[slot] != slotTint_[slot]) rewrite.push_back(slot);
  buffers_.setSurfaceTint(tint, rewrite);
  slotTint_.swap(tint);
  rebuildSelectionOverlay(editor);
  haveSelectionBounds_ = false;
  const uint32_t per = s.facesPerBaseSlot();
  for (uint32_t slot = 0; slot < slotTint_.size(); ++slot)
    if (slotTint_[slot] == kTintSelected)
      for (uint32_t c = 4 * slot * per; c < 4 * (slot + 1) * per; ++c) growSelectionBounds(s.cornerPosition(c));
  for (const glm::vec3& p : selectedPointPositions_) growSelectionBounds(p);
  times_.selection = stage.lapMs();
}

void SceneView::stepUpload(double budgetMs) {
  if (!surface_) return;
  // The times add up over the upload's frames (the frame-time overlay shows them once it ends).
  Stopwatch stage;
  if (buffers_.surfaceUploading()) {
    const bool done = buffers_.continueSurface(*surface_, budgetMs);
    const double ms = stage.lapMs();
    times_.buffers += ms;
    if (!done) return;
    ++meshGeneration_;  // now drawn whole
    budgetMs -= ms;  // the picking tree starts in the same step, with what is left of it
  }
  if (treePending_) {
    surfaceBvh_.beginBuild(*surface_);
    treePending_ = false;
  }
  // Then the picking tree, over frames too.
  surfaceBvh_.continueBuild(std::max(budgetMs, 0.0));
  times_.picking += stage.lapMs();
}

void SceneView::syncPostMesh(const Editor& editor, bool modelChanged, std::optional<uint64_t> since, double uploadBudgetMs) {
  Stopwatch stage;
  surface_ = nullptr;
  surfaceBvh_.clear();
  treePending_ = false;
  slotTint_.clear();
  mesh_ = &editor.displayMesh();
  times_.mesh = stage.lapMs();
  if (modelChanged) {
    // An edit that kept the topology rewrites what it touched (buffers by ranges, the picking
    // tree refitted); a new mesh, or one changed all over, is uploaded and indexed whole.
    bool local = false;
    if (since) {
      const Editor::MeshEdits edits = editor.postEditsSince(*since);
      std::vector<uint32_t> movedFaces;
      local = !edits.everything && buffers_.updateMesh(*mesh_, edits.vertices, edits.faces, movedFaces, times_.bytesUploaded);
      if (local) {
        times_.buffers = stage.lapMs();
        bvh_.continueBuild(std::numeric_limits<double>::infinity());  // a tree under way is finished first
        bvh_.refit(*mesh_, movedFaces);
        buffers_.setBounds(bvh_.lo(), bvh_.hi());
        times_.picking = stage.lapMs();
        times_.slotsRedone = movedFaces.size() + edits.faces.size();
      }
    }
    if (!local) {
      buffers_.upload(*mesh_);
      times_.buffers = stage.lapMs();
      // Drawn now, picked once its tree is whole: built over the next syncs (a frame's share
      // each), as the live surface's; this frame has spent its share on the upload.
      bvh_.beginBuild(editor.postMeshShared());
      times_.picking = stage.lapMs();
      times_.slotsRedone = mesh_->faceCount();
    }
  }
  const std::vector<uint8_t> tint = selectedFaceTint(editor, *mesh_);
  times_.bytesUploaded += buffers_.setTint(tint);
  rebuildSelectionOverlay(editor);
  haveSelectionBounds_ = false;
  for (uint64_t f : editor.selection().faces)
    if (f < mesh_->faceCount())
      for (uint32_t i = 0; i < mesh_->faceSize(f); ++i) growSelectionBounds(glm::vec3(mesh_->positions[mesh_->faceCorners(f)[i]]));
  for (const glm::vec3& p : selectedPointPositions_) growSelectionBounds(p);
  times_.selection = stage.lapMs();
}

size_t SceneView::mismatchedGpuVertices(const Editor& editor) const {
  return buffers_.mismatchedMeshVertices(*mesh_, selectedFaceTint(editor, *mesh_));
}

void SceneView::growSelectionBounds(const glm::vec3& p) {
  selectionLo_ = haveSelectionBounds_ ? glm::min(selectionLo_, p) : p;
  selectionHi_ = haveSelectionBounds_ ? glm::max(selectionHi_, p) : p;
  haveSelectionBounds_ = true;
}

bool SceneView::selectionBounds(glm::vec3& lo, glm::vec3& hi) const {
  lo = selectionLo_;
  hi = selectionHi_;
  return haveSelectionBounds_;
}

// ---- display faces ----

size_t SceneView::faceSlots() const {
  if (surface_) return surface_->faceSlots();
  return mesh_ ? mesh_->faceCount() : 0;
}

size_t SceneView::liveFaceCount() const {
  if (surface_) return surface_->aliveFaceCount();
  return mesh_ ? mesh_->faceCount() : 0;
}

bool SceneView::faceAlive(uint32_t f) const { return f < faceSlots() && (!surface_ || surface_->faceAlive(f)); }

uint32_t SceneView::faceSize(uint32_t f) const { return surface_ ? 4 : mesh_->faceSize(f); }

glm::vec3 SceneView::faceCorner(uint32_t f, uint32_t i) const {
  if (surface_) return surface_->cornerPosition(4 * f + i);
  return glm::vec3(mesh_->positions[mesh_->faceCorners(f)[i]]);
}

glm::vec3 SceneView::faceCentroid(uint32_t f) const {
  glm::vec3 sum(0.0f);
  const uint32_t n = faceSize(f);
  for (uint32_t i = 0; i < n; ++i) sum += faceCorner(f, i);
  return sum / float(n);
}

std::vector<uint32_t> SceneView::facesOfSlot(uint32_t slot) const {
  std::vector<uint32_t> faces;
  if (!surface_ || slot >= surface_->baseSlots() || !surface_->baseAlive(slot)) return faces;
  const uint32_t per = surface_->facesPerBaseSlot();
  for (uint32_t f = slot * per; f < (slot + 1) * per; ++f) faces.push_back(f);
  return faces;
}

std::optional<RayHit> SceneView::raycast(const glm::vec3& origin, const glm::vec3& dir, float tMax) const {
  return surface_ ? surfaceBvh_.raycast(origin, dir, tMax) : bvh_.raycast(origin, dir, tMax);
}

bool SceneView::visible(const glm::vec3& eye, const glm::vec3& point, float slack) const {
  return surface_ ? surfaceBvh_.visible(eye, point, slack) : bvh_.visible(eye, point, slack);
}

// ---- overlays ----

void SceneView::rebuildSelectionOverlay(const Editor& editor) {
  const Selection& sel = editor.selection();
  std::vector<ColorVertex> points, lines;
  if (editor.phase() == Phase::PostProcessing) {
    const auto& pos = mesh_->positions;
    for (uint64_t v : sel.vertices)
      if (v < pos.size()) points.push_back({glm::vec3(pos[v]), palette::kSelected});
    for (uint64_t e : sel.edges) {
      const uint64_t a = e >> 32, b = e & 0xffffffffu;
      if (a >= pos.size() || b >= pos.size()) continue;
      lines.push_back({glm::vec3(pos[a]), palette::kSelected});
      lines.push_back({glm::vec3(pos[b]), palette::kSelected});
    }
  } else {
    for (uint64_t key : sel.vertices) points.push_back({glm::vec3(CubeGrid::cellOf(key)), palette::kSelected});
  }
  selectedPoints_.set(points);
  selectedLines_.set(lines);
  selectedPointPositions_.clear();
  for (const ColorVertex& v : points) selectedPointPositions_.push_back(v.pos);
  for (const ColorVertex& v : lines) selectedPointPositions_.push_back(v.pos);
}

void SceneView::setHover(const Highlight& hover) {
  if (hover == hover_ && hoverTriangles_.size() + hoverLines_.size() + hoverPoints_.size() > 0) return;
  hover_ = hover;
  std::vector<ColorVertex> tris, lines, points;
  for (uint32_t f : hover.faces) {
    if (!faceAlive(f)) continue;
    const uint32_t n = faceSize(f);
    for (uint32_t i = 1; i + 1 < n; ++i)
      for (uint32_t k : {0u, i, i + 1}) tris.push_back({faceCorner(f, k), palette::kHover});
  }
  const glm::vec4 strong(palette::kHover.r, palette::kHover.g, palette::kHover.b, 1.0f);
  for (const auto& [a, b] : hover.lines) {
    lines.push_back({a, strong});
    lines.push_back({b, strong});
  }
  for (const glm::vec3& p : hover.points) points.push_back({p, strong});
  hoverTriangles_.set(tris);
  hoverLines_.set(lines);
  hoverPoints_.set(points);
}

Scene SceneView::scene() {
  Scene s;
  s.mesh = &buffers_;
  s.selectedLines = &selectedLines_;
  s.selectedPoints = &selectedPoints_;
  s.hoverTriangles = &hoverTriangles_;
  s.hoverLines = &hoverLines_;
  s.hoverPoints = &hoverPoints_;
  s.haveBox = hasGeometry();
  s.boxMin = buffers_.bboxMin();
  s.boxMax = buffers_.bboxMax();
  return s;
}

}  // namespace bl::render
