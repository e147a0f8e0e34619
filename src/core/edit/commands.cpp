// The command registry and the handlers behind Editor::run. A handler validates everything
// first and builds the complete change; only then does it commit, so a failed command
// changes nothing.
#include "core/edit/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "core/base64.h"
#include "core/edit/entities.h"
#include "core/edit/paint.h"
#include "core/mesh/mesh_ops.h"
#include "core/subdiv/live_surface.h"
#include "core/subdiv/refine.h"

namespace bl {

namespace {

struct CommandError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& msg) { throw CommandError(msg); }

// "1 cube", "3 cubes", "2 vertices": the counts of the status-bar messages.
std::string count(size_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }
std::string nCubes(size_t n) { return count(n, "cube", "cubes"); }
std::string nFaces(size_t n) { return count(n, "face", "faces"); }
std::string nVertices(size_t n) { return count(n, "vertex", "vertices"); }

// ---- argument parsing ----

double number(const Json& args, const char* name, std::optional<double> fallback = std::nullopt) {
  auto it = args.find(name);
  if (it == args.end() || it->is_null()) {
    if (fallback) return *fallback;
    fail(std::string("missing argument '") + name + "'");
  }
  if (!it->is_number()) fail(std::string("argument '") + name + "' must be a number");
  double v = it->get<double>();
  if (!std::isfinite(v)) fail(std::string("argument '") + name + "' must be finite");
  return v;
}

int integer(const Json& args, const char* name, std::optional<int> fallback = std::nullopt) {
  double v = number(args, name, fallback ? std::optional<double>(*fallback) : std::nullopt);
  if (v != std::floor(v) || std::abs(v) > 1e9) fail(std::string("argument '") + name + "' must be an integer");
  return int(v);
}

std::string text(const Json& args, const char* name, std::optional<std::string> fallback = std::nullopt) {
  auto it = args.find(name);
  if (it == args.end() || it->is_null()) {
    if (fallback) return *fallback;
    fail(std::string("missing argument '") + name + "'");
  }
  if (!it->is_string()) fail(std::string("argument '") + name + "' must be a string");
  return it->get<std::string>();
}

bool flag(const Json& args, const char* name, bool fallback) {
  auto it = args.find(name);
  if (it == args.end() || it->is_null()) return fallback;
  if (it->is_boolean()) return it->get<bool>();
  if (it->is_number()) return it->get<double>() != 0;
  fail(std::string("argument '") + name + "' must be true or false");
}

float unit(double v, const char* what) {
  if (!(v >= 0.0 && v <= 1.0)) fail(std::string(what) + " must be between 0 and 1");
  return float(v);
}

Rgba parseColor(const Json& j) {
  Rgba c;
  if (j.is_array() && (j.size() == 3 || j.size() == 4)) {
    for (const auto& x : j)
      if (!x.is_number()) fail("color components must be numbers");
    c.r = unit(j[0].get<double>(), "color.r");
    c.g = unit(j[1].get<double>(), "color.g");
    c.b = unit(j[2].get<double>(), "color.b");
    c.a = j.size() == 4 ? unit(j[3].get<double>(), "color.a") : 1.0f;
  } else if (j.is_object()) {
    c.r = unit(number(j, "r"), "color.r");
    c.g = unit(number(j, "g"), "color.g");
    c.b = unit(number(j, "b"), "color.b");
    c.a = unit(number(j, "a", 1.0), "color.a");
  } else {
    fail("color must be [r, g, b, a] with components in 0..1");
  }
  return c;
}

int parseDir(const Json& j) {
  if (j.is_string()) {
    if (auto d = dirFromName(j.get<std::string>())) return *d;
    fail("unknown face direction '" + j.get<std::string>() + "' (bottom, front, right, back, left, top or -y, +z, +x, -z, -x, +y)");
  }
  if (j.is_number_integer() && j.get<int>() >= 0 && j.get<int>() < kDirCount) return j.get<int>();
  fail("face direction must be a name like \"top\" or 0..5");
}

glm::ivec3 parseCell(const Json& j) {
  if (j.is_array() && j.size() >= 3) {
    glm::ivec3 c;
    for (int i = 0; i < 3; ++i) {
      if (!j[i].is_number() || j[i].get<double>() != std::floor(j[i].get<double>()) || std::abs(j[i].get<double>()) > 1e9)
        fail("cell coordinates must be integers");
      c[i] = int(j[i].get<double>());
    }
    return c;
  }
  if (j.is_object()) return {integer(j, "x"), integer(j, "y"), integer(j, "z")};
  fail("a cell is [x, y, z]");
}

// Attribute changes shared by setFaces and setNewCube: only the fields given are changed.
struct AttrPatch {
  std::optional<Rgba> color;
  std::optional<float> face, edge, vertex;
  std::optional<bool> smooth;
  std::optional<FaceTile> tile;  // the tile's place (none: no tile); its turn and mirror below
  std::optional<uint8_t> tileRotation;
  std::optional<bool> tileMirror;
  std::optional<MaterialId> material;
  bool empty() const { return !color && !face && !edge && !vertex && !smooth && !tile && !tileRotation && !tileMirror && !material; }
  void applyTo(FaceAttr& a) const {
    if (color) a.color = *color;
    if (face) a.factors.face = *face;
    if (edge) a.factors.edge = *edge;
    if (vertex) a.factors.vertex = *vertex;
    if (smooth) a.smooth = *smooth;
    if (tile) {
      a.tile.column = tile->column;
      a.tile.row = tile->row;
      if (!tile->has()) a.tile = FaceTile();
    }
    if (tileRotation && a.tile.has()) a.tile.rotation = *tileRotation;
    if (tileMirror && a.tile.has()) a.tile.mirror = *tileMirror;
    if (material) a.material = *material;
  }
};

// `tile`: [column, row] of the model's atlas, or null (none).
FaceTile parseTile(const Editor& e, const Json& j) {
  if (j.is_null()) return FaceTile();
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    fail("a tile is [column, row] (whole numbers from 0, from the atlas's top left) or null");
  const int64_t col = j[0].get<int64_t>(), row = j[1].get<int64_t>();
  if (col < 0 || row < 0 || col > 4096 || row > 4096) fail("a tile's column and row count from 0");
  FaceTile t;
  t.column = int16_t(col);
  t.row = int16_t(row);
  static const TextureAtlas kNone;
  if (std::string p = tileProblem(e.atlas() ? *e.atlas() : kNone, t); !p.empty()) fail(p);
  return t;
}

// `material`: the name of one of the model's materials, or null (none).
MaterialId parseMaterialName(const Editor& e, const Json& j) {
  if (j.is_null()) return kNoMaterial;
  if (!j.is_string()) fail("material must be a material's name or null");
  const MaterialId id = e.materials().idOf(j.get<std::string>());
  if (id == kNoMaterial) fail("no material named '" + j.get<std::string>() + "' (defineMaterial makes one)");
  return id;
}

AttrPatch parsePatch(const Json& args, const Editor& e) {
  AttrPatch p;
  if (args.contains("tile")) p.tile = parseTile(e, args["tile"]);
  if (args.contains("tileRotation")) {
    const int64_t r = integer(args, "tileRotation");
    if (r < 0 || r > 3) fail("tileRotation is 0 to 3 (quarter turns counter-clockwise)");
    p.tileRotation = uint8_t(r);
  }
  if (args.contains("tileMirror")) p.tileMirror = flag(args, "tileMirror", false);
  if (args.contains("material")) p.material = parseMaterialName(e, args["material"]);
  if (args.contains("color")) p.color = parseColor(args["color"]);
  if (args.contains("alpha")) {
    Rgba c = p.color.value_or(Rgba{});
    if (!p.color) fail("give alpha inside color: [r, g, b, a]");
    c.a = unit(number(args, "alpha"), "alpha");
    p.color = c;
  }
  if (args.contains("preset")) {
    auto preset = presetFromName(text(args, "preset"));
    if (!preset) fail("unknown preset '" + text(args, "preset") + "' (block, sphere, octahedron)");
    FaceFactors f = presetFactors(*preset);
    p.face = f.face;
    p.edge = f.edge;
    p.vertex = f.vertex;
  }
  if (args.contains("factors")) {
    const Json& f = args["factors"];
    if (!f.is_object()) fail("factors must be {\"face\": f, \"edge\": e, \"vertex\": v}");
    if (f.contains("face")) p.face = unit(number(f, "face"), "face factor");
    if (f.contains("edge")) p.edge = unit(number(f, "edge"), "edge factor");
    if (f.contains("vertex")) p.vertex = unit(number(f, "vertex"), "vertex factor");
  }
  if (args.contains("smooth")) p.smooth = flag(args, "smooth", true);
  return p;
}

}  // namespace

// Friend of Editor: the handlers' access to its state.
struct CommandContext {
  Editor& e;
  bool mirrored = false;      // the command is one of kMirroredCommands: symmetry mode repeats its edit
  size_t mirroredChanges = 0;  // cells the mirror images changed besides the command's own
  CubeGrid& grid() { return e.grid_; }
  Selection& sel() { return e.selection_; }
  void commit(std::vector<CubeChange> changes, const std::string& label) {
    Result<size_t> committed = e.commitCubeChanges(std::move(changes), label, {mirrored, false});
    if (!committed.ok()) fail(committed.error());
    mirroredChanges += *committed;
  }
  // Paint strokes: a stroke is open while its history entry is the newest and the model has not
  // changed since (no other edit, undo or redo).
  Editor::PaintStroke& stroke() { return e.paintStroke_; }
  bool strokeOpen() const {
    return e.paintStroke_.revision == e.revision_ && e.paintStroke_.historySize == e.history_.size() && !e.history_.canRedo();
  }
  void commitStroke(std::vector<CubeChange> changes, const std::string& label, bool continuing) {
    Result<size_t> committed = e.commitCubeChanges(std::move(changes), label, {mirrored, continuing});
    if (!committed.ok()) fail(committed.error());
    mirroredChanges += *committed;
    e.paintStroke_.revision = e.revision_;
    e.paintStroke_.historySize = e.history_.size();
  }
  void noteRecentColor(const Rgba& color) { e.noteRecentColor(color); }
  void selectionChanged() { e.touchSelection(); }
  // The look (atlas, materials): replaced as one undo step with the cube changes it needs.
  const ModelLook& look() const { return e.look_; }
  void commitLook(ModelLook after, std::vector<CubeChange> changes, const std::string& label) {
    e.commitLook(std::move(after), std::move(changes), label);
  }
  bool pixelStrokeOpen() const {
    return e.pixelStroke_.lookRevision == e.lookRevision_ && e.pixelStroke_.historySize == e.history_.size() && !e.history_.canRedo();
  }
  void commitPixels(PixelChange change, const std::string& label, bool continuing) {
    e.commitPixels(std::move(change), label, continuing);
    e.pixelStroke_.lookRevision = e.lookRevision_;
    e.pixelStroke_.historySize = e.history_.size();
  }

