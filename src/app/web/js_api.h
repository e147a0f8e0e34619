// The JavaScript API of the web editor (web/bricklayer-api.js wraps it as window.bricklayer).
// C functions exported to JS over the one bl::Session the app registers at start.
//
// The app calls once, after creating its Session and before the main loop:
//     bl::app::installJsApi(&session, [](const std::string& msg) { /* status bar */ });
// This file compiles natively too (the bl_* functions are then plain C functions nobody calls),
// so the app may call installJsApi on both platforms.
//
// Contract with the app (src/app, src/ui):
//   - std::string bl::app::appDebugJson();   defined by the app: a JSON object (camera matrices,
//     viewport, ...; please include "status": the status-bar text). Declared weak here: when
//     the app does not define it, bl_debug() returns {}.
//   - src/ui/widget_rects.h: lastFrameWidgetRects() (fields id, x, y, w, h, layer, ...) —
//     bl_widget_rects() returns them unchanged; fieldAtPoint(x, y) for bl_field_at. They are ImGui coordinates: with
//     SDL_WINDOW_ALLOW_HIGHDPI on Emscripten, ImGui's DisplaySize is the canvas' CSS size, so
//     these are CSS pixels relative to the canvas' top-left corner (what page.mouse uses).
//   - a file dropped on the page (or picked with no openFilePicker pending) goes to the handler
//     set by setOpenFileHandler(); without one it is loaded into the session and the result is
//     shown with showMessage.
//
// Memory: every returned char* is a malloc'd NUL-terminated UTF-8 JSON string that the caller
// frees with bl_free (or Module._free). bl_export keeps the exported files in a buffer owned
// here until the next bl_export; bl_export_data(i) / bl_export_size(i) point into it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace bl {
class Session;
}

namespace bl::app {

using ShowMessageFn = std::function<void(const std::string&)>;
using OpenFileFn = std::function<void(std::string name, std::vector<uint8_t> bytes)>;

void installJsApi(bl::Session* session, ShowMessageFn showMessage);

// The browser's main loop sleeps while the editor idles: no tick per animation frame at all
// (ticking at 60 Hz, an idle page's Chromium took 0.81 s of CPU in 5 s here; asleep 0.47). The app puts it to
// sleep (sleepMainLoop, from its idle frame); the page's input listeners (bl_wake), every bl_*
// call that may change what is shown and the export worker's reports wake it. Natively: no-ops.
// wakeInMs >= 0: also wake after that long (a tooltip due then).
void sleepMainLoop(double wakeInMs = -1);
void wakeMainLoop();
bool mainLoopAsleep();  // tests wait for it (_debug().asleep) instead of for a time

// What happens to a file dropped onto the page (also used when no picker is pending).
void setOpenFileHandler(OpenFileFn onFile);
// Routes a file that arrived from the browser (drop or picker) — used by browser_files.cpp.
void deliverBrowserFile(std::string name, std::vector<uint8_t> bytes, bool fromPicker);
// The bytes the page wrote into bl_file_buffer's buffer (which is then empty).
std::vector<uint8_t> takeFileBuffer();

// The last message passed to showMessage through this API (for tests: bl_status()).
const std::string& lastJsApiMessage();

// Defined by the app (src/app); weak so that a missing definition links (bl_debug gives {}).
std::string appDebugJson() __attribute__((weak));
std::string appCheckViewJson() __attribute__((weak));

}  // namespace bl::app

extern "C" {
// {"op": ...} JSON in -> result JSON out ({"ok":true,...} / {"ok":false,"error":...}).
char* bl_run(const char* commandJson);
// Opens the file in bl_file_buffer's buffer (its name tells the format) as one undoable step;
// on error nothing changes.
char* bl_load(const char* fileName);
// Exports {"format": "glb"|"gltf"|"obj"|"stl"|"stl-ascii"|"brl"} with options JSON
// ({"scale":1,"subdiv":-1,"baseName":"model"}). Result: {"ok":true,"files":[{"name","size"}]}.
char* bl_export(const char* format, const char* optionsJson);
// The same request as an export job (session/export_job.h) for the export worker: {"ok":true,
// "size"} and its bytes at bl_export_data(0), or {"ok":false,"error"}.
char* bl_export_job(const char* format, const char* optionsJson);
const uint8_t* bl_export_data(int fileIndex);
size_t bl_export_size(int fileIndex);
// The autosave, a slice per call: bl_autosave_begin() answers as bl_state() and starts a BRL
// file of the model as it is; bl_autosave_step(ms, maxBytes) writes for about that long, or about
// that many bytes, and is 1 when the
// file is complete; after each step bl_autosave_data() / bl_autosave_size() hold the bytes it
// wrote (the file's next piece).
char* bl_autosave_begin();
int bl_autosave_step(double budgetMs, double maxBytes);
const uint8_t* bl_autosave_data();
size_t bl_autosave_size();
// The fields of `bricklayer-cli info`.
char* bl_stats();
char* bl_undo();
char* bl_redo();
// [{"id","x","y","w","h"[,"field","fieldW","value"]}] of the last frame (CSS pixels, canvas top-left origin).
char* bl_widget_rects();
// The page's text field over the field `id` typed `text` (done: Enter, or the field was left).
void bl_field_edit(const char* id, const char* text, int done);
// View > Control size: 0 automatic, 1 mouse, 2 finger.
void bl_set_control_size(int kind);
// The app's debug JSON plus {"jsApi":{"status": last message}}.
char* bl_debug();
// {"ok", "revision" (bumps on every model change), "canUndo", "canRedo", "undoLabel", "redoLabel",
//  "document" (name without extension)}.
char* bl_state();
// {"status": last message shown through the JS API}.
char* bl_status();
// Shows a message in the app's status bar (showMessage of installJsApi).
void bl_show_message(const char* text);
void bl_free(void* p);
// A file from the page, in two calls: bl_file_buffer(size) makes room for its bytes (null when
// there is none) and the page writes them there; then bl_load opens them, or bl_file_picked
// delivers them from the picker (fromPicker=1) or a drop (0) (browser_files.cpp).
uint8_t* bl_file_buffer(size_t size);
void bl_file_picked(const char* fileName, int fromPicker);
}
