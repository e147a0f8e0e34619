// An export written away from the editor (the browser's export worker, web/bricklayer-export-
// worker.js): what the export needs, copied out of the editor when it starts, so that the editor
// goes on while a big or high-level export is written, and so that it can be cancelled by
// dropping the job. Session::exportJob() makes one, packExportJob() turns it into bytes for the
// worker (plain arrays: both sides are builds of this code), runExportJob() writes its files.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/grid/cube_grid.h"
#include "core/mesh/poly_mesh.h"
#include "core/result.h"
#include "io/format.h"

namespace bl {

struct ExportJob {
  std::string format;  // a FileFormat id
  io::ExportOptions options;
  // The modelling phase: these cubes (the model, or the selected ones) subdivided to `level`.
  std::optional<CubeGrid> cubes;
  int level = 0;
  // Post-processing: this mesh (the model, or the selected faces) subdivided `subdiv` times.
  std::optional<PolyMesh> mesh;
  int subdiv = 0;
  // The model's look (BRL keeps it; a copy: the job runs while the editor edits on).
  std::optional<TextureAtlas> atlas;
  MaterialLibrary materials;
  // The faces of the level-0 surface when known (the editor's shell, for the whole model);
  // 0: at most six per cube.
  size_t baseFaces = 0;
  // How many faces the file will hold, or a bound (for the choice between writing at once and a job).
  size_t outputFaces() const;
};

// Where a job is, for a progress bar: what it does now, and how far that stage is (0..1).
using ExportProgress = std::function<void(const std::string& stage, double fraction)>;

// The files of a job, as Session::exportFiles gives them for the same request (the same
// geometry and attributes; faces in the order of a fresh build). Progress is told between
// steps of about 50 ms.
Result<std::vector<io::OutputFile>> runExportJob(const ExportJob& job, const ExportProgress& progress = {});

io::Bytes packExportJob(const ExportJob& job);
// A message for anything but what packExportJob wrote (a truncated or foreign buffer).
Result<ExportJob> unpackExportJob(const io::Bytes& bytes);

}  // namespace bl
