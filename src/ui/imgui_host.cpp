#include "ui/imgui_host.h"
#include "ui/item_labels.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <SDL.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_impl_sdl.h>

#include "render/gl.h"
#include "ui/editor_ui.h"

#ifdef __EMSCRIPTEN__
// ImGui's backend reads the GL state it restores after drawing (see imgui_gl_queries.h). The
// blend state it finds is always the renderer's: Renderer::drawScene sets it (alpha over, added)
// before anything it blends. The scissor box matters to no one after ImGui: whoever enables the
// scissor test sets the box first. Both are answered here; WebGL answers the rest from its cache.
extern "C" void blImGuiGetIntegerv(unsigned int pname, int* data) {
  switch (pname) {
    case GL_BLEND_SRC_RGB:
    case GL_BLEND_SRC_ALPHA: *data = GL_SRC_ALPHA; return;
    case GL_BLEND_DST_RGB:
    case GL_BLEND_DST_ALPHA: *data = GL_ONE_MINUS_SRC_ALPHA; return;
    case GL_BLEND_EQUATION_RGB:
    case GL_BLEND_EQUATION_ALPHA: *data = GL_FUNC_ADD; return;
    case GL_SCISSOR_BOX: glGetIntegerv(GL_VIEWPORT, data); return;
    default: glGetIntegerv(GLenum(pname), data);
  }
}
#endif

namespace bl::ui {

void ImGuiHost::init(SDL_Window* window, void* glContext, const char* glslVersion, float fontScale) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
  // Rasterise the font at the framebuffer scale and draw it back down: sharp on HiDPI.
  fontScale = std::clamp(fontScale, 1.0f, 4.0f);
  ImFontConfig font;
  font.SizePixels = std::round(14.0f * fontScale);
  font.OversampleH = font.OversampleV = 1;
  font.PixelSnapH = true;
  io.Fonts->AddFontDefault(&font);
  io.FontGlobalScale = 14.0f / font.SizePixels;
  EditorUi::applyStyle(1.0f);
  ImGui_ImplSDL2_InitForOpenGL(window, glContext);
  ImGui_ImplOpenGL3_Init(glslVersion);
  initialised_ = true;
}

void ImGuiHost::shutdown() {
  if (!initialised_) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  initialised_ = false;
}

void ImGuiHost::processEvent(const SDL_Event& event) {
  if (event.type == SDL_KEYUP) {
    const int key = event.key.keysym.scancode;
    if (std::find(keysDownSinceFrame_.begin(), keysDownSinceFrame_.end(), key) != keysDownSinceFrame_.end()) {
      keyUpsHeld_.push_back(key);
      return;
    }
  }
  ImGui_ImplSDL2_ProcessEvent(&event);
  if (event.type == SDL_KEYDOWN || event.type == SDL_KEYUP) {
    // The modifiers as they were at this key (SDL's state is already that after every queued event).
    const Uint16 mod = event.key.keysym.mod;
    ImGuiIO& io = ImGui::GetIO();
    io.KeyShift = (mod & KMOD_SHIFT) != 0;
    io.KeyCtrl = (mod & KMOD_CTRL) != 0;
    io.KeyAlt = (mod & KMOD_ALT) != 0;
    io.KeySuper = (mod & KMOD_GUI) != 0;
  }
  if (event.type == SDL_KEYDOWN) {
    const int key = event.key.keysym.scancode;
    keysDownSinceFrame_.push_back(key);
    keyUpsDue_.erase(std::remove(keyUpsDue_.begin(), keyUpsDue_.end(), key), keyUpsDue_.end());
  }
  if (event.type == SDL_FINGERDOWN) {
    ++fingersDown_;
    fingerLifted_ = false;
  } else if (event.type == SDL_FINGERUP) {
    fingersDown_ = std::max(fingersDown_ - 1, 0);
    if (fingersDown_ == 0) fingerLifted_ = true, framesSinceLift_ = 0;
  } else if (event.type == SDL_MOUSEMOTION && event.motion.which != SDL_TOUCH_MOUSEID) {
    fingerLifted_ = false;  // a real mouse is back
  } else if (event.type == SDL_MOUSEBUTTONDOWN && event.button.which == SDL_TOUCH_MOUSEID &&
             event.button.button == SDL_BUTTON_LEFT) {
    touchPress_ = TouchPress::Waiting;
    touchDown_[0] = float(event.button.x);
    touchDown_[1] = float(event.button.y);
    touchDownMs_ = SDL_GetTicks();
    touchWaitFrames_ = 0;
    popupAtTouchDown_ = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  }
}

