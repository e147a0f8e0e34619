// The editor window: frame layout, menus, dialogs, overlays, keys. The toolbars and the status
// bar are in toolbars.cpp, panels with tabs in panels.cpp, the 3D view's input in view_input.cpp.
#include "ui/editor_ui.h"
#include "ui/item_labels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <imgui.h>
#include <imgui_internal.h>  // the hovered id and current window, for delayed tooltips

#include "core/edit/commands.h"
#include "core/edit/paint.h"
#include "render/gl.h"
#include "ui/widgets.h"

namespace bl::ui {

namespace {
// What File > Open (and Ctrl+O) offers: every format with a reader (io/formats.cpp).
const char* const kOpenableFiles = ".brl,.obj,.glb,.gltf,.stl";
}  // namespace

std::string widgetRectsJson(const std::vector<WidgetRect>& rects) {
  Json out = Json::array();
  for (const WidgetRect& r : rects) {
    Json j = {{"id", r.id}, {"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}};
    j["layer"] = r.layer;
    if (r.popup) j["popup"] = true;
    if (r.cut) j["cut"] = true;
    if (r.partly) j["partly"] = true;
    if (r.disabled) j["disabled"] = true;
    if (!r.text.empty()) {
      j["text"] = r.text;
      j["textW"] = r.textW;
      j["room"] = r.room;
    }
    if (!r.field.empty()) {
      j["field"] = r.field;
      j["fieldW"] = r.fieldW > 0 ? r.fieldW : r.w;
      j["value"] = r.value;
    }
    out.push_back(std::move(j));
  }
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

EditorUi::EditorUi(Session& session, PlatformFiles files) : session_(session), files_(std::move(files)) {
  restoreExportChoices();
  previewSettings_.showGrid = false;
  previewSettings_.showAxes = false;
  previewCamera_.target = glm::vec3(0.5f);
  previewCamera_.distance = 2.3f;
  previewCamera_.yaw = 0.65f;
  previewCamera_.pitch = 0.45f;
}

EditorUi::~EditorUi() = default;

bool EditorUi::initGraphics(std::string& error) {
  if (!renderer_.init()) {
    error = renderer_.error();
    return false;
  }
  graphicsReady_ = true;
  return true;
}

void EditorUi::applyStyle(float uiScale) {
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.WindowBorderSize = 0.0f;
  style.FramePadding = ImVec2(6, 4);
  style.ItemSpacing = ImVec2(6, 5);
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.15f, 0.155f, 0.17f, 1.0f);
  style.Colors[ImGuiCol_Button] = ImVec4(0.26f, 0.28f, 0.32f, 1.0f);
  style.Colors[ImGuiCol_ButtonActive] = ImVec4(0.85f, 0.30f, 0.20f, 1.0f);  // the selection red, toned down
  if (uiScale != 1.0f) style.ScaleAllSizes(uiScale);
}

void EditorUi::applyFingerStyle() {
  applyStyle(1.0f);
  ImGuiStyle& style = ImGui::GetStyle();
  style.FramePadding = ImVec2(10, 14);  // 16 px text + 2 x 14: 44 px, Apple's and Google's minimum
  style.WindowPadding = ImVec2(10, 16);  // room for the first and last menu item's whole height
  style.ItemSpacing = ImVec2(8, 8);
  style.ItemInnerSpacing = ImVec2(8, 6);
  style.ScrollbarSize = 22;
  style.GrabMinSize = 24;
  style.TouchExtraPadding = ImVec2(2, 2);
}

FingerSpacing::FingerSpacing(bool on) : on_(on) {
  if (on_) ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(ImGui::GetStyle().ItemSpacing.x, 44.0f - ImGui::GetFontSize()));
}
FingerSpacing::~FingerSpacing() {
  if (on_) ImGui::PopStyleVar();
}

void EditorUi::applyControlSize() {
  const int want = fingerSized() ? 1 : 0;
  if (want == appliedFingerSized_) return;
  ImGuiIO& io = ImGui::GetIO();
  if (mouseFontScale_ == 0) mouseFontScale_ = io.FontGlobalScale;
  if (want) applyFingerStyle();
  else applyStyle(1.0f);
  io.FontGlobalScale = mouseFontScale_ * (want ? 16.0f / 14.0f : 1.0f);
  appliedFingerSized_ = want;
}

// ---------------------------------------------------------------- helpers

void EditorUi::record(const char* id, float textInset) {
  // Only the part that can be seen (and clicked): a panel scrolled or too short for its
  // content clips its widgets, and a widget out of sight is left out of the list.
  // A popup's first frame is laid out unseen (ImGui measures it there): nothing to tap yet.
  const ImGuiWindow* window = ImGui::GetCurrentWindow();
  if (window->HiddenFramesCannotSkipItems > 0 || window->HiddenFramesCanSkipItems > 0) return;
  const ImVec2 itemMin = ImGui::GetItemRectMin(), itemMax = ImGui::GetItemRectMax();
  const ImVec2 clipMin = ImGui::GetWindowDrawList()->GetClipRectMin(), clipMax = ImGui::GetWindowDrawList()->GetClipRectMax();
  const ImVec2 a(std::max(itemMin.x, clipMin.x), std::max(itemMin.y, clipMin.y));
  const ImVec2 b(std::min(itemMax.x, clipMax.x), std::min(itemMax.y, clipMax.y));
  if (b.x - a.x < 2.0f || b.y - a.y < 2.0f) return;
  WidgetRect r{id, a.x, a.y, b.x - a.x, b.y - a.y};
  r.window = ImGui::GetCurrentWindow()->RootWindow->ID;
  r.cut = itemMin.x < clipMin.x - 0.5f || itemMax.x > clipMax.x + 0.5f;
  r.partly = itemMin.y < clipMin.y - 0.5f || itemMax.y > clipMax.y + 0.5f;
  r.disabled = (ImGui::GetItemFlags() & ImGuiItemFlags_Disabled) != 0;
  // The label ImGui drew inside it (a checkbox, menu or menu item is sized to its label).
  const ItemLabel& label = lastItemLabel();
  if (label.id == ImGui::GetItemID() && !label.text.empty() && !label.sizedToText) {
    if (textInset < 0) textInset = ImGui::GetStyle().FramePadding.x;
    r.text = label.text;
    r.textW = ImGui::CalcTextSize(label.text.c_str()).x;
    r.room = itemMax.x - itemMin.x - 2 * textInset;
  }
  rects_.push_back(std::move(r));
}

void EditorUi::recordText(const char* id, const char* text, float room) {
  const size_t before = rects_.size();
  record(id);
  noteShownText(before, text, room);
}

void EditorUi::noteShownText(size_t rectsBefore, const char* text, float room) {
  if (rects_.size() == rectsBefore) return;  // out of sight: not recorded
  rects_.back().text = text;
  rects_.back().textW = ImGui::CalcTextSize(text, nullptr, true).x;
  rects_.back().room = room;
}

namespace {
// The windows that take the pointer, back to front as ImGui draws them (a child is drawn with
// its root): ImGui's own order, which decides what a click reaches.
std::vector<ImGuiWindow*> windowsBackToFront() {
  std::vector<ImGuiWindow*> out;
  for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
    if (!w->WasActive || w->Hidden || w->RootWindow != w || (w->Flags & ImGuiWindowFlags_NoMouseInputs)) continue;
    out.push_back(w);
  }
  return out;
}
}  // namespace

std::vector<WidgetRect> EditorUi::widgetRectsWithLayers() const {
  const std::vector<ImGuiWindow*> windows = windowsBackToFront();
  std::vector<WidgetRect> out = lastRects_;
  for (WidgetRect& r : out) {
    for (size_t i = 0; i < windows.size(); ++i) {
      if (windows[i]->ID != r.window) continue;
      r.layer = int(i);
      r.popup = (windows[i]->Flags & (ImGuiWindowFlags_Popup | ImGuiWindowFlags_Modal)) != 0;
    }
  }
  return out;
}

// The windows that take input, back to front (tests: what lies over what).
Json EditorUi::windowsJson() const {
  Json out = Json::array();
  for (const ImGuiWindow* w : windowsBackToFront()) {
    const ImRect r = w->OuterRectClipped;
    out.push_back({{"name", w->Name}, {"x", r.Min.x}, {"y", r.Min.y}, {"w", r.GetWidth()}, {"h", r.GetHeight()},
                   {"popup", (w->Flags & (ImGuiWindowFlags_Popup | ImGuiWindowFlags_Modal)) != 0}});
  }
  return out;
}

unsigned EditorUi::windowAt(float x, float y) const {
  const std::vector<ImGuiWindow*> windows = windowsBackToFront();
  for (auto it = windows.rbegin(); it != windows.rend(); ++it) {
    const ImRect r = (*it)->OuterRectClipped;
    if (x >= r.Min.x && x < r.Max.x && y >= r.Min.y && y < r.Max.y) return (*it)->ID;
  }
  return 0;
}

bool EditorUi::beginList(const char* label, const char* id, const char* shown, int flags) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float arrow = (flags & ImGuiComboFlags_NoArrowButton) ? 0.0f : ImGui::GetFrameHeight();
  const float room = ImGui::CalcItemWidth() - arrow - 2 * style.FramePadding.x;
  // A finger's rows are taller: the list takes the screen's height before it scrolls.
  if (fingerSized()) flags |= ImGuiComboFlags_HeightLargest;
  const bool open = ImGui::BeginCombo(label, shown, flags);
  recordText(id, shown, room);
  return open;
}

