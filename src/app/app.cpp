#include "app/app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <SDL.h>

#include "app/web/browser_files.h"
#include "app/web/js_api.h"
#include "core/stopwatch.h"
#include "render/gl.h"
#include "ui/editor_ui.h"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#include <emscripten/heap.h>
#include <emscripten/html5.h>
#else
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#endif

namespace bl {

namespace {
App* g_app = nullptr;  // the one App (set by its constructor)

bool readWholeFile(const std::string& path, std::vector<uint8_t>& bytes, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path;
    return false;
  }
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

// SDL key -> the names used in shortcut strings.
std::string keyName(SDL_Keycode key) {
  if (key >= SDLK_a && key <= SDLK_z) return std::string(1, char('A' + (key - SDLK_a)));
  if (key >= SDLK_0 && key <= SDLK_9) return std::string(1, char('0' + (key - SDLK_0)));
  if (key >= SDLK_KP_1 && key <= SDLK_KP_9) return std::string(1, char('1' + (key - SDLK_KP_1)));
  if (key >= SDLK_F1 && key <= SDLK_F12) return "F" + std::to_string(1 + key - SDLK_F1);
  switch (key) {
    case SDLK_DELETE: return "Delete";
    case SDLK_BACKSPACE: return "Backspace";
    case SDLK_ESCAPE: return "Escape";
    case SDLK_RETURN: return "Enter";
    case SDLK_TAB: return "Tab";
    case SDLK_SPACE: return "Space";
    default: return "";
  }
}
}  // namespace

App* theApp() { return g_app; }

const char* appUsage() {
  return "usage: bricklayer [--open model.brl] [--run '{\"op\":...}']... [--screenshot out.png]\n"
         "                  [--size WIDTHxHEIGHT] [--frames N]\n"
         "  --open FILE        open a .brl, .obj, .glb, .gltf or .stl at start (default: examples/spaceship.brl)\n"
         "  --run JSON         run a command after opening (repeatable), e.g. '{\"op\":\"setSubdivLevel\",\"level\":2}'\n"
         "  --screenshot PNG   render a few frames, save the window as PNG and quit\n"
         "                     (windowless: SDL_VIDEODRIVER=offscreen bricklayer --screenshot out.png)\n"
         "  --size WxH         window size in points (default 1280x800)\n"
         "  --frames N         frames rendered before the screenshot (default 6)\n"
         "  scripted input (one frame per step, before the screenshot; POS is X,Y in points or @widget.id):\n"
         "  --click POS  --rclick POS  --ctrl-click POS  --hover POS  --key 'Ctrl+Z'  --type TEXT\n"
         "  --wheel N  --wait FRAMES\n"
         "  --drag X1,Y1,X2,Y2 (left: rectangle)  --mdrag / --rdrag / --alt-drag (orbit)\n";
}

bool parseAppOptions(int argc, char** argv, AppOptions& o, std::string& error) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        error = a + " needs a value";
        return false;
      }
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--open") {
      if (!value(o.openPath)) return false;
    } else if (a == "--run") {
      if (!value(v)) return false;
      o.commands.push_back(v);
    } else if (a == "--screenshot") {
      if (!value(o.screenshotPath)) return false;
    } else if (a == "--size") {
      if (!value(v) || std::sscanf(v.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 320 || o.height < 240) {
        error = "--size wants WIDTHxHEIGHT, at least 320x240";
        return false;
      }
    } else if (a == "--frames") {
      if (!value(v)) return false;
      o.screenshotFrames = std::max(1, std::atoi(v.c_str()));
    } else if (InputScript::isOption(a)) {
      if (!value(v) || !o.script.addOption(a, v, error)) return false;
    } else if (a == "--help" || a == "-h") {
      error = "help";
      return false;
    } else if (!a.empty() && a[0] != '-' && o.openPath.empty()) {
      o.openPath = a;  // a file given like an editor's argument
    } else {
      error = "unknown argument " + a;
      return false;
    }
  }
  return true;
}

App::App(AppOptions options) : options_(std::move(options)), script_(options_.script) { g_app = this; }

