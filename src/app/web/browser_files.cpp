// Browser side of files (Emscripten only): downloads through a Blob, the hidden file input,
// dropped files. See browser_files.h. The JS half of drops lives in web/bricklayer-api.js.
#include "app/web/browser_files.h"

#include <emscripten.h>

#include <utility>
#include <vector>

#include "app/web/js_api.h"

// clang-format off
EM_JS(void, bl_js_save_file, (const char* name, const uint8_t* data, size_t size), {
  const bytes = HEAPU8.slice(data, data + size);  // copy: the heap may grow or be reused
  const fileName = UTF8ToString(name);
  const blob = new Blob([bytes], {type: "application/octet-stream"});
  const url = URL.createObjectURL(blob);
  const a = document.createElement("a");
  a.href = url;
  a.download = fileName;
  a.style.display = "none";
  document.body.appendChild(a);
  a.click();
  setTimeout(function() { URL.revokeObjectURL(url); a.remove(); }, 30000);
  if (/\.brl$/i.test(fileName) && window.bricklayer && window.bricklayer._markSaved) window.bricklayer._markSaved();
});

EM_JS(void, bl_js_open_picker, (const char* accept), {
  let input = document.getElementById("bl-file-input");
  if (!input) {
    input = document.createElement("input");
    input.type = "file";
    input.id = "bl-file-input";
    input.style.display = "none";
    document.body.appendChild(input);
  }
  if (!input.dataset.blBound) {
    input.dataset.blBound = "1";
    input.addEventListener("change", function() {
      const file = input.files && input.files[0];
      input.value = "";
      if (!file) return;
      file.arrayBuffer().then(function(buf) {
        if (window.bricklayer && window.bricklayer._deliverUserFile)
          window.bricklayer._deliverUserFile(new Uint8Array(buf), file.name, 1);
      });
    });
  }
  input.accept = UTF8ToString(accept);
  input.click();
});

// Returns the bytes written into buf (without the 0), or -1: absent, unreadable or too long.
EM_JS(int, bl_js_load_setting, (const char* key, char* buf, int capacity), {
  let v = null;
  try { v = window.localStorage.getItem("bricklayer." + UTF8ToString(key)); } catch (e) { return -1; }
  if (v === null || lengthBytesUTF8(v) >= capacity) return -1;
  return stringToUTF8(v, buf, capacity);
});

EM_JS(void, bl_js_store_setting, (const char* key, const char* value), {
  try { window.localStorage.setItem("bricklayer." + UTF8ToString(key), UTF8ToString(value)); } catch (e) {}
});

EM_JS(void, bl_js_start_export, (const uint8_t* job, size_t size), {
  const bytes = HEAPU8.slice(job, job + size);  // the worker takes this copy (a transfer)
  window.bricklayer._startUiExport(bytes);
});

EM_JS(void, bl_js_cancel_export, (), {
  window.bricklayer._cancelUiExport();
});

EM_JS(void, bl_js_copy_link, (), {
  if (window.bricklayer && window.bricklayer.copyLink) window.bricklayer.copyLink();
});
// clang-format on

namespace {
std::function<void(std::string, std::vector<uint8_t>)> g_pendingPicker;
bl::app::ExportProgressFn g_exportProgress;
bl::app::ExportDoneFn g_exportDone;
}

namespace bl::app {

bool saveFile(const std::string& name, const std::vector<uint8_t>& bytes, std::string* error) {
  bl_js_save_file(name.c_str(), bytes.data(), bytes.size());
  return true;
}

void openFilePicker(const char* accept, std::function<void(std::string name, std::vector<uint8_t> bytes)> onFile) {
  g_pendingPicker = std::move(onFile);
  bl_js_open_picker(accept ? accept : "");
}

void copyShareLink() { bl_js_copy_link(); }

void startBackgroundExport(const std::vector<uint8_t>& job) { bl_js_start_export(job.data(), job.size()); }
void cancelBackgroundExport() { bl_js_cancel_export(); }
void setBackgroundExportHandlers(ExportProgressFn progress, ExportDoneFn done) {
  g_exportProgress = std::move(progress);
  g_exportDone = std::move(done);
}

std::string loadSetting(const std::string& key) {
  std::string text(kMaxSettingBytes, '\0');
  const int n = bl_js_load_setting(key.c_str(), text.data(), int(text.size()));
  text.resize(n > 0 ? size_t(n) : 0);
  return text;
}

void storeSetting(const std::string& key, const std::string& value) {
  if (value.size() < kMaxSettingBytes) bl_js_store_setting(key.c_str(), value.c_str());
}

}  // namespace bl::app

// The file in bl_file_buffer's buffer, from the picker (fromPicker=1) or dropped (0).
extern "C" EMSCRIPTEN_KEEPALIVE void bl_file_picked(const char* fileName, int fromPicker) {
  bl::app::wakeMainLoop();
  std::vector<uint8_t> data = bl::app::takeFileBuffer();
  std::string name = fileName ? fileName : "";
  if (g_pendingPicker) {
    auto cb = std::move(g_pendingPicker);
    g_pendingPicker = nullptr;
    cb(std::move(name), std::move(data));
    return;
  }
  bl::app::deliverBrowserFile(std::move(name), std::move(data), fromPicker != 0);
}

// The export worker's reports (web/bricklayer-api.js): a stage and how far it is, then the end.
extern "C" EMSCRIPTEN_KEEPALIVE void bl_background_export_progress(const char* stage, double fraction) {
  bl::app::wakeMainLoop();
  if (g_exportProgress) g_exportProgress(stage ? stage : "", fraction);
}
extern "C" EMSCRIPTEN_KEEPALIVE void bl_background_export_done(const char* message, int isError) {
  bl::app::wakeMainLoop();
  if (g_exportDone) g_exportDone(message ? message : "", isError != 0);
}