bool EditorUi::listRow(const char* label, bool selected, const char* id) {
  const FingerSpacing spacing(fingerSized());
  const bool chosen = ImGui::Selectable(label, selected);
  const float inset = 0.5f * ImGui::GetStyle().ItemSpacing.x;  // a row's text sits half a spacing in
  const size_t before = rects_.size();
  record(id, inset);
  // A row's highlight may pass under the list's rim: it is cut only where its text is.
  if (rects_.size() > before)
    rects_.back().cut = ImGui::GetItemRectMin().x + inset + rects_.back().textW > ImGui::GetWindowDrawList()->GetClipRectMax().x + 0.5f;
  if (selected) ImGui::SetItemDefaultFocus();
  return chosen;
}

void EditorUi::endList() { ImGui::EndCombo(); }

const WidgetRect* EditorUi::fieldAt(float x, float y) const {
  const unsigned top = windowAt(x, y);
  for (const WidgetRect& r : lastRects_) {
    const float w = r.fieldW > 0 ? r.fieldW : r.w;
    if (!r.field.empty() && !r.disabled && r.window == top && x >= r.x && x < r.x + w && y >= r.y && y < r.y + r.h) return &r;
  }
  return nullptr;
}

void EditorUi::recordField(const char* id, const char* kind, std::string value, float fieldW) {
  const size_t before = rects_.size();
  record(id);
  if (rects_.size() == before) return;  // out of sight
  rects_.back().field = kind;
  rects_.back().fieldW = fieldW > 0 ? std::min(fieldW, rects_.back().w) : 0;
  rects_.back().value = std::move(value);
}

bool EditorUi::takeFieldEdit(const char* id, std::string& text, FieldEnd& end) {
  const auto it = fieldEdits_.find(id);
  if (it == fieldEdits_.end()) return false;
  text = std::move(it->second.text);
  end = it->second.end;
  fieldEdits_.erase(it);
  // ImGui's own editing of the field (begun by the same tap) gives way to the page's, which
  // would otherwise keep ImGui's copy of the text and write it back.
  if (ImGui::GetIO().WantTextInput) ImGui::ClearActiveID();
  return true;
}

bool EditorUi::takeTypedFloat(const char* id, std::optional<float>& typed, FieldEnd& end) {
  std::string text;
  if (!takeFieldEdit(id, text, end)) return false;
  char* stop = nullptr;
  const float v = std::strtof(text.c_str(), &stop);
  typed = stop != text.c_str() && std::isfinite(v) ? std::optional<float>(v) : std::nullopt;
  return true;
}

bool EditorUi::intField(const char* label, const char* id, int* value, bool count) {
  std::string text;
  FieldEnd end = FieldEnd::Typing;
  bool changed = false;
  if (takeFieldEdit(id, text, end)) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (end != text.c_str()) changed = *value != int(v), *value = int(std::clamp(v, -2147483647L, 2147483647L));
  }
  ImGui::PushID(id);
  changed |= ImGui::InputInt(label, value, 0, 0);
  ImGui::PopID();
  recordField(id, count ? "count" : "int", std::to_string(*value));
  return changed;
}

bool EditorUi::floatField(const char* label, const char* id, float* value, float step, float stepFast, const char* format) {
  std::optional<float> typed;
  FieldEnd end = FieldEnd::Typing;
  bool changed = false;
  if (takeTypedFloat(id, typed, end) && typed) changed = *value != *typed, *value = *typed;
  // The text part is what the steppers (two square buttons) and the label leave.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float textW = ImGui::CalcItemWidth() - 2 * (ImGui::GetFrameHeight() + style.ItemInnerSpacing.x);
  ImGui::PushID(id);
  changed |= ImGui::InputFloat(label, value, step, stepFast, format);
  ImGui::PopID();
  char shown[32];
  std::snprintf(shown, sizeof shown, format, *value);
  recordField(id, "float", shown, textW);
  return changed;
}

bool EditorUi::valueSlider(const char* label, const char* id, int type, void* value, const void* min,
                           const void* max, const char* format) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float frameW = ImGui::CalcItemWidth();
  const bool changed = ImGui::SliderScalar(label, type, value, min, max, "", ImGuiSliderFlags_AlwaysClamp);
  // Where the handle is (ImGui's layout: the grab's travel is the frame less 2 px a side).
  const double v = type == ImGuiDataType_Float ? *static_cast<float*>(value) : *static_cast<int*>(value);
  const double lo = type == ImGuiDataType_Float ? *static_cast<const float*>(min) : *static_cast<const int*>(min);
  const double hi = type == ImGuiDataType_Float ? *static_cast<const float*>(max) : *static_cast<const int*>(max);
  const float t = hi > lo ? float((v - lo) / (hi - lo)) : 0.0f;
  const ImVec2 a = ImGui::GetItemRectMin(), b(a.x + frameW, ImGui::GetItemRectMax().y);
  const float grabW = type == ImGuiDataType_Float ? style.GrabMinSize
                                                  : std::max((frameW - 4.0f) / float(hi - lo + 1), style.GrabMinSize);
  const float grabX = a.x + 2.0f + t * (frameW - 4.0f - grabW);
  char text[32];
  if (type == ImGuiDataType_Float) std::snprintf(text, sizeof text, format, *static_cast<float*>(value));
  else std::snprintf(text, sizeof text, format, *static_cast<int*>(value));
  const ImVec2 size = ImGui::CalcTextSize(text);
  // The side of the handle with more room.
  const float leftRoom = grabX - a.x - style.FramePadding.x, rightRoom = b.x - (grabX + grabW) - style.FramePadding.x;
  const float x = leftRoom >= rightRoom ? a.x + std::max(style.FramePadding.x, 0.5f * (leftRoom + style.FramePadding.x - size.x))
                                        : grabX + grabW + std::max(0.0f, 0.5f * (rightRoom - size.x));
  ImGui::GetWindowDrawList()->AddText(ImVec2(x, 0.5f * (a.y + b.y - size.y)), ImGui::GetColorU32(ImGuiCol_Text), text);
  const size_t before = rects_.size();
  record(id);
  noteShownText(before, text, std::max(leftRoom, rightRoom));
  if (rects_.size() > before) rects_.back().w = std::min(rects_.back().w, frameW);  // the part a press moves (its label follows)
  return changed;
}

