// Small ImGui helpers shared by the panels (src/ui only). Everything that pushes onto an ImGui
// stack (style colours, disabled state) does it through a scope object, so a push and its pop
// can never come apart: a button that flips its own state between the two once popped a colour
// it had never pushed and corrupted ImGui's memory.
#pragma once
#include <imgui.h>

namespace bl::ui {

// Style colour pushed for the scope, when `on`.
class ScopedColor {
 public:
  ScopedColor(bool on, ImGuiCol which, const ImVec4& color) : on_(on) {
    if (on_) ImGui::PushStyleColor(which, color);
  }
  ~ScopedColor() {
    if (on_) ImGui::PopStyleColor();
  }
  ScopedColor(const ScopedColor&) = delete;
  ScopedColor& operator=(const ScopedColor&) = delete;

 private:
  const bool on_;
};

// Widgets disabled for the scope, when `disabled`.
class ScopedDisabled {
 public:
  explicit ScopedDisabled(bool disabled) { ImGui::BeginDisabled(disabled); }
  ~ScopedDisabled() { ImGui::EndDisabled(); }
  ScopedDisabled(const ScopedDisabled&) = delete;
  ScopedDisabled& operator=(const ScopedDisabled&) = delete;
};

// A button drawn in the active (selection red) colour while `active`.
inline bool activeButton(const char* label, bool active, const ImVec2& size = ImVec2(0, 0)) {
  ScopedColor color(active, ImGuiCol_Button, ImGui::GetStyle().Colors[ImGuiCol_ButtonActive]);
  return ImGui::Button(label, size);
}

// A button that switches *state on and off, shown active while on.
inline bool toggleButton(const char* label, bool* state, const ImVec2& size = ImVec2(0, 0)) {
  if (!activeButton(label, *state, size)) return false;
  *state = !*state;
  return true;
}

}  // namespace bl::ui
