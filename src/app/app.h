// The application: one SDL window with a GL context (GL 3.3 core natively, WebGL2 on the web),
// Dear ImGui, the Session and the editor's UI. There is exactly one App; main() owns it.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/input_script.h"
#include "session/session.h"
#include "ui/imgui_host.h"

struct SDL_Window;
union SDL_Event;

namespace bl::ui {
class EditorUi;
}

namespace bl {

struct AppOptions {
  std::string openPath;                 // model opened at start (default: the spaceship example)
  std::vector<std::string> commands;    // JSON commands run after opening (--run)
  std::string screenshotPath;           // native: render a few frames, save a PNG and quit
  int width = 1280, height = 800;       // window size in UI points
  int screenshotFrames = 6;             // frames after the input script, before the screenshot
  InputScript script;                   // --click, --drag, --key ...
};

// Parses the command line; false with a message on a bad argument. --help fills `usage`.
bool parseAppOptions(int argc, char** argv, AppOptions& options, std::string& error);
const char* appUsage();

class App {
 public:
  explicit App(AppOptions options);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  bool init(std::string& error);
  // One iteration of the main loop; false once the app should quit.
  bool frame();
  // A frame that ran out of memory (an upload, a build): the view keeps the last state it
  // drew, the status bar says so, and the next frame starts clean (main.cpp catches it).
  void frameOutOfMemory();
  int exitCode() const { return exitCode_; }

  Session& session() { return session_; }
  static constexpr uint32_t kSettleMs = 150;
  static constexpr int kSettleFrames = 4;
  ui::EditorUi& ui() { return *ui_; }
  void setSettleMs(uint32_t ms) { settleMs_ = ms; }
  // Camera matrices, viewport and UI state as JSON (the JS API's bl_debug).
  std::string debugJson() const;
  std::string checkViewJson() const;

 private:
  void handleEvent(const SDL_Event& e);
  void openStartFile();
  bool saveScreenshot(const std::string& path, int fbWidth, int fbHeight, std::string& error);

  AppOptions options_;
  Session session_;
  InputScript script_;
  ui::ImGuiHost imgui_;
  std::unique_ptr<ui::EditorUi> ui_;
  SDL_Window* window_ = nullptr;
  void* glContext_ = nullptr;
  bool quit_ = false;
  std::string title_;
  int frameCount_ = 0, framesAfterScript_ = 0;
  // Idle: no frame is drawn once nothing happened for kSettleMs and kSettleFrames frames (see
  // frame()): the frames count too, since a popup is laid out over two or three frames however
  // long each takes (a slow device, a busy machine). It was a whole second (for ImGui's hover
  // timer, now the tooltip's own timed frame): at 40 ms a frame of a software GPU that was 1.2
  // s of CPU after every input, most of the 3.3 s a page load took.
  uint32_t settleMs_ = kSettleMs;  // tests may shorten it (setSettleMsForTests): fewer frames drawn
  uint32_t busyUntilMs_ = 0;
  uint32_t timedFrameAtMs_ = 0;  // a frame the UI asked for (EditorUi::msUntilTimedFrame), 0: none
  int settleFramesLeft_ = 0;
  uint64_t lastState_[3] = {0, 0, 0};
  uint64_t idleTicks_ = 0;
  int exitCode_ = 0;
  std::map<int64_t, std::pair<float, float>> fingers_;  // touch points in UI points
};

// The one App, while it exists (for the JS API and the tests' widget table).
App* theApp();

}  // namespace bl