App::~App() {
  ui_.reset();  // GL objects go while the context is alive
  imgui_.shutdown();
  if (glContext_) SDL_GL_DeleteContext(glContext_);
  if (window_) SDL_DestroyWindow(window_);
  SDL_Quit();
  if (g_app == this) g_app = nullptr;
}

bool App::init(std::string& error) {
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_TIMER | SDL_INIT_EVENTS) != 0) {
    error = std::string("SDL_Init: ") + SDL_GetError();
    return false;
  }
#ifdef __EMSCRIPTEN__
  // How big a model may grow here: from the wasm heap's ceiling, at most the 2 GB seen to work in
  // Chromium (a 2.5 million-face mesh took 1.8 GB; the next subdivision, needing 7 GB, failed).
  session_.editor.setFaceLimitsForHeap(std::min(double(emscripten_get_heap_max()), 2.0 * (1u << 30)));
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_ES);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 0);
  const char* glslVersion = "#version 300 es";
  // The page sizes the canvas; start with its CSS size.
  double cssW = 0, cssH = 0;
  if (emscripten_get_element_css_size("#canvas", &cssW, &cssH) == EMSCRIPTEN_RESULT_SUCCESS && cssW > 0 && cssH > 0) {
    options_.width = int(cssW);
    options_.height = int(cssH);
  }
#else
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_FORWARD_COMPATIBLE_FLAG);
  const char* glslVersion = "#version 330 core";
#endif
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
  SDL_GL_SetAttribute(SDL_GL_STENCIL_SIZE, 8);
  SDL_SetHint(SDL_HINT_TOUCH_MOUSE_EVENTS, "1");  // taps still press buttons

  // 4x multisampling smooths the cube edges; without it if the platform cannot.
  for (const int samples : {4, 0}) {
    SDL_GL_SetAttribute(SDL_GL_MULTISAMPLEBUFFERS, samples > 0 ? 1 : 0);
    SDL_GL_SetAttribute(SDL_GL_MULTISAMPLESAMPLES, samples);
    window_ = SDL_CreateWindow("Bricklayer", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options_.width,
                               options_.height, SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (window_) glContext_ = SDL_GL_CreateContext(window_);
    if (glContext_) break;
    if (window_) SDL_DestroyWindow(window_);
    window_ = nullptr;
  }
  if (!window_ || !glContext_) {
    error = std::string("cannot open a window with an OpenGL context: ") + SDL_GetError();
    return false;
  }
  SDL_GL_MakeCurrent(window_, glContext_);
  SDL_GL_SetSwapInterval(1);

  int ww = 1, wh = 1, dw = 1, dh = 1;
  SDL_GetWindowSize(window_, &ww, &wh);
  SDL_GL_GetDrawableSize(window_, &dw, &dh);
  imgui_.init(window_, glContext_, glslVersion, float(dw) / float(std::max(ww, 1)));

  ui::PlatformFiles files;
  files.save = [](const std::string& name, const std::vector<uint8_t>& bytes) {
    std::string err;
    if (!app::saveFile(name, bytes, &err)) return name + " (failed: " + err + ")";
#ifdef __EMSCRIPTEN__
    return name;  // a download
#else
    std::error_code ec;
    const std::filesystem::path where = std::filesystem::absolute(name, ec);
    return ec ? name : where.string();
#endif
  };
#ifdef __EMSCRIPTEN__
  files.pick = [](const char* accept, std::function<void(std::string, std::vector<uint8_t>)> onFile) {
    app::openFilePicker(accept, std::move(onFile));
  };
  files.copyLink = [] { app::copyShareLink(); };
  files.startExport = app::startBackgroundExport;
  files.cancelExport = app::cancelBackgroundExport;
#else
  files.readPath = readWholeFile;
#endif
  files.loadSetting = app::loadSetting;
  files.storeSetting = app::storeSetting;
  ui_ = std::make_unique<ui::EditorUi>(session_, std::move(files));
  if (!ui_->initGraphics(error)) return false;
#ifdef __EMSCRIPTEN__
  // A coarse pointer (a finger) as the main one: a tablet or phone, keyboard or not.
  ui_->setCoarsePointer(EM_ASM_INT({ return window.matchMedia && matchMedia('(pointer: coarse)').matches ? 1 : 0; }) != 0);
#endif

  // Messages from the page (e.g. "Restored your unsaved work") are reports like a command's.
  app::installJsApi(&session_, [this](const std::string& msg) {
    session_.report(msg, false);
    ui_->followSessionReport();
  });
  app::setOpenFileHandler([this](std::string name, std::vector<uint8_t> bytes) { ui_->openBytes(name, std::move(bytes)); });
#ifdef __EMSCRIPTEN__
  // The export worker's reports arrive between frames; each wakes an idle loop to show it.
  const auto wake = [] {
    SDL_Event e{};
    e.type = SDL_USEREVENT;
    SDL_PushEvent(&e);
  };
  app::setBackgroundExportHandlers(
      [this, wake](const std::string& stage, double fraction) {
        ui_->backgroundExportProgress(stage, fraction);
        wake();
      },
      [this, wake](const std::string& message, bool isError) {
        ui_->backgroundExportDone(message, isError);
        wake();
      });
#endif

  openStartFile();
  for (const std::string& text : options_.commands) {
    const Json command = Json::parse(text, nullptr, false);
    if (command.is_discarded()) {
      std::fprintf(stderr, "--run: not JSON: %s\n", text.c_str());
      exitCode_ = 2;
      continue;
    }
    const Json result = ui_->run(command);
    std::printf("%s -> %s\n", text.c_str(), result.dump().c_str());
    if (!result.value("ok", false)) exitCode_ = 1;
  }
  return true;
}

