// Dear ImGui's context and its SDL2 + OpenGL3 backends, behind a header without ImGui or SDL,
// so that src/ui stays the only code that includes imgui.h.
#pragma once
#include <vector>

union SDL_Event;
struct ImGuiIO;
struct SDL_Window;

namespace bl::ui {

// Mouse and modifier state that replaces the real one for a frame (scripted input: the
// native --click/--drag options that screenshots and tests use).
struct SyntheticInput {
  float x = 0, y = 0;  // UI points
  bool down[3] = {false, false, false};  // left, right, middle
  bool ctrl = false, shift = false, alt = false;
  float wheel = 0;
  const char* text = nullptr;  // typed this frame (UTF-8)
};

class ImGuiHost {
 public:
  // glslVersion: "#version 330 core" natively, "#version 300 es" on the web.
  // fontScale: framebuffer pixels per point, so text is rasterised sharp on HiDPI screens.
  void init(SDL_Window* window, void* glContext, const char* glslVersion, float fontScale);
  void shutdown();
  void processEvent(const SDL_Event& event);
  void beginFrame(const SyntheticInput* input = nullptr);
  void endFrame();  // ends the frame's widgets (ImGui::Render)
  void draw();      // draws ImGui's draw data into the bound framebuffer
  bool wantsTextInput() const;

 private:
  bool initialised_ = false;
  float lastMousePos_[2] = {-1e9f, -1e9f};
  bool lastMouseDown_[3] = {false, false, false};
  bool heldPress_[3] = {false, false, false};  // a press delivered on the next frame (see beginFrame)
  // A key pressed and released between two frames (a quick tap, a test's key press, a slow frame
  // of a big model) would never be seen down by ImGui 1.86, which reads the keys' state once a
  // frame: its release waits for the next frame. Scancodes.
  std::vector<int> keysDownSinceFrame_, keyUpsHeld_, keyUpsDue_;
  // A finger's emulated press, held back until the finger taps, holds still or drags sideways
  // (see settleTouchPress). Scroll: it is never delivered.
  enum class TouchPress { None, Waiting, Scroll, Pressed };
  // Held this still this long: a press. Long, as a drag sideways presses at once and a button
  // acts on its release anyway; short of the view's long press (0.55 s).
  static constexpr unsigned kTouchHoldMs = 400;
  TouchPress touchPress_ = TouchPress::None;
  float touchDown_[2] = {0, 0};
  unsigned touchDownMs_ = 0;
  int touchWaitFrames_ = 0;
  bool popupAtTouchDown_ = false;
  void settleTouchPress(ImGuiIO& io);
  int fingersDown_ = 0;
  bool fingerLifted_ = false;  // the last pointer was a finger, now lifted: nothing is hovered
  int framesSinceLift_ = 0;
};

}  // namespace bl::ui