  void requireModelling(const char* what) {
    if (e.phase_ != Phase::Modelling)
      fail(std::string(what) + " works on cubes and is not available in post-processing");
  }
  void requirePost(const char* what) {
    if (e.phase_ != Phase::PostProcessing) fail(std::string(what) + " is available in post-processing only");
  }
  void checkCell(const glm::ivec3& c) {
    if (!CubeGrid::inBounds(c))
      fail("cell " + cellText(c) + " is outside the grid (coordinates within +-" + std::to_string(CubeGrid::kCoordLimit) + ")");
  }
  Cube newCube(const glm::ivec3& cell) {
    Cube c;
    c.cell = cell;
    c.faces.fill(e.newCubeAttr_);
    return c;
  }
  std::set<CellKey> selectedCells() { return e.selectedCubeCells(); }
  std::set<uint64_t> allExposedFaces() {
    std::set<uint64_t> out;
    for (const Cube& c : grid().cubes())
      for (int d = 0; d < kDirCount; ++d)
        if (!grid().occupied(c.cell + dirNormal(d))) out.insert(faceSelKey(c.cell, d));
    return out;
  }
  // A post-processing edit. When it changes the topology, indices in the selection would point
  // at other elements, so the selection is cleared.
  void commitPost(PolyMesh mesh, const std::string& label, bool topologyChanged = false) {
    if (topologyChanged) e.selection_.clear();
    ModelSnapshot before = e.snapshotNow(false), after = before;
    after.mesh = std::make_shared<PolyMesh>(std::move(mesh));
    e.commitSnapshot(std::move(before), std::move(after), label);
  }
  const PolyMesh& post() { return *e.postMesh_; }
  // A post-processing edit that keeps the topology: only what it changed is stored and redrawn.
  void commitPostChange(MeshChange change, const std::string& label) { e.commitMeshChange(std::move(change), label); }
  void enterPost(int level) {
    ModelSnapshot before = e.snapshotNow(false);
    ModelSnapshot after;
    after.phase = Phase::PostProcessing;
    // The shown surface when it is the level asked for; else one built for it.
    after.mesh = std::make_shared<PolyMesh>(toPostProcessing(
        level == e.subdivLevel_ ? e.displayMesh() : subdividedSurface(e.shell(), e.grid(), level)));
    e.commitSnapshot(std::move(before), std::move(after), "Enter post-processing");
  }
  Editor& editor() { return e; }
  FaceAttr& newCubeAttr() { return e.newCubeAttr_; }
  int subdivLevel() const { return e.subdivLevel_; }
  Phase phase() const { return e.phase_; }
  void setSubdivLevel(int level) { e.setSubdivLevel(level); }
  size_t surfaceFaceLimit() const { return e.surfaceFaceLimit_; }
  // Refuse (before anything starts) what would make the live surface or the post-processing
  // mesh bigger than the editor's limit ("Subdividing would give 6.3 million faces; the limit
  // here is 2 million faces"), or not fit in memory beside the model; then make room at once
  // (called right before the command builds its result, a new surface or mesh of `faces`; a
  // command that builds less, or whose later checks may still refuse it, checks and makes room
  // itself: addCube).
  void requireSurfaceRoom(size_t faces, const std::string& doing) {
    requireRoom(faces, e.surfaceFaceLimit_, doing);
    requireMemory(double(faces) * Editor::kSurfaceBytesPerFace, doing);
    makeRoom(double(faces) * Editor::kSurfaceBytesPerFace);
  }
  void requireMeshRoom(size_t faces, const std::string& doing) {
    requireRoom(faces, e.meshFaceLimit_, doing);
    requireMemory(double(faces) * Editor::kMeshBytesPerFace, doing);
    makeRoom(double(faces) * Editor::kMeshBytesPerFace);
  }
  // The result and the model shown, which stays while it is built, must fit together.
  void requireMemory(double resultBytes, const std::string& doing) {
    const std::string refusal = e.memoryRefusal(resultBytes, doing);
    if (!refusal.empty()) fail(refusal);
  }
  // The history gives way first: what the result will take and the history together stay
  // within the editor's memory budget (its oldest undo steps dropped, said in the message).
  size_t droppedUndoSteps = 0;
  void makeRoom(double resultBytes) { droppedUndoSteps += e.makeRoom(resultBytes); }
  static void requireRoom(size_t faces, size_t limit, const std::string& doing) {
    const std::string refusal = Editor::roomRefusal(faces, limit, doing);
    if (!refusal.empty()) fail(refusal);
  }
  // The faces of the shell (the cubes' exposed faces) and of its surface at `level`.
  size_t shellFaces() { return e.shell().faceCount(); }
  static size_t atLevel(size_t faces, int level) { return faces << (2 * level); }
  void setSymmetry(const Symmetry& s) { e.symmetry_ = s; }
  SelectMode& selectMode() { return e.selectMode_; }
};

namespace {

using Handler = std::function<Json(CommandContext&, const Json&)>;

// ---- modelling ----

Json addCube(CommandContext& c, const Json& a) {
  c.requireModelling("Add cube");
  glm::ivec3 origin{integer(a, "x"), integer(a, "y"), integer(a, "z")};
  glm::ivec3 n{integer(a, "nx", 1), integer(a, "ny", 1), integer(a, "nz", 1)};
  for (int i = 0; i < 3; ++i)
    if (n[i] < 1 || n[i] > 1000) fail("batch counts must be between 1 and 1000");
  size_t total = size_t(n.x) * n.y * n.z;
  if (c.grid().size() + total > CubeGrid::kMaxCubes)
    fail("the model would exceed " + std::to_string(CubeGrid::kMaxCubes) + " cubes");
  // A block shows at most its box's surface (2 (xy + yz + zx) faces): refused when the model's
  // faces and those, at the level shown, would pass the limit.
  const size_t exposed = 2 * (size_t(n.x) * n.y + size_t(n.y) * n.z + size_t(n.x) * n.z);
  const size_t facesAfter = CommandContext::atLevel(c.shellFaces() + exposed, c.subdivLevel());
  // What is built beside the model: the added faces, updated in place; or, for a batch big enough
  // to rebuild the shell (Editor::applyCubeChanges), a whole new surface.
  const bool rebuilds = total > 256 && total * 16 > c.grid().size();
  const double resultBytes =
      double(rebuilds ? facesAfter : CommandContext::atLevel(exposed, c.subdivLevel())) * Editor::kSurfaceBytesPerFace;
  const std::string adding = "Adding " + std::to_string(total) + " cubes at level " + std::to_string(c.subdivLevel());
  if (total > 1) {
    CommandContext::requireRoom(facesAfter, c.surfaceFaceLimit(), adding);
    c.requireMemory(resultBytes, adding);
  }
  AttrPatch patch = parsePatch(a, c.editor());
  std::vector<CubeChange> changes;
  changes.reserve(total);
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        glm::ivec3 cell = origin + glm::ivec3(x, y, z);
        c.checkCell(cell);
        if (c.grid().occupied(cell)) fail("cell " + cellText(cell) + " is already occupied");
        Cube cube = c.newCube(cell);
        for (FaceAttr& f : cube.faces) patch.applyTo(f);
        changes.push_back({cell, std::nullopt, cube});
      }
  if (total > 1) c.makeRoom(resultBytes);
  c.commit(std::move(changes), total == 1 ? "Add cube" : "Add " + std::to_string(total) + " cubes");
  const std::string message = total == 1 ? "Added a cube at " + cellText(origin)
                                         : "Added " + nCubes(total) + " (" + std::to_string(n.x) + " x " + std::to_string(n.y) + " x " +
                                               std::to_string(n.z) + ") from " + cellText(origin);
  return Json{{"ok", true}, {"added", total}, {"message", message}};
}