void App::openStartFile() {
  std::vector<std::string> candidates;
  if (!options_.openPath.empty()) {
    candidates.push_back(options_.openPath);
  } else {
#ifdef __EMSCRIPTEN__
    candidates.push_back("/examples/spaceship.brl");  // embedded by the web build
#else
    candidates.push_back("examples/spaceship.brl");
#ifdef BL_SOURCE_DIR
    candidates.push_back(std::string(BL_SOURCE_DIR) + "/examples/spaceship.brl");
#endif
#endif
  }
  for (const std::string& path : candidates) {
    std::vector<uint8_t> bytes;
    std::string error;
    if (!readWholeFile(path, bytes, error)) continue;
    const Json r = ui_->openBytes(path, std::move(bytes));
    if (!r.value("ok", false)) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), r.value("error", std::string()).c_str());
      exitCode_ = 1;
    }
    // The start file is not an edit the user should undo.
    session_.editor.history().clear();
    return;
  }
  if (!options_.openPath.empty()) {
    std::fprintf(stderr, "cannot open %s\n", options_.openPath.c_str());
    ui_->setStatus("Cannot open " + options_.openPath, true);
    exitCode_ = 1;
  }
}

void App::handleEvent(const SDL_Event& e) {
  imgui_.processEvent(e);
  switch (e.type) {
    case SDL_QUIT:
      quit_ = true;
      break;
    case SDL_WINDOWEVENT:
      if (e.window.event == SDL_WINDOWEVENT_CLOSE && e.window.windowID == SDL_GetWindowID(window_)) quit_ = true;
      break;
    case SDL_DROPFILE: {  // a file dropped on the window (native; the web has its own drop handler)
      std::vector<uint8_t> bytes;
      std::string error;
      const std::string path = e.drop.file ? e.drop.file : "";
      SDL_free(e.drop.file);
      if (readWholeFile(path, bytes, error))
        ui_->openBytes(path, std::move(bytes));
      else
        ui_->setStatus(error, true);
      break;
    }
    case SDL_KEYDOWN: {
      ui::KeyPress press;
      press.key = keyName(e.key.keysym.sym);
      if (press.key.empty()) break;
      const Uint16 mod = e.key.keysym.mod;
      press.ctrl = (mod & (KMOD_CTRL | KMOD_GUI)) != 0;
      press.shift = (mod & KMOD_SHIFT) != 0;
      press.alt = (mod & KMOD_ALT) != 0;
      ui_->onKey(press);
      break;
    }
    case SDL_FINGERDOWN:
    case SDL_FINGERMOTION:
    case SDL_FINGERUP: {
      int ww = 1, wh = 1;
      SDL_GetWindowSize(window_, &ww, &wh);
      if (e.type == SDL_FINGERUP)
        fingers_.erase(e.tfinger.fingerId);
      else
        fingers_[e.tfinger.fingerId] = {e.tfinger.x * ww, e.tfinger.y * wh};
      std::vector<ui::Finger> fingers;
      for (const auto& [id, p] : fingers_) fingers.push_back({id, p.first, p.second});
      ui_->onFingers(fingers);
      break;
    }
    default:
      break;
  }
}