bool EditorUi::factorField(const char* label, const char* id, float* value) {
  std::optional<float> typed;
  FieldEnd end = FieldEnd::Typing;
  bool done = false;
  if (takeTypedFloat(id, typed, end)) {
    if (typed) *value = std::clamp(*typed, 0.0f, 1.0f);
    done = end != FieldEnd::Typing;
  }
  ImGui::PushID(id);
  ImGui::DragFloat(label, value, 0.005f, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  ImGui::PopID();
  done |= ImGui::IsItemDeactivatedAfterEdit();
  char shown[16];
  std::snprintf(shown, sizeof shown, "%.2f", *value);
  const size_t before = rects_.size();
  recordField(id, "float", shown);
  noteShownText(before, shown, ImGui::GetItemRectSize().x - 2 * ImGui::GetStyle().FramePadding.x);  // centred in its frame
  return done;
}

bool EditorUi::textField(const char* label, const char* id, char* buffer, size_t size, bool enterReturns, int inputFlags) {
  std::string text;
  FieldEnd end = FieldEnd::Typing;
  const bool edited = takeFieldEdit(id, text, end);
  if (edited) std::snprintf(buffer, size, "%s", text.c_str());
  ImGui::PushID(id);
  const bool enter = ImGui::InputText(label, buffer, size, inputFlags | (enterReturns ? ImGuiInputTextFlags_EnterReturnsTrue : 0));
  ImGui::PopID();
  recordField(id, "text", buffer);
  // With enterReturns only Enter acts (a dialog acts on its button or Enter, never on a tap
  // elsewhere that ended the typing); without, every change counts.
  return enter || (edited && (end == FieldEnd::Enter || !enterReturns));
}

void EditorUi::tipText(const char* text) {
  if (!ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) return;
  hoverTip_ = text;
  showDelayedTooltip();
}

void EditorUi::tip(const char* commandName) {
  if (!ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) return;
  if (const CommandInfo* info = findCommand(commandName)) {
    hoverTip_ = info->help;
    if (info->shortcut[0]) hoverTip_ += std::string("   [") + info->shortcut + "]";
    showDelayedTooltip();
  }
}

void EditorUi::showDelayedTooltip() {
  // The status bar shows the tip at once; a tooltip follows after a moment of rest, except in
  // menus (their items say what they do) and while a mouse button is down.
  // The rest is timed by the clock, not by ImGui's hover timer: an idle editor draws no frames
  // (app.cpp), so it asks for one at the moment the tooltip is due (msUntilTimedFrame).
  const ImGuiContext& g = *ImGui::GetCurrentContext();
  const bool inPopup = g.CurrentWindow && (g.CurrentWindow->Flags & ImGuiWindowFlags_Popup);
  if (inPopup || ImGui::IsAnyMouseDown()) return;
  // The item is known by its id and its tip (a text has no id).
  const size_t item = std::hash<std::string>{}(hoverTip_) ^ g.HoveredId;
  tooltipAsked_ = true;
  if (item != tooltipItem_) {
    tooltipItem_ = item;
    tooltipHover_.lapMs();
  }
  const double left = kTooltipDelayMs - tooltipHover_.elapsedMs();
  if (left <= 0) {
    ImGui::SetTooltip("%s", hoverTip_.c_str());
    tooltipShown_ = hoverTip_;
  } else
    timedFrameMs_ = timedFrameMs_ < 0 ? left : std::min(timedFrameMs_, left);
}

const char* EditorUi::shortcut(const char* commandName) const {
  const CommandInfo* info = findCommand(commandName);
  return info && info->shortcut[0] ? info->shortcut : nullptr;
}

void EditorUi::toggleBuildMode() {
  buildMode_ = !buildMode_;
  if (buildMode_) {
    endStroke();
    paintTool_ = PaintTool::None;
  }
  // On a touch screen the hints name the buttons, not keys a tablet has no way to press.
  setStatus(!buildMode_       ? "Build mode off"
            : touchScreen_ ? "Build mode: tap a face to place a cube against it (tap Build to leave)"
                           : "Build mode: click a face to place a cube against it (B to leave)");
}

namespace {
const char* paintToolName(EditorUi::PaintTool t) {
  switch (t) {
    case EditorUi::PaintTool::Brush: return "brush";
    case EditorUi::PaintTool::Fill: return "fill";
    case EditorUi::PaintTool::Eyedropper: return "eyedropper";
    default: return "none";
  }
}
}  // namespace

void EditorUi::togglePaintTool(PaintTool tool) {
  endStroke();
  paintTool_ = paintTool_ == tool ? PaintTool::None : tool;
  if (paintTool_ != PaintTool::None) buildMode_ = false;
  switch (paintTool_) {
    case PaintTool::Brush:
      setStatus(touchScreen_ ? "Paint: one finger paints the faces it passes over, two fingers orbit and zoom (tap Paint to leave)"
                             : "Paint: drag over faces to colour them; right or middle drag orbits (P to leave)");
      break;
    case PaintTool::Fill:
      setStatus(touchScreen_ ? "Fill: tap a face to colour it and the faces of its colour joined to it (tap Fill to leave)"
                             : "Fill: click a face to colour it and the faces of its colour joined to it (Shift+P to leave)");
      break;
    case PaintTool::Eyedropper:
      setStatus(touchScreen_ ? "Eyedropper: tap a face to take its colour (tap Pick to leave)"
                             : "Eyedropper: click a face to take its colour (I to leave)");
      break;
    default: setStatus("Paint tools off"); break;
  }
}

// A warning (red) stays until the next success; the tip of the control under the pointer comes
// before an info message.
const std::string& EditorUi::shownStatus() const { return statusError_ || hoverTip_.empty() ? status_ : hoverTip_; }

bool EditorUi::dialogOpen() const {
  return ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel) || showShortcuts_ || showAbout_;
}

void EditorUi::setStatus(const std::string& text, bool isError) {
  status_ = text;
  statusError_ = isError;
}

Json EditorUi::run(const Json& command) {
  Json result = session_.run(command);
  followSessionReport();
  return result;
}

void EditorUi::scrollPanelByFinger(const Finger& now, const Finger& before) {
  // The window under the finger when the drag began (or the nearest one around it that can
  // scroll): it keeps scrolling when the finger leaves it, as a list does.
  ImGuiWindow* w = gesture_.scrollWindow ? ImGui::FindWindowByID(gesture_.scrollWindow) : nullptr;
  if (!w) {
    w = ImGui::GetCurrentContext()->HoveredWindow;
    while (w && w->ScrollMax.y <= 0.0f && (w->Flags & ImGuiWindowFlags_ChildWindow)) w = w->ParentWindow;
    if (!w || w->ScrollMax.y <= 0.0f) return;
    gesture_.scrollWindow = w->ID;
  }
  ImGui::SetScrollY(w, std::clamp(w->Scroll.y - (now.y - before.y), 0.0f, w->ScrollMax.y));
  // The press that began the drag is no click: the widget under it lets go.
  ImGui::ClearActiveID();
}

void EditorUi::followSessionReport() {
  // The Session reports every command and load, whoever ran it (this UI, the JS API, the embed
  // protocol): the status bar says what the last one did, or why it failed (red).
  const Session::Report& r = session_.lastReport();
  if (r.serial == shownReport_) return;
  shownReport_ = r.serial;
  if (!r.text.empty() || r.isError) setStatus(r.text, r.isError);
}

void EditorUi::frameModel() {
  // A model whose surface is still being built is framed once it is whole (its bounds are not
  // known before).
  if (editor().phase() == Phase::Modelling && !editor().surfaceReady()) {
    const Stopwatch step;
    const bool built = editor().stepSurface(surfaceBuildBudgetMs_);
    stepWorkMs_ += step.elapsedMs();  // (an open's first step counts as its frame's)
    stepWork_ = stepWorkNow();
    if (!built) {
      frameWhenBuilt_ = true;
      return;
    }
  }
  syncMainView();
  camera_.viewport = glm::vec2(viewRect_.w, viewRect_.h) * pixelScale_;
  if (mainView_.hasGeometry())
    camera_.frame(mainView_.bboxMin(), mainView_.bboxMax());
  else
    camera_.frame(glm::vec3(-2.0f, 0.0f, -2.0f), glm::vec3(2.0f, 1.0f, 2.0f));
}

// An edit of an empty model (or of one far smaller: the first cube, then a batch floor) that
// puts cubes out of the view frames the model; a model that only grew a little, or is still in
// view, keeps the user's camera.
void EditorUi::frameIfOutgrown() {
  const uint64_t revision = editor().revision();
  if (revision == outgrowRevision_ || editor().phase() != Phase::Modelling || !editor().surfaceReady() || viewRect_.w <= 1) return;
  outgrowRevision_ = revision;
  const bool has = mainView_.hasGeometry();
  const float size = has ? glm::length(mainView_.bboxMax() - mainView_.bboxMin()) : 0.0f;
  const float before = outgrowSize_;
  outgrowSize_ = size;
  if (!has || size <= std::max(before, 0.5f) * 3.0f) return;
  camera_.viewport = glm::vec2(viewRect_.w, viewRect_.h) * pixelScale_;
  const glm::mat4 clip = camera_.projection() * camera_.view();
  const glm::vec3 lo = mainView_.bboxMin(), hi = mainView_.bboxMax();
  bool outside = false;
  for (int corner = 0; corner < 8 && !outside; ++corner) {
    const glm::vec4 p = clip * glm::vec4(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z, 1.0f);
    outside = p.w <= 0.0f || std::fabs(p.x) > p.w || std::fabs(p.y) > p.w;
  }
  if (outside) frameModel();
}

void EditorUi::frameSelection() {
  mainView_.sync(session_.editor);
  glm::vec3 lo, hi;
  if (!mainView_.selectionBounds(lo, hi)) return frameModel();
  camera_.viewport = glm::vec2(viewRect_.w, viewRect_.h) * pixelScale_;
  camera_.frame(lo - glm::vec3(0.5f), hi + glm::vec3(0.5f));  // a little room around a single face
}

Json EditorUi::openBytes(const std::string& name, std::vector<uint8_t> bytes) {
  Json result = session_.load(std::move(bytes), name);
  if (result.value("ok", false)) {
    const size_t slash = name.find_last_of("/\\");
    setStatus("Opened " + (slash == std::string::npos ? name : name.substr(slash + 1)));
    frameModel();
  } else {
    setStatus("Open " + name + ": " + result.value("error", std::string("failed")), true);
  }
  return result;
}

Json EditorUi::exportAs(const std::string& format) {
  ExportRequest request = requestWithChoices(format);
  // Saving .brl in the modelling phase keeps the cubes (type 1), whatever level is shown.
  if (format == "brl" && editor().phase() == Phase::Modelling) request.subdiv = 0;
  return exportRequest(request);
}

