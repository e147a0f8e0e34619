// The open document: loading goes through io::readModel (a broken file never reaches the
// editor), exporting picks the cubes or the right mesh for the phase and level asked for.
#include "session/session.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <optional>

#include "core/mesh/mesh_ops.h"
#include "core/stopwatch.h"
#include "core/subdiv/live_surface.h"
#include "core/subdiv/refine.h"

namespace bl {

namespace {
constexpr const char* kNothingSelected = "export: nothing is selected (select cubes or faces, or export the whole model)";
constexpr const char* kNoFacesSelected = "export: no faces are selected (select faces, or export the whole model)";

std::string baseNameOf(const std::string& fileName) {
  size_t s = fileName.find_last_of("/\\");
  return s == std::string::npos ? fileName : fileName.substr(s + 1);
}
std::string stemOf(const std::string& fileName) {
  std::string name = baseNameOf(fileName);
  size_t d = name.find_last_of('.');
  return d == std::string::npos || d == 0 ? name : name.substr(0, d);
}
}  // namespace

namespace {
// The faces of the cubes' shell: each cube face with no cube against it.
size_t exposedFaces(const CubeGrid& grid) {
  size_t faces = 0;
  for (const Cube& c : grid.cubes())
    for (int d = 0; d < kDirCount; ++d) faces += !grid.occupied(c.cell + dirNormal(d));
  return faces;
}
std::string undoStepsDropped(size_t n) {
  return n == 0 ? std::string() : " (the " + std::to_string(n) + " oldest undo steps dropped to make room)";
}
}  // namespace

Json Session::load(io::Bytes bytes, const std::string& fileName) {
  const std::string name = baseNameOf(fileName);
  auto refuse = [&](const std::string& why) {
    report("Open " + name + ": " + why, true);
    return Json{{"ok", false}, {"error", why}};
  };
  // What would not fit is refused before it is read where the file tells its size (OBJ, STL),
  // else once read, before it replaces the model; the model open stays as it is either way.
  std::string refusal = Editor::roomRefusal(io::countFaces(bytes, fileName), editor.meshFaceLimit(), "Opening " + name);
  if (!refusal.empty()) return refuse(refusal);
  std::optional<Result<io::LoadedModel>> read;
  try {
    read = io::readModel(bytes, fileName);
  } catch (const std::bad_alloc&) {
    return refuse("out of memory while reading it; the model open is unchanged");
  }
  Result<io::LoadedModel>& r = *read;
  io::Bytes().swap(bytes);
  if (!r.ok()) return refuse(r.error());
  const std::string label = "Open " + name;
  Json out = {{"ok", true}};
  std::string note;
  if (r->cubes) {
    // Shown at the level set, or at the highest one whose surface fits.
    const size_t shellFaces = exposedFaces(*r->cubes);
    const int asked = editor.subdivLevel();
    int level = asked;
    while (level > 0 && (shellFaces << (2 * level)) > editor.surfaceFaceLimit()) --level;
    if (level != asked) {
      note = " at level " + std::to_string(level) + ": " +
             Editor::roomRefusal(shellFaces << (2 * asked), editor.surfaceFaceLimit(), "level " + std::to_string(asked));
      editor.run({{"op", "setSubdivLevel"}, {"level", level}});
    }
    note += undoStepsDropped(editor.makeRoom(double(shellFaces << (2 * level)) * Editor::kSurfaceBytesPerFace));
    out["kind"] = "cubes";
    out["cubes"] = r->cubes->size();
    ModelLook look;
    if (r->atlas) look.atlas = std::make_shared<TextureAtlas>(std::move(*r->atlas));
    look.materials = std::move(r->materials);
    editor.replaceWithCubes(std::move(*r->cubes), label, std::move(look));
  } else if (r->mesh) {
    const size_t faces = r->mesh->faceCount();
    refusal = Editor::roomRefusal(faces, editor.meshFaceLimit(), "Opening " + name);
    if (refusal.empty()) refusal = editor.memoryRefusal(double(faces) * Editor::kMeshBytesPerFace, "Opening " + name);
    if (!refusal.empty()) return refuse(refusal);
    note = undoStepsDropped(editor.makeRoom(double(faces) * Editor::kMeshBytesPerFace));
    out["kind"] = "mesh";
    out["vertices"] = r->mesh->vertexCount();
    out["faces"] = faces;
    editor.replaceWithMesh(std::move(*r->mesh), label);
  } else {
    return {{"ok", false}, {"error", fileName + ": the file holds no model"}};
  }
  documentName = stemOf(fileName);
  out["name"] = documentName;
  report("Opened " + name + note, false);
  if (!note.empty()) out["message"] = "Opened " + name + note;
  return out;
}

Json Session::run(const Json& command) {
  const Stopwatch timer;
  Json result = editor.run(command);
  const double ms = timer.elapsedMs();
  std::string op = "command";
  if (command.is_object() && command.contains("op") && command["op"].is_string()) op = command["op"].get<std::string>();
  if (result.value("ok", false)) {
    if (op == "new") documentName = "untitled";
    report(result.value("message", std::string()), false);
  } else {
    report(op + ": " + result.value("error", std::string("failed")), true);
  }
  report_.ms = ms;
  return result;
}

void Session::report(std::string text, bool isError) {
  report_.text = std::move(text);
  report_.isError = isError;
  ++report_.serial;
  report_.ms = 0;
}

void Session::newModel() { run({{"op", "new"}}); }

namespace {
// The writer's options of a request, or a message for a request no export can meet.
Result<io::ExportOptions> exportOptionsOf(const ExportRequest& request, const std::string& documentName) {
  using R = Result<io::ExportOptions>;
  const io::FileFormat* fmt = io::formatById(request.format);
  if (!fmt || !fmt->write) return R::fail("unknown export format '" + request.format + "'");
  if (request.subdiv < -1 || request.subdiv > kMaxSubdivLevel)
    return R::fail("subdiv must be -1 (as shown) or 0.." + std::to_string(kMaxSubdivLevel));
  io::ExportOptions opt;
  opt.scale = request.scale;
  opt.unit = request.unit;
  opt.up = request.up;
  opt.linearColours = request.linearColours;
  opt.baseName = request.baseName.empty() ? documentName : request.baseName;
  if (opt.baseName.empty()) opt.baseName = "model";
  return opt;
}
}  // namespace

CubeGrid Session::selectedCubes() const {
  // The selected cubes (and the cubes of selected faces) as a model of their own.
  CubeGrid selected;
  for (CellKey k : editor.selectedCubeCells())
    if (const Cube* c = editor.grid().find(CubeGrid::cellOf(k))) selected.put(*c);
  return selected;
}

Result<PolyMesh> Session::selectedPostFaces() const {
  // Post-processing: the selected faces as a mesh of their own (an open one, in general).
  const std::set<uint64_t>& sel = editor.selection().faces;
  if (sel.empty()) return Result<PolyMesh>::fail(kNoFacesSelected);
  return facesOnly(editor.postMesh(), std::vector<uint32_t>(sel.begin(), sel.end()));
}

Result<std::vector<io::OutputFile>> Session::exportFiles(const ExportRequest& request) {
  using R = Result<std::vector<io::OutputFile>>;
  Result<io::ExportOptions> opt = exportOptionsOf(request, documentName);
  if (!opt.ok()) return R::fail(opt.error());
  const std::string tooBig = roomForExport(request);
  if (!tooBig.empty()) return R::fail(tooBig);
  const io::FileFormat* fmt = io::formatById(request.format);
  const bool brl = std::string(fmt->id) == "brl";
  io::ExportInput in;
  in.atlas = editor.atlas();
  in.materials = &editor.materials();
  PolyMesh owned;
  CubeGrid selected;
  if (editor.phase() == Phase::Modelling) {
    const int level = request.subdiv < 0 ? editor.subdivLevel() : request.subdiv;
    if (request.selectionOnly) {
      // The selected cubes through the same path as a whole model: their own shell, subdivided.
      selected = selectedCubes();
      if (selected.empty()) return R::fail(kNothingSelected);
      owned = subdividedSurface(selected, level);
      in.mesh = &owned;
      if (brl && level == 0) in.cubes = &selected;
    } else if (brl && level == 0) {
      in.cubes = &editor.grid();
      in.mesh = &editor.baseMesh();
    } else if (level == editor.subdivLevel()) {
      in.mesh = &editor.displayMesh();
    } else {
      owned = subdividedSurface(editor.shell(), editor.grid(), level);
      in.mesh = &owned;
    }
  } else {
    const PolyMesh* source = &editor.postMesh();
    if (request.selectionOnly) {
      Result<PolyMesh> selected = selectedPostFaces();
      if (!selected.ok()) return R::fail(selected.error());
      owned = std::move(*selected);
      source = &owned;
    }
    if (request.subdiv > 0) owned = subdivide(*source, request.subdiv);  // reads *source before it is replaced
    in.mesh = request.subdiv > 0 ? &owned : source;
  }
  return fmt->write(in, *opt);
}

std::string Session::roomForExport(const ExportRequest& request) {
  if (request.format == "brl" && editor.phase() == Phase::Modelling && request.subdiv <= 0 &&
      (request.subdiv == 0 || editor.subdivLevel() == 0))
    return std::string();  // the cubes themselves
  size_t faces = exportFaces(request);
  // A shell still being built is counted by a bound (six faces a cube): before refusing by it,
  // the shell is finished and counted.
  if (faces > editor.exportFaceLimit() && editor.phase() == Phase::Modelling && editor.shellBuilding()) {
    editor.shell();
    faces = exportFaces(request);
  }
  std::string refusal = Editor::roomRefusal(faces, editor.exportFaceLimit(), "Exporting");
  if (refusal.empty()) refusal = editor.memoryRefusal(double(faces) * Editor::kExportBytesPerFace, "Exporting");
  // What the export builds, beside the model and its history: the history gives way first.
  if (refusal.empty()) editor.makeRoom(double(faces) * Editor::kExportBytesPerFace);
  return refusal;
}

size_t Session::exportFaces(const ExportRequest& request) const {
  if (!exportOptionsOf(request, documentName).ok()) return 0;
  const auto times4 = [](size_t faces, int level) { return faces << (2 * std::max(level, 0)); };
  if (editor.phase() == Phase::Modelling) {
    const int level = request.subdiv < 0 ? editor.subdivLevel() : request.subdiv;
    if (request.selectionOnly) {
      // As ExportJob::outputFaces() for the selected cubes: at most six faces each.
      size_t cubes = 0;
      for (CellKey k : editor.selectedCubeCells()) cubes += editor.grid().find(CubeGrid::cellOf(k)) != nullptr;
      return times4(6 * cubes, level);
    }
    // (A shell still being built is not finished for this: the bound will do.)
    return times4(editor.shellBuilding() ? 6 * editor.grid().size() : editor.shell().faceCount(), level);
  }
  const size_t faces = request.selectionOnly ? editor.selection().faces.size() : editor.postMesh().faceCount();
  return times4(faces, request.subdiv);
}

Result<ExportJob> Session::exportJob(const ExportRequest& request) {
  using R = Result<ExportJob>;
  Result<io::ExportOptions> opt = exportOptionsOf(request, documentName);
  if (!opt.ok()) return R::fail(opt.error());
  const std::string tooBig = roomForExport(request);
  if (!tooBig.empty()) return R::fail(tooBig);
  ExportJob job;
  job.format = request.format;
  job.options = *opt;
  if (editor.atlas()) job.atlas = *editor.atlas();
  job.materials = editor.materials();
  if (editor.phase() == Phase::Modelling) {
    job.level = request.subdiv < 0 ? editor.subdivLevel() : request.subdiv;
    job.cubes = request.selectionOnly ? selectedCubes() : editor.grid();
    if (request.selectionOnly && job.cubes->empty()) return R::fail(kNothingSelected);
    // (A shell still being built is not finished for this: the bound will do.)
    if (!request.selectionOnly && !editor.shellBuilding()) job.baseFaces = editor.shell().faceCount();
  } else {
    job.subdiv = std::max(request.subdiv, 0);
    if (request.selectionOnly) {
      Result<PolyMesh> selected = selectedPostFaces();
      if (!selected.ok()) return R::fail(selected.error());
      job.mesh = std::move(*selected);
    } else {
      job.mesh = editor.postMesh();
    }
  }
  return job;
}

Result<ExportRequest> exportRequestFromJson(const std::string& format, const Json& options) {
  using R = Result<ExportRequest>;
  ExportRequest req;
  req.format = format;
  const io::FileFormat* fmt = io::formatById(format);
  if (!fmt || !fmt->write) return R::fail("unknown export format '" + format + "' (brl, obj, stl, stl-ascii, glb, gltf, 3mf)");
  if (options.is_null()) return req;
  if (!options.is_object()) return R::fail("export options must be an object");
  for (auto it = options.begin(); it != options.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    if (k == "format") {
      continue;
    } else if (k == "scale") {
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() <= 0)
        return R::fail("scale must be a number > 0");
      req.scale = v.get<double>();
    } else if (k == "subdiv") {
      if (!v.is_number_integer() || v.get<long long>() < -1 || v.get<long long>() > kMaxSubdivLevel)
        return R::fail("subdiv must be an integer from -1 to " + std::to_string(kMaxSubdivLevel));
      req.subdiv = int(v.get<long long>());
    } else if (k == "unit") {
      if (!v.is_string() || !io::lengthUnitFromName(v.get<std::string>())) return R::fail("unit must be \"mm\", \"cm\" or \"m\"");
      req.unit = io::lengthUnitFromName(v.get<std::string>());
    } else if (k == "up") {
      if (!v.is_string() || !io::upAxisFromName(v.get<std::string>())) return R::fail("up must be \"y\" or \"z\"");
      req.up = io::upAxisFromName(v.get<std::string>());
    } else if (k == "linearColours" || k == "mtlLinear" || k == "selection") {
      if (!v.is_boolean()) return R::fail(k + " must be true or false");
      (k == "selection" ? req.selectionOnly : req.linearColours) = v.get<bool>();
    } else if (k == "baseName" || k == "name") {
      if (!v.is_string()) return R::fail(k + " must be a string");
      req.baseName = v.get<std::string>();
      if (req.baseName.find_first_of("/\\") != std::string::npos) return R::fail(k + " must be a plain file name");
    } else {
      return R::fail("unknown export option '" + k + "' (scale, unit, up, linearColours, selection, subdiv, baseName)");
    }
  }
  return req;
}