bool App::frame() {
  SDL_Event e;
  bool input = false;
  while (SDL_PollEvent(&e)) {
    handleEvent(e);
    input = true;
  }
  if (input) ui_->noteInput();
  // An idle editor draws nothing (a tablet showing a still model does no work): it draws on input,
  // on a change from anywhere (a command, a load, a message: the Session's report), while the
  // surface of a big model is being built or sent to the GPU over several frames, while a finger
  // is down, while a script or screenshot runs, and for a few frames after each of these (popups
  // that open a frame later, a hovered item's highlight); a tooltip due later asks for its own
  // frame. Skipping the frame leaves the canvas showing the last one.
  const Editor& ed = session_.editor;
  const uint64_t state[3] = {ed.revision(), ed.selectionRevision(), session_.lastReport().serial};
  const bool changed = std::memcmp(state, lastState_, sizeof state) != 0;
  std::memcpy(lastState_, state, sizeof state);
  const uint32_t now = SDL_GetTicks();
  const bool surfaceToBuild = ui_->surfaceOnItsWay();
  const bool timedFrameDue = timedFrameAtMs_ != 0 && int32_t(now - timedFrameAtMs_) >= 0;
  if (timedFrameDue) timedFrameAtMs_ = 0;
  if (input || changed || surfaceToBuild || timedFrameDue || ui_->layoutSettling() || !fingers_.empty() || !script_.empty() ||
      !options_.screenshotPath.empty() || frameCount_ < 3) {
    busyUntilMs_ = now + settleMs_;
    settleFramesLeft_ = kSettleFrames;
  }
  if (int32_t(now - busyUntilMs_) > 0 && settleFramesLeft_ <= 0) {
    ++idleTicks_;
    // A tooltip due later draws then (the last frame built knows when).
    const double timed = ui_->msUntilTimedFrame();
    if (timed >= 0) timedFrameAtMs_ = now + uint32_t(std::ceil(timed));
#ifdef __EMSCRIPTEN__
    app::sleepMainLoop(timed);  // no more ticks until input, a call or that time wakes it (js_api.h)
#else
    SDL_WaitEventTimeout(nullptr, timed >= 0 ? std::clamp(int(timed) + 1, 1, 50) : 50);  // nothing else paces it
#endif
    return !quit_;
  }
  --settleFramesLeft_;

  const ui::SyntheticInput* synthetic = nullptr;
  // The script starts once a frame has been built: "@widget" positions need its rectangles.
  if (!script_.empty() && frameCount_ >= 2) {
    std::optional<ui::KeyPress> key;
    std::string error;
    synthetic = &script_.advance(ui_->widgetRects(), key, error);
    if (!error.empty()) {
      std::fprintf(stderr, "input script: %s\n", error.c_str());
      exitCode_ = 1;
    }
    if (key) ui_->onKey(*key);
  }
  Stopwatch frameTime, stage;
  imgui_.beginFrame(synthetic);
  ui_->build();
  imgui_.endFrame();
  const double widgetsMs = stage.lapMs();

  int fbWidth = 1, fbHeight = 1;
  SDL_GL_GetDrawableSize(window_, &fbWidth, &fbHeight);
  ui_->renderViews(fbWidth, fbHeight);
  glViewport(0, 0, fbWidth, fbHeight);
  imgui_.draw();
  // Shown in the next frame's overlay (GL calls are queued: "draw" is the CPU side of drawing).
  ui_->setFrameTiming(frameTime.elapsedMs(), widgetsMs, stage.lapMs());

  // The window title names the document and the phase.
  const std::string title = "Bricklayer - " + session_.documentName +
                            (session_.editor.phase() == Phase::PostProcessing ? " (post-processing)" : "");
  if (title != title_) {
    title_ = title;
    SDL_SetWindowTitle(window_, title_.c_str());
  }
  ++frameCount_;
  if ((script_.empty() || script_.finished()) && !options_.screenshotPath.empty()) ++framesAfterScript_;
  if (!options_.screenshotPath.empty() && framesAfterScript_ >= options_.screenshotFrames) {
    std::string error;
    if (saveScreenshot(options_.screenshotPath, fbWidth, fbHeight, error)) {
      std::printf("screenshot %s (%dx%d)\n", options_.screenshotPath.c_str(), fbWidth, fbHeight);
    } else {
      std::fprintf(stderr, "screenshot: %s\n", error.c_str());
      exitCode_ = 1;
    }
    quit_ = true;
  }
  SDL_GL_SwapWindow(window_);
  return !quit_;
}