Json EditorUi::exportRequest(const ExportRequest& request) {
  // A big export (a big model, a high level) is written in the background where the platform
  // can; .brl files stay at once: saving marks the work saved, which must not wait.
  // The size is estimated first: the job copies the whole model, which a small export or a
  // refused one need not pay for.
  if (files_.startExport && request.format != "brl" && session_.exportFaces(request) >= kBackgroundExportFaces) {
    if (backgroundExport_.active) {
      const std::string error = "an export is being written; wait for it or cancel it first";
      setStatus("Export " + request.format + ": " + error, true);
      return {{"ok", false}, {"error", error}};
    }
    Result<ExportJob> job = session_.exportJob(request);
    if (!job.ok()) {
      setStatus("Export " + request.format + ": " + job.error(), true);
      return {{"ok", false}, {"error", job.error()}};
    }
    const std::string name = io::shortName(*io::formatById(request.format));
    backgroundExport_ = {true, name, "Starting", 0.0};
    files_.startExport(packExportJob(*job));
    setStatus("Exporting " + name + " in the background ...");
    return {{"ok", true}, {"background", true}};
  }
  auto files = session_.exportFiles(request);
  if (!files.ok()) {
    setStatus("Export " + request.format + ": " + files.error(), true);
    return {{"ok", false}, {"error", files.error()}};
  }
  Json names = Json::array();
  std::string message;
  for (const io::OutputFile& f : files.value()) {
    names.push_back(f.name);
    const std::string said = files_.save ? files_.save(f.name, f.bytes) : f.name;
    message += (message.empty() ? "" : ", ") + said;
  }
  setStatus("Saved " + message);
  return {{"ok", true}, {"files", names}};
}

void EditorUi::backgroundExportProgress(const std::string& stage, double fraction) {
  if (!backgroundExport_.active) return;
  backgroundExport_.stage = stage;
  backgroundExport_.fraction = std::clamp(fraction, 0.0, 1.0);
}

void EditorUi::backgroundExportDone(const std::string& message, bool isError) {
  if (!backgroundExport_.active) return;
  backgroundExport_.active = false;
  // A report like a command's: edits made meanwhile do not hide it.
  session_.report(message, isError);
  followSessionReport();
}

void EditorUi::cancelBackgroundExport() {
  if (!backgroundExport_.active) return;
  if (files_.cancelExport) files_.cancelExport();
  backgroundExport_.active = false;
  setStatus("Export " + backgroundExport_.format + " cancelled: nothing was saved");
}

void EditorUi::saveDocument() { exportAs("brl"); }

void EditorUi::newDocument() {
  session_.newModel();
  setStatus("New model");
  frameModel();
}

void EditorUi::openDialog(const char* accept) {
  if (files_.pick) {
    files_.pick(accept, [this](std::string name, std::vector<uint8_t> bytes) { openBytes(name, std::move(bytes)); });
  } else {
    openAccept_ = accept;
    wantOpenPath_ = true;
  }
}

// ---------------------------------------------------------------- frame

void EditorUi::build() {
  ImGuiIO& io = ImGui::GetIO();
  pixelScale_ = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;
  rects_.clear();
  hoverTip_.clear();
  layoutSettling_ = false;
  timedFrameMs_ = -1;
  tooltipShown_.clear();
  if (!tooltipAsked_) tooltipItem_ = 0;  // nothing with a tip was under the pointer last frame
  tooltipAsked_ = false;
  applyControlSize();  // from the next frame on (the font's size is fixed for this one)
  // A phone (either way up) or a small window: nothing fits beside the view.
  compact_ = io.DisplaySize.x < 700.0f || io.DisplaySize.y < 500.0f;
  // Finger-sized controls at full width would take three or four toolbar rows of a tablet's
  // height: a finger gets the phone's one row of lists everywhere.
  rowOfLists_ = compact_ || fingerSized();
  if (!compact_) undoInToolbar_ = touchScreen_;  // (a phone's menu bar may have room for them)

  followSessionReport();
  if (closeDialogs_) {
    closeDialogs_ = false;
    showShortcuts_ = showAbout_ = false;
    if (ImGui::GetCurrentContext()->OpenPopupStack.Size > 0) ImGui::ClosePopupToLevel(0, true);
  }
  // A big model's new surface is built and sent to the GPU a frame's share at a time (the
  // progress shows over the view); the view keeps showing the last one until it is whole.
  surfaceBuildBudgetMs_ = stepBudgetMs(betweenFrames_.lapMs());
  stepWorkMs_ = 0;
  stepWork_ = stepWorkNow();
  if (session_.editor.phase() == Phase::Modelling) {
    if (!session_.editor.surfaceReady()) {
      // The frame-time overlay counts the build, over all its frames, as the mesh stage.
      const Stopwatch step;
      session_.editor.stepSurface(surfaceBuildBudgetMs_);
      surfaceBuildMs_ += step.elapsedMs();
      stepWorkMs_ += step.elapsedMs();
    }
    if (frameWhenBuilt_ && session_.editor.surfaceReady()) {
      frameWhenBuilt_ = false;
      frameModel();
    }
  }
  // The painting tools work on cubes: post-processing (or its undo) turns them off.
  if (session_.editor.phase() != Phase::Modelling && paintTool_ != PaintTool::None) {
    endStroke();
    paintTool_ = PaintTool::None;
  }
  syncMainView();
  noteEditTimes();
  if (!framedOnce_ && viewRect_.w > 1) {
    framedOnce_ = true;
    frameModel();
  }
  frameIfOutgrown();

  // The mirror plane hovered in a menu last frame is drawn in the view this frame.
  mirrorPreviewShown_ = mirrorPreview_;
  mirrorPreview_ = {};

  menuBar();
  toolbars();
  layout();
  viewWindow();
  sidePanel();
  statusBar();
  dialogs();

  lastRects_.swap(rects_);
}

void EditorUi::recoverFromFailedFrame(const std::string& message) {
  ImGuiContext* g = ImGui::GetCurrentContext();
  if (g && g->WithinFrameScope) {
    ImGui::ErrorCheckEndFrameRecover(nullptr);  // the windows and style pushes left open
    ImGui::EndFrame();
  }
  drag_ = Drag::None;
  setStatus(message, true);
}

void EditorUi::layout() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float top = toolbarBottom_, height = std::max(display.y - toolbarBottom_ - statusHeight_, 1.0f);
  viewRect_ = {0, top, display.x, height};
  if (!compact_) {
    // The side panel on the right. Wider for a finger: its controls are larger and the face
    // table needs the room.
    const float panelWidth = fingerSized() ? std::min(420.0f, std::max(330.0f, display.x * 0.32f))
                                           : std::min(360.0f, std::max(260.0f, display.x * 0.28f));
    viewRect_.w = std::max(display.x - panelWidth, 1.0f);
    panelRect_ = {viewRect_.w, top, display.x - viewRect_.w, height};
  } else if (!panelOpen_) {
    panelRect_ = {display.x, top, 0, 0};  // folded away: the view has the whole screen
  } else if (display.y >= display.x) {
    // Portrait: a bottom sheet under the view, about half the height.
    const float sheet = std::round(height * 0.5f);
    viewRect_.h = std::max(height - sheet, 1.0f);
    panelRect_ = {0, top + viewRect_.h, display.x, sheet};
  } else {
    // Landscape: a drawer on the right.
    const float drawer = std::clamp(display.x * 0.45f, std::min(280.0f, display.x), 380.0f);
    viewRect_.w = std::max(display.x - drawer, 1.0f);
    panelRect_ = {viewRect_.w, top, display.x - viewRect_.w, height};
  }
}

