// The JS API over the one Session (see js_api.h). Everything here returns errors as JSON
// results; nothing throws across the JS boundary.
#include "app/web/js_api.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

#include <nlohmann/json.hpp>

#include "session/session.h"

#if __has_include("ui/widget_rects.h")
#include "ui/widget_rects.h"
#define BL_HAVE_WIDGET_RECTS 1
#endif

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#include <emscripten/eventloop.h>
#else
#define EMSCRIPTEN_KEEPALIVE
#endif

namespace bl::app {
namespace {

using Json = nlohmann::json;

bl::Session* g_session = nullptr;
bool g_loopAsleep = false;
ShowMessageFn g_showMessage;
OpenFileFn g_openFile;
std::string g_lastMessage;
std::vector<io::OutputFile> g_exported;
const io::Bytes* g_autosaved = nullptr;  // the session's last autosave piece
io::Bytes g_fileBuffer;                   // bl_file_buffer's

char* dupString(const std::string& s) {
  char* out = static_cast<char*>(std::malloc(s.size() + 1));
  if (!out) return nullptr;
  std::memcpy(out, s.data(), s.size());
  out[s.size()] = '\0';
  return out;
}

char* reply(const Json& j) { return dupString(j.dump(-1, ' ', false, Json::error_handler_t::replace)); }
char* fail(const std::string& msg) { return reply(Json{{"ok", false}, {"error", msg}}); }

void show(const std::string& msg) {
  g_lastMessage = msg;
  if (g_showMessage) g_showMessage(msg);
}

}  // namespace

void installJsApi(bl::Session* session, ShowMessageFn showMessage) {
  g_session = session;
  g_showMessage = std::move(showMessage);
}

void sleepMainLoop(double wakeInMs) {
#ifdef __EMSCRIPTEN__
  if (g_loopAsleep) return;
  g_loopAsleep = true;
  emscripten_pause_main_loop();  // the tick running now is the last until a wake
  if (wakeInMs >= 0) emscripten_set_timeout([](void*) { wakeMainLoop(); }, wakeInMs + 1, nullptr);
#else
  (void)wakeInMs;
#endif
}

void wakeMainLoop() {
#ifdef __EMSCRIPTEN__
  if (!g_loopAsleep) return;
  g_loopAsleep = false;
  emscripten_resume_main_loop();  // the next tick at the next animation frame
#endif
}

bool mainLoopAsleep() { return g_loopAsleep; }

void setOpenFileHandler(OpenFileFn onFile) { g_openFile = std::move(onFile); }

std::vector<uint8_t> takeFileBuffer() { return std::exchange(g_fileBuffer, std::vector<uint8_t>()); }

const std::string& lastJsApiMessage() { return g_lastMessage; }

void deliverBrowserFile(std::string name, std::vector<uint8_t> bytes, bool /*fromPicker*/) {
  if (g_openFile) {
    g_openFile(std::move(name), std::move(bytes));
    return;
  }
  if (!g_session) return;
  Json r = g_session->load(std::move(bytes), name);
  if (r.value("ok", false))
    show("Opened " + name);
  else
    show("Could not open " + name + ": " + r.value("error", std::string("unknown error")));
}

}  // namespace bl::app

using namespace bl::app;
using Json = nlohmann::json;

extern "C" {

EMSCRIPTEN_KEEPALIVE char* bl_run(const char* commandJson) {
  wakeMainLoop();
  if (!g_session) return fail("the editor is not ready");
  if (!commandJson) return fail("no command");
  Json cmd = Json::parse(commandJson, nullptr, /*allow_exceptions=*/false);
  if (cmd.is_discarded()) return fail("the command is not valid JSON");
  if (!cmd.is_object()) return fail("a command is a JSON object like {\"op\": \"addCube\", \"x\": 0, \"y\": 0, \"z\": 0}");
  try {
    return reply(g_session->run(cmd));
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what());
  }
}

// The page writes a file's bytes straight into this buffer (then bl_load or bl_file_picked takes
// them), so a big file is held once: copying a 28 MB model a second time, into fresh memory,
// had cost about 90 ms of its open. Null when there is no room.
EMSCRIPTEN_KEEPALIVE uint8_t* bl_file_buffer(size_t size) {
  try {
    g_fileBuffer.assign(size, 0);
  } catch (const std::bad_alloc&) {
    g_fileBuffer = bl::io::Bytes();
    return nullptr;
  }
  return g_fileBuffer.data();
}

