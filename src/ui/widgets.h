// Small ImGui helpers shared by the panels (src/ui only). Everything that pushes onto an ImGui
// stack (style colours, disabled state) does it through a scope object, so a push and its pop
// can never come apart: a button that flips its own state between the two once popped a colour
// it had never pushed and corrupted ImGui's memory.
#pragma once
#include <imgui.h>

namespace bl::ui {

// The selection modes' command names and labels, by SelectMode, and the colour of an error.
inline const char* const kModeNames[6] = {"none", "vertex", "edge", "face", "body", "all"};
// Mode "none" selects nothing by a click (it leaves the selection as it is): its button says
// what a click then does. Clearing the selection is Select none (its own button).
inline const char* const kModeLabels[6] = {"Orbit", "Vertex", "Edge", "Face", "Body", "All"};
inline const ImVec4 kErrorColor(1.0f, 0.32f, 0.28f, 1.0f);

// The size of a button for `label`: at least 44 px wide for a finger (a short label such as
// "+X" would make it narrower than a fingertip), as wide as its label otherwise.
inline ImVec2 buttonSize(const char* label, bool finger) {
  if (!finger) return ImVec2(0, 0);
  const float text = ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
  return ImVec2(text < 44.0f ? 44.0f : text, 0);
}

// The next item on the same row when `width` of it still fits the window, else on the next row.
inline void sameLineIfFits(float width, float spacing = -1.0f) {
  const float gap = spacing >= 0 ? spacing : ImGui::GetStyle().ItemSpacing.x;
  if (ImGui::GetItemRectMax().x + gap + width <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine(0, gap);
}
inline float buttonWidth(const char* label) {
  return ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
}

// A hint (greyed text) wrapped at the window's edge rather than cut off there.
inline void hintText(const char* text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextWrapped("%s", text);
  ImGui::PopStyleColor();
}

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

// A style variable (a size) pushed for the scope, when `on`.
class ScopedStyleVar {
 public:
  ScopedStyleVar(bool on, ImGuiStyleVar which, const ImVec2& value) : on_(on) {
    if (on_) ImGui::PushStyleVar(which, value);
  }
  ~ScopedStyleVar() {
    if (on_) ImGui::PopStyleVar();
  }
  ScopedStyleVar(const ScopedStyleVar&) = delete;
  ScopedStyleVar& operator=(const ScopedStyleVar&) = delete;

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

// A button with a small down arrow after its label: it opens a list below itself.
inline bool dropdownButton(const char* label, bool active = false) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float arrow = ImGui::GetFontSize() * 0.55f;
  const ImVec2 text = ImGui::CalcTextSize(label, nullptr, true);
  ImGui::PushStyleVar(ImGuiStyleVar_ButtonTextAlign, ImVec2(0.0f, 0.5f));  // the label left, the arrow right
  const bool pressed = activeButton(label, active, ImVec2(text.x + 2 * style.FramePadding.x + arrow + style.ItemInnerSpacing.x, 0));
  ImGui::PopStyleVar();
  const ImVec2 max = ImGui::GetItemRectMax(), min = ImGui::GetItemRectMin();
  const float cx = max.x - style.FramePadding.x - arrow * 0.5f, cy = (min.y + max.y) * 0.5f;
  ImGui::GetWindowDrawList()->AddTriangleFilled(ImVec2(cx - arrow * 0.5f, cy - arrow * 0.25f), ImVec2(cx + arrow * 0.5f, cy - arrow * 0.25f),
                                                ImVec2(cx, cy + arrow * 0.35f), ImGui::GetColorU32(ImGuiCol_Text));
  return pressed;
}

}  // namespace bl::ui