void EditorUi::menuBar() {
  if (!ImGui::BeginMainMenuBar()) return;
  // For a finger, menu entries (and the menus' items) are 44 px high: the spacing is part of an
  // entry's hit area.
  const FingerSpacing spacing(fingerSized());
  // A phone's menu bar also carries Undo, Redo and Panel: its entries sit closer.
  const ScopedStyleVar closer(compact_, ImGuiStyleVar_ItemSpacing, ImVec2(5.0f, ImGui::GetStyle().ItemSpacing.y));
  const bool modelling = editor().phase() == Phase::Modelling;
  const bool hasSelection = !editor().selection().empty();

  const bool fileOpen = ImGui::BeginMenu("File");
  record("menu.File");
  if (fileOpen) {
    if (ImGui::MenuItem("New", shortcut("new"))) newDocument();
    record("file.new");
    tip("new");
    if (ImGui::MenuItem("Open...", "Ctrl+O")) openDialog(kOpenableFiles);
    record("file.open");
    tipText("Open a .brl model, or an .obj, .glb, .gltf or .stl mesh (for post-processing)");
    if (ImGui::MenuItem("Save .brl", "Ctrl+S")) saveDocument();
    record("file.save");
    tipText("Save the model as <name>.brl");
    if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) {
      std::snprintf(nameField_, sizeof nameField_, "%s", session_.documentName.c_str());
      wantSaveAs_ = true;
    }
    record("file.save_as");
    tipText("Save the model under a new name");
    ImGui::Separator();
    if (ImGui::MenuItem("Import mesh...")) openDialog(".obj,.glb,.gltf,.stl");
    record("file.import_obj");
    tipText("Open an OBJ, glTF or STL mesh for post-processing");
    if (ImGui::MenuItem("Export...")) wantExport_ = true;
    record("file.export_dialog");
    tipText("Export with a choice of format, level, size, up axis and the selection only");
    const bool exportOpen = ImGui::BeginMenu("Export");
    record("file.export");
    if (exportOpen) {
      if (ImGui::MenuItem("OBJ + MTL")) exportAs("obj");
      record("file.export_obj");
      tipText("Wavefront OBJ with its material library (colours)");
      if (ImGui::MenuItem("STL")) exportAs("stl");
      record("file.export_stl");
      tipText("Binary STL for 3D printing: +Z up, one cube = 1 mm unless File > Export... says otherwise");
      if (ImGui::MenuItem("3MF")) exportAs("3mf");
      record("file.export_3mf");
      tipText("3MF for 3D printing: +Z up, one cube = 1 mm unless File > Export... says otherwise, with the face colours");
      if (ImGui::MenuItem("GLB")) exportAs("glb");
      record("file.export_glb");
      tipText("glTF binary with vertex colours: Blender, three.js, model viewers");
      ImGui::EndMenu();
    }
    if (files_.copyLink) {
      if (ImGui::MenuItem("Copy link")) files_.copyLink();
      record("file.copy_link");
      tipText("Copy a link that opens this model (the model travels in the link: small models only)");
    }
    ImGui::EndMenu();
  }

  const bool editOpen = ImGui::BeginMenu("Edit");
  record("menu.Edit");
  if (editOpen) {
    const std::string undoText = "Undo " + editor().undoLabel(), redoText = "Redo " + editor().redoLabel();
    if (ImGui::MenuItem(editor().canUndo() ? undoText.c_str() : "Undo", shortcut("undo"), false, editor().canUndo()))
      run({{"op", "undo"}});
    record("edit.undo");
    tip("undo");
    if (ImGui::MenuItem(editor().canRedo() ? redoText.c_str() : "Redo", "Ctrl+Shift+Z / Ctrl+Y", false, editor().canRedo()))
      run({{"op", "redo"}});
    record("edit.redo");
    tip("redo");
    ImGui::Separator();
    if (ImGui::MenuItem("Extrude", shortcut("extrude"), false, modelling && hasSelection)) run({{"op", "extrude"}});
    record("edit.extrude");
    tip("extrude");
    if (ImGui::MenuItem("Delete", shortcut("delete"), false, modelling && hasSelection)) run({{"op", "delete"}});
    record("edit.delete");
    tip("delete");
    const bool mirrorOpen = ImGui::BeginMenu("Mirror", modelling && hasSelection);
    record("edit.mirror");
    if (mirrorOpen) {
      mirrorMenu("edit.mirror_");
      ImGui::EndMenu();
    }
    const bool entityOpen = ImGui::BeginMenu("Entity cube", modelling && hasSelection);
    record("edit.entity");
    if (entityOpen) {
      entityCubeItems("edit.entity_");
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Select all", shortcut("selectAll"))) run({{"op", "selectAll"}});
    record("edit.select_all");
    tip("selectAll");
    if (ImGui::MenuItem("Select none", shortcut("selectNone"))) run({{"op", "selectNone"}});
    record("edit.select_none");
    tip("selectNone");
    const bool symmetryOpen = ImGui::BeginMenu("Symmetry", modelling);
    record("edit.symmetry");
    if (symmetryOpen) {
      symmetryControls("edit.symmetry_");
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Build mode", "B", buildMode_, modelling)) toggleBuildMode();
    record("edit.build_mode");
    tipText("Click a face to place a cube against it (Minecraft-like)");
    ImGui::Separator();
    paintToolItems();
    ImGui::EndMenu();
  }

  const bool viewOpen = ImGui::BeginMenu("View");
  record("menu.View");
  if (viewOpen) {
    using render::DrawMode;
    if (ImGui::MenuItem("Solid", nullptr, settings_.mode == DrawMode::Solid)) settings_.mode = DrawMode::Solid;
    record("view.solid");
    if (ImGui::MenuItem("Wireframe", nullptr, settings_.mode == DrawMode::Wireframe)) settings_.mode = DrawMode::Wireframe;
    record("view.wireframe");
    tipText("Edges only; a rectangle selects hidden elements too");
    if (ImGui::MenuItem("Bounding box", nullptr, settings_.mode == DrawMode::BoundingBox)) settings_.mode = DrawMode::BoundingBox;
    record("view.bbox");
    ImGui::Separator();
    ImGui::MenuItem("Grid", nullptr, &settings_.showGrid);
    record("view.grid");
    ImGui::MenuItem("Axes", nullptr, &settings_.showAxes);
    record("view.axes");
    ImGui::MenuItem("Cube edges (black)", nullptr, &settings_.showCubeEdges);
    record("view.cube_edges");
    ImGui::MenuItem("Subdivision edges (orange)", nullptr, &settings_.showSubdivEdges);
    record("view.subdiv_edges");
    ImGui::Separator();
    if (ImGui::MenuItem("Frame selection", "F")) frameSelection();
    record("view.frame");
    tipText("Centre the view on the selection (or the whole model when nothing is selected)");
    if (ImGui::MenuItem("Frame whole model")) frameModel();
    record("view.frame_all");
    if (ImGui::MenuItem("Swap main and preview", nullptr, swapped_)) swapped_ = !swapped_;
    record("view.swap");
    ImGui::Separator();
    ImGui::MenuItem("Frame times", nullptr, &showFrameTimes_);
    record("view.frame_times");
    tipText("Milliseconds per frame, and the last edit's time by stage");
    ImGui::Separator();
    if (ImGui::BeginMenu("Control size")) {
      if (ImGui::MenuItem("Automatic (finger on a touch screen)", nullptr, controlSize_ == ControlSize::Auto)) controlSize_ = ControlSize::Auto;
      record("view.controls_auto");
      if (ImGui::MenuItem("Mouse", nullptr, controlSize_ == ControlSize::Mouse)) controlSize_ = ControlSize::Mouse;
      record("view.controls_mouse");
      if (ImGui::MenuItem("Finger (44 px)", nullptr, controlSize_ == ControlSize::Finger)) controlSize_ = ControlSize::Finger;
      record("view.controls_finger");
      ImGui::EndMenu();
    }
    record("view.controls");
    ImGui::EndMenu();
  }

  const bool helpOpen = ImGui::BeginMenu("Help");
  record("menu.Help");
  if (helpOpen) {
    if (ImGui::MenuItem("Shortcuts", "F1")) showShortcuts_ = true;
    record("help.shortcuts");
    if (ImGui::MenuItem("About Bricklayer")) showAbout_ = true;
    record("help.about");
    ImGui::EndMenu();
  }
  if (compact_) compactMenuBarItems();
  ImGui::EndMainMenuBar();
}

void EditorUi::compactMenuBarItems() {
  // At the right end when there is room: the toolbar has no room left for them.
  // On the narrowest phones Undo and Redo go to the toolbar instead.
  const ImGuiStyle& style = ImGui::GetStyle();
  auto itemWidth = [&](const char* label) { return ImGui::CalcTextSize(label).x + 2 * style.ItemSpacing.x + 2.0f; };
  const float room = ImGui::GetWindowContentRegionMax().x - ImGui::GetCursorPosX();
  const float undoRedo = itemWidth("Undo") + itemWidth("Redo");
  undoInToolbar_ = touchScreen_ && undoRedo + itemWidth("Panel") > room;
  const bool here = touchScreen_ && !undoInToolbar_;
  const float width = itemWidth("Panel") + (here ? undoRedo : 0.0f);
  if (width < room) ImGui::SetCursorPosX(ImGui::GetWindowContentRegionMax().x - width);
  if (here) {
    if (ImGui::MenuItem("Undo", nullptr, false, editor().canUndo())) run({{"op", "undo"}});
    record("toolbar.undo");
    tip("undo");
    if (ImGui::MenuItem("Redo", nullptr, false, editor().canRedo())) run({{"op", "redo"}});
    record("toolbar.redo");
    tip("redo");
  }
  if (ImGui::MenuItem("Panel", nullptr, panelOpen_)) panelOpen_ = !panelOpen_;
  record("layout.panel");
  tipText("Show or hide the panel: the next cube, face form, colour, post-processing");
}

// The selected cubes' cell range on one axis (cubes and the cubes of selected faces).
bool EditorUi::selectedCellRange(int axis, int& lo, int& hi) const {
  const Selection& sel = session_.editor.selection();
  bool any = false;
  auto take = [&](const glm::ivec3& cell) {
    lo = any ? std::min(lo, cell[axis]) : cell[axis];
    hi = any ? std::max(hi, cell[axis]) : cell[axis];
    any = true;
  };
  for (uint64_t k : sel.cubes) take(CubeGrid::cellOf(k));
  for (uint64_t f : sel.faces) take(faceSelCell(f));
  return any;
}

// The items of a Mirror menu (Edit menu and the view's context menu): about the selection's
// own sides (the copy attaches), the world planes, or a typed coordinate. The plane under the
// pointer is drawn in the view while the menu is open.
void EditorUi::entityCubeItems(const std::string& idPrefix) {
  const bool modelling = editor().phase() == Phase::Modelling, hasSelection = !editor().selection().empty();
  const FingerSpacing spacing(fingerSized());
  if (ImGui::MenuItem("Merge into one cube", nullptr, false, modelling && hasSelection)) run({{"op", "mergeCubes"}});
  record((idPrefix + "merge").c_str());
  tip("mergeCubes");
  if (ImGui::MenuItem("Split into unit cubes", nullptr, false, modelling && hasSelection)) run({{"op", "splitCube"}});
  record((idPrefix + "split").c_str());
  tip("splitCube");
  ImGui::Separator();
  ImGui::TextDisabled("Scale of Cube (at the far side)");
  const char* axes[3] = {"x", "y", "z"};
  const char* upper[3] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis)
    for (int by : {1, -1}) {
      const std::string label = std::string(by > 0 ? "Grow " : "Shrink ") + upper[axis] + (by > 0 ? "  (+1)" : "  (-1)");
      if (ImGui::MenuItem(label.c_str(), nullptr, false, modelling && hasSelection))
        run({{"op", "scaleCube"}, {"axis", axes[axis]}, {"by", by}});
      record((idPrefix + (by > 0 ? "grow_" : "shrink_") + axes[axis]).c_str());
      tip("scaleCube");
    }
}