Json extrude(CommandContext& c, const Json& a) {
  c.requireModelling("Extrude");
  std::vector<uint64_t> faces;
  bool fromSelection = !a.contains("faces");
  if (fromSelection) {
    // Selected faces, and every open face of the selected cubes (Body mode grows them).
    std::set<uint64_t> chosen;
    // A selected rectangle of an entity cube extrudes as a whole: a cube against each of its units.
    const Shell& shell = c.editor().shell();
    for (uint64_t f : c.sel().faces) {
      const uint32_t slot = shell.faceSlot(faceSelCell(f), faceSelDir(f));
      if (slot == Shell::kNone || !shell.faceEntity(slot)) {
        chosen.insert(f);
        continue;
      }
      const glm::ivec3 anchor = shell.faceSource(slot).cell, span = shell.faceSpan(slot);
      for (int z = 0; z < span.z; ++z)
        for (int y = 0; y < span.y; ++y)
          for (int x = 0; x < span.x; ++x) chosen.insert(faceSelKey(anchor + glm::ivec3(x, y, z), faceSelDir(f)));
    }
    for (CellKey k : c.sel().cubes)
      for (int d = 0; d < kDirCount; ++d) {
        glm::ivec3 cell = CubeGrid::cellOf(k);
        if (!c.grid().occupied(cell + dirNormal(d))) chosen.insert(faceSelKey(cell, d));
      }
    faces.assign(chosen.begin(), chosen.end());
  } else {
    if (!a["faces"].is_array()) fail("faces must be a list of [x, y, z, dir]");
    for (const Json& f : a["faces"]) {
      if (!f.is_array() || f.size() != 4) fail("a face is [x, y, z, dir]");
      faces.push_back(faceSelKey(parseCell(f), parseDir(f[3])));
    }
  }
  if (faces.empty()) fail("Extrude needs selected faces (Face mode) or cubes (Body mode)");
  std::map<CellKey, CubeChange> targets;
  std::set<uint64_t> newSelection;
  for (uint64_t f : faces) {
    glm::ivec3 cell = faceSelCell(f);
    int dir = faceSelDir(f);
    if (!c.grid().occupied(cell)) fail("no cube at " + cellText(cell) + " to extrude from");
    glm::ivec3 target = cell + dirNormal(dir);
    c.checkCell(target);
    if (c.grid().occupied(target))
      fail("cannot extrude the " + std::string(dirName(dir)) + " face of " + cellText(cell) + ": cell " + cellText(target) + " is occupied");
    targets.emplace(CubeGrid::key(target), CubeChange{target, std::nullopt, c.newCube(target)});
    newSelection.insert(faceSelKey(target, dir));
  }
  if (c.grid().size() + targets.size() > CubeGrid::kMaxCubes) fail("the model would exceed the maximum number of cubes");
  std::vector<CubeChange> changes;
  for (auto& [k, ch] : targets) changes.push_back(ch);
  const size_t added = changes.size();
  c.commit(std::move(changes), "Extrude");
  if (fromSelection) {
    // Keep extruding from the new faces (press E again to continue the row).
    c.sel().faces = newSelection;
    c.selectionChanged();
  }
  return Json{{"ok", true}, {"added", added}, {"message", "Extruded " + nFaces(faces.size()) + ": " + nCubes(added) + " added"}};
}

std::vector<glm::ivec3> cellsArgOrSelection(CommandContext& c, const Json& a, const char* what) {
  std::vector<glm::ivec3> cells;
  if (a.contains("cubes")) {
    if (!a["cubes"].is_array()) fail("cubes must be a list of [x, y, z]");
    for (const Json& j : a["cubes"]) cells.push_back(parseCell(j));
  } else {
    for (CellKey k : c.selectedCells()) cells.push_back(CubeGrid::cellOf(k));
  }
  if (cells.empty()) fail(std::string(what) + " needs selected cubes (Body mode) or faces");
  for (const glm::ivec3& cell : cells)
    if (!c.grid().occupied(cell)) fail("no cube at " + cellText(cell));
  return cells;
}

Json deleteCubes(CommandContext& c, const Json& a) {
  c.requireModelling("Delete");
  std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Delete");
  std::set<CellKey> unique;
  std::vector<CubeChange> changes;
  for (const glm::ivec3& cell : cells)
    if (unique.insert(CubeGrid::key(cell)).second) changes.push_back({cell, *c.grid().find(cell), std::nullopt});
  size_t n = changes.size();
  c.commit(std::move(changes), n == 1 ? "Delete cube" : "Delete " + std::to_string(n) + " cubes");
  return Json{{"ok", true}, {"deleted", n}, {"message", "Deleted " + nCubes(n)}};
}

// Moves or mirrors a set of cubes: `mapping` gives each source its new cube. With keepSources the
// sources stay (mirror copies); otherwise they leave their cells (move).
Json relocate(CommandContext& c, const std::vector<glm::ivec3>& sources, const std::function<Cube(const Cube&)>& mapping,
              bool keepSources, const std::string& label) {
  std::set<CellKey> sourceKeys;
  for (const glm::ivec3& s : sources) sourceKeys.insert(CubeGrid::key(s));
  std::map<CellKey, CubeChange> changes;
  auto change = [&](const glm::ivec3& cell) -> CubeChange& {
    auto [it, inserted] = changes.try_emplace(CubeGrid::key(cell), CubeChange{cell, std::nullopt, std::nullopt});
    if (inserted) {
      if (const Cube* cur = c.grid().find(cell)) it->second.before = it->second.after = *cur;
    }
    return it->second;
  };
  if (!keepSources)
    for (const glm::ivec3& s : sources) change(s).after = std::nullopt;
  // Entity cubes go along whole: a copy is a new entity; cells moved without the rest of their
  // entity become unit cubes.
  std::map<uint32_t, uint32_t> entityAfter;
  uint32_t nextId = c.grid().freeEntityId();
  auto copyId = [&] {  // an id neither in use nor given to another copy
    while (nextId && nextId <= CubeGrid::kMaxEntityId && c.grid().entityBox(nextId)) ++nextId;
    if (!nextId || nextId > CubeGrid::kMaxEntityId) fail("every entity id is in use");
    return nextId++;
  };
  for (uint32_t id : entitiesOf(c.grid(), sources)) {
    const std::vector<glm::ivec3>& cells = c.grid().entityCells(id);
    const bool whole = std::all_of(cells.begin(), cells.end(), [&](const glm::ivec3& e) { return sourceKeys.count(CubeGrid::key(e)) > 0; });
    entityAfter[id] = !whole ? 0 : keepSources ? copyId() : id;
  }
  std::set<CellKey> targetKeys;
  for (const glm::ivec3& s : sources) {
    Cube moved = mapping(*c.grid().find(s));
    if (moved.entity) moved.entity = entityAfter[moved.entity];
    c.checkCell(moved.cell);
    CellKey k = CubeGrid::key(moved.cell);
    bool freed = !keepSources && sourceKeys.count(k);
    // No "Mirror: " in front: the caller knows the command, and the status bar names it.
    if (c.grid().occupied(moved.cell) && !freed) fail("cell " + cellText(moved.cell) + " is occupied");
    if (!targetKeys.insert(k).second) fail("two cubes would land in " + cellText(moved.cell));
    change(moved.cell).after = moved;
  }
  if (keepSources && c.grid().size() + sources.size() > CubeGrid::kMaxCubes) fail("the model would exceed the maximum number of cubes");
  std::vector<CubeChange> list;
  for (auto& [k, ch] : changes)
    if (ch.before != ch.after) list.push_back(ch);
  c.commit(std::move(list), label);
  return Json{{"ok", true}, {"cubes", sources.size()}};
}

Json moveCubes(CommandContext& c, const Json& a) {
  c.requireModelling("Move");
  auto dir = dirFromName(text(a, "direction"));
  if (!dir) fail("direction must be one of +x, -x, +y, -y, +z, -z");
  int distance = integer(a, "distance", 1);
  if (distance < 1 || distance > 100000) fail("distance must be a whole number of cubes, 1 or more");
  std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Move");
  glm::ivec3 offset = dirNormal(*dir) * distance;
  Selection oldSel = c.sel();
  Json r = relocate(c, cells, [&](const Cube& cube) {
    Cube m = cube;
    m.cell += offset;
    return m;
  }, false, "Move");
  r["message"] = "Moved " + nCubes(cells.size()) + " " + text(a, "direction") + " by " + std::to_string(distance);
  // The selection moves with the cubes.
  Selection moved;
  for (uint64_t k : oldSel.cubes) moved.cubes.insert(CubeGrid::key(CubeGrid::cellOf(k) + offset));
  for (uint64_t f : oldSel.faces) moved.faces.insert(faceSelKey(faceSelCell(f) + offset, faceSelDir(f)));
  c.sel() = moved;
  c.selectionChanged();
  return r;
}

// The mirror plane (axis = plane, a lattice plane): "plane" given = that coordinate (0 is the
// world plane); otherwise the side of the cubes' bounding box, "+" (default: the face at its
// maximum) or "-" (at its minimum), so that the copy attaches to the cubes it comes from.
int mirrorPlane(const std::vector<glm::ivec3>& cells, int axis, const Json& a) {
  if (a.contains("plane") && !a["plane"].is_null()) {
    if (a.contains("side")) fail("give either plane or side, not both");
    const int plane = integer(a, "plane");
    if (std::abs(plane) > CubeGrid::kCoordLimit) fail("the mirror plane is outside the grid");
    return plane;
  }
  const std::string side = text(a, "side", std::string("+"));
  if (side != "+" && side != "-") fail("side must be \"+\" (the far side of the selection) or \"-\" (the near side)");
  int lo = cells.front()[axis], hi = lo;
  for (const glm::ivec3& cell : cells) {
    lo = std::min(lo, cell[axis]);
    hi = std::max(hi, cell[axis]);
  }
  return side == "+" ? hi + 1 : lo;
}

Json mirrorCubes(CommandContext& c, const Json& a) {
  c.requireModelling("Mirror");
  const std::string axisName = text(a, "axis", std::string("x"));
  auto axis = axisFromName(axisName);
  if (!axis) fail("axis must be x, y or z");
  std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Mirror");
  const int plane = mirrorPlane(cells, *axis, a);
  // The faces on the mirrored axis trade places.
  int swapA = -1, swapB = -1;
  for (int d = 0; d < kDirCount; ++d)
    if (dirNormal(d)[*axis] == 1) swapA = d;
    else if (dirNormal(d)[*axis] == -1) swapB = d;
  Json r = relocate(c, cells, [&](const Cube& cube) {
    Cube m = cube;
    m.cell[*axis] = 2 * plane - cube.cell[*axis] - 1;
    std::swap(m.faces[swapA], m.faces[swapB]);
    for (int d = 0; d < kDirCount; ++d) {  // each face shows its tile's mirror image
      const int to = d == swapA ? swapB : (d == swapB ? swapA : d);
      m.faces[to].tile = reflectedTile(cube.faces[d].tile, d, *axis);
    }
    return m;
  }, true, "Mirror");
  r["plane"] = plane;
  r["message"] = "Mirrored " + nCubes(cells.size()) + " about " + axisName + " = " + std::to_string(plane);
  return r;
}