EMSCRIPTEN_KEEPALIVE char* bl_load(const char* fileName) {
  wakeMainLoop();
  bl::io::Bytes data = takeFileBuffer();
  if (!g_session) return fail("the editor is not ready");
  std::string name = fileName ? fileName : "";
  if (name.empty()) return fail("a file name is needed to know the format (e.g. model.brl)");
  try {
    return reply(g_session->load(std::move(data), name));
  } catch (const std::exception& e) {
    return fail(std::string("could not open ") + name + ": " + e.what());
  }
}

// The request of bl_export's arguments, or a message.
static bl::Result<bl::ExportRequest> requestOf(const char* format, const char* optionsJson) {
  Json options = Json::object();
  if (optionsJson && *optionsJson) {
    options = Json::parse(optionsJson, nullptr, false);
    if (options.is_discarded() || !options.is_object()) return bl::Result<bl::ExportRequest>::fail("export options must be a JSON object");
  }
  return bl::exportRequestFromJson(format ? format : "", options);
}

EMSCRIPTEN_KEEPALIVE char* bl_export(const char* format, const char* optionsJson) {
  wakeMainLoop();
  g_exported.clear();
  if (!g_session) return fail("the editor is not ready");
  try {
    auto req = requestOf(format, optionsJson);
    if (!req.ok()) return fail(req.error());
    auto files = g_session->exportFiles(req.value());
    if (!files.ok()) return fail(files.error());
    g_exported = std::move(files.value());
  } catch (const std::exception& e) {
    return fail(std::string("export failed: ") + e.what());
  }
  Json list = Json::array();
  for (const auto& f : g_exported) list.push_back(Json{{"name", f.name}, {"size", f.bytes.size()}});
  return reply(Json{{"ok", true}, {"files", list}});
}

// The same request as an export job's bytes (bl_export_data(0)), for the export worker.
EMSCRIPTEN_KEEPALIVE char* bl_export_job(const char* format, const char* optionsJson) {
  wakeMainLoop();
  g_exported.clear();
  if (!g_session) return fail("the editor is not ready");
  try {
    auto req = requestOf(format, optionsJson);
    if (!req.ok()) return fail(req.error());
    auto job = g_session->exportJob(req.value());
    if (!job.ok()) return fail(job.error());
    g_exported.push_back({"job", bl::packExportJob(job.value())});
  } catch (const std::exception& e) {
    return fail(std::string("export failed: ") + e.what());
  }
  return reply(Json{{"ok", true}, {"size", g_exported[0].bytes.size()}});
}

// The page has copied the files out: their memory goes back at once (a big export's bytes were
// kept until the next export, hundreds of MB the next command could not have).
EMSCRIPTEN_KEEPALIVE void bl_export_release() { std::vector<bl::io::OutputFile>().swap(g_exported); }

EMSCRIPTEN_KEEPALIVE const uint8_t* bl_export_data(int i) {
  if (i < 0 || size_t(i) >= g_exported.size()) return nullptr;
  return g_exported[size_t(i)].bytes.data();
}

EMSCRIPTEN_KEEPALIVE size_t bl_export_size(int i) {
  if (i < 0 || size_t(i) >= g_exported.size()) return 0;
  return g_exported[size_t(i)].bytes.size();
}

// The autosave changes nothing that is shown: it leaves a sleeping loop asleep.
EMSCRIPTEN_KEEPALIVE char* bl_autosave_begin() {
  g_autosaved = nullptr;
  if (!g_session) return fail("the editor is not ready");
  g_session->beginAutosave();
  return bl_state();
}

// One slice of at most about `maxBytes`: the page copies each piece out, and a big piece costs
// its copy on the main thread.
EMSCRIPTEN_KEEPALIVE int bl_autosave_step(double budgetMs, double maxBytes) {
  bool done = true;
  g_autosaved = g_session ? &g_session->stepAutosave(budgetMs, size_t(std::max(maxBytes, 1.0)), done) : nullptr;
  return done ? 1 : 0;
}

EMSCRIPTEN_KEEPALIVE const uint8_t* bl_autosave_data() { return g_autosaved ? g_autosaved->data() : nullptr; }
EMSCRIPTEN_KEEPALIVE size_t bl_autosave_size() { return g_autosaved ? g_autosaved->size() : 0; }

EMSCRIPTEN_KEEPALIVE char* bl_stats() {
  if (!g_session) return fail("the editor is not ready");
  try {
    Json s = g_session->editor.stats();
    if (s.is_object() && !s.contains("ok")) s["ok"] = true;
    return reply(s);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what());
  }
}

EMSCRIPTEN_KEEPALIVE char* bl_undo() {
  wakeMainLoop();
  if (!g_session) return fail("the editor is not ready");
  return reply(g_session->run({{"op", "undo"}}));
}

