// The open document: the Editor plus the file formats. Menus, the JS API and the CLI
// load and export through here, so a broken file is rejected before the editor sees it.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/edit/editor.h"
#include "io/format.h"
#include "session/export_job.h"

namespace bl {

struct ExportRequest {
  std::string format;     // a FileFormat id: brl, obj, stl, stl-ascii, glb, gltf
  double scale = 1.0;     // one cube = scale x unit (io::ExportOptions)
  std::optional<io::LengthUnit> unit;  // unset: the file's own unit
  std::optional<io::UpAxis> up;        // unset: the format's default
  bool linearColours = false;          // OBJ and FBX: linear material colours (Blender)
  // Only the selection: in modelling the selected cubes (and the cubes of selected faces) as
  // their own closed shell; in post-processing the selected faces (an open mesh, in general).
  bool selectionOnly = false;
  int subdiv = -1;        // -1: the level shown in the editor; in post-processing the mesh as it is
  std::string baseName;   // default: the document's name
};

class Session {
 public:
  Editor editor;
  std::string documentName = "spaceship";  // without extension

  // Reads a file into the editor as one undoable step, or returns {"ok":false,"error":...}
  // and leaves the open model untouched. The bytes are freed once read, before the shell is
  // built: its arrays then reuse their memory, where a 28 MB model's text had held fresh pages.
  Json load(io::Bytes bytes, const std::string& fileName);
  // Runs an editor command; document-level effects (the name after "new") are kept here.
  // Menus and the JS API run commands through this, not through the Editor directly.
  Json run(const Json& command);
  // Starts a new empty model (undoable).
  void newModel();
  // What the last command or load did, for the status bar: every caller (menus, keys, the JS
  // API, the embed protocol) goes through run()/load(), so the editor's status bar follows edits
  // made from outside too. `serial` bumps with each report.
  struct Report {
    std::string text;
    bool isError = false;
    uint64_t serial = 0;
    double ms = 0;  // how long the command or load took (the frame-time overlay)
  };
  const Report& lastReport() const { return report_; }
  void report(std::string text, bool isError);

  // The files an export writes (OBJ gives .obj and .mtl).
  Result<std::vector<io::OutputFile>> exportFiles(const ExportRequest& request);
  // The same export as a job to be written elsewhere (export_job.h): copies of what it needs,
  // so that the editor can go on meanwhile. Refuses what exportFiles refuses.
  Result<ExportJob> exportJob(const ExportRequest& request);
  // What exportJob(request)->outputFaces() would say (the file's faces, or a bound), without
  // copying anything: the choice between writing at once and a job is made on it. 0 for a
  // request exportFiles refuses (its message then comes from there).
  size_t exportFaces(const ExportRequest& request) const;
  // Why the export would not fit in memory ("Exporting would give 9 million faces; the limit
  // here is 4 million faces"); or, when it fits, "" once room is made for it (the history's
  // oldest undo steps give way first). exportFiles and exportJob call it before they start.
  std::string roomForExport(const ExportRequest& request);

  // The browser's autosave: a BRL file of the model as it is now, written a slice at a time
  // (io::BrlCubeWriter) so that a big model never holds a frame for long. A post-processing
  // mesh is written whole by beginAutosave() and handed out in pieces. Each step gives the
  // bytes written in it, at most about `maxBytes` (the pieces of the file in order; the caller
  // copies each out before the next step); `done` is set by the last.
  void beginAutosave();
  const io::Bytes& stepAutosave(double budgetMs, size_t maxBytes, bool& done);

 private:
  CubeGrid selectedCubes() const;
  Result<PolyMesh> selectedPostFaces() const;  // fails when no face is selected
  Report report_;
  io::BrlCubeWriter autosaveCubes_;
  io::Bytes autosavePiece_;  // the last step's piece; its memory serves every slice
  io::Bytes autosaveMesh_;
  size_t autosaveMeshSent_ = 0;
  bool autosaveMeshPending_ = false;
};

// Parses {"scale": 10, "unit": "mm", "up": "z", "linearColours": true (or its older name "mtlLinear"), "selection": true,
// "subdiv": 2, "baseName": "ship"} (the JS API's export options; all optional).
Result<ExportRequest> exportRequestFromJson(const std::string& format, const Json& options);

}  // namespace bl