Json setFaces(CommandContext& c, const Json& a) {
  c.requireModelling("Set faces");
  AttrPatch patch = parsePatch(a, c.editor());
  if (patch.empty()) fail("give color, preset, factors, smooth, tile, tileRotation, tileMirror or material");
  std::set<uint64_t> targets;
  if (a.contains("faces")) {
    for (const Json& f : a["faces"]) {
      if (!f.is_array() || f.size() != 4) fail("a face is [x, y, z, dir]");
      targets.insert(faceSelKey(parseCell(f), parseDir(f[3])));
    }
  } else if (a.contains("dir")) {
    int dir = parseDir(a["dir"]);
    for (CellKey k : c.selectedCells()) targets.insert(faceSelKey(CubeGrid::cellOf(k), dir));
  } else {
    targets.insert(c.sel().faces.begin(), c.sel().faces.end());
    for (CellKey k : c.sel().cubes)
      for (int d = 0; d < kDirCount; ++d) targets.insert(faceSelKey(CubeGrid::cellOf(k), d));
  }
  if (targets.empty()) fail("select faces or cubes first");
  std::map<CellKey, CubeChange> changes;
  for (uint64_t f : targets) {
    glm::ivec3 cell = faceSelCell(f);
    const Cube* cube = c.grid().find(cell);
    if (!cube) fail("no cube at " + cellText(cell));
    auto [it, inserted] = changes.try_emplace(CubeGrid::key(cell), CubeChange{cell, *cube, *cube});
    patch.applyTo(it->second.after->faces[faceSelDir(f)]);
  }
  std::vector<CubeChange> list;
  for (auto& [k, ch] : changes)
    if (ch.before != ch.after) list.push_back(ch);
  size_t n = list.size();
  c.commit(std::move(list), "Set faces");
  std::string what;
  auto add = [&](bool given, const char* name) {
    if (given) what += (what.empty() ? "" : ", ") + std::string(name);
  };
  add(bool(patch.color), "colour");
  add(patch.face || patch.edge || patch.vertex, "shape");
  add(bool(patch.smooth), "smooth flag");
  add(patch.tile || patch.tileRotation || patch.tileMirror, "tile");
  add(bool(patch.material), "material");
  const std::string message = n == 0 ? "No change: the " + nFaces(targets.size()) + " already had that " + what
                                     : "Changed the " + what + " of " + nFaces(targets.size());
  return Json{{"ok", true}, {"cubes", n}, {"faces", targets.size()}, {"message", message}};
}

// ---- painting ----

// A face of the shell, [x, y, z, dir]: its cube exists and the cell it faces is empty.
uint64_t exposedFace(CommandContext& c, const Json& j) {
  if (!j.is_array() || j.size() != 4) fail("a face is [x, y, z, dir]");
  const glm::ivec3 cell = parseCell(j);
  const int dir = parseDir(j[3]);
  if (!c.grid().occupied(cell)) fail("no cube at " + cellText(cell));
  if (c.grid().occupied(cell + dirNormal(dir)))
    fail("the " + std::string(dirName(dir)) + " face of " + cellText(cell) + " is inside the model");
  return faceSelKey(cell, dir);
}

// What the brush and the fill put on a face: the colour, tile and material given, or the current
// ones (the next cube's, see Editor::newCubeAttr).
struct FacePaint {
  Rgba color;
  FaceTile tile;
  MaterialId material = kNoMaterial;
  bool on(const FaceAttr& a) const { return a.color == color && a.tile == tile && a.material == material; }
  void applyTo(FaceAttr& a) const {
    a.color = color;
    a.tile = tile;
    a.material = material;
  }
};
FacePaint paintOf(CommandContext& c, const Json& a) {
  const FaceAttr& current = c.newCubeAttr();
  FacePaint p{a.contains("color") ? parseColor(a["color"]) : current.color, current.tile, current.material};
  if (a.contains("tile")) {
    p.tile = parseTile(c.editor(), a["tile"]);
    if (a.contains("tileRotation")) p.tile.rotation = uint8_t(std::clamp(integer(a, "tileRotation"), 0, 3));
    if (a.contains("tileMirror")) p.tile.mirror = flag(a, "tileMirror", false);
  }
  if (a.contains("material")) p.material = parseMaterialName(c.editor(), a["material"]);
  // A tile or material that is gone (a new atlas, a deleted material) paints none.
  if (!c.editor().atlas() || !c.editor().atlas()->holds(p.tile)) p.tile = FaceTile();
  if (!c.editor().materials().find(p.material)) p.material = kNoMaterial;
  return p;
}

std::string colorText(const Rgba& c) {
  char text[48];
  const uint32_t k = colorKey(c);
  std::snprintf(text, sizeof text, "#%06X", unsigned(k >> 8));
  std::string out = text;
  if (c.a < 1.0f) {
    std::snprintf(text, sizeof text, " (alpha %.2f)", c.a);
    out += text;
  }
  return out;
}

// The per-cell changes that give the faces the paint; `changed` gets the faces that did not
// have it yet (the others change nothing).
std::vector<CubeChange> repaint(CommandContext& c, const std::set<uint64_t>& faces, const FacePaint& paint, std::vector<uint64_t>& changed) {
  std::map<CellKey, CubeChange> byCell;
  for (uint64_t f : faces) {
    const glm::ivec3 cell = faceSelCell(f);
    const Cube& cube = *c.grid().find(cell);
    if (paint.on(cube.faces[faceSelDir(f)])) continue;
    auto [it, inserted] = byCell.try_emplace(CubeGrid::key(cell), CubeChange{cell, cube, cube});
    paint.applyTo(it->second.after->faces[faceSelDir(f)]);
    changed.push_back(f);
  }
  std::vector<CubeChange> list;
  list.reserve(byCell.size());
  for (auto& [k, ch] : byCell) list.push_back(std::move(ch));
  return list;
}

Json paint(CommandContext& c, const Json& a) {
  c.requireModelling("Paint");
  if (!a.contains("faces") || !a["faces"].is_array()) fail("faces must be a list of [x, y, z, dir]");
  std::set<uint64_t> faces;
  for (const Json& f : a["faces"]) faces.insert(exposedFace(c, f));
  if (faces.empty()) fail("give the faces to paint: faces [[x, y, z, \"top\"], ...]");
  const FacePaint paint = paintOf(c, a);
  const Rgba& color = paint.color;
  const bool continuing = flag(a, "continue", false) && c.strokeOpen();
  std::vector<uint64_t> changed;
  std::vector<CubeChange> changes = repaint(c, faces, paint, changed);
  auto& stroke = c.stroke();
  if (!continuing) {
    stroke.faces.clear();
    stroke.revision = 0;  // closed until this stroke commits something
  }
  stroke.faces.insert(changed.begin(), changed.end());
  const size_t total = stroke.faces.size();
  if (!changes.empty()) c.commitStroke(std::move(changes), "Paint " + nFaces(total), continuing);
  c.noteRecentColor(color);
  const std::string message = total == 0 ? "No change: the " + nFaces(faces.size()) + " already had that colour"
                                         : "Painted " + nFaces(total) + " " + colorText(color);
  return Json{{"ok", true}, {"painted", changed.size()}, {"stroke", total}, {"message", message}};
}

Json fill(CommandContext& c, const Json& a) {
  c.requireModelling("Fill");
  if (!a.contains("face")) fail("give the face to fill from: face [x, y, z, \"top\"]");
  const uint64_t start = exposedFace(c, a["face"]);
  const FacePaint paint = paintOf(c, a);
  const Rgba& color = paint.color;
  const Shell& shell = c.editor().shell();
  const uint32_t slot = shell.faceSlot(faceSelCell(start), faceSelDir(start));
  if (slot == Shell::kNone) fail("the face is not on the model's surface");
  std::set<uint64_t> faces;
  for (uint32_t s : sameColorRegion(shell, c.grid(), slot)) {
    const Shell::FaceSource src = shell.faceSource(s);
    faces.insert(faceSelKey(src.cell, src.dir));
  }
  std::vector<uint64_t> changed;
  std::vector<CubeChange> changes = repaint(c, faces, paint, changed);
  c.commit(std::move(changes), "Fill " + nFaces(changed.size()));
  c.noteRecentColor(color);
  const std::string message = changed.empty() ? "No change: the " + nFaces(faces.size()) + " there already have that colour"
                                              : "Filled " + nFaces(changed.size()) + " " + colorText(color);
  return Json{{"ok", true}, {"filled", changed.size()}, {"message", message}};
}

Json pickColor(CommandContext& c, const Json& a) {
  c.requireModelling("Eyedropper");
  if (!a.contains("face")) fail("give the face to take the colour of: face [x, y, z, \"top\"]");
  const uint64_t f = exposedFace(c, a["face"]);
  const FaceAttr& face = c.grid().find(faceSelCell(f))->faces[faceSelDir(f)];
  const Rgba color = face.color;
  c.newCubeAttr().color = color;
  c.newCubeAttr().tile = face.tile;
  c.newCubeAttr().material = face.material;
  c.noteRecentColor(color);
  const Material* material = c.editor().materials().find(face.material);
  std::string also;
  if (face.tile.has()) also += ", tile " + tileText(face.tile);
  if (material) also += ", material " + material->name;
  return Json{{"ok", true},
              {"color", {color.r, color.g, color.b, color.a}},
              {"tile", face.tile.has() ? Json::array({face.tile.column, face.tile.row}) : Json(nullptr)},
              {"tileRotation", face.tile.rotation},
              {"tileMirror", face.tile.mirror},
              {"material", material ? Json(material->name) : Json(nullptr)},
              {"message", "Colour " + colorText(color) + also + " from the " + dirName(faceSelDir(f)) + " face of " + cellText(faceSelCell(f))}};
}

// ---- textures and materials ----

// The atlas's message part: "a 64 x 32 atlas of 16-pixel tiles (4 x 2)".
std::string atlasText(const TextureAtlas& t) {
  return "a " + std::to_string(t.width) + " x " + std::to_string(t.height) + " atlas of " + std::to_string(t.tileSize) +
         "-pixel tiles (" + std::to_string(t.columns()) + " x " + std::to_string(t.rows()) + ")";
}

