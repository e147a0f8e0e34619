#include "core/edit/editor.h"

#include "core/edit/entities.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "core/edit/paint.h"
#include "core/mesh/mesh_ops.h"
#include "core/stopwatch.h"
#include "core/subdiv/refine.h"

namespace bl {

Json runCommand(Editor& editor, const Json& command);  // commands.cpp

Editor::Editor() : postMesh_(std::make_shared<PolyMesh>()) {
  newCubeAttr_.color = {0.72f, 0.74f, 0.78f, 1.0f};
  newCubeAttr_.factors = presetFactors(Preset::Block);
  newCubeAttr_.smooth = true;
}

Json Editor::run(const Json& command) { return runCommand(*this, command); }

void Editor::touchModel() {
  ++revision_;
  ++selectionRevision_;
}

// ---- cube edits ----

void Editor::applyCubeChanges(const std::vector<CubeChange>& changes, bool forward) {
  // A build under way reads the shell and grid as they are: finish it.
  if (pending_ || shell_.rebuilding()) surface();
  std::vector<glm::ivec3> cells;
  cells.reserve(changes.size());
  auto apply = [&](const CubeChange& c) {
    const std::optional<Cube>& target = forward ? c.after : c.before;
    if (target)
      grid_.put(*target);
    else
      grid_.remove(c.cell);
    cells.push_back(c.cell);
  };
  if (forward)
    for (const CubeChange& c : changes) apply(c);
  else
    for (auto it = changes.rbegin(); it != changes.rend(); ++it) apply(*it);
  // A local update looks at the 125 cells around each changed one; past a sixteenth of the
  // model (a big batch, its undo) building both anew costs less.
  if (cells.size() > 256 && cells.size() * 16 > grid_.size()) {
    rebuildShell();
  } else {
    shell_.update(grid_, cells);
    if (!surfaceStale_) surface_.update(shell_, grid_);
  }
  touchModel();
  pruneSelection();
}

// The shell and the surface anew, over frames if the UI steps them (stepSurface): the view keeps
// the last surface meanwhile; anything that needs the new shell finishes it (shell()).
void Editor::rebuildShell() {
  pending_.reset();  // it was reading the old shell
  shell_.beginRebuild(grid_);
  surfaceStale_ = true;
  buildIncludesShell_ = true;
}

Result<size_t> Editor::commitCubeChanges(std::vector<CubeChange> changes, const std::string& label, CommitOptions options) {
  size_t mirrorCount = 0;
  if (options.mirrored && symmetry_.on()) {
    Result<MirroredChanges> withMirrors = withMirroredChanges(changes, symmetry_, grid_);
    if (!withMirrors.ok()) return Status::fail(withMirrors.error());
    changes = std::move(withMirrors->changes);
    mirrorCount = withMirrors->mirrored;
  }
  spreadEntitySides(changes, grid_);
  if (changes.empty()) return size_t(0);
  applyCubeChanges(changes, true);
  // The edit and its mirror images are one step; the label says so ("Undo: Add cube (mirrored)").
  const std::string shownLabel = mirrorCount > 0 ? label + " (mirrored)" : label;
  const HistoryEntry* last = history_.undoEntry();
  if (options.mergeWithLast && last && last->isCubeEdit() && !history_.canRedo()) {
    history_.amendLast(changes, shownLabel);
    return mirrorCount;
  }
  HistoryEntry entry;
  entry.label = shownLabel;
  entry.cubeChanges = std::move(changes);
  history_.push(std::move(entry));
  return mirrorCount;
}

std::string Editor::facesText(size_t n) {
  char text[64];
  if (n >= 1'000'000) std::snprintf(text, sizeof text, "%.3g million faces", double(n) / 1e6);  // "6.3", "1.03", "4"
  else std::snprintf(text, sizeof text, "%zu faces", n);
  return text;
}

std::string Editor::roomRefusal(size_t faces, size_t limit, const std::string& doing) {
  return faces > limit ? doing + " would give " + facesText(faces) + "; the limit here is " + facesText(limit) : std::string();
}

double Editor::modelBytes() const {
  // Both, whatever the phase: the live surface stays built in post-processing (for the way back).
  return double(postMesh_->faceCount()) * kMeshBytesPerFace + double(surface_.aliveFaceCount()) * kSurfaceBytesPerFace;
}

std::string Editor::memoryRefusal(double resultBytes, const std::string& doing) const {
  const double model = modelBytes();
  if (memoryBudget_ == 0 || resultBytes <= model || resultBytes + model <= double(memoryBudget_)) return std::string();
  char text[160];
  std::snprintf(text, sizeof text, " would need about %.3g GB beside the model shown (%.2g GB); the limit here is %.3g GB",
                resultBytes / 1e9, model / 1e9, double(memoryBudget_) / 1e9);
  return doing + text;
}

size_t Editor::makeRoom(double resultBytes) {
  if (memoryBudget_ == 0) return 0;
  // The model shown (with its buffers and picking) stays while the result is built beside it.
  const double room = double(memoryBudget_) - resultBytes - modelBytes();
  return history_.makeRoom(room > 0 ? size_t(room) : 0);
}

void Editor::noteRecentColor(const Rgba& color) {
  const uint32_t key = colorKey(color);
  recentColors_.erase(std::remove_if(recentColors_.begin(), recentColors_.end(), [&](const Rgba& c) { return colorKey(c) == key; }),
                      recentColors_.end());
  recentColors_.insert(recentColors_.begin(), color);
  if (recentColors_.size() > kRecentColors) recentColors_.resize(kRecentColors);
}

// ---- whole-model edits ----

ModelSnapshot Editor::snapshotNow(bool withGrid) const {
  ModelSnapshot s;
  s.phase = phase_;
  if (withGrid) {
    s.grid = std::make_shared<CubeGrid>();  // the cubes move in when this state is left
    s.gridCubes = grid_.size();
  }
  s.mesh = postMesh_;
  return s;
}

void Editor::setPostMesh(std::shared_ptr<PolyMesh> mesh) {
  postMesh_ = mesh ? std::move(mesh) : std::make_shared<PolyMesh>();
}

void Editor::commitMeshChange(MeshChange change, const std::string& label) {
  HistoryEntry entry;
  entry.label = label;
  entry.meshChange = std::move(change);
  history_.push(std::move(entry));  // before the mesh changes: an allocation failing here changes nothing
  applyMeshChange(history_.undoEntry()->meshChange, true);
}

void Editor::applyMeshChange(const MeshChange& change, bool forward) {
  MeshJournalEntry noted{revision_ + 1, change.vertices, change.faces};
  change.apply(*postMesh_, forward);
  touchModel();
  // The journal keeps the last few changes (what views that missed some frames catch up on); a
  // view further behind takes the whole mesh anew.
  constexpr size_t kJournalEntries = 64, kJournalItems = size_t(1) << 22;
  meshJournalItems_ += noted.vertices.size() + noted.faces.size();
  meshJournal_.push_back(std::move(noted));
  while (meshJournal_.size() > kJournalEntries || (meshJournal_.size() > 1 && meshJournalItems_ > kJournalItems)) {
    meshJournalItems_ -= meshJournal_.front().vertices.size() + meshJournal_.front().faces.size();
    meshJournal_.pop_front();
  }
}

Editor::MeshEdits Editor::postEditsSince(uint64_t since) const {
  MeshEdits out;
  if (since == revision_) return out;
  // Every revision after `since` must be a journalled change; anything else was a whole change.
  const bool covered = !meshJournal_.empty() && since < revision_ && meshJournal_.back().revision == revision_ &&
                       meshJournal_.front().revision <= since + 1 &&
                       meshJournal_.back().revision - meshJournal_.front().revision + 1 == meshJournal_.size();
  if (!covered) {
    out.everything = true;
    return out;
  }
  for (const MeshJournalEntry& e : meshJournal_) {
    if (e.revision <= since) continue;
    out.vertices.insert(out.vertices.end(), e.vertices.begin(), e.vertices.end());
    out.faces.insert(out.faces.end(), e.faces.begin(), e.faces.end());
  }
  for (std::vector<uint32_t>* v : {&out.vertices, &out.faces}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  return out;
}

void Editor::applySnapshot(const ModelSnapshot& s, const ModelSnapshot& from) {
  bool phaseChanged = s.phase != phase_;
  if (s.grid) {
    // The cubes change places, none is copied (a copy of 100k cubes held an open for 85 ms in
    // the browser): the grid left goes to `from`, the entry's side for the state being left; the
    // one arrived at comes out of `s`, where it was put when its state was left through this
    // entry (the only way back to it), and `s` is left empty.
    std::swap(grid_, *s.grid);
    std::swap(*s.grid, *from.grid);
    rebuildShell();
  }
  phase_ = s.phase;
  setPostMesh(s.mesh);
  meshJournal_.clear();  // a whole change: views take the mesh anew
  meshJournalItems_ = 0;
  if (phaseChanged || s.grid) selection_.clear();
  if (phase_ == Phase::PostProcessing && selectMode_ == SelectMode::Body) selectMode_ = SelectMode::Face;
  touchModel();
  pruneSelection();
}

void Editor::commitSnapshot(ModelSnapshot before, ModelSnapshot after, const std::string& label, std::optional<ModelLook> look) {
  applySnapshot(after, before);
  HistoryEntry entry;
  entry.label = label;
  entry.before = std::move(before);
  entry.after = std::move(after);
  if (look) {  // the model's look replaced with it (an open): one step
    entry.lookBefore = look_;
    entry.lookAfter = std::move(*look);
    setLook(*entry.lookAfter);
  }
  history_.push(std::move(entry));
}

void Editor::replaceWithCubes(CubeGrid grid, const std::string& label, ModelLook look) {
  ModelSnapshot before = snapshotNow(true);
  ModelSnapshot after;
  after.phase = Phase::Modelling;
  after.gridCubes = grid.size();
  after.grid = std::make_shared<CubeGrid>(std::move(grid));
  selection_.clear();
  commitSnapshot(std::move(before), std::move(after), label, std::move(look));
}

void Editor::replaceWithMesh(PolyMesh mesh, const std::string& label) {
  ModelSnapshot before = snapshotNow(true);
  ModelSnapshot after;
  after.phase = Phase::PostProcessing;
  after.grid = std::make_shared<CubeGrid>();
  after.mesh = std::make_shared<PolyMesh>(std::move(mesh));
  selection_.clear();
  commitSnapshot(std::move(before), std::move(after), label);
}

bool Editor::undo() {
  const HistoryEntry* e = history_.undoEntry();
  if (!e) return false;
  if (!e->pixelChange.empty()) applyPixels(e->pixelChange, false);  // (in place: before the look it belongs to)
  if (e->lookBefore) setLook(*e->lookBefore);
  if (e->isSnapshot())
    applySnapshot(*e->before, *e->after);
  else if (e->isMeshChange())
    applyMeshChange(e->meshChange, false);
  else if (!e->cubeChanges.empty() || (!e->lookBefore && e->pixelChange.empty()))
    applyCubeChanges(e->cubeChanges, false);
  history_.stepBack();
  return true;
}

bool Editor::redo() {
  const HistoryEntry* e = history_.redoEntry();
  if (!e) return false;
  if (e->lookAfter) setLook(*e->lookAfter);
  if (!e->pixelChange.empty()) applyPixels(e->pixelChange, true);
  if (e->isSnapshot())
    applySnapshot(*e->after, *e->before);
  else if (e->isMeshChange())
    applyMeshChange(e->meshChange, true);
  else if (!e->cubeChanges.empty() || (!e->lookAfter && e->pixelChange.empty()))
    applyCubeChanges(e->cubeChanges, true);
  history_.stepForward();
  return true;
}

// ---- the look ----

void Editor::setLook(const ModelLook& look) {
  if (look.atlas != look_.atlas) {
    atlasReplaced_ = lookRevision_ + 1;
    pixelJournal_.clear();
  }
  look_ = look;
  ++lookRevision_;  // (not the model's revision: views upload the atlas alone, the faces stay)
}

void Editor::applyPixels(const PixelChange& change, bool forward) {
  if (!look_.atlas) return;
  change.apply(*look_.atlas, forward);
  int lo = look_.atlas->height, hi = 0;
  for (uint32_t p : change.pixels) {
    const int row = int(p / uint32_t(look_.atlas->width));
    lo = std::min(lo, row);
    hi = std::max(hi, row + 1);
  }
  ++lookRevision_;
  constexpr size_t kJournal = 64;
  pixelJournal_.push_back({lookRevision_, {lo, hi}});
  if (pixelJournal_.size() > kJournal) {
    atlasReplaced_ = std::max(atlasReplaced_, pixelJournal_.front().first);  // older ones are forgotten
    pixelJournal_.pop_front();
  }
}

std::optional<std::pair<int, int>> Editor::atlasRowsSince(uint64_t since) const {
  if (since >= lookRevision_) return std::pair<int, int>{0, 0};
  if (since < atlasReplaced_) return std::nullopt;
  std::pair<int, int> rows{INT32_MAX, 0};
  for (const auto& [revision, r] : pixelJournal_)
    if (revision > since) rows = {std::min(rows.first, r.first), std::max(rows.second, r.second)};
  if (rows.first > rows.second) rows.first = rows.second;
  return rows;
}

void Editor::commitLook(ModelLook after, std::vector<CubeChange> changes, const std::string& label) {
  HistoryEntry entry;
  entry.label = label;
  entry.lookBefore = look_;
  entry.lookAfter = after;
  entry.cubeChanges = std::move(changes);
  history_.push(std::move(entry));  // before anything changes: an allocation failing here changes nothing
  const HistoryEntry& pushed = *history_.undoEntry();
  setLook(*pushed.lookAfter);
  if (!pushed.cubeChanges.empty()) applyCubeChanges(pushed.cubeChanges, true);
}

void Editor::commitPixels(PixelChange change, const std::string& label, bool mergeWithLast) {
  const HistoryEntry* last = history_.undoEntry();
  if (mergeWithLast && last && !last->pixelChange.empty() && !history_.canRedo()) {
    history_.amendLastPixels(change, label);
  } else {
    HistoryEntry entry;
    entry.label = label;
    entry.pixelChange = change;
    history_.push(std::move(entry));
  }
  applyPixels(change, true);
}

std::optional<size_t> Editor::stepsBackToModelling() const {
  if (phase_ != Phase::PostProcessing) return std::nullopt;
  for (size_t i = history_.cursor(); i > 0; --i) {
    const HistoryEntry& e = history_.at(i - 1);
    if (e.before && e.before->phase == Phase::Modelling) return history_.cursor() - (i - 1);
  }
  return std::nullopt;
}

std::string Editor::undoLabel() const { return history_.undoEntry() ? history_.undoEntry()->label : ""; }
std::string Editor::redoLabel() const { return history_.redoEntry() ? history_.redoEntry()->label : ""; }

// Drops selected items that no longer exist (after delete, move, undo, ...).
void Editor::pruneSelection() {
  if (phase_ == Phase::Modelling) {
    for (auto it = selection_.cubes.begin(); it != selection_.cubes.end();)
      it = grid_.occupied(CubeGrid::cellOf(*it)) ? std::next(it) : selection_.cubes.erase(it);
    for (auto it = selection_.faces.begin(); it != selection_.faces.end();) {
      glm::ivec3 cell = faceSelCell(*it);
      bool exposed = grid_.occupied(cell) && !grid_.occupied(cell + dirNormal(faceSelDir(*it)));
      it = exposed ? std::next(it) : selection_.faces.erase(it);
    }
    selection_.edges.clear();
    for (auto it = selection_.vertices.begin(); it != selection_.vertices.end();) {
      glm::ivec3 p = CubeGrid::cellOf(*it);
      bool corner = false;
      for (int o = 0; o < 8 && !corner; ++o)
        corner = grid_.occupied(p - glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1));
      it = corner ? std::next(it) : selection_.vertices.erase(it);
    }
  } else {
    const PolyMesh& m = *postMesh_;
    selection_.cubes.clear();
    for (auto it = selection_.faces.begin(); it != selection_.faces.end();)
      it = *it < m.faceCount() ? std::next(it) : selection_.faces.erase(it);
    for (auto it = selection_.vertices.begin(); it != selection_.vertices.end();)
      it = *it < m.vertexCount() ? std::next(it) : selection_.vertices.erase(it);
    for (auto it = selection_.edges.begin(); it != selection_.edges.end();)
      it = (*it >> 32) < m.vertexCount() && (*it & 0xffffffffu) < m.vertexCount() ? std::next(it)
                                                                                  : selection_.edges.erase(it);
  }
}

// ---- derived meshes ----

const PolyMesh& Editor::baseMesh() const {
  if (phase_ == Phase::PostProcessing) return *postMesh_;
  if (baseRevision_ != revision_) {
    shell().buildMesh(grid_, base_, sources_);
    baseRevision_ = revision_;
  }
  return base_;
}

const std::vector<Shell::FaceSource>& Editor::faceSources() const {
  baseMesh();
  return sources_;
}

const PolyMesh& Editor::displayMesh() const {
  if (phase_ == Phase::PostProcessing) return *postMesh_;
  const PolyMesh& base = baseMesh();
  if (subdivLevel_ == 0) return base;
  if (displayRevision_ != revision_ || displayLevel_ != subdivLevel_) {
    surface().toPolyMesh(display_);
    displayRevision_ = revision_;
    displayLevel_ = subdivLevel_;
  }
  return display_;
}

const LiveSurface& Editor::surface() const {
  if (!surfaceReady()) stepSurface(std::numeric_limits<double>::infinity());
  return surface_;
}

void Editor::setSubdivLevel(int level) {
  subdivLevel_ = level;
  if (pending_ && pending_->level() != level) pending_.reset();
}

const Shell& Editor::shell() const {
  shell_.continueRebuild(grid_, std::numeric_limits<double>::infinity());
  return shell_;
}

double Editor::surfaceBuildProgress() const {
  if (surfaceReady()) return 1.0;
  // The shell's share of a build that includes it, by what each costs: the surface of level L
  // has 4^L faces per shell face (measured on a 100k-cube sponge: the shell a third of level 1).
  const double shellShare = buildIncludesShell_ ? 1.0 / (1.0 + 0.5 * double(1 << (2 * subdivLevel_))) : 0.0;
  if (shell_.rebuilding()) return shellShare * shell_.rebuildProgress();
  return shellShare + (1.0 - shellShare) * (pending_ ? pending_->buildProgress() : 0.0);
}

bool Editor::stepSurface(double budgetMs) const {
  if (surfaceReady()) return true;
  const Stopwatch clock;
  if (shell_.rebuilding()) {
    if (!shell_.continueRebuild(grid_, budgetMs)) return false;
    budgetMs = std::max(0.0, budgetMs - clock.elapsedMs());
  }
  if (!pending_) {
    pending_ = std::make_unique<LiveSurface>();
    pending_->beginBuild(shell_, subdivLevel_);
  }
  if (!pending_->continueBuild(shell_, grid_, budgetMs)) return false;
  surface_ = std::move(*pending_);  // same address: views see a new build serial
  pending_.reset();
  surfaceStale_ = false;
  buildIncludesShell_ = false;
  return true;
}

Json Editor::stats() const {
  MeshStats s = phase_ == Phase::Modelling ? surface().stats() : analyze(displayMesh());
  Json j;
  j["cubes"] = phase_ == Phase::Modelling ? grid_.size() : 0;  // unit cells, entity cubes' too
  j["entityCubes"] = phase_ == Phase::Modelling ? grid_.entityIds().size() : 0;
  j["vertices"] = s.vertices;
  j["edges"] = s.edges;
  j["faces"] = s.faces;
  j["triangles"] = s.triangles;
  j["shells"] = s.shells;
  j["closed"] = s.closed;
  j["manifold"] = s.manifold;
  j["oriented"] = s.oriented;
  j["volume"] = s.volume;
  j["bbox"] = {{"min", {s.bboxMin.x, s.bboxMin.y, s.bboxMin.z}}, {"max", {s.bboxMax.x, s.bboxMax.y, s.bboxMax.z}}};
  j["phase"] = phase_ == Phase::Modelling ? "modelling" : "post-processing";
  j["subdivLevel"] = phase_ == Phase::Modelling ? subdivLevel_ : 0;
  return j;
}

std::vector<uint32_t> Editor::selectedPostVertices() const {
  std::vector<uint32_t> verts;
  if (phase_ != Phase::PostProcessing) return verts;
  const PolyMesh& m = *postMesh_;
  std::vector<uint8_t> mark(m.vertexCount(), 0);
  for (uint64_t v : selection_.vertices) mark[v] = 1;
  for (uint64_t e : selection_.edges) {
    mark[e >> 32] = 1;
    mark[e & 0xffffffffu] = 1;
  }
  for (uint64_t f : selection_.faces)
    for (uint32_t i = 0; i < m.faceSize(f); ++i) mark[m.faceCorners(f)[i]] = 1;
  for (uint32_t v = 0; v < m.vertexCount(); ++v)
    if (mark[v]) verts.push_back(v);
  return verts;
}

std::set<CellKey> Editor::selectedCubeCells() const {
  std::set<CellKey> cells(selection_.cubes.begin(), selection_.cubes.end());
  for (uint64_t f : selection_.faces) cells.insert(CubeGrid::key(faceSelCell(f)));
  return cells;
}

}  // namespace bl
