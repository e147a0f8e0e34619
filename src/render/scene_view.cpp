#include "render/scene_view.h"

#include "core/stopwatch.h"

namespace bl::render {

std::vector<uint8_t> selectedFaceTint(const Editor& editor, const PolyMesh& display) {
  const Selection& sel = editor.selection();
  std::vector<uint8_t> tint(display.faceCount(), kTintNone);
  if (sel.faces.empty() && sel.cubes.empty()) return tint;
  if (editor.phase() == Phase::PostProcessing) {
    for (uint64_t f : sel.faces)
      if (f < tint.size()) tint[f] = kTintSelected;
    return tint;
  }
  const auto& sources = editor.faceSources();
  for (size_t f = 0; f < display.faceCount(); ++f) {
    const int32_t src = display.faces[f].source;
    if (src < 0 || size_t(src) >= sources.size()) continue;
    const Shell::FaceSource& s = sources[src];
    if (sel.faces.count(faceSelKey(s.cell, s.dir)) || sel.cubes.count(CubeGrid::key(s.cell))) tint[f] = kTintSelected;
  }
  return tint;
}

void SceneView::sync(const Editor& editor) {
  const bool modelChanged = editor_ != &editor || editor.revision() != revision_ ||
                            editor.subdivLevel() != level_ || editor.phase() != phase_;
  const bool selectionChanged = modelChanged || editor.selectionRevision() != selectionRevision_;
  if (!selectionChanged) return;
  editor_ = &editor;
  revision_ = editor.revision();
  selectionRevision_ = editor.selectionRevision();
  level_ = editor.subdivLevel();
  phase_ = editor.phase();
  Stopwatch stage;
  times_ = SyncTimes();
  times_.modelChanged = modelChanged;
  mesh_ = &editor.displayMesh();
  times_.mesh = stage.lapMs();
  if (modelChanged) {
    buffers_.upload(*mesh_);
    times_.buffers = stage.lapMs();
    bvh_.build(*mesh_);
    times_.picking = stage.lapMs();
    ++meshGeneration_;
    hover_ = Highlight();
    setHover(Highlight());
    stage.lapMs();
  }
  const std::vector<uint8_t> tint = selectedFaceTint(editor, *mesh_);
  buffers_.setTint(tint);
  rebuildSelectionOverlay(editor);

  haveSelectionBounds_ = false;
  auto grow = [&](const glm::vec3& p) {
    selectionLo_ = haveSelectionBounds_ ? glm::min(selectionLo_, p) : p;
    selectionHi_ = haveSelectionBounds_ ? glm::max(selectionHi_, p) : p;
    haveSelectionBounds_ = true;
  };
  for (size_t f = 0; f < tint.size(); ++f)
    if (tint[f] == kTintSelected)
      for (uint32_t i = 0; i < mesh_->faceSize(f); ++i) grow(glm::vec3(mesh_->positions[mesh_->faceCorners(f)[i]]));
  for (const glm::vec3& p : selectedPointPositions_) grow(p);
  times_.selection = stage.lapMs();
}

bool SceneView::selectionBounds(glm::vec3& lo, glm::vec3& hi) const {
  lo = selectionLo_;
  hi = selectionHi_;
  return haveSelectionBounds_;
}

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
  if (mesh_) {
    for (uint32_t f : hover.faces) {
      if (f >= mesh_->faceCount()) continue;
      const uint32_t n = mesh_->faceSize(f);
      const uint32_t* c = mesh_->faceCorners(f);
      for (uint32_t i = 1; i + 1 < n; ++i)
        for (uint32_t v : {c[0], c[i], c[i + 1]}) tris.push_back({glm::vec3(mesh_->positions[v]), palette::kHover});
    }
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