// Faces whose tile the atlas does not hold (they show none until a bigger one comes).
size_t facesOutside(const CubeGrid& grid, const TextureAtlas& atlas) {
  size_t n = 0;
  for (const Cube& cube : grid.cubes())
    for (const FaceAttr& f : cube.faces) n += f.tile.has() && !atlas.holds(f.tile);
  return n;
}

Json replaceAtlas(CommandContext& c, TextureAtlas atlas, const std::string& label, const std::string& what) {
  ModelLook after = c.look();
  after.atlas = std::make_shared<TextureAtlas>(std::move(atlas));
  const TextureAtlas& t = *after.atlas;
  const size_t outside = facesOutside(c.grid(), t);
  c.commitLook(std::move(after), {}, label);
  std::string message = what + ": " + atlasText(t);
  if (outside) message += "; " + nFaces(outside) + " use tiles outside it and show none";
  return Json{{"ok", true}, {"width", t.width}, {"height", t.height}, {"tileSize", t.tileSize},
              {"columns", t.columns()}, {"rows", t.rows()}, {"message", message}};
}

Json loadTexture(CommandContext& c, const Json& a) {
  if (a.contains("path")) fail("loadTexture takes the PNG's bytes here (png: base64); a path is read by the command-line tool");
  if (!a.contains("png") || !a["png"].is_string()) fail("give the PNG image: png (its bytes as base64)");
  const int tileSize = integer(a, "tileSize", kDefaultTileSize);
  Result<std::vector<uint8_t>> bytes = base64Decode(a["png"].get<std::string>());
  if (!bytes.ok()) fail("png: " + bytes.error());
  Result<TextureAtlas> atlas = atlasFromPng(bytes->data(), bytes->size(), tileSize);
  if (!atlas.ok()) fail(atlas.error());
  return replaceAtlas(c, std::move(*atlas), "Load texture", "Loaded the texture");
}

Json newTexture(CommandContext& c, const Json& a) {
  Result<TextureAtlas> atlas = blankAtlas(integer(a, "columns", 16), integer(a, "rows", 16), integer(a, "tileSize", kDefaultTileSize));
  if (!atlas.ok()) fail(atlas.error());
  return replaceAtlas(c, std::move(*atlas), "New texture", "New texture");
}

Json defineMaterial(CommandContext& c, const Json& a) {
  const std::string name = text(a, "name");
  if (std::string p = materialNameProblem(name); !p.empty()) fail(p);
  MaterialLibrary library = c.look().materials;
  const MaterialId existing = library.idOf(name);
  Material m = existing != kNoMaterial ? *library.find(existing) : presetMaterial(MaterialPreset::Plastic, name);
  if (a.contains("preset")) {
    const std::optional<MaterialPreset> preset = materialPresetFromName(text(a, "preset"));
    if (!preset) fail("unknown material preset '" + text(a, "preset") + "' (plastic, metal, glass, emit)");
    m = presetMaterial(*preset, name);
  }
  if (a.contains("baseColor")) m.baseColor = parseColor(a["baseColor"]);
  if (a.contains("metallic")) m.metallic = unit(number(a, "metallic"), "metallic");
  if (a.contains("roughness")) m.roughness = unit(number(a, "roughness"), "roughness");
  if (a.contains("transmission")) m.transmission = unit(number(a, "transmission"), "transmission");
  if (a.contains("emissive")) {
    const Rgba e = parseColor(a["emissive"]);
    m.emissive = glm::vec3(e.r, e.g, e.b);
  }
  if (a.contains("emissiveStrength")) {
    const double s = number(a, "emissiveStrength");
    if (!(s >= 0.0 && s <= 1000.0)) fail("emissiveStrength must be 0 to 1000");
    m.emissiveStrength = float(s);
  }
  if (existing == kNoMaterial && library.entries().size() >= MaterialLibrary::kMaxMaterials)
    fail("a model has at most " + std::to_string(MaterialLibrary::kMaxMaterials) + " materials");
  if (existing != kNoMaterial && *library.find(existing) == m)
    return Json{{"ok", true}, {"message", "No change: material " + name + " already is so"}};
  library.define(m);
  ModelLook after = c.look();
  after.materials = std::move(library);
  c.commitLook(std::move(after), {}, existing ? "Change material " + name : "New material " + name);
  return Json{{"ok", true}, {"message", (existing ? "Changed material " : "New material ") + name}};
}

Json deleteMaterial(CommandContext& c, const Json& a) {
  const std::string name = text(a, "name");
  const MaterialId id = c.look().materials.idOf(name);
  if (id == kNoMaterial) fail("no material named '" + name + "'");
  // Faces that used it fall back to none, in the same undo step.
  std::vector<CubeChange> changes;
  size_t faces = 0;
  for (const Cube& cube : c.grid().cubes()) {
    Cube after = cube;
    for (FaceAttr& f : after.faces)
      if (f.material == id) {
        f.material = kNoMaterial;
        ++faces;
      }
    if (after != cube) changes.push_back({cube.cell, cube, after});
  }
  ModelLook look = c.look();
  look.materials.remove(id);
  c.commitLook(std::move(look), std::move(changes), "Delete material " + name);
  if (c.newCubeAttr().material == id) c.newCubeAttr().material = kNoMaterial;
  return Json{{"ok", true}, {"faces", faces},
              {"message", "Deleted material " + name + (faces ? "; " + nFaces(faces) + " now use none" : std::string())}};
}

// Pixels of one tile: [[x, y, [r, g, b, a]], ...], x and y within the tile from its top left.
Json paintPixels(CommandContext& c, const Json& a) {
  const TextureAtlas* atlas = c.look().atlas.get();
  if (!atlas) fail("the model has no texture: load one (loadTexture) or make one (newTexture) first");
  if (!a.contains("tile")) fail("give the tile to paint in: tile [column, row]");
  const FaceTile tile = parseTile(c.editor(), a["tile"]);
  if (!tile.has()) fail("give the tile to paint in: tile [column, row]");
  if (!a.contains("pixels") || !a["pixels"].is_array()) fail("pixels must be a list of [x, y, [r, g, b, a]]");
  const int size = atlas->tileSize;
  std::map<uint32_t, uint32_t> painted;  // pixel -> packed RGBA (the last one given wins)
  for (const Json& p : a["pixels"]) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number_integer() || !p[1].is_number_integer())
      fail("a pixel is [x, y, [r, g, b, a]] with x and y whole numbers");
    const int64_t x = p[0].get<int64_t>(), y = p[1].get<int64_t>();
    if (x < 0 || y < 0 || x >= size || y >= size)
      fail("pixel [" + std::to_string(x) + ", " + std::to_string(y) + "] is outside the " + std::to_string(size) + "-pixel tile");
    const Rgba col = parseColor(p[2]);
    uint32_t packed = 0;
    const float ch[4] = {col.r, col.g, col.b, col.a};
    for (int k = 0; k < 4; ++k) packed |= uint32_t(std::lround(std::clamp(ch[k], 0.0f, 1.0f) * 255.0f)) << (8 * k);
    const uint32_t px = uint32_t(tile.column * size + int(x)), py = uint32_t(tile.row * size + int(y));
    painted[py * uint32_t(atlas->width) + px] = packed;
  }
  if (painted.size() > (size_t(1) << 20)) fail("at most a million pixels at a time");
  PixelChange change;
  for (const auto& [pixel, rgba] : painted) {
    const uint8_t* old = atlas->rgba.data() + size_t(pixel) * 4;
    const uint32_t before = uint32_t(old[0]) | uint32_t(old[1]) << 8 | uint32_t(old[2]) << 16 | uint32_t(old[3]) << 24;
    if (before == rgba) continue;
    change.pixels.push_back(pixel);
    change.before.push_back(before);
    change.after.push_back(rgba);
  }
  const bool continuing = flag(a, "continue", false) && c.pixelStrokeOpen();
  const size_t n = change.pixels.size();
  if (n > 0) c.commitPixels(std::move(change), "Paint pixels in tile " + tileText(tile), continuing);
  return Json{{"ok", true}, {"painted", n},
              {"message", n ? "Painted " + std::to_string(n) + (n == 1 ? " pixel" : " pixels") + " of tile " + tileText(tile)
                            : "No change: the pixels already had those colours"}};
}

Json setNewCube(CommandContext& c, const Json& a) {
  AttrPatch patch = parsePatch(a, c.editor());
  patch.applyTo(c.newCubeAttr());
  return Json{{"ok", true}, {"message", "Next cube changed"}};
}

Json setSubdivLevel(CommandContext& c, const Json& a) {
  int level = integer(a, "level");
  if (level < 0 || level > kMaxSubdivLevel) fail("subdivision level must be 0 to " + std::to_string(kMaxSubdivLevel));
  if (c.phase() == Phase::Modelling && level > c.subdivLevel())
    c.requireSurfaceRoom(CommandContext::atLevel(c.shellFaces(), level), "Level " + std::to_string(level));
  c.setSubdivLevel(level);
  c.selectionChanged();
  return Json{{"ok", true}, {"message", "Subdivision level " + std::to_string(level)}};
}