void EditorUi::mirrorMenu(const std::string& idPrefix) {
  const char* axes[3] = {"x", "y", "z"};
  const char* upper[3] = {"X", "Y", "Z"};
  auto item = [&](const std::string& label, const std::string& id, int axis, int plane, Json command) {
    if (ImGui::MenuItem(label.c_str())) run(command);
    record((idPrefix + id).c_str());
    tip("mirror");
    if (ImGui::IsItemHovered()) mirrorPreview_ = {axis, plane};
  };
  for (int axis = 0; axis < 3; ++axis) {
    int lo = 0, hi = 0;
    selectedCellRange(axis, lo, hi);
    item(std::string("+") + upper[axis] + " side  (" + axes[axis] + " = " + std::to_string(hi + 1) + ")",
         std::string("plus_") + axes[axis], axis, hi + 1, {{"op", "mirror"}, {"axis", axes[axis]}, {"side", "+"}});
    item(std::string("-") + upper[axis] + " side  (" + axes[axis] + " = " + std::to_string(lo) + ")",
         std::string("minus_") + axes[axis], axis, lo, {{"op", "mirror"}, {"axis", axes[axis]}, {"side", "-"}});
  }
  ImGui::Separator();
  for (int axis = 0; axis < 3; ++axis)
    item(std::string("World plane ") + upper[axis] + " = 0", std::string("world_") + axes[axis], axis, 0,
         {{"op", "mirror"}, {"axis", axes[axis]}, {"plane", 0}});
  ImGui::Separator();
  ImGui::TextUnformatted("About");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 3.5f);
  intField("##mirrorat", (idPrefix + "at").c_str(), &mirrorAt_);
  mirrorAt_ = std::clamp(mirrorAt_, -CubeGrid::kCoordLimit, CubeGrid::kCoordLimit);
  tipText("The coordinate of the mirror plane; then choose its axis");
  for (int axis = 0; axis < 3; ++axis) {
    ImGui::SameLine(0, 3);
    const std::string label = std::string(upper[axis]) + "##mirrorat";
    if (ImGui::Button(label.c_str())) {
      run({{"op", "mirror"}, {"axis", axes[axis]}, {"plane", mirrorAt_}});
      ImGui::CloseCurrentPopup();
    }
    record((idPrefix + "at_" + axes[axis]).c_str());
    tipText("Mirror about the plane at the typed coordinate on this axis");
    if (ImGui::IsItemHovered()) mirrorPreview_ = {axis, mirrorAt_};
  }
}

void EditorUi::drawMirrorPreview() {
  const MirrorPreview p = mirrorPreviewShown_;
  if (p.axis < 0 || !mainView_.hasGeometry() || swapped_) return;
  // A square on the plane, a little larger than the model across the other two axes.
  const int u = (p.axis + 1) % 3, v = (p.axis + 2) % 3;
  const glm::vec3 lo = mainView_.bboxMin() - glm::vec3(1.0f), hi = mainView_.bboxMax() + glm::vec3(1.0f);
  glm::vec3 corners[4];
  for (int k = 0; k < 4; ++k) {
    corners[k][p.axis] = float(p.plane);
    corners[k][u] = (k == 1 || k == 2) ? hi[u] : lo[u];
    corners[k][v] = (k >= 2) ? hi[v] : lo[v];
  }
  ImVec2 screen[4];
  for (int k = 0; k < 4; ++k) {
    const glm::vec3 s = camera_.project(corners[k]);
    if (s.z < 0.0f || s.z > 1.0f) return;  // behind the camera: nothing sensible to draw
    screen[k] = ImVec2(viewRect_.x + s.x / pixelScale_, viewRect_.y + s.y / pixelScale_);
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 colours[3] = {IM_COL32(230, 60, 60, 70), IM_COL32(70, 200, 70, 70), IM_COL32(70, 110, 240, 70)};
  dl->AddQuadFilled(screen[0], screen[1], screen[2], screen[3], colours[p.axis]);
  dl->AddQuad(screen[0], screen[1], screen[2], screen[3], colours[p.axis] | IM_COL32(0, 0, 0, 255), 2.0f);
  const char* names[3] = {"x", "y", "z"};
  const std::string label = std::string(names[p.axis]) + " = " + std::to_string(p.plane);
  dl->AddText(screen[2], IM_COL32(255, 255, 255, 255), label.c_str());
}

void EditorUi::dialogs() {
  if (wantOpenPath_) {
    ImGui::OpenPopup("Open file");
    wantOpenPath_ = false;
  }
  if (wantSaveAs_) {
    ImGui::OpenPopup("Save as");
    wantSaveAs_ = false;
  }
  if (wantConfirmPost_) {
    ImGui::OpenPopup("Enter post-processing?");
    wantConfirmPost_ = false;
  }
  exportDialog();
  const ImVec2 centre(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f);

  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Open file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("Path of a file (%s):", openAccept_.c_str());
    ImGui::SetNextItemWidth(420);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = textField("##path", "open.path", pathField_, sizeof pathField_, true);
    if (ImGui::Button("Open") || enter) {
      std::vector<uint8_t> bytes;
      std::string error;
      if (files_.readPath && files_.readPath(pathField_, bytes, error)) {
        openBytes(pathField_, std::move(bytes));
        ImGui::CloseCurrentPopup();
      } else {
        setStatus(error.empty() ? std::string("cannot read ") + pathField_ : error, true);
      }
    }
    record("open.ok");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Save as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("Name (without .brl):");
    ImGui::SetNextItemWidth(300);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = textField("##name", "saveas.name", nameField_, sizeof nameField_, true);
    if ((ImGui::Button("Save") || enter) && nameField_[0]) {
      std::string name = nameField_;
      if (name.size() > 4 && name.substr(name.size() - 4) == ".brl") name.resize(name.size() - 4);
      session_.documentName = name;
      saveDocument();
      ImGui::CloseCurrentPopup();
    }
    record("saveas.ok");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Enter post-processing?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("The cubes become a free vertex / edge / face mesh,");
    ImGui::TextUnformatted("subdivided at the level shown. Adding and moving cubes");
    ImGui::TextUnformatted("ends here; Back to modelling (Post tab) brings the cubes");
    ImGui::TextUnformatted("back, and Redo the post-processing edits.");
    if (ImGui::Button("Enter post-processing")) {
      run({{"op", "enterPostProcessing"}, {"level", editor().subdivLevel()}});
      ImGui::CloseCurrentPopup();
    }
    record("post.confirm");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    record("post.cancel");
    ImGui::EndPopup();
  }

  if (showShortcuts_) {
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Shortcuts", &showShortcuts_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
      record("shortcuts.window");
      if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
        auto row = [](const char* keys, const char* what) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(keys);
          ImGui::TableSetColumnIndex(1);
          ImGui::TextUnformatted(what);
        };
        for (const CommandInfo& c : commands())
          if (c.shortcut[0]) row(c.shortcut, c.label);
        row("Ctrl+Y", "Redo");
        row("Ctrl+S", "Save .brl");
        row("Ctrl+O", "Open");
        row("F", "Frame the selection (or the model)");
        row("B", "Build mode on / off");
        row("P / Shift+P / I", "Paint brush / fill / eyedropper on or off");
        row("Paint: left drag (finger: one finger)", "Colour the faces passed over (one undo step)");
        row("Paint: right or middle drag (two fingers)", "Orbit (two fingers also pinch zoom)");
        row("Middle drag, Alt+left drag, right drag", "Orbit");
        row("Shift+middle drag", "Pan");
        row("Wheel", "Zoom");
        row("Click / Ctrl+click", "Select / add to the selection");
        row("Left drag", "Select inside a rectangle");
        row("Symmetry (toolbar, Edit menu)", "Mirror adds, extrudes, deletes and face changes in x, y, z planes");
        row("Entity (toolbar, Edit menu, right click)", "Merge cubes filling a box into one big cube; Split; Grow / Shrink");
        row("Right click", "Extrude, Delete, Mirror, Entity cube");
        row("Drag an arrow on the selection", "Move it along x, y or z (whole cubes; post-processing: Drag snap)");
        row("Drag a box (post-processing)", "Scale the selection along that axis");
        row("Right click or Escape while dragging", "Cancel the drag");
        row("One finger / two fingers", "Orbit / pinch zoom and pan");
        row("One finger on an arrow or box", "Drag it (a second finger cancels)");
        row("Tap / long press", "Select / Extrude, Delete, Mirror, Entity cube menu");
        row("Long press, then drag", "Select inside a rectangle");
        row("Select > Multi-select (finger)", "Taps add to the selection, as Ctrl+click");
        row("Two-finger tap / three-finger tap", "Undo / redo");
        row("Finger drag on a panel", "Scroll it");
        ImGui::EndTable();
      }
    }
    ImGui::End();
  }
  if (showAbout_) {
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("About Bricklayer", &showAbout_, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
      ImGui::TextUnformatted("Bricklayer - low-poly modelling with cubes");
      ImGui::TextUnformatted("Cubes, Catmull-Clark subdivision with face / edge / vertex factors,");
      ImGui::TextUnformatted("post-processing of the free mesh; export OBJ, STL, glTF and 3MF.");
      ImGui::TextDisabled("After the thesis' cube modeller (Qt), rebuilt with SDL2 + Dear ImGui.");
    }
    ImGui::End();
  }
}

