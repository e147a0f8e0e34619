// The editor window: frame layout, menus, toolbars, status bar and dialogs.
// Panels with tabs are in panels.cpp, the 3D view's input in view_input.cpp.
#include "ui/editor_ui.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <imgui.h>
#include <imgui_internal.h>  // the hover timer, for delayed tooltips (1.86 has no public one)

#include "core/edit/commands.h"
#include "core/edit/paint.h"
#include "render/gl.h"
#include "ui/widgets.h"

namespace bl::ui {

namespace {
const char* const kModeNames[6] = {"none", "vertex", "edge", "face", "body", "all"};
const char* const kModeLabels[6] = {"None", "Vertex", "Edge", "Face", "Body", "All"};
const ImVec4 kErrorColor(1.0f, 0.32f, 0.28f, 1.0f);
// What File > Open (and Ctrl+O) offers: every format with a reader (io/formats.cpp).
const char* const kOpenableFiles = ".brl,.obj,.glb,.gltf,.stl";
}  // namespace

std::string widgetRectsJson(const std::vector<WidgetRect>& rects) {
  Json out = Json::array();
  for (const WidgetRect& r : rects) {
    Json j = {{"id", r.id}, {"x", r.x}, {"y", r.y}, {"w", r.w}, {"h", r.h}};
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

void EditorUi::record(const char* id) {
  // Only the part that can be seen (and clicked): a panel scrolled or too short for its
  // content clips its widgets, and a widget out of sight is left out of the list.
  ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const ImVec2 clipMin = ImGui::GetWindowDrawList()->GetClipRectMin(), clipMax = ImGui::GetWindowDrawList()->GetClipRectMax();
  a = ImVec2(std::max(a.x, clipMin.x), std::max(a.y, clipMin.y));
  b = ImVec2(std::min(b.x, clipMax.x), std::min(b.y, clipMax.y));
  if (b.x - a.x < 2.0f || b.y - a.y < 2.0f) return;
  rects_.push_back({id, a.x, a.y, b.x - a.x, b.y - a.y});
}

void EditorUi::recordField(const char* id, const char* kind, std::string value, float fieldW) {
  const size_t before = rects_.size();
  record(id);
  if (rects_.size() == before) return;  // out of sight
  rects_.back().field = kind;
  rects_.back().fieldW = fieldW > 0 ? std::min(fieldW, rects_.back().w) : 0;
  rects_.back().value = std::move(value);
}

bool EditorUi::takeFieldEdit(const char* id, std::string& text, bool& done) {
  const auto it = fieldEdits_.find(id);
  if (it == fieldEdits_.end()) return false;
  text = std::move(it->second.text);
  done = it->second.done;
  fieldEdits_.erase(it);
  // ImGui's own editing of the field (begun by the same tap) gives way to the page's, which
  // would otherwise keep ImGui's copy of the text and write it back.
  if (ImGui::GetIO().WantTextInput) ImGui::ClearActiveID();
  return true;
}

bool EditorUi::intField(const char* label, const char* id, int* value, bool count) {
  std::string text;
  bool done = false, changed = false;
  if (takeFieldEdit(id, text, done)) {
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
  std::string text;
  bool done = false, changed = false;
  if (takeFieldEdit(id, text, done)) {
    char* end = nullptr;
    const float v = std::strtof(text.c_str(), &end);
    if (end != text.c_str() && std::isfinite(v)) changed = *value != v, *value = v;
  }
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

bool EditorUi::textField(const char* label, const char* id, char* buffer, size_t size, bool enterReturns) {
  std::string text;
  bool done = false;
  const bool edited = takeFieldEdit(id, text, done);
  if (edited) std::snprintf(buffer, size, "%s", text.c_str());
  ImGui::PushID(id);
  const bool enter = ImGui::InputText(label, buffer, size, enterReturns ? ImGuiInputTextFlags_EnterReturnsTrue : 0);
  ImGui::PopID();
  recordField(id, "text", buffer);
  return enter || (edited && (done || !enterReturns));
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
  const ImGuiContext& g = *ImGui::GetCurrentContext();
  const bool inPopup = g.CurrentWindow && (g.CurrentWindow->Flags & ImGuiWindowFlags_Popup);
  if (!inPopup && g.HoveredIdTimer > 0.7f && !ImGui::IsAnyMouseDown()) ImGui::SetTooltip("%s", hoverTip_.c_str());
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
  setStatus(buildMode_ ? "Build mode: click a face to place a cube against it (B to leave)" : "Build mode off");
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
      setStatus(touchScreen_ ? "Paint: one finger paints the faces it passes over, two fingers orbit and zoom (P to leave)"
                             : "Paint: drag over faces to colour them; right or middle drag orbits (P to leave)");
      break;
    case PaintTool::Fill: setStatus("Fill: click a face to colour it and the faces of its colour joined to it (Shift+P to leave)"); break;
    case PaintTool::Eyedropper: setStatus("Eyedropper: click a face to take its colour (I to leave)"); break;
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
  if (editor().phase() == Phase::Modelling && !editor().stepSurface(surfaceBuildBudgetMs_)) {
    frameWhenBuilt_ = true;
    return;
  }
  mainView_.sync(session_.editor);
  camera_.viewport = glm::vec2(viewRect_.w, viewRect_.h) * pixelScale_;
  if (mainView_.hasGeometry())
    camera_.frame(mainView_.bboxMin(), mainView_.bboxMax());
  else
    camera_.frame(glm::vec3(-2.0f, 0.0f, -2.0f), glm::vec3(2.0f, 1.0f, 2.0f));
}

void EditorUi::frameSelection() {
  mainView_.sync(session_.editor);
  glm::vec3 lo, hi;
  if (!mainView_.selectionBounds(lo, hi)) return frameModel();
  camera_.viewport = glm::vec2(viewRect_.w, viewRect_.h) * pixelScale_;
  camera_.frame(lo - glm::vec3(0.5f), hi + glm::vec3(0.5f));  // a little room around a single face
}

Json EditorUi::openBytes(const std::string& name, const std::vector<uint8_t>& bytes) {
  Json result = session_.load(bytes, name);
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
  if (files_.startExport && request.format != "brl") {
    Result<ExportJob> job = session_.exportJob(request);
    if (!job.ok()) {
      setStatus("Export " + request.format + ": " + job.error(), true);
      return {{"ok", false}, {"error", job.error()}};
    }
    if (job->outputFaces() >= kBackgroundExportFaces) {
      if (backgroundExport_.active) {
        const std::string error = "an export is being written; wait for it or cancel it first";
        setStatus("Export " + request.format + ": " + error, true);
        return {{"ok", false}, {"error", error}};
      }
      const std::string name = io::shortName(*io::formatById(request.format));
      backgroundExport_ = {true, name, "Starting", 0.0};
      files_.startExport(packExportJob(*job));
      setStatus("Exporting " + name + " in the background ...");
      return {{"ok", true}, {"background", true}};
    }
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
    files_.pick(accept, [this](std::string name, std::vector<uint8_t> bytes) { openBytes(name, bytes); });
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
  applyControlSize();  // from the next frame on (the font's size is fixed for this one)
  // A phone (either way up) or a small window: nothing fits beside the view.
  compact_ = io.DisplaySize.x < 700.0f || io.DisplaySize.y < 500.0f;

  followSessionReport();
  if (closeDialogs_) {
    closeDialogs_ = false;
    showShortcuts_ = showAbout_ = false;
    if (ImGui::GetCurrentContext()->OpenPopupStack.Size > 0) ImGui::ClosePopupToLevel(0, true);
  }
  // A big model's new surface is built a frame's share at a time (the progress shows over the
  // view); the view keeps showing the last one until it is whole.
  // Its share is 25 ms at first, then half the time between two frames of the build (up to
  // 100 ms): where drawing a frame is slow (a software GPU) the build takes no longer than it must.
  const double sinceLastFrame = betweenFrames_.lapMs();
  surfaceBuildBudgetMs_ = session_.editor.surfaceBuilding()
                              ? std::clamp(0.5 * sinceLastFrame, kSurfaceBuildBudgetMs, 100.0)
                              : kSurfaceBuildBudgetMs;
  if (surfaceBuildStepCapMs_ > 0) surfaceBuildBudgetMs_ = std::min(surfaceBuildBudgetMs_, surfaceBuildStepCapMs_);
  if (session_.editor.phase() == Phase::Modelling) {
    if (!session_.editor.surfaceReady()) {
      // The frame-time overlay counts the build, over all its frames, as the mesh stage.
      const Stopwatch step;
      session_.editor.stepSurface(surfaceBuildBudgetMs_);
      surfaceBuildMs_ += step.elapsedMs();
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
  mainView_.sync(session_.editor);
  noteEditTimes();
  if (!framedOnce_ && viewRect_.w > 1) {
    framedOnce_ = true;
    frameModel();
  }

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

// ---------------------------------------------------------------- symmetry

// The toolbar's Symmetry button (red while on; the view's corner and the status bar name the
// planes): its list holds symmetryControls.
void EditorUi::symmetryDropdown(bool compact) {
  const bool modelling = editor().phase() == Phase::Modelling;
  const char* popup = "##symmetrymenu";
  ImVec2 below;
  {
    ScopedDisabled disabled(!modelling);
    const char* label = compact ? "Sym##symmetry" : "Symmetry##symmetry";
    if (dropdownButton(label, editor().symmetry().on() || ImGui::IsPopupOpen(popup))) ImGui::OpenPopup(popup);
    below = ImVec2(ImGui::GetItemRectMin().x, ImGui::GetItemRectMax().y + 2.0f);
  }
  record("toolbar.symmetry");
  tipText(editor().symmetry().on() ? "Symmetry on: every add, extrude, delete and face change is mirrored; click to change or turn off"
                                   : "Symmetry: mirror every add, extrude, delete and face change in an x, y or z plane");
  ImGui::SetNextWindowPos(below, ImGuiCond_Appearing);
  if (ImGui::BeginPopup(popup)) {
    symmetryControls("symmetry.");
    ImGui::EndPopup();
  }
}

// Per axis: on/off, the plane's coordinate (steps of a half: whole numbers lie between cells,
// halves through cell centres) and Centre (the middle of the selection or model); then Off.
void EditorUi::symmetryControls(const std::string& idPrefix) {
  const Symmetry sym = editor().symmetry();
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis)
    if (sym.twicePlane[axis]) symmetryPlane_[axis] = float(sym.plane(axis));  // set by the JS API too
  // The whole setting anew: each axis on as it is, but `flip` switched, `centre` centred.
  auto apply = [&](int flip, int centre) {
    Json cmd = {{"op", "setSymmetry"}};
    for (int axis = 0; axis < 3; ++axis) {
      const bool on = sym.twicePlane[axis].has_value() != (axis == flip);
      if (axis == centre) cmd[names[axis]] = "centre";
      else if (on) cmd[names[axis]] = symmetryPlane_[axis];
    }
    run(cmd);
  };
  ImGui::TextDisabled("Mirror each edit in the planes:");
  const float fieldWidth = ImGui::GetFontSize() * 3.5f + 2 * (ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x);
  for (int axis = 0; axis < 3; ++axis) {
    const bool on = sym.twicePlane[axis].has_value();
    const std::string id = idPrefix + names[axis];
    const std::string axisLabel = std::string(1, "XYZ"[axis]) + " =##symaxis";
    if (activeButton(axisLabel.c_str(), on)) apply(axis, -1);
    record((id + ".toggle").c_str());
    tipText(on ? "Mirroring in this axis: click to stop" : "Mirror in this axis, about the plane at the coordinate beside it");
    ImGui::SameLine(0, 4);
    ImGui::SetNextItemWidth(fieldWidth);
    ImGui::PushID(axis);
    if (floatField("##symplane", (id + ".plane").c_str(), &symmetryPlane_[axis], 0.5f, 1.0f, "%.1f")) {
      // Whole or half numbers only: the planes of the cube lattice.
      symmetryPlane_[axis] = std::clamp(std::round(symmetryPlane_[axis] * 2.0f) * 0.5f, -float(CubeGrid::kCoordLimit),
                                        float(CubeGrid::kCoordLimit));
      if (on) apply(-1, -1);
    }
    tipText("The plane's coordinate: a whole number lies between two layers of cubes, a half (0.5) through the middle of one");
    ImGui::SameLine(0, 4);
    if (ImGui::Button("Centre##symcentre")) apply(-1, axis);
    ImGui::PopID();
    record((id + ".centre").c_str());
    tipText("Put this plane through the middle of the selected cubes (or of the whole model) and turn it on");
  }
  {
    ScopedDisabled disabled(!sym.on());
    if (ImGui::Button("Off##symoff")) {
      run({{"op", "setSymmetry"}});
      ImGui::CloseCurrentPopup();
    }
  }
  record((idPrefix + "off").c_str());
  tipText("Turn symmetry off: edits act on what they are given only");
  ImGui::SameLine();
  ImGui::TextDisabled("Move and Mirror are never mirrored");
}

// Each plane in use, across the model and a cube and a half beyond it (at least 6 wide).
std::vector<render::MirrorPlane> EditorUi::symmetryPlanes() const {
  std::vector<render::MirrorPlane> planes;
  const Symmetry& sym = editor().symmetry();
  if (editor().phase() != Phase::Modelling || !sym.on()) return planes;
  glm::vec3 lo(-3.0f, 0.0f, -3.0f), hi(3.0f, 4.0f, 3.0f);
  if (mainView_.hasGeometry()) {
    lo = mainView_.bboxMin();
    hi = mainView_.bboxMax();
  }
  for (int axis = 0; axis < 3; ++axis)
    if (sym.twicePlane[axis]) {
      lo[axis] = std::min(lo[axis], float(sym.plane(axis)));
      hi[axis] = std::max(hi[axis], float(sym.plane(axis)));
    }
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] -= 1.5f;
    hi[axis] += 1.5f;
    if (hi[axis] - lo[axis] < 6.0f) {
      const float middle = 0.5f * (lo[axis] + hi[axis]);
      lo[axis] = middle - 3.0f;
      hi[axis] = middle + 3.0f;
    }
  }
  for (int axis = 0; axis < 3; ++axis)
    if (sym.twicePlane[axis]) {
      render::MirrorPlane p{axis, lo, hi};
      p.lo[axis] = p.hi[axis] = float(sym.plane(axis));
      planes.push_back(p);
    }
  return planes;
}

void EditorUi::toolbars() {
  const ImGuiIO& io = ImGui::GetIO();
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, top));
  ImGui::SetNextWindowSizeConstraints(ImVec2(io.DisplaySize.x, 0), ImVec2(io.DisplaySize.x, 400));
  // A phone keeps the toolbar's rim thin: the screen's height is scarce, in landscape above all.
  if (compact_) ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(ImGui::GetStyle().WindowPadding.x, 6.0f));
  ImGui::Begin("##toolbars", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (compact_) ImGui::PopStyleVar();  // Begin has taken it; the lists keep the usual padding
  // Toolbar groups flow like words: a group that would not fit (by its width last frame)
  // starts a new row.
  int groupIndex = 0;
  const float gap = compact_ ? 6.0f : 18.0f;
  // A group `onlyIfRoom` is left out rather than start a row of its own (a phone's one row).
  auto group = [&](auto&& controls, bool onlyIfRoom = false) {
    if (groupIndex > 0) {
      const float used = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x;
      const float need = compact_ ? gap : 2 * gap + 8.0f;
      const bool fits = used + need + toolbarGroupWidth_[groupIndex] <= ImGui::GetWindowContentRegionMax().x;
      if (!fits && onlyIfRoom) {
        ++groupIndex;
        return;
      }
      if (fits) {
        ImGui::SameLine(0, gap);
        if (!compact_) {
          ImGui::TextDisabled("|");
          ImGui::SameLine(0, gap);
        }
      }
    }
    ImGui::BeginGroup();
    controls();
    ImGui::EndGroup();
    toolbarGroupWidth_[groupIndex++] = ImGui::GetItemRectSize().x;
  };
  if (compact_) {
    // A phone: Add, Select and Move open their controls in a list below their button. Narrower
    // padding keeps the row on a 390 px screen (the buttons stay 44 px high).
    const ScopedStyleVar narrower(true, ImGuiStyleVar_FramePadding, ImVec2(7.0f, ImGui::GetStyle().FramePadding.y));
    const bool modelling = editor().phase() == Phase::Modelling;
    auto dropdown = [&](const char* label, const char* id, const char* popup, const char* tipLine, bool enabled,
                        auto&& controls) {
      ImVec2 below;
      {
        ScopedDisabled disabled(!enabled);
        if (dropdownButton(label, ImGui::IsPopupOpen(popup))) ImGui::OpenPopup(popup);
        below = ImVec2(ImGui::GetItemRectMin().x, ImGui::GetItemRectMax().y + 2.0f);
      }
      record(id);
      tipText(tipLine);
      ImGui::SetNextWindowPos(below, ImGuiCond_Appearing);
      if (ImGui::BeginPopup(popup)) {
        controls();
        ImGui::EndPopup();
      }
    };
    group([&] {
      dropdown("Add", "toolbar.add", "##addmenu", "Add a cube (or a batch of cubes) at x y z", modelling, [&] {
        ImGui::TextDisabled("Add a cube at x, y, z");
        addCubeControls(true);
      });
    });
    // A portrait phone's row has no room for a Paint button: the Select list (what a tap does)
    // leads to the Paint list, and its button names the paint tool that is on.
    const bool paintInSelect = io.DisplaySize.x < 600.0f;
    auto paintList = [&] {
      paintToolItems();
      ImGui::Separator();
      paletteControls(true);
    };
    // The tool that is on shows on the button that holds it (its list is closed while painting).
    auto markTool = [&] {
      if (paintTool_ == PaintTool::None) return;
      const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
      ImGui::GetWindowDrawList()->AddRect(a, b, IM_COL32(255, 205, 80, 255), ImGui::GetStyle().FrameRounding, 0, 2.0f);
    };
    ImVec2 belowSelect;
    group([&] {
      const char* label = !paintInSelect || paintTool_ == PaintTool::None ? kModeLabels[int(editor().selectMode())]
                          : paintTool_ == PaintTool::Brush                ? "Paint"
                          : paintTool_ == PaintTool::Fill                 ? "Fill"
                                                                          : "Pick";
      dropdown(label, "toolbar.select", "##selectmenu",
               paintInSelect ? "What a tap does: select (faces, cubes, corners...) or paint" : "What a tap selects (faces, cubes, corners...)",
               true, [&] {
                 selectModeItems();
                 if (paintInSelect) {
                   ImGui::Separator();
                   const FingerSpacing spacing(fingerSized());
                   if (ImGui::MenuItem("Paint...", nullptr, paintTool_ != PaintTool::None, modelling)) openPaintList_ = true;
                   record("toolbar.paint_list");
                   tipText("Paint brush, fill, eyedropper and the palette");
                 }
               });
      belowSelect = ImVec2(ImGui::GetItemRectMin().x, ImGui::GetItemRectMax().y + 2.0f);
      if (paintInSelect) {
        markTool();
        // Opened from the Select list (which has closed by now), under the same button.
        if (openPaintList_) ImGui::OpenPopup("##paintmenu");
        openPaintList_ = false;
        ImGui::SetNextWindowPos(belowSelect, ImGuiCond_Appearing);
        if (ImGui::BeginPopup("##paintmenu")) {
          paintList();
          ImGui::EndPopup();
        }
      }
    });
    group([&] {
      dropdown("Move", "toolbar.move", "##movemenu", "Move the selected cubes", modelling, [&] {
        ImGui::TextDisabled("Move the selection by");
        moveControls();
      });
    });
    group([&] { buildButtons(); });
    if (!paintInSelect) group([&] {
      dropdown("Paint", "toolbar.paint", "##paintmenu", "Paint brush, fill, eyedropper and the palette", modelling, paintList);
      markTool();
    });
    if (undoInToolbar_) group([&] { undoRedoButtons(); });
    // Where the row has no room for it (a phone upright), Edit > Symmetry holds the same list.
    group([&] { symmetryDropdown(true); }, true);
  } else {
    group([&] {
      ImGui::TextUnformatted("Add cube");
      ImGui::SameLine();
      addCubeControls(false);
    });
    group([&] {
      ImGui::TextUnformatted("Select");
      selectModeButtons();
    });
    group([&] {
      ImGui::TextUnformatted("Move");
      ImGui::SameLine();
      moveControls();
    });
    group([&] {
      buildButtons();
      ImGui::SameLine(0, 6);
      symmetryDropdown(false);
    });
    group([&] { paintToolButtons(); });
    // Undo / Redo, on a touch screen (no Ctrl+Z there; a two-finger tap undoes too).
    if (touchScreen_) group([&] { undoRedoButtons(); });
  }
  toolbarBottom_ = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y;
  ImGui::End();
}

void EditorUi::addCubeControls(bool stacked) {
  const bool modelling = editor().phase() == Phase::Modelling;
  ScopedDisabled disabled(!modelling);
  const float field = ImGui::GetFontSize() * 3.2f;
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (i) ImGui::SameLine();
    ImGui::SetNextItemWidth(field);
    intField("##add", (std::string("addcube.") + axes[i]).c_str(), &addPos_[i]);
    tipText(i == 0 ? "x of the new cube" : i == 1 ? "y of the new cube (up)" : "z of the new cube");
  }
  ImGui::SameLine();
  toggleButton("Batch", &batch_);
  record("addcube.batch");
  tipText("Batch mode: add nx x ny x nz cubes from x y z");
  // On a narrow screen the batch counts and Add go on a second row rather than off the edge.
  const ImGuiStyle& style = ImGui::GetStyle();
  const float countsWidth = 3 * (field + style.ItemSpacing.x) + ImGui::CalcTextSize("Add").x + 2 * style.FramePadding.x;
  const bool wrap = batch_ && (stacked || ImGui::GetItemRectMax().x + style.ItemSpacing.x + countsWidth >
                                              ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x);
  if (batch_) {
    const char* counts[3] = {"nx", "ny", "nz"};
    for (int i = 0; i < 3; ++i) {
      if (!(wrap && i == 0)) ImGui::SameLine();
      ImGui::SetNextItemWidth(field);
      intField("##count", (std::string("addcube.") + counts[i]).c_str(), &batchCount_[i], true);
      batchCount_[i] = std::clamp(batchCount_[i], 1, 1000);
      tipText("Number of cubes along this axis");
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Add")) {
    Json cmd = {{"op", "addCube"}, {"x", addPos_[0]}, {"y", addPos_[1]}, {"z", addPos_[2]}};
    if (batch_) {
      cmd["nx"] = batchCount_[0];
      cmd["ny"] = batchCount_[1];
      cmd["nz"] = batchCount_[2];
    }
    run(cmd);
  }
  record("addcube.add");
  tip("addCube");
}

namespace {
bool modeAvailable(int mode, bool modelling) {
  return !(modelling && mode == int(SelectMode::Edge)) && !(!modelling && mode == int(SelectMode::Body));
}
const char* const kModeTips[6] = {
    "No selection: clicks only orbit   [1]",
    "Select vertices (in modelling: shows a corner's coordinates)   [2]",
    "Select edges (post-processing)   [3]",
    "Select faces; Ctrl+click adds, drag a rectangle   [4]",
    "Select whole cubes (modelling)   [5]",
    "Select the whole model   [6]"};
const char* const kMultiTip = "Multi-select: a tap adds to the selection, or takes away what is selected (Ctrl+click)";
}  // namespace

void EditorUi::selectModeButtons() {
  const bool modelling = editor().phase() == Phase::Modelling;
  const int current = int(editor().selectMode());
  for (int m = 0; m < 6; ++m) {
    ImGui::SameLine(0, m == 0 ? -1.0f : 2.0f);
    {
      ScopedDisabled disabled(!modeAvailable(m, modelling));
      if (activeButton(kModeLabels[m], m == current)) run({{"op", "setSelectMode"}, {"mode", kModeNames[m]}});
    }
    record((std::string("mode.") + kModeNames[m]).c_str());
    tipText(kModeTips[m]);
  }
  // A finger has no Ctrl key.
  if (touchScreen_) {
    ImGui::SameLine(0, 8);
    toggleButton("Multi", &multiSelect_);
    record("mode.multi");
    tipText(kMultiTip);
  }
}

void EditorUi::selectModeItems() {
  const FingerSpacing spacing(fingerSized());
  const bool modelling = editor().phase() == Phase::Modelling;
  const int current = int(editor().selectMode());
  for (int m = 0; m < 6; ++m) {
    if (ImGui::MenuItem(kModeLabels[m], nullptr, m == current, modeAvailable(m, modelling)))
      run({{"op", "setSelectMode"}, {"mode", kModeNames[m]}});
    record((std::string("mode.") + kModeNames[m]).c_str());
    tipText(kModeTips[m]);
  }
  ImGui::Separator();
  ImGui::MenuItem("Multi-select", nullptr, &multiSelect_);
  record("mode.multi");
  tipText(kMultiTip);
}

void EditorUi::moveControls() {
  ScopedDisabled disabled(editor().phase() != Phase::Modelling);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 3.2f);
  intField("##movedist", "move.distance", &moveDistance_, true);
  moveDistance_ = std::clamp(moveDistance_, 1, 100000);
  tipText("Distance of a move, in cubes");
  const char* dirs[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  const char* dirLabels[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  for (int d = 0; d < 6; ++d) {
    ImGui::SameLine(0, 2);
    if (ImGui::Button(dirLabels[d])) run({{"op", "move"}, {"direction", dirs[d]}, {"distance", moveDistance_}});
    record((std::string("move.") + dirs[d]).c_str());
    tip("move");
  }
}

void EditorUi::buildButtons() {
  ScopedDisabled disabled(editor().phase() != Phase::Modelling);
  if (activeButton("Build", buildMode_)) toggleBuildMode();
  record("build.toggle");
  tipText("Build mode: a click on a face places a cube against it   [B]");
  ImGui::SameLine(0, 2);
  if (ImGui::Button("Extrude")) run({{"op", "extrude"}});
  record("extrude");
  tip("extrude");
}

namespace {
const char* const kBrushTip = "Paint brush: drag over faces to give them the current colour (a stroke is one undo step)   [P]";
const char* const kFillTip = "Fill: colour a face and every face joined to it that has its colour   [Shift+P]";
const char* const kEyedropperTip = "Eyedropper: take the colour of the face you click as the current colour   [I]";
}  // namespace

void EditorUi::paintToolButtons() {
  ScopedDisabled disabled(editor().phase() != Phase::Modelling);
  if (activeButton("Paint", paintTool_ == PaintTool::Brush)) togglePaintTool(PaintTool::Brush);
  record("paint.brush");
  tipText(kBrushTip);
  ImGui::SameLine(0, 2);
  if (activeButton("Fill", paintTool_ == PaintTool::Fill)) togglePaintTool(PaintTool::Fill);
  record("paint.fill");
  tipText(kFillTip);
  ImGui::SameLine(0, 2);
  if (activeButton("Pick", paintTool_ == PaintTool::Eyedropper)) togglePaintTool(PaintTool::Eyedropper);
  record("paint.eyedropper");
  tipText(kEyedropperTip);
  ImGui::SameLine(0, 4);
  // The current colour, square like a button: it opens the palette under itself.
  const Rgba c = editor().newCubeAttr().color;
  const float side = ImGui::GetFrameHeight();
  if (ImGui::ColorButton("##paintcolour", ImVec4(c.r, c.g, c.b, c.a), ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoTooltip,
                         ImVec2(side, side)))
    ImGui::OpenPopup("##palette");
  record("paint.colour");
  tipText("The current colour: what the brush and fill paint and the next cube gets; click for the palette");
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetItemRectMin().x, ImGui::GetItemRectMax().y + 2.0f), ImGuiCond_Appearing);
  if (ImGui::BeginPopup("##palette")) {
    paletteControls(true);
    ImGui::EndPopup();
  }
}

void EditorUi::paintToolItems() {
  const FingerSpacing spacing(fingerSized());
  const bool modelling = editor().phase() == Phase::Modelling;
  if (ImGui::MenuItem("Paint brush", "P", paintTool_ == PaintTool::Brush, modelling)) togglePaintTool(PaintTool::Brush);
  record("paint.brush_item");
  tipText(kBrushTip);
  if (ImGui::MenuItem("Fill", "Shift+P", paintTool_ == PaintTool::Fill, modelling)) togglePaintTool(PaintTool::Fill);
  record("paint.fill_item");
  tipText(kFillTip);
  if (ImGui::MenuItem("Eyedropper", "I", paintTool_ == PaintTool::Eyedropper, modelling)) togglePaintTool(PaintTool::Eyedropper);
  record("paint.eyedropper_item");
  tipText(kEyedropperTip);
}

namespace {
std::string colourName(const Rgba& c) {
  char text[64];
  const uint32_t k = colorKey(c);
  if (c.a < 1.0f) std::snprintf(text, sizeof text, "#%06X, alpha %.2f", unsigned(k >> 8), c.a);
  else std::snprintf(text, sizeof text, "#%06X", unsigned(k >> 8));
  return text;
}
}  // namespace

void EditorUi::paletteControls(bool inPopup) {
  const bool modelling = editor().phase() == Phase::Modelling;
  ScopedDisabled disabled(!modelling);
  const Rgba current = editor().newCubeAttr().color;
  // The custom colour: the picker of the current colour.
  float color[4] = {current.r, current.g, current.b, current.a};
  if (ImGui::ColorEdit4("Current colour##palette", color, ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_AlphaBar |
                                                         ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoTooltip))
    run({{"op", "setNewCube"}, {"color", {color[0], color[1], color[2], color[3]}}});
  record("palette.custom");
  tipText("The current colour (brush, fill and the next cube): click for a picker with any colour and transparency");
  if (!stroke_.active && modelColorsRevision_ != editor().revision()) {
    modelColors_ = colorsInUse(editor().grid(), 48);
    modelColorsRevision_ = editor().revision();
  }
  // Swatches as big as a button: a finger's 44 px, a mouse's frame height.
  const float size = ImGui::GetFrameHeight();
  const float spacing = 4.0f;
  const float right = inPopup ? ImGui::GetCursorScreenPos().x + std::max(6 * (size + spacing), ImGui::GetContentRegionAvail().x)
                              : ImGui::GetCursorScreenPos().x + ImGui::GetContentRegionAvail().x;
  auto swatches = [&](const std::vector<Rgba>& colors, const char* idPrefix) {
    for (size_t i = 0; i < colors.size(); ++i) {
      if (i > 0) {
        ImGui::SameLine(0, spacing);
        if (ImGui::GetCursorScreenPos().x + size > right + 0.5f) ImGui::NewLine();
      }
      const Rgba& c = colors[i];
      const std::string id = std::string(idPrefix) + std::to_string(i);
      if (ImGui::ColorButton(("##" + id).c_str(), ImVec4(c.r, c.g, c.b, c.a),
                             ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoTooltip, ImVec2(size, size))) {
        run({{"op", "setNewCube"}, {"color", {c.r, c.g, c.b, c.a}}});
        if (inPopup) ImGui::CloseCurrentPopup();  // back to the view, to paint with it
      }
      record(id.c_str());
      if (colorKey(c) == colorKey(current)) {  // the current colour is framed
        const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        ImGui::GetWindowDrawList()->AddRect(ImVec2(a.x - 1, a.y - 1), ImVec2(b.x + 1, b.y + 1), IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
      }
      if (ImGui::IsItemHovered()) {
        hoverTip_ = colourName(c) + ": make it the current colour";
        showDelayedTooltip();
      }
    }
  };
  ImGui::TextDisabled("Model colours");
  if (modelColors_.empty()) ImGui::TextDisabled("(no cubes yet)");
  swatches(modelColors_, "palette.model.");
  ImGui::TextDisabled("Recent");
  if (editor().recentColors().empty()) ImGui::TextDisabled("(colours painted or picked come here)");
  swatches(editor().recentColors(), "palette.recent.");
}

void EditorUi::undoRedoButtons() {
  {
    ScopedDisabled disabled(!editor().canUndo());
    if (ImGui::Button("Undo")) run({{"op", "undo"}});
  }
  record("toolbar.undo");
  tip("undo");
  ImGui::SameLine(0, 2);
  {
    ScopedDisabled disabled(!editor().canRedo());
    if (ImGui::Button("Redo")) run({{"op", "redo"}});
  }
  record("toolbar.redo");
  tip("redo");
}

void EditorUi::statusBar() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // A line of text, not a control: no taller for a finger.
  statusHeight_ = ImGui::GetFontSize() + 12.0f;
  ImGui::SetNextWindowPos(ImVec2(0, display.y - statusHeight_));
  ImGui::SetNextWindowSize(ImVec2(display.x, statusHeight_));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 0.5f * (statusHeight_ - ImGui::GetFontSize())));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollbar);
  const Editor& ed = session_.editor;
  const Selection& sel = ed.selection();
  std::string selText;
  if (ed.phase() == Phase::Modelling && sel.vertices.size() == 1) {
    const glm::ivec3 p = CubeGrid::cellOf(*sel.vertices.begin());
    selText = "vertex (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
  } else {
    const size_t n = sel.faces.size() + sel.cubes.size() + sel.vertices.size() + sel.edges.size();
    selText = std::to_string(n) + " selected";
  }
  // The model's numbers on the right, in a long and a short form; the message or tip on the
  // left. The tip wins: when it does not fit beside the long counters the short ones are
  // shown, and when not even those fit, none.
  char full[256], brief[128];
  if (ed.phase() == Phase::Modelling) {
    const char* mode = buildMode_ ? "BUILD"
                       : paintTool_ == PaintTool::Brush ? "PAINT"
                       : paintTool_ == PaintTool::Fill ? "FILL"
                       : paintTool_ == PaintTool::Eyedropper ? "EYEDROPPER" : "modelling";
    const bool plain = mode == std::string("modelling");
    const std::string symmetry = ed.symmetry().on() ? "  |  SYMMETRY " + symmetryText(ed.symmetry()) : "";
    std::snprintf(full, sizeof full, "%s  |  %zu cubes  %zu faces  level %d  |  %s%s", selText.c_str(), ed.grid().size(),
                  ed.surfaceReady() ? ed.surface().aliveFaceCount() : mainView_.liveFaceCount(),
                  ed.surfaceReady() ? ed.subdivLevel() : ed.shownLevel(),  // what the view shows
                  mode, symmetry.c_str());
    std::snprintf(brief, sizeof brief, "%zu cubes  L%d%s%s%s", ed.grid().size(), ed.subdivLevel(), plain ? "" : "  ", plain ? "" : mode,
                  ed.symmetry().on() ? "  SYM" : "");
  } else {
    std::snprintf(full, sizeof full, "%s  |  %zu vertices  %zu faces  |  post-processing", selText.c_str(),
                  ed.postMesh().vertexCount(), ed.postMesh().faceCount());
    std::snprintf(brief, sizeof brief, "%zu faces  post", ed.postMesh().faceCount());
  }
  const std::string& message = shownStatus();
  const bool showTipAfterError = statusError_ && !hoverTip_.empty();
  const float gap = 24.0f;
  const float leftWidth = ImGui::CalcTextSize(message.c_str()).x +
                          (showTipAfterError ? gap + ImGui::CalcTextSize(hoverTip_.c_str()).x : 0.0f);
  const float room = display.x - 2 * 8.0f - gap;
  const char* info = full;
  if (leftWidth + ImGui::CalcTextSize(full).x > room) info = brief;
  if (leftWidth + ImGui::CalcTextSize(info).x > room) info = "";
  const float infoWidth = ImGui::CalcTextSize(info).x;
  const float infoX = display.x - infoWidth - 8.0f;
  statusClipped_ = leftWidth > infoX - gap - 8.0f;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::PushClipRect(ImVec2(0, origin.y - 4), ImVec2(infoX - gap * 0.5f, origin.y + statusHeight_), true);
  ImGui::BeginGroup();
  if (statusError_) {
    ImGui::TextColored(kErrorColor, "%s", status_.c_str());
    if (showTipAfterError) {
      ImGui::SameLine(0, gap);
      ImGui::TextDisabled("%s", hoverTip_.c_str());
    }
  } else if (!hoverTip_.empty()) {
    ImGui::TextDisabled("%s", hoverTip_.c_str());
  } else {
    ImGui::TextUnformatted(status_.c_str());
  }
  ImGui::EndGroup();
  ImGui::PopClipRect();
  record("status");
  if (info[0]) {
    ImGui::SameLine(infoX - ImGui::GetWindowPos().x);
    ImGui::TextDisabled("%s", info);
  }
  ImGui::End();
  ImGui::PopStyleVar();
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
        openBytes(pathField_, bytes);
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
    ImGui::TextUnformatted("ends here; Undo brings the cubes back.");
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
        row("Right click", "Extrude, Delete, Mirror");
        row("Drag an arrow on the selection", "Move it along x, y or z (whole cubes; post-processing: Drag snap)");
        row("Drag a box (post-processing)", "Scale the selection along that axis");
        row("Right click or Escape while dragging", "Cancel the drag");
        row("One finger / two fingers", "Orbit / pinch zoom and pan");
        row("One finger on an arrow or box", "Drag it (a second finger cancels)");
        row("Tap / long press", "Select / Extrude, Delete, Mirror menu");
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
  const size_t slotsTotal = mainView_.surface() ? mainView_.surface()->baseSlots() : t.slotsRedone;
  lastEdit_ = {session_.lastReport().ms, t.mesh + surfaceBuildMs_, t.buffers, t.picking, t.selection,
               mainView_.liveFaceCount(), t.slotsRedone, slotsTotal, t.bytesUploaded};
  surfaceBuildMs_ = 0;
}