// {"x": 0, "z": 0.5}: each axis given is mirrored about that plane (a whole number lies between
// cells, a half number through their centres; "centre" takes the middle of the selected cubes,
// or of the model); the axes not given are off, so {} turns symmetry off.
Json setSymmetry(CommandContext& c, const Json& a) {
  if (a.contains("axis") || a.contains("plane") || a.contains("axes"))
    fail("give each mirrored axis with its plane, e.g. {\"op\": \"setSymmetry\", \"x\": 0, \"z\": 0.5}; no axis turns symmetry off");
  Symmetry symmetry;
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    auto it = a.find(names[axis]);
    if (it == a.end() || it->is_null()) continue;
    if (it->is_string() && (*it == "centre" || *it == "center")) {
      std::set<CellKey> cells = c.selectedCells();
      if (cells.empty())
        for (const Cube& cube : c.grid().cubes()) cells.insert(CubeGrid::key(cube.cell));
      if (cells.empty()) fail(std::string("there are no cubes to centre the ") + names[axis] + " plane on");
      int lo = CubeGrid::cellOf(*cells.begin())[axis], hi = lo;
      for (CellKey k : cells) {
        lo = std::min(lo, CubeGrid::cellOf(k)[axis]);
        hi = std::max(hi, CubeGrid::cellOf(k)[axis]);
      }
      symmetry.twicePlane[axis] = lo + hi + 1;  // twice the middle of [lo, hi + 1]
      continue;
    }
    if (!it->is_number())
      fail(std::string("the ") + names[axis] + " plane must be a number (a whole or half number) or \"centre\"");
    const double plane = it->get<double>();
    if (!std::isfinite(plane) || 2 * plane != std::floor(2 * plane))
      fail(std::string("the ") + names[axis] + " plane must be a whole number (between cells) or a half number (through cell centres)");
    if (std::abs(plane) > CubeGrid::kCoordLimit) fail(std::string("the ") + names[axis] + " plane is outside the grid");
    symmetry.twicePlane[axis] = int(2 * plane);
  }
  c.setSymmetry(symmetry);
  return Json{{"ok", true}, {"symmetry", symmetryJson(symmetry)},
              {"message", symmetry.on() ? "Symmetry on: " + symmetryText(symmetry) : "Symmetry off"}};
}

Json enterPostProcessing(CommandContext& c, const Json& a) {
  c.requireModelling("Enter post-processing");
  int level = integer(a, "level", c.subdivLevel());
  if (level < 0 || level > kMaxSubdivLevel) fail("subdivision level must be 0 to " + std::to_string(kMaxSubdivLevel));
  if (c.grid().empty()) fail("there is no model to post-process: add cubes first");
  c.requireMeshRoom(CommandContext::atLevel(c.shellFaces(), level), "Post-processing at level " + std::to_string(level));
  c.enterPost(level);
  return Json{{"ok", true},
              {"message", "Post-processing at level " + std::to_string(level) + ": " + nVertices(c.post().vertexCount()) + ", " +
                              nFaces(c.post().faceCount())}};
}

// ---- entity cubes ----

Json mergeCubes(CommandContext& c, const Json& a) {
  c.requireModelling("Merge");
  const std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Merge");
  Result<std::vector<CubeChange>> changes = mergeChanges(c.grid(), cells);
  if (!changes.ok()) fail(changes.error());
  const size_t n = changes->size();
  const uint32_t id = changes->front().after->entity;
  c.commit(std::move(*changes), "Merge cubes");
  const glm::ivec3 size = c.grid().entityBox(id)->size();
  return Json{{"ok", true},
              {"cubes", n},
              {"entity", id},
              {"size", Json::array({size.x, size.y, size.z})},
              {"message", "Merged " + nCubes(n) + " into one " + std::to_string(size.x) + " x " + std::to_string(size.y) + " x " +
                              std::to_string(size.z) + " entity cube"}};
}

Json splitCube(CommandContext& c, const Json& a) {
  c.requireModelling("Split");
  const std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Split");
  const size_t entities = entitiesOf(c.grid(), cells).size();
  Result<std::vector<CubeChange>> changes = splitChanges(c.grid(), cells);
  if (!changes.ok()) fail(changes.error());
  const size_t n = changes->size();
  c.commit(std::move(*changes), "Split cube");
  return Json{{"ok", true},
              {"cubes", n},
              {"message", "Split " + count(entities, "entity cube", "entity cubes") + " into " + nCubes(n)}};
}

Json scaleCube(CommandContext& c, const Json& a) {
  c.requireModelling("Scale of Cube");
  const std::string axisName = text(a, "axis");
  auto axis = axisFromName(axisName);
  if (!axis) fail("axis must be x, y or z");
  const int by = integer(a, "by");
  if (by == 0 || std::abs(by) > 1000) fail("by must be a whole number of cubes, -1000..1000 and not 0");
  const std::string side = text(a, "side", std::string("+"));
  if (side != "+" && side != "-") fail("side must be \"+\" (grow or shrink at the far side) or \"-\" (the near side)");
  const std::vector<glm::ivec3> cells = cellsArgOrSelection(c, a, "Scale of Cube");
  const std::vector<uint32_t> ids = entitiesOf(c.grid(), cells);
  Result<std::vector<CubeChange>> changes = scaleChanges(c.grid(), cells, *axis, by, side == "+");
  if (!changes.ok()) fail(changes.error());
  const uint32_t id = ids.front();
  const bool grows = by > 0;
  // The selection follows the entity: all its cells once it has grown or shrunk.
  c.commit(std::move(*changes), "Scale of Cube");
  Selection& sel = c.sel();
  sel.faces.clear();
  sel.cubes.clear();
  for (const glm::ivec3& cell : c.grid().entityCells(id)) sel.cubes.insert(CubeGrid::key(cell));
  c.selectionChanged();
  const glm::ivec3 size = c.grid().entityBox(id)->size();
  return Json{{"ok", true},
              {"size", Json::array({size.x, size.y, size.z})},
              {"message", std::string(grows ? "Grew" : "Shrank") + " the entity cube along " + axisName + " to " + std::to_string(size.x) +
                              " x " + std::to_string(size.y) + " x " + std::to_string(size.z)}};
}

// ---- post-processing ----

std::vector<uint32_t> requirePostVertices(CommandContext& c, const char* what) {
  std::vector<uint32_t> v = c.editor().selectedPostVertices();
  if (v.empty()) fail(std::string(what) + " needs selected vertices, edges or faces");
  return v;
}

Json ppMove(CommandContext& c, const Json& a) {
  c.requirePost("Position");
  std::string modeName = text(a, "mode", std::string("relative"));
  MoveMode mode;
  if (modeName == "relative") mode = MoveMode::Relative;
  else if (modeName == "absolute") mode = MoveMode::Absolute;
  else if (modeName == "centre" || modeName == "center") mode = MoveMode::Centre;
  else fail("mode must be relative, absolute or centre");
  std::array<std::optional<double>, 3> value;
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    if (a.contains(names[i]) && !a[names[i]].is_null()) {
      value[i] = number(a, names[i]);
      if (std::abs(*value[i]) > 1e6) fail("positions are limited to +-1e6");
    }
  if (!value[0] && !value[1] && !value[2]) fail("give x, y or z");
  std::vector<uint32_t> verts = requirePostVertices(c, "Position");
  MeshChange change;
  change.positionsAfter = movedPositions(c.post(), verts, mode, value);
  change.positionsBefore = positionsOf(c.post(), verts);
  change.vertices = std::move(verts);
  c.commitPostChange(std::move(change), "Position");
  const size_t moved = c.editor().history().undoEntry()->meshChange.vertices.size();
  return Json{{"ok", true}, {"vertices", moved}, {"message", "Moved " + nVertices(moved) + " (" + modeName + ")"}};
}

Json ppScale(CommandContext& c, const Json& a) {
  c.requirePost("Scale");
  glm::dvec3 f{number(a, "x", 1.0), number(a, "y", 1.0), number(a, "z", 1.0)};
  for (int i = 0; i < 3; ++i)
    if (std::abs(f[i]) > 1e4) fail("scale factors are limited to +-10000");
  std::vector<uint32_t> verts = requirePostVertices(c, "Scale");
  const size_t n = verts.size();
  MeshChange change;
  change.positionsAfter = scaledPositions(c.post(), verts, f);
  change.positionsBefore = positionsOf(c.post(), verts);
  change.vertices = std::move(verts);
  c.commitPostChange(std::move(change), "Scale");
  return Json{{"ok", true}, {"vertices", n}, {"message", "Scaled " + nVertices(n)}};
}

Json ppFaces(CommandContext& c, const Json& a, bool colour) {
  c.requirePost(colour ? "Face colour" : "Smooth");
  if (c.sel().faces.empty()) fail("select faces first (Face mode)");
  Rgba color;
  bool smooth = true;
  if (colour) color = parseColor(a.contains("color") ? a["color"] : Json());
  else smooth = flag(a, "smooth", true);
  const size_t n = c.sel().faces.size();
  MeshChange change;
  change.faces.reserve(n);
  change.facesBefore.reserve(n);
  for (uint64_t f : c.sel().faces) {  // ascending: a std::set
    change.faces.push_back(uint32_t(f));
    change.facesBefore.push_back(c.post().faces[f]);
  }
  change.facesAfter = change.facesBefore;
  for (FaceData& d : change.facesAfter) {
    if (colour) d.color = color;
    else {
      d.smooth = smooth;
      d.factors = presetFactors(smooth ? Preset::Sphere : Preset::Block);
    }
  }
  c.commitPostChange(std::move(change), colour ? "Face colour" : "Smooth");
  return Json{{"ok", true}, {"faces", n},
              {"message", colour ? "Coloured " + nFaces(n) : (smooth ? "Smooth on for " : "Smooth off for ") + nFaces(n)}};
}

Json ppSubdivide(CommandContext& c, const Json& a) {
  c.requirePost("Apply subdivision");
  int level = integer(a, "level", 1);
  if (level < 1 || level > 3) fail("apply 1 to 3 levels at a time");
  // Level 1 makes a quad of each corner of each face; each further level four of each quad.
  c.requireMeshRoom(CommandContext::atLevel(c.post().corners.size(), level - 1), "Subdividing");
  c.commitPost(subdivide(c.post(), level), "Apply subdivision", true);
  return Json{{"ok", true}, {"faces", c.post().faceCount()}, {"message", "Subdivided the mesh: " + nFaces(c.post().faceCount())}};
}

Json ppSubdivideSelected(CommandContext& c, const Json& a) {
  c.requirePost("Subdivide selected");
  if (c.sel().faces.empty()) fail("select the faces to subdivide first (Face mode)");
  std::vector<uint8_t> mark(c.post().faceCount(), 0);
  size_t corners = 0;
  for (uint64_t f : c.sel().faces) {
    mark[f] = 1;
    corners += c.post().faceSize(uint32_t(f));
  }
  const size_t selected = c.sel().faces.size();
  c.requireMeshRoom(c.post().faceCount() - selected + corners, "Subdividing the selected faces");
  c.commitPost(subdivideSelectedFaces(c.post(), mark), "Subdivide selected faces", true);
  return Json{{"ok", true}, {"faces", c.post().faceCount()},
              {"message", "Subdivided " + nFaces(selected) + ": the mesh has " + nFaces(c.post().faceCount())}};
}

