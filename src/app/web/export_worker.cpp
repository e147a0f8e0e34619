// The export worker's own wasm (bricklayer-export.js/.wasm, run by web/bricklayer-export-worker.js):
// the core and the writers without the editor, SDL or GL. It writes one export job (session/
// export_job.h) that the page packed, and tells its progress between steps, so that a big or
// high-level export never holds the page's main thread.
#include <emscripten.h>

#include <string>
#include <vector>

#include "session/export_job.h"

namespace {
std::vector<bl::io::OutputFile> g_files;
std::string g_error;
}  // namespace

// clang-format off
EM_JS(void, bl_worker_progress, (const char* stage, double fraction), {
  if (Module["onJobProgress"]) Module["onJobProgress"](UTF8ToString(stage), fraction);
});
// clang-format on

extern "C" {
// Writes the job's files (1) or keeps a message (0).
EMSCRIPTEN_KEEPALIVE int bl_job_run(const uint8_t* data, size_t size) {
  g_files.clear();
  g_error.clear();
  bl::Result<bl::ExportJob> job = bl::unpackExportJob(bl::io::Bytes(data, data + size));
  if (!job.ok()) {
    g_error = job.error();
    return 0;
  }
  auto files = bl::runExportJob(*job, [](const std::string& stage, double f) { bl_worker_progress(stage.c_str(), f); });
  if (!files.ok()) {
    g_error = files.error();
    return 0;
  }
  g_files = std::move(*files);
  return 1;
}
EMSCRIPTEN_KEEPALIVE const char* bl_job_error() { return g_error.c_str(); }
EMSCRIPTEN_KEEPALIVE int bl_job_file_count() { return int(g_files.size()); }
EMSCRIPTEN_KEEPALIVE const char* bl_job_file_name(int i) { return g_files.at(size_t(i)).name.c_str(); }
EMSCRIPTEN_KEEPALIVE const uint8_t* bl_job_file_data(int i) { return g_files.at(size_t(i)).bytes.data(); }
EMSCRIPTEN_KEEPALIVE size_t bl_job_file_size(int i) { return g_files.at(size_t(i)).bytes.size(); }
// The files' memory back before the next job.
EMSCRIPTEN_KEEPALIVE void bl_job_clear() { std::vector<bl::io::OutputFile>().swap(g_files); }
}