EMSCRIPTEN_KEEPALIVE char* bl_redo() {
  wakeMainLoop();
  if (!g_session) return fail("the editor is not ready");
  return reply(g_session->run({{"op", "redo"}}));
}

EMSCRIPTEN_KEEPALIVE char* bl_widget_rects() {
#ifdef BL_HAVE_WIDGET_RECTS
  return dupString(bl::ui::widgetRectsJson(bl::ui::lastFrameWidgetRects()));
#else
  return reply(Json::array());
#endif
}

// The text field a tap at (x, y) reaches (JSON array of zero or one rectangle): none under a
// menu, list or dialog.
EMSCRIPTEN_KEEPALIVE char* bl_field_at(float x, float y) {
#ifdef BL_HAVE_WIDGET_RECTS
  std::vector<bl::ui::WidgetRect> hit;
  if (const bl::ui::WidgetRect* r = bl::ui::fieldAtPoint(x, y)) hit.push_back(*r);
  return dupString(bl::ui::widgetRectsJson(hit));
#else
  (void)x, (void)y;
  return reply(Json::array());
#endif
}

EMSCRIPTEN_KEEPALIVE void bl_field_edit(const char* id, const char* text, int end) {
  wakeMainLoop();
#ifdef BL_HAVE_WIDGET_RECTS
  if (id && text && end >= 0 && end <= 2) bl::ui::editFieldFromPage(id, text, bl::ui::FieldEnd(end));
#else
  (void)id, (void)text, (void)end;
#endif
}

EMSCRIPTEN_KEEPALIVE void bl_set_control_size(int kind) {
  wakeMainLoop();
#ifdef BL_HAVE_WIDGET_RECTS
  bl::ui::setControlSize(kind);
#else
  (void)kind;
#endif
}

EMSCRIPTEN_KEEPALIVE void bl_set_settle_ms(double ms) {
#ifdef BL_HAVE_WIDGET_RECTS
  bl::ui::setSettleMsForTests(ms);
#else
  (void)ms;
#endif
}

EMSCRIPTEN_KEEPALIVE void bl_set_build_step_cap(double ms) {
  wakeMainLoop();
#ifdef BL_HAVE_WIDGET_RECTS
  bl::ui::setSurfaceBuildStepCapForTests(ms);
#else
  (void)ms;
#endif
}

EMSCRIPTEN_KEEPALIVE char* bl_debug() {
  Json d = Json::object();
  if (&bl::app::appDebugJson) {
    Json app = Json::parse(bl::app::appDebugJson(), nullptr, false);
    if (!app.is_discarded()) d = app;
    if (!d.is_object()) d = Json{{"app", d}};
  }
  d["jsApi"] = Json{{"status", g_lastMessage}, {"ready", g_session != nullptr}};
  return reply(d);
}

// Tests: EditorUi::checkView() (the GPU's copy of the post-processing mesh against a whole upload).
EMSCRIPTEN_KEEPALIVE char* bl_check_view() {
  if (!&bl::app::appCheckViewJson) return fail("no app");
  Json j = Json::parse(bl::app::appCheckViewJson(), nullptr, false);
  return reply(j.is_discarded() ? Json{{"ok", false}} : j);
}

EMSCRIPTEN_KEEPALIVE char* bl_state() {
  if (!g_session) return fail("the editor is not ready");
  const bl::Editor& ed = g_session->editor;
  return reply(Json{{"ok", true},
                    // The model's and its look's (a texture or material change is an unsaved change too).
                    {"revision", ed.revision() + ed.lookRevision()},
                    {"selectionRevision", ed.selectionRevision()},
                    {"phase", ed.phase() == bl::Phase::Modelling ? "modelling" : "post-processing"},
                    {"canUndo", ed.canUndo()},
                    {"canRedo", ed.canRedo()},
                    {"undoLabel", ed.undoLabel()},
                    {"redoLabel", ed.redoLabel()},
                    {"symmetry", bl::symmetryJson(ed.symmetry())},
                    {"document", g_session->documentName}});
}

EMSCRIPTEN_KEEPALIVE char* bl_status() { return reply(Json{{"status", g_lastMessage}}); }

EMSCRIPTEN_KEEPALIVE void bl_show_message(const char* text) {
  wakeMainLoop();
  show(text ? text : "");
}

// The page's input listeners (web/bricklayer-api.js): SDL queues the event, the loop must run.
EMSCRIPTEN_KEEPALIVE void bl_wake() { wakeMainLoop(); }

EMSCRIPTEN_KEEPALIVE void bl_free(void* p) { std::free(p); }

}  // extern "C"