// ---------------------------------------------------------------- frame times

void EditorUi::setFrameTiming(double frameMs, double widgetsMs, double drawMs) {
  frameMs_ = frameMs;
  widgetsMs_ = widgetsMs;
  drawMs_ = drawMs;
  frameMsAverage_ = frameMsAverage_ == 0 ? frameMs : frameMsAverage_ * 0.9 + frameMs * 0.1;
}

void EditorUi::noteEditTimes() {
  // A new drawn mesh: the edit (or level change) that made it, by stage, once it is all uploaded.
  if (mainView_.meshGeneration() == timedGeneration_ || mainView_.uploading()) return;
  timedGeneration_ = mainView_.meshGeneration();
  const render::SyncTimes& t = mainView_.lastSyncTimes();
  // Post-processing: the faces rewritten of all (a local update rewrites a few).
  const size_t slotsTotal = mainView_.surface() ? mainView_.surface()->baseSlots() : mainView_.liveFaceCount();
  lastEdit_ = {session_.lastReport().ms, t.mesh + surfaceBuildMs_, t.buffers, t.picking, t.selection,
               mainView_.liveFaceCount(), t.slotsRedone, slotsTotal, t.bytesUploaded};
  surfaceBuildMs_ = 0;
}

// A frame's share of the stepped work. A new piece of work (a load, a level change) starts with
// 25 ms. Then, right after input (the last half second), half the time between two frames, 25 to
// 100 ms, so that the editor answers as it works; otherwise four times what the rest of a frame
// costs, up to 400 ms: where a frame is slow in itself (SwiftShader's WebGL: about 100 ms however
// little it draws) the work pays that cost a few times instead of dozens (the 97,556-cube sponge
// at level 1 took 21 frames). The share grows at most fourfold a frame, so that a short build
// still shows its progress for a frame or two.
double EditorUi::stepBudgetMs(double sinceLastFrame) const {
  double budget = kSurfaceBuildBudgetMs;
  if (surfaceOnItsWay() && stepWorkMs_ > 0 && stepWork_ == stepWorkNow()) {
    constexpr double kInputQuietMs = 500;
    if (sinceInput_.elapsedMs() < kInputQuietMs)
      budget = std::clamp(0.5 * sinceLastFrame, kSurfaceBuildBudgetMs, 100.0);
    else
      budget = std::clamp(4.0 * std::max(0.0, sinceLastFrame - stepWorkMs_), kSurfaceBuildBudgetMs, 400.0);
    budget = std::min(budget, 4.0 * surfaceBuildBudgetMs_);
  }
  return surfaceBuildStepCapMs_ > 0 ? std::min(budget, surfaceBuildStepCapMs_) : budget;
}

uint64_t EditorUi::stepWorkNow() const {
  const Editor& ed = session_.editor;
  return ed.revision() * 8 + uint64_t(ed.subdivLevel());  // (levels 0-4)
}

void EditorUi::syncMainView() {
  const bool working = surfaceOnItsWay();
  const Stopwatch step;
  mainView_.sync(session_.editor, std::max(0.0, surfaceBuildBudgetMs_ - stepWorkMs_));
  if (working || mainView_.uploading()) stepWorkMs_ += step.elapsedMs();
}

bool EditorUi::surfaceOnItsWay() const {
  const Editor& ed = session_.editor;
  return (ed.phase() == Phase::Modelling && !ed.surfaceReady()) || mainView_.uploading();
}

void EditorUi::surfaceBuildOverlay() {
  const Editor& ed = editor();
  if (ed.phase() != Phase::Modelling || !(ed.surfaceBuilding() || mainView_.uploading())) return;
  // Over the middle of the view (a narrow view on a phone: kept on the screen, in front of the
  // panels): what is being built, how far, and a way back to what is shown.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float pad = ImGui::GetStyle().WindowPadding.x, margin = 8.0f;
  const float bar = std::max(std::min(18.0f * ImGui::GetFontSize(), display.x - 2 * (margin + pad)), 60.0f);
  const float w = bar + 2 * pad;
  const float x = std::clamp(viewRect_.x + 0.5f * (viewRect_.w - w), margin, std::max(margin, display.x - w - margin));
  ImGui::SetNextWindowPos(ImVec2(x, viewRect_.y + viewRect_.h * 0.5f), ImGuiCond_Always, ImVec2(0.0f, 0.5f));
  ImGui::Begin("##surfacebuild", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing);
  ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
  // A new model (an open, a big batch, their undo) first gets its shell; then its surface.
  const bool uploading = !ed.surfaceBuilding();
  if (ed.shellBuilding())
    ImGui::Text("Building the shell of %zu cubes ...", ed.grid().size());
  else if (uploading)
    ImGui::TextUnformatted("Sending the surface to the GPU ...");
  else if (ed.subdivLevel() == 0)
    ImGui::TextUnformatted("Preparing the surface ...");
  else
    ImGui::Text("Subdividing to level %d ...", ed.subdivLevel());
  ImGui::ProgressBar(float(uploading ? mainView_.uploadProgress() : ed.surfaceBuildProgress()), ImVec2(bar, 0.0f));
  record("view.build_progress");
  // Cancel goes back to the level on screen: only a level change can be cancelled, not a new model.
  if (!uploading && !ed.shellBuilding() && ed.subdivLevel() != ed.shownLevel()) {
    if (ImGui::Button("Cancel")) run({{"op", "setSubdivLevel"}, {"level", ed.shownLevel()}});
    record("view.cancel_build");
    tipText(("Stay at level " + std::to_string(ed.shownLevel())).c_str());
  }
  ImGui::End();
}

void EditorUi::backgroundExportOverlay() {
  if (!backgroundExport_.active) return;
  // Near the bottom of the view, clear of a surface build's bar in its middle: the editor stays
  // usable meanwhile (the file is the model as it was when the export began).
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float pad = ImGui::GetStyle().WindowPadding.x, margin = 8.0f;
  const float bar = std::max(std::min(18.0f * ImGui::GetFontSize(), display.x - 2 * (margin + pad)), 60.0f);
  const float w = bar + 2 * pad;
  // Clear of the orientation gizmo in the view's bottom-left corner: beside it, or on a narrow
  // view (a phone) above it.
  constexpr float kGizmoRoom = 84.0f;
  float x = std::clamp(viewRect_.x + 0.5f * (viewRect_.w - w), margin, std::max(margin, display.x - w - margin));
  float bottom = viewRect_.y + viewRect_.h - margin;
  if (x < viewRect_.x + kGizmoRoom) {
    if (viewRect_.x + kGizmoRoom + w <= viewRect_.x + viewRect_.w - margin)
      x = viewRect_.x + kGizmoRoom;
    else
      bottom -= kGizmoRoom;
  }
  // The text wraps inside the bar's width. The window's height is worked out here, in the frame
  // that draws it: an auto-fitted height lags a frame behind a stage whose text takes another
  // line, and in that frame Cancel was drawn a line away from where the pointer aimed.
  const std::string text = "Exporting " + backgroundExport_.format + ": " + backgroundExport_.stage + " ...";
  const ImGuiStyle& style = ImGui::GetStyle();
  const float textH = ImGui::CalcTextSize(text.c_str(), nullptr, false, bar).y;
  const float h = 2 * style.WindowPadding.y + textH + 2 * (style.ItemSpacing.y + ImGui::GetFrameHeight());
  ImGui::SetNextWindowPos(ImVec2(x, bottom), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("##backgroundexport", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing);
  ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + bar);
  ImGui::TextUnformatted(text.c_str());
  ImGui::PopTextWrapPos();
  ImGui::ProgressBar(float(backgroundExport_.fraction), ImVec2(bar, 0.0f));
  record("view.export_progress");
  if (ImGui::Button("Cancel")) cancelBackgroundExport();
  record("view.cancel_export");
  tipText("Stop writing the file: nothing is saved");
  ImGui::End();
}