bool EditorUi::surfaceOnItsWay() const {
  const Editor& ed = session_.editor;
  return ed.phase() == Phase::Modelling && (!ed.surfaceReady() || mainView_.uploading());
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
  const float x = std::clamp(viewRect_.x + 0.5f * (viewRect_.w - w), margin, std::max(margin, display.x - w - margin));
  ImGui::SetNextWindowPos(ImVec2(x, viewRect_.y + viewRect_.h - margin), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::Begin("##backgroundexport", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoFocusOnAppearing);
  ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
  ImGui::Text("Exporting %s: %s ...", backgroundExport_.format.c_str(), backgroundExport_.stage.c_str());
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

Json EditorUi::debugState() const {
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
      {"batch", batch_},
      {"backgroundExport", {{"active", backgroundExport_.active}, {"format", backgroundExport_.format}, {"stage", backgroundExport_.stage}, {"fraction", backgroundExport_.fraction}}},
      {"surfaceBuild", {{"building", editor().surfaceBuilding()}, {"shell", editor().shellBuilding()}, {"uploading", mainView_.uploading()}, {"progress", editor().surfaceBuildProgress()}}},
      {"frameTimes",
       {{"shown", showFrameTimes_},
        {"frameMs", frameMs_},
        {"lastEdit",
         {{"command", lastEdit_.command}, {"mesh", lastEdit_.mesh}, {"buffers", lastEdit_.buffers},
          {"picking", lastEdit_.picking}, {"selection", lastEdit_.selection}, {"faces", lastEdit_.faces},
          {"slots", lastEdit_.slots}, {"slotsTotal", lastEdit_.slotsTotal}, {"bytes", lastEdit_.bytes}}}}},
      // The Post-processing tab's Position fields: values, relative flags, the selection's centre.
      {"postFields",
       {{"values", {ppPos_[0], ppPos_[1], ppPos_[2]}},
        {"relative", {ppRelative_[0], ppRelative_[1], ppRelative_[2]}},
        {"centre", {ppCentre_[0], ppCentre_[1], ppCentre_[2]}}}},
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