// ---- selection ----

Json setSelectMode(CommandContext& c, const Json& a) {
  auto mode = selectModeFromName(text(a, "mode"));
  if (!mode) fail("mode must be none, vertex, edge, face, body or all");
  bool post = c.editor().phase() == Phase::PostProcessing;
  if (post && *mode == SelectMode::Body) fail("Body selection needs cubes and is not available in post-processing");
  if (!post && *mode == SelectMode::Edge) fail("Edge selection is available in post-processing only");
  c.selectMode() = *mode;
  static const char* const modeLabels[] = {"None", "Vertex", "Edge", "Face", "Body", "All"};
  const std::string message = std::string("Select mode: ") + modeLabels[int(*mode)];
  if (*mode == SelectMode::All) {
    // "All" selects the whole model at once.
    if (post)
      for (uint32_t f = 0; f < c.post().faceCount(); ++f) c.sel().faces.insert(f);
    else
      for (const Cube& cube : c.grid().cubes()) c.sel().cubes.insert(CubeGrid::key(cube.cell));
  }
  c.selectionChanged();
  return Json{{"ok", true}, {"message", message}};
}

bool postEdgeExists(const PolyMesh& m, uint32_t a, uint32_t b) {
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    for (uint32_t i = 0; i < n; ++i)
      if ((v[i] == a && v[(i + 1) % n] == b) || (v[i] == b && v[(i + 1) % n] == a)) return true;
  }
  return false;
}

uint32_t parseIndex(const Json& j, size_t limit, const char* what) {
  if (!j.is_number_integer() || j.get<int64_t>() < 0 || size_t(j.get<int64_t>()) >= limit)
    fail(std::string(what) + " index out of range");
  return uint32_t(j.get<int64_t>());
}

Json select(CommandContext& c, const Json& a) {
  bool add = flag(a, "add", false), toggle = flag(a, "toggle", false);
  Selection picked;
  bool post = c.editor().phase() == Phase::PostProcessing;
  auto list = [&](const char* name) -> const Json& {
    static const Json empty = Json::array();
    if (!a.contains(name)) return empty;
    if (!a[name].is_array()) fail(std::string(name) + " must be a list");
    return a[name];
  };
  if (post) {
    const PolyMesh& m = c.post();
    for (const Json& j : list("faces")) picked.faces.insert(parseIndex(j, m.faceCount(), "face"));
    for (const Json& j : list("vertices")) picked.vertices.insert(parseIndex(j, m.vertexCount(), "vertex"));
    for (const Json& j : list("edges")) {
      if (!j.is_array() || j.size() != 2) fail("an edge is [a, b]");
      uint32_t v0 = parseIndex(j[0], m.vertexCount(), "vertex"), v1 = parseIndex(j[1], m.vertexCount(), "vertex");
      if (!postEdgeExists(m, v0, v1)) fail("there is no edge between vertices " + std::to_string(v0) + " and " + std::to_string(v1));
      picked.edges.insert(edgeKey(v0, v1));
    }
    if (a.contains("cubes")) fail("there are no cubes in post-processing");
  } else {
    for (const Json& j : list("faces")) {
      if (!j.is_array() || j.size() != 4) fail("a face is [x, y, z, dir]");
      glm::ivec3 cell = parseCell(j);
      int dir = parseDir(j[3]);
      if (!c.grid().occupied(cell)) fail("no cube at " + cellText(cell));
      if (c.grid().occupied(cell + dirNormal(dir))) fail("the " + std::string(dirName(dir)) + " face of " + cellText(cell) + " is inside the model");
      // A unit face inside an entity cube's rectangle selects the rectangle, known by its anchor.
      if (c.grid().find(cell)->entity) {
        const Shell& shell = c.editor().shell();
        const uint32_t slot = shell.faceSlot(cell, dir);
        if (slot != Shell::kNone) cell = shell.faceSource(slot).cell;
      }
      picked.faces.insert(faceSelKey(cell, dir));
    }
    for (const Json& j : list("cubes")) {
      glm::ivec3 cell = parseCell(j);
      if (!c.grid().occupied(cell)) fail("no cube at " + cellText(cell));
      picked.cubes.insert(CubeGrid::key(cell));
    }
    for (const Json& j : list("vertices")) {
      glm::ivec3 p = parseCell(j);
      bool corner = false;
      for (int o = 0; o < 8 && !corner; ++o) corner = c.grid().occupied(p - glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1));
      if (!corner) fail("no cube has a corner at " + cellText(p));
      picked.vertices.insert(CubeGrid::key(p));
    }
    if (a.contains("edges")) fail("edges can be selected in post-processing only");
  }
  Selection& s = c.sel();
  if (!add && !toggle) s.clear();
  auto merge = [&](std::set<uint64_t>& dst, const std::set<uint64_t>& src) {
    for (uint64_t k : src) {
      if (toggle && dst.count(k)) dst.erase(k);
      else dst.insert(k);
    }
  };
  merge(s.faces, picked.faces);
  merge(s.cubes, picked.cubes);
  merge(s.vertices, picked.vertices);
  merge(s.edges, picked.edges);
  c.selectionChanged();
  const size_t n = s.faces.size() + s.cubes.size() + s.vertices.size() + s.edges.size();
  return Json{{"ok", true}, {"selected", n}, {"message", std::to_string(n) + " selected"}};
}

Json selectAll(CommandContext& c, const Json&) {
  Selection& s = c.sel();
  s.clear();
  SelectMode mode = c.editor().selectMode();
  if (c.editor().phase() == Phase::PostProcessing) {
    const PolyMesh& m = c.post();
    if (mode == SelectMode::Vertex)
      for (uint32_t v = 0; v < m.vertexCount(); ++v) s.vertices.insert(v);
    else if (mode == SelectMode::Edge)
      for (size_t f = 0; f < m.faceCount(); ++f)
        for (uint32_t i = 0, n = m.faceSize(f); i < n; ++i) s.edges.insert(edgeKey(m.faceCorners(f)[i], m.faceCorners(f)[(i + 1) % n]));
    else
      for (uint32_t f = 0; f < m.faceCount(); ++f) s.faces.insert(f);
  } else if (mode == SelectMode::Face) {
    s.faces = c.allExposedFaces();
  } else {
    for (const Cube& cube : c.grid().cubes()) s.cubes.insert(CubeGrid::key(cube.cell));
  }
  c.selectionChanged();
  const size_t n = s.faces.size() + s.cubes.size() + s.vertices.size() + s.edges.size();
  return Json{{"ok", true}, {"selected", n}, {"message", "Selected all: " + std::to_string(n)}};
}

Json selectNone(CommandContext& c, const Json&) {
  c.sel().clear();
  c.selectionChanged();
  return Json{{"ok", true}, {"message", "Selection cleared"}};
}

Json newModel(CommandContext& c, const Json&) {
  c.editor().replaceWithCubes(CubeGrid(), "New model");
  return Json{{"ok", true}, {"message", "New model"}};
}

Json undo(CommandContext& c, const Json&) {
  const std::string label = c.editor().undoLabel();
  if (!c.editor().undo()) fail("nothing to undo");
  return Json{{"ok", true}, {"undone", label}, {"message", "Undo: " + label}};
}

Json redo(CommandContext& c, const Json&) {
  const std::string label = c.editor().redoLabel();
  if (!c.editor().redo()) fail("nothing to redo");
  return Json{{"ok", true}, {"redone", label}, {"message", "Redo: " + label}};
}

// Back to modelling: the cubes as they were when post-processing began, by going back through
// the history to before it in one step; the post-processing edits stay in the history, and Redo
// returns to them one by one. Nothing changes when there are no cubes to go back to.
Json backToModelling(CommandContext& c, const Json&) {
  Editor& ed = c.editor();
  if (ed.phase() != Phase::PostProcessing) fail("not in post-processing: the model is cubes already");
  const std::optional<size_t> steps = ed.stepsBackToModelling();
  if (!steps) fail("no cubes to go back to: the step that began post-processing is no longer in the history");
  for (size_t i = 0; i < *steps; ++i) ed.undo();
  const size_t edits = *steps - 1;
  return Json{{"ok", true}, {"steps", *steps},
              {"message", "Back to modelling: the cubes as post-processing began from them" +
                              (edits ? "; Redo returns to its " + std::to_string(edits) + (edits == 1 ? " edit" : " edits")
                                     : std::string("; Redo returns to post-processing"))}};
}

struct Entry {
  CommandInfo info;
  Handler handler;
};