void App::frameOutOfMemory() {
  if (ui_) ui_->recoverFromFailedFrame("Out of memory while drawing: the view shows the last state that fitted. Undo, a lower level or a smaller model frees memory.");
}

bool App::saveScreenshot(const std::string& path, int w, int h, std::string& error) {
#ifdef __EMSCRIPTEN__
  error = "screenshots are a native feature";
  return false;
#else
  std::vector<uint8_t> pixels(size_t(w) * h * 4), flipped(pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  for (int y = 0; y < h; ++y)  // GL rows start at the bottom, PNG rows at the top
    std::memcpy(&flipped[size_t(y) * w * 4], &pixels[size_t(h - 1 - y) * w * 4], size_t(w) * 4);
  for (size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;  // the window is opaque
  if (!stbi_write_png(path.c_str(), w, h, 4, flipped.data(), w * 4)) {
    error = "cannot write " + path;
    return false;
  }
  return true;
#endif
}

std::string App::debugJson() const {
  Json j = ui_ ? ui_->debugState() : Json::object();
  j["frame"] = frameCount_;       // frames drawn
  j["idleTicks"] = idleTicks_;    // main-loop ticks that drew nothing (idle)
  j["asleep"] = app::mainLoopAsleep();  // no ticks until input or a call wakes the loop
  return j.dump();
}

std::string App::checkViewJson() const { return ui_ ? ui_->checkView().dump() : "{}"; }

namespace app {
// Declared (weak) in js_api.h: the JS API's bl_debug() and bl_check_view() return them.
std::string appDebugJson() { return theApp() ? theApp()->debugJson() : "{}"; }
std::string appCheckViewJson() { return theApp() ? theApp()->checkViewJson() : "{}"; }
}  // namespace app

namespace ui {
// Declared in widget_rects.h; the table lives in the App's one EditorUi.
std::vector<WidgetRect> lastFrameWidgetRects() {
  return theApp() ? theApp()->ui().widgetRectsWithLayers() : std::vector<WidgetRect>{};
}
const WidgetRect* fieldAtPoint(float x, float y) {
  return theApp() ? theApp()->ui().fieldAt(x, y) : nullptr;
}
void setSurfaceBuildStepCapForTests(double ms) {
  if (theApp()) theApp()->ui().setSurfaceBuildStepCap(ms);
}
void setSettleMsForTests(double ms) {
  if (theApp()) theApp()->setSettleMs(ms < 0 ? App::kSettleMs : uint32_t(std::min(ms, 10000.0)));
}
void editFieldFromPage(const std::string& id, const std::string& text, FieldEnd end) {
  if (!theApp()) return;
  theApp()->ui().editField(id, text, end);
  // The loop may be idle: an event makes it draw the field with its new text.
  SDL_Event wake{};
  wake.type = SDL_USEREVENT;
  SDL_PushEvent(&wake);
  app::wakeMainLoop();
}
void setControlSize(int kind) {
  using C = EditorUi::ControlSize;
  if (theApp()) theApp()->ui().setControlSize(kind == 1 ? C::Mouse : kind == 2 ? C::Finger : C::Auto);
}
}  // namespace ui

}  // namespace bl