void ImGuiHost::settleTouchPress(ImGuiIO& io) {
  // A finger's press waits until it is clear what the finger does, as a touch screen's lists do:
  // a tap (lifted before it went far) presses where it came down, a frame after the pointer got
  // there; a drag that goes up or down scrolls the panel and presses nothing (a slider it began
  // on keeps its value); a drag sideways (a slider) or a finger held still presses where it came
  // down; a second finger makes it a gesture that presses nothing.
  const ImVec2 down(touchDown_[0], touchDown_[1]);
  switch (touchPress_) {
    case TouchPress::None:
      return;
    case TouchPress::Waiting: {
      const float dx = io.MousePos.x - down.x, dy = io.MousePos.y - down.y;
      const bool moved = std::sqrt(dx * dx + dy * dy) > kTouchSlopPx;
      bool press = false;
      // A menu that opened meanwhile (the view's long press) would take the late press for a
      // click outside it and close.
      const bool menuOpened = !popupAtTouchDown_ && ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
      if (fingersDown_ > 1 || menuOpened) touchPress_ = TouchPress::Scroll;
      // A tap. Not a frame later in a menu: a submenu opens on hover, and the late press would
      // close it again (see the pointer jump below).
      else if (fingersDown_ == 0) press = touchWaitFrames_ > 0 || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
      else if (moved && std::fabs(dy) > std::fabs(dx)) touchPress_ = TouchPress::Scroll;
      else press = moved || SDL_GetTicks() - touchDownMs_ >= kTouchHoldMs;
      ++touchWaitFrames_;
      if (press) {
        touchPress_ = TouchPress::Pressed;
        io.MousePos = down;
        io.MouseDown[0] = true;
      } else {
        io.MouseDown[0] = false;
      }
      return;
    }
    case TouchPress::Scroll:
      io.MouseDown[0] = false;
      if (fingersDown_ == 0) touchPress_ = TouchPress::None;
      return;
    case TouchPress::Pressed:
      if (!io.MouseDown[0]) touchPress_ = TouchPress::None;  // released
      return;
  }
}

void ImGuiHost::beginFrame(const SyntheticInput* input) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  // The releases held back from the frame before (see keyUpsHeld_); this frame's wait for the next.
  for (const int key : keyUpsDue_) io.KeysDown[key] = false;
  if (!keyUpsDue_.empty()) {
    const SDL_Keymod mod = SDL_GetModState();
    io.KeyShift = (mod & KMOD_SHIFT) != 0;
    io.KeyCtrl = (mod & KMOD_CTRL) != 0;
    io.KeyAlt = (mod & KMOD_ALT) != 0;
    io.KeySuper = (mod & KMOD_GUI) != 0;
  }
  keyUpsDue_.swap(keyUpsHeld_);
  keyUpsHeld_.clear();
  keysDownSinceFrame_.clear();
  if (input) {
    io.MousePos = ImVec2(input->x, input->y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input->down[b];
    io.KeyCtrl = input->ctrl;
    io.KeyShift = input->shift;
    io.KeyAlt = input->alt;
    io.MouseWheel = input->wheel;
    if (input->text) io.AddInputCharactersUTF8(input->text);
  }
  // A press that arrives together with a jump of the pointer (a finger tap, a pen, a test's click)
  // is delivered one frame later: ImGui then sees the pointer over the widget first. Without that,
  // widgets that allow overlap (tabs) ignore a tap that follows a tap elsewhere, as they hover
  // only what was hovered the frame before.
  // Not while a menu or popup is open: a submenu opens on hover, and on a narrow screen it may open
  // under the finger, which the held press would then click.
  const bool jumped = (std::abs(io.MousePos.x - lastMousePos_[0]) > 1.0f || std::abs(io.MousePos.y - lastMousePos_[1]) > 1.0f) &&
                      !ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  const bool wasDown = lastMouseDown_[0] || lastMouseDown_[1] || lastMouseDown_[2];
  const bool touchPress = touchPress_ != TouchPress::None && !input;
  if (touchPress) settleTouchPress(io);
  for (int b = 0; b < 3; ++b) {
    if (heldPress_[b]) {
      io.MouseDown[b] = true;  // the held press, even if the finger is already up (a tap)
      heldPress_[b] = false;
    } else if (io.MouseDown[b] && !lastMouseDown_[b] && jumped && !input && !touchPress) {
      io.MouseDown[b] = false;
      heldPress_[b] = true;
    }
    lastMouseDown_[b] = io.MouseDown[b];
  }
  // A lifted finger points at nothing (SDL leaves its emulated mouse where the finger was, and
  // the button there would show its hover colour and tooltip until the next touch). Two frames
  // after the lift, once the tap's press and release have both been delivered.
  if (fingerLifted_ && !input && ++framesSinceLift_ > 2 && !wasDown && !heldPress_[0] && !heldPress_[1] &&
      !heldPress_[2] && !io.MouseDown[0] && !io.MouseDown[1] && !io.MouseDown[2])
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
  lastMousePos_[0] = io.MousePos.x;
  lastMousePos_[1] = io.MousePos.y;
  // Headless browsers under virtual time can report a zero step; ImGui asserts on it.
  if (!(io.DeltaTime > 0.0f)) io.DeltaTime = 1.0f / 60.0f;
  io.DeltaTime = std::min(io.DeltaTime, 0.25f);
  enableItemLabels();
  ImGui::NewFrame();
}

void ImGuiHost::endFrame() { ImGui::Render(); }

void ImGuiHost::draw() { ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData()); }

bool ImGuiHost::wantsTextInput() const { return ImGui::GetIO().WantTextInput; }

}  // namespace bl::ui