// The commands whose cube edits symmetry mode repeats in its mirror planes (a command here commits
// through CommandContext::commit; a new edit command is mirrored by adding its name). Move and
// mirror are not: they relocate the selection as given, and mirror is an explicit symmetric copy.
const std::set<std::string> kMirroredCommands = {"addCube", "extrude", "delete", "setFaces", "paint", "fill"};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {{"addCube", "Add", "Add a cube at x y z, or a batch of nx x ny x nz cubes from there", "", true, "x, y, z (integers); nx=1, ny=1, nz=1 (a batch of nx*ny*nz cubes, 1..1000 each way); color, preset, factors, smooth as in setFaces (default: the next cube's)"}, addCube},
      {{"extrude", "Extrude", "Add one cube against each selected face", "E", true, "faces=selection: [[x, y, z, dir], ...], dir \"bottom\"|\"front\"|\"right\"|\"back\"|\"left\"|\"top\" or \"-y\"|\"+z\"|\"+x\"|\"-z\"|\"-x\"|\"+y\"; from the selection, the open faces of selected cubes too"}, extrude},
      {{"delete", "Delete", "Delete the selected cubes", "Delete", true, "cubes=selection: [[x, y, z], ...] (from the selection, the cubes of selected faces too)"}, deleteCubes},
      {{"move", "Move", "Move the selected cubes by the distance", "", true, "direction \"+x\"|\"-x\"|\"+y\"|\"-y\"|\"+z\"|\"-z\"; distance=1 (cubes); cubes=selection: [[x, y, z], ...]"}, moveCubes},
      {{"mirror", "Mirror", "Copy the selected cubes mirrored: about their own side (attached), the world plane or a coordinate", "", true, "axis=\"x\" (\"x\"|\"y\"|\"z\"); side=\"+\" (the far face of the cubes' bounding box on that axis, so the copy attaches) or \"-\" (the near face), or plane N instead of side (the plane axis = N; 0: the world plane); cubes=selection: [[x, y, z], ...]"}, mirrorCubes},
      {{"mergeCubes", "Merge", "Merge the selected cubes, which must fill a box, into one entity cube that rounds as one big cube", "", true, "cubes=selection: [[x, y, z], ...] (unit cubes filling their bounding box, at least two; every side takes the attributes of that side of the box's minimum cube)"}, mergeCubes},
      {{"splitCube", "Split", "Split the selected entity cubes back into unit cubes", "", true, "cubes=selection: [[x, y, z], ...] (any cell of each entity cube to split)"}, splitCube},
      {{"scaleCube", "Scale of Cube", "Grow or shrink the selected entity cube by whole cubes along an axis", "", true, "axis \"x\"|\"y\"|\"z\"; by (whole cubes, negative shrinks); side=\"+\" (at the far side of the box on that axis) or \"-\" (the near side); cubes=selection: [[x, y, z], ...] (a cell of one whole entity cube)"}, scaleCube},
      {{"setFaces", "Set faces", "Change colour, shape, smooth flag, tile or material of the selected faces or cubes", "", true, "any of color [r, g, b] or [r, g, b, a] (0..1), preset \"block\"|\"sphere\"|\"octahedron\", factors {\"face\", \"edge\", \"vertex\"} (0..1), smooth true|false, tile [column, row]|null (of the atlas), tileRotation 0..3 (quarter turns counter-clockwise), tileMirror true|false, material NAME|null; faces=selection: [[x, y, z, dir], ...], or dir (that face of each selected cube); from the selection, every face of selected cubes"}, setFaces},
      {{"paint", "Paint", "Paint brush: drag over faces to give them the current colour (a stroke is one undo step)", "", true, "faces [[x, y, z, dir], ...]; color=the current colour (setNewCube's) [r, g, b] or [r, g, b, a]; tile=the current tile [column, row]|null, tileRotation, tileMirror; material=the current material NAME|null; continue=false (true: join the stroke the last paint began, one undo step, if nothing else changed the model since)"}, paint},
      {{"fill", "Fill", "Fill: colour the face and every face joined to it across edges that has the same colour", "", true, "face [x, y, z, dir]; color, tile, material=the current ones (as paint)"}, fill},
      {{"pickColor", "Eyedropper", "Eyedropper: take a face's colour, tile and material as the current ones", "", false, "face [x, y, z, dir]"}, pickColor},
      {{"setNewCube", "Next cube", "Shape, colour and smooth flag of the next cube", "", false, "any of color, preset, factors, smooth, tile, tileRotation, tileMirror, material (as in setFaces)"}, setNewCube},
      {{"loadTexture", "Import texture", "Use a PNG image as the model's texture atlas, cut into square tiles", "", true, "png (the PNG's bytes, base64; the command-line tool also takes path, relative to the working directory); tileSize=16 (4..64 pixels, dividing the image; at most 4096 x 4096)"}, loadTexture},
      {{"newTexture", "New texture", "Make a blank texture atlas (white tiles to draw on)", "", true, "columns=16, rows=16; tileSize=16 (4..64 pixels)"}, newTexture},
      {{"paintPixels", "Paint pixels", "Paint pixels of one tile of the atlas (a stroke is one undo step)", "", true, "tile [column, row]; pixels [[x, y, [r, g, b, a]], ...] (x, y in the tile from its top left); continue=false (true: join the stroke the last paintPixels began)"}, paintPixels},
      {{"defineMaterial", "Material", "Add a material to the model's library, or change one", "", true, "name (letters, digits, _ - .); preset=\"plastic\" (\"plastic\"|\"metal\"|\"glass\"|\"emit\"; for a new one, or to start again from it); baseColor [r, g, b, a], metallic, roughness, transmission (0..1), emissive [r, g, b], emissiveStrength (0..1000)"}, defineMaterial},
      {{"deleteMaterial", "Delete material", "Remove a material; the faces that used it use none", "", true, "name"}, deleteMaterial},
      {{"setSymmetry", "Symmetry", "Mirror every add, extrude, delete and face change in the chosen x, y, z planes", "", false, "x, y, z: each a plane (a whole number: between cells; a half number: through cell centres; \"centre\": the middle of the selected cubes, or of the model) or null (that axis off); none given: symmetry off. While on, addCube, extrude, delete and setFaces also edit the mirrored cells in the same undo step; move and mirror are not mirrored"}, setSymmetry},
      {{"setSubdivLevel", "Subdivision level", "How many times the shown model is subdivided (0-4)", "", false, "level 0..4"}, setSubdivLevel},
      {{"enterPostProcessing", "Enter post-processing", "Turn the model into a free vertex/edge/face mesh (undo brings the cubes back)", "", true, "level=the shown level (0..4)"}, enterPostProcessing},
      {{"ppMove", "Position", "Move the selection: relative by the values, absolute to them, or its centre to them", "", true, "mode=\"relative\" (\"relative\"|\"absolute\"|\"centre\"); x, y, z (only the axes given)"}, ppMove},
      {{"ppScale", "Scale", "Scale the selection about its centre per axis", "", true, "x=1, y=1, z=1 (factors per axis)"}, ppScale},
      {{"ppColor", "Face colour", "Colour of the selected faces", "", true, "color [r, g, b] or [r, g, b, a] (0..1)"}, [](CommandContext& c, const Json& a) { return ppFaces(c, a, true); }},
      {{"ppSmooth", "Smooth", "Smooth or simple subdivision for the selected faces", "", true, "smooth=true"}, [](CommandContext& c, const Json& a) { return ppFaces(c, a, false); }},
      {{"ppSubdivide", "Apply subdivision", "Subdivide the whole mesh and apply it", "", true, "level=1 (1..3 levels applied at once)"}, ppSubdivide},
      {{"ppSubdivideSelected", "Subdivide selected", "Subdivide only the selected faces; the mesh stays closed", "", true, "none (the selected faces)"}, ppSubdivideSelected},
      {{"setSelectMode", "Select mode", "None, Vertex, Edge, Face, Body or All", "1-6", false, "mode \"none\"|\"vertex\"|\"edge\"|\"face\"|\"body\"|\"all\" (\"all\" selects the whole model)"}, setSelectMode},
      {{"select", "Select", "Click selects, Ctrl+click adds, drag a rectangle to select inside it", "", false, "faces, cubes, vertices, edges (lists); add=false, toggle=false. Modelling: faces [[x, y, z, \"top\"], ...], cubes [[x, y, z], ...], vertices [[x, y, z], ...] (cube corners); post-processing: faces [i, ...], vertices [i, ...], edges [[a, b], ...]"}, select},
      {{"selectAll", "Select all", "Select everything of the current mode", "Ctrl+A", false, "none (everything the select mode picks)"}, selectAll},
      {{"selectNone", "Select none", "Clear the selection", "Escape", false, "none"}, selectNone},
      {{"new", "New", "Start an empty model", "Ctrl+N", true, "none"}, newModel},
      {{"backToModelling", "Back to modelling", "Leave post-processing for the cubes it began from; its edits stay in the history for Redo", "", false, "none"}, backToModelling},
      {{"undo", "Undo", "Undo the last edit", "Ctrl+Z", false, "none"}, undo},
      {{"redo", "Redo", "Redo the edit undone last", "Ctrl+Shift+Z", false, "none"}, redo},
  };
  return entries;
}

}  // namespace

const std::vector<CommandInfo>& commands() {
  static const std::vector<CommandInfo> infos = [] {
    std::vector<CommandInfo> v;
    for (const Entry& e : registry()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const CommandInfo* findCommand(const std::string& name) {
  for (const CommandInfo& c : commands())
    if (name == c.name) return &c;
  return nullptr;
}

Json runCommand(Editor& editor, const Json& command) {
  try {
    if (!command.is_object()) fail("a command is a JSON object like {\"op\": \"addCube\", \"x\": 0, \"y\": 0, \"z\": 0}");
    auto op = command.find("op");
    if (op == command.end() || !op->is_string()) fail("the command has no \"op\"");
    for (const Entry& e : registry())
      if (*op == e.info.name) {
        CommandContext context{editor};
        context.mirrored = kMirroredCommands.count(e.info.name) > 0;
        Json result = e.handler(context, command);
        if (context.droppedUndoSteps > 0 && result.value("ok", false)) {
          result["droppedUndoSteps"] = context.droppedUndoSteps;
          result["message"] = result.value("message", std::string()) + " (the " + count(context.droppedUndoSteps, "oldest undo step", "oldest undo steps") +
                              " dropped to make room)";
        }
        if (context.mirroredChanges > 0) {
          result["mirrored"] = context.mirroredChanges;
          result["message"] = result.value("message", std::string()) + " and " + count(context.mirroredChanges, "mirrored cube", "mirrored cubes");
        }
        return result;
      }
    fail("unknown command '" + op->get<std::string>() + "'");
  } catch (const CommandError& err) {
    return Json{{"ok", false}, {"error", err.what()}};
  } catch (const Json::exception& err) {
    return Json{{"ok", false}, {"error", std::string("bad arguments: ") + err.what()}};
  } catch (const std::bad_alloc&) {
    return Json{{"ok", false}, {"error", "out of memory: the operation was not done"}};
  }
}

}  // namespace bl
