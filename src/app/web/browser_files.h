// Files to and from the browser: downloads, the file picker, dropped files.
//
// Build (src/app/CMakeLists.txt adds these by platform):
//   Emscripten: src/app/web/js_api.cpp src/app/web/browser_files.cpp
//   native:     src/app/web/js_api.cpp src/app/web/browser_files_native.cpp
//
// Web: saveFile makes a Blob and clicks an <a download> (works without a user gesture; caught
// by Playwright's 'download' event). openFilePicker opens the page's hidden <input type=file>
// (id "bl-file-input", created on demand); the picked file comes back through the callback on
// a later frame. A file dropped onto the page while a picker is pending goes to that picker's
// callback; otherwise to the handler set with bl::app::setOpenFileHandler (js_api.h) — so a
// dropped file opens exactly like a picked one if the app registers its Open callback there.
//
// Native stand-ins: saveFile writes <name> into the current directory; openFilePicker reads
// the file named by the environment variable BL_OPEN_FILE (if set) and calls onFile at once,
// otherwise it prints a message and does nothing.
//
// Settings (a few short texts kept across visits, e.g. the export dialog's choices): the web
// keeps them in localStorage under "bricklayer.<key>", natively a file <key> in
// $BL_SETTINGS_DIR, else $XDG_CONFIG_HOME/bricklayer, else ~/.config/bricklayer. Where the page
// may not store (a sandboxed frame, storage blocked) loading gives "" and storing does nothing.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace bl::app {

// Returns false (and leaves a message in *error if given) when the file could not be written.
bool saveFile(const std::string& name, const std::vector<uint8_t>& bytes, std::string* error = nullptr);

// accept: like the HTML attribute, e.g. ".brl,.obj". A new call replaces a pending one.
void openFilePicker(const char* accept, std::function<void(std::string name, std::vector<uint8_t> bytes)> onFile);

// A setting's text, or "" when it was never stored, cannot be read or is longer than kMaxSettingBytes.
std::string loadSetting(const std::string& key);
void storeSetting(const std::string& key, const std::string& value);
inline constexpr size_t kMaxSettingBytes = 4096;

#ifdef __EMSCRIPTEN__
// File > Copy link (web only): the page's bricklayer.copyLink() puts a link that carries the
// model into the clipboard and says so in the status bar (web/bricklayer-api.js).
void copyShareLink();

// Exports written by the page's export worker (web/bricklayer-export-worker.js), so that a big
// one never holds a frame: the bytes of an export job (session/export_job.h) go to the worker,
// which downloads the files it writes. Its progress and its end come back through the handlers
// (the message is what the status bar says: the files saved, or why not). One at a time.
using ExportProgressFn = std::function<void(const std::string& stage, double fraction)>;
using ExportDoneFn = std::function<void(const std::string& message, bool isError)>;
void startBackgroundExport(const std::vector<uint8_t>& job);
void cancelBackgroundExport();  // stops the worker; the done handler is not called
void setBackgroundExportHandlers(ExportProgressFn progress, ExportDoneFn done);
#endif

}  // namespace bl::app