void EditorUi::frameTimesOverlay() {
  if (!showFrameTimes_) return;
  const EditTimes& e = lastEdit_;
  char text[512];
  std::snprintf(text, sizeof text,
                "frame %.1f ms (avg %.1f): widgets %.1f, draw %.1f\n"
                "last edit: command %.1f, mesh %.1f, buffers %.1f, picking %.1f, selection %.1f ms\n"
                "%zu faces drawn; the edit redid %zu of %zu shell slots, %.0f KB to the GPU",
                frameMs_, frameMsAverage_, widgetsMs_, drawMs_, e.command, e.mesh, e.buffers, e.picking, e.selection, e.faces,
                e.slots, e.slotsTotal, double(e.bytes) / 1024.0);
  // Top right of the view; wrapped to the view's width on a narrow screen (a phone).
  const float wrap = std::max(viewRect_.w - 28.0f, 60.0f);
  const ImVec2 size = ImGui::CalcTextSize(text, nullptr, false, wrap);
  const ImVec2 at(viewRect_.x + std::max(viewRect_.w - size.x - 14.0f, 14.0f), viewRect_.y + 8.0f);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(at.x - 6, at.y - 4), ImVec2(at.x + size.x + 6, at.y + size.y + 4), IM_COL32(15, 15, 18, 190), 4.0f);
  dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), at, IM_COL32(230, 230, 230, 255), text, nullptr, wrap);
}

// ---------------------------------------------------------------- keys

void EditorUi::onKey(const KeyPress& press) {
  if (ImGui::GetIO().WantTextInput) return;
  // While a menu, popup, dialog or help window is open, Escape closes it (next frame) and the
  // editor's shortcuts wait.
  if (dialogOpen()) {
    if (matches("Escape", press)) {
      closeDialogs_ = true;
      return;
    }
    if (ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel)) return;  // help windows let keys through
  }
  // A handle being dragged: Escape lets it go without a change; other keys wait for the drop,
  // so that an undo cannot pull the selection away under the drag.
  if (gizmoDrag_.active) {
    if (matches("Escape", press)) finishGizmoDrag(false);
    return;
  }
  const bool modelling = editor().phase() == Phase::Modelling;
  // Keys of the application itself (no command behind them).
  if (matches("Ctrl+S", press)) return saveDocument();
  if (matches("Ctrl+O", press)) return openDialog(kOpenableFiles);
  if (matches("Ctrl+Shift+S", press)) {
    std::snprintf(nameField_, sizeof nameField_, "%s", session_.documentName.c_str());
    wantSaveAs_ = true;
    return;
  }
  if (matches("Ctrl+Y", press)) {
    run({{"op", "redo"}});
    return;
  }
  if (matches("F", press)) return frameSelection();
  if (matches("F1", press)) {
    showShortcuts_ = !showShortcuts_;
    return;
  }
  if (matches("B", press) && modelling) return toggleBuildMode();
  if (matches("P", press) && modelling) return togglePaintTool(PaintTool::Brush);
  if (matches("Shift+P", press) && modelling) return togglePaintTool(PaintTool::Fill);
  if (matches("I", press) && modelling) return togglePaintTool(PaintTool::Eyedropper);
  if (press.key.size() == 1 && press.key[0] >= '1' && press.key[0] <= '6' && !press.ctrl && !press.alt) {
    run({{"op", "setSelectMode"}, {"mode", kModeNames[press.key[0] - '1']}});
    return;
  }
  if (matches("Backspace", press) && modelling) {  // Delete on laptop keyboards
    run({{"op", "delete"}});
    return;
  }
  // Everything else from the command registry.
  for (const CommandInfo& c : commands())
    if (matches(c.shortcut, press)) {
      run({{"op", c.name}});
      return;
    }
}

// ---------------------------------------------------------------- debug state

namespace {
Json colorsJson(const std::vector<Rgba>& colors) {
  Json out = Json::array();
  for (const Rgba& c : colors) out.push_back({c.r, c.g, c.b, c.a});
  return out;
}
}  // namespace

Json EditorUi::checkView() const {
  if (editor().phase() != Phase::PostProcessing) return Json{{"ok", false}, {"error", "post-processing only"}};
  return Json{{"ok", true}, {"corners", editor().postMesh().corners.size()}, {"wrong", mainView_.mismatchedGpuVertices(editor())}};
}

Json EditorUi::debugState() const {
  const bool modelling = editor().phase() == Phase::Modelling;
  auto mat = [](const glm::mat4& m) {
    Json a = Json::array();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
    return a;  // column-major, as GL and glm store it
  };
  const glm::vec3 eye = camera_.eye();
  return {
      {"camera",
       {{"target", {camera_.target.x, camera_.target.y, camera_.target.z}},
        {"eye", {eye.x, eye.y, eye.z}},
        {"yaw", camera_.yaw},
        {"pitch", camera_.pitch},
        {"distance", camera_.distance},
        {"fovY", camera_.fovY},
        {"view", mat(camera_.view())},
        {"projection", mat(camera_.projection())}}},
      // The view's rectangle in UI points (CSS pixels on the web), top-left origin; a world point
      // p maps to x = rect.x + (ndc.x + 1) / 2 * rect.w, y = rect.y + (1 - ndc.y) / 2 * rect.h.
      {"viewport", {{"x", viewRect_.x}, {"y", viewRect_.y}, {"w", viewRect_.w}, {"h", viewRect_.h}}},
      {"pixelScale", pixelScale_},
      {"drawMode", render::drawModeLabel(settings_.mode)},
      {"swapped", swapped_},
      {"buildMode", buildMode_},
      // The painting tools: the tool on, the current colour, the palette as shown, a stroke under way.
      {"paint",
       {{"tool", paintToolName(paintTool_)},
        {"color", {editor().newCubeAttr().color.r, editor().newCubeAttr().color.g, editor().newCubeAttr().color.b, editor().newCubeAttr().color.a}},
        {"modelColors", colorsJson(modelColors_)},
        {"recentColors", colorsJson(editor().recentColors())},
        {"stroke", stroke_.active}}},
      // A menu, popup, dialog or help window is open; a text field has the keyboard.
      {"popupOpen", dialogOpen()},
      {"textInput", ImGui::GetIO().WantTextInput},
      {"activeItem", ImGui::GetActiveID() ? activeItemLabel() : std::string()},  // the label of what has the pointer or keys
      {"tooltip", tooltipShown_},  // the tooltip drawn in the last frame ("": none)
      {"batch", batch_},
      {"backgroundExport", {{"active", backgroundExport_.active}, {"format", backgroundExport_.format}, {"stage", backgroundExport_.stage}, {"fraction", backgroundExport_.fraction}}},
      // Only the modelling phase builds a surface (post-processing leaves an empty grid's shell unbuilt).
      {"surfaceBuild", {{"building", modelling && editor().surfaceBuilding()}, {"shell", modelling && editor().shellBuilding()}, {"uploading", mainView_.uploading()}, {"progress", editor().surfaceBuildProgress()}}},
      {"frameTimes",
       {{"shown", showFrameTimes_},
        {"frameMs", frameMs_},
        {"lastEdit",
         {{"command", lastEdit_.command}, {"mesh", lastEdit_.mesh}, {"buffers", lastEdit_.buffers},
          {"picking", lastEdit_.picking}, {"selection", lastEdit_.selection}, {"faces", lastEdit_.faces},
          {"slots", lastEdit_.slots}, {"slotsTotal", lastEdit_.slotsTotal}, {"bytes", lastEdit_.bytes}}},
        // The main view's last sync that did anything (an edit, or a selection change: its tint).
        {"lastSync",
         {{"mesh", mainView_.lastSyncTimes().mesh}, {"buffers", mainView_.lastSyncTimes().buffers},
          {"picking", mainView_.lastSyncTimes().picking}, {"selection", mainView_.lastSyncTimes().selection},
          {"bytes", mainView_.lastSyncTimes().bytesUploaded}}}}},
      // The Post-processing tab's Position fields: values, relative flags, the selection's centre.
      {"postFields",
       {{"values", {ppPos_[0], ppPos_[1], ppPos_[2]}},
        {"relative", {ppRelative_[0], ppRelative_[1], ppRelative_[2]}},
        {"centre", {ppCentre_[0], ppCentre_[1], ppCentre_[2]}}}},
      {"selected", editor().selection().faces.size() + editor().selection().cubes.size() +
                       editor().selection().vertices.size() + editor().selection().edges.size()},
      {"windows", windowsJson()},
      {"status", status_},
      {"statusIsError", statusError_},
      {"statusShown", shownStatus()},
      {"statusClipped", statusClipped_},
      {"symmetry", symmetryJson(editor().symmetry())},
      {"symmetryPlanes", [&] {
         Json planes = Json::array();
         for (const render::MirrorPlane& p : symmetryPlanes())
           planes.push_back({{"axis", std::string(1, "xyz"[p.axis])}, {"lo", {p.lo.x, p.lo.y, p.lo.z}}, {"hi", {p.hi.x, p.hi.y, p.hi.z}}});
         return planes;
       }()},
      {"gizmo", gizmoDebug()},
      {"mirrorPreview", mirrorPreviewShown_.axis < 0 ? Json(nullptr)
                                                      : Json{{"axis", std::string(1, "xyz"[mirrorPreviewShown_.axis])},
                                                             {"plane", mirrorPreviewShown_.plane}}},
  };
}

}  // namespace bl::ui