void Session::beginAutosave() {
  autosaveMeshPending_ = false;
  autosavePiece_.clear();
  if (editor.phase() == Phase::Modelling) {
    autosaveCubes_.begin(editor.grid(), editor.atlas(), &editor.materials());
    return;
  }
  io::ExportInput in;
  in.mesh = &editor.postMesh();
  auto files = io::writeBrl(in, io::ExportOptions());
  autosaveMesh_ = files.ok() ? std::move(files->front().bytes) : io::Bytes();
  autosaveMeshSent_ = 0;
  autosaveMeshPending_ = true;
}

const io::Bytes& Session::stepAutosave(double budgetMs, size_t maxBytes, bool& done) {
  if (autosaveMeshPending_) {
    const size_t n = std::min(std::max<size_t>(maxBytes, 1), autosaveMesh_.size() - autosaveMeshSent_);
    autosavePiece_.assign(autosaveMesh_.begin() + std::ptrdiff_t(autosaveMeshSent_),
                          autosaveMesh_.begin() + std::ptrdiff_t(autosaveMeshSent_ + n));
    autosaveMeshSent_ += n;
    done = autosaveMeshSent_ == autosaveMesh_.size();
    if (done) {
      autosaveMeshPending_ = false;
      io::Bytes().swap(autosaveMesh_);
    }
    return autosavePiece_;
  }
  done = autosaveCubes_.step(budgetMs, maxBytes);
  autosaveCubes_.takeWritten(autosavePiece_);
  return autosavePiece_;
}

}  // namespace bl
