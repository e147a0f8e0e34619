// The toolbars (Add cube, Select, Move, Build, Symmetry, Paint, Undo/Redo; one row of lists on a
// phone) and the status bar. Every control runs a command through EditorUi::run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <imgui.h>
#include <imgui_internal.h>

#include "core/edit/commands.h"
#include "core/edit/paint.h"
#include "ui/editor_ui.h"
#include "ui/widgets.h"

namespace bl::ui {

// ---------------------------------------------------------------- symmetry

// The toolbar's Symmetry button (red while on; the view's corner and the status bar name the
// planes): its list holds symmetryControls.
// Entity cubes: Merge, Split, Scale of Cube in a list under the button.
void EditorUi::entityDropdown() {
  const char* popup = "##entitymenu";
  ImVec2 below;
  {
    ScopedDisabled disabled(editor().phase() != Phase::Modelling);
    if (dropdownButton("Entity##entity", ImGui::IsPopupOpen(popup))) ImGui::OpenPopup(popup);
    below = ImVec2(ImGui::GetItemRectMin().x, ImGui::GetItemRectMax().y + 2.0f);
  }
  record("toolbar.entity");
  tipText("Entity cubes: merge selected cubes that fill a box into one big cube, split it, scale it by whole cubes");
  ImGui::SetNextWindowPos(below, ImGuiCond_Appearing);
  if (ImGui::BeginPopup(popup)) {
    entityCubeItems("entity.");
    ImGui::EndPopup();
  }
}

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
    if (activeButton(axisLabel.c_str(), on, buttonSize(axisLabel.c_str(), fingerSized()))) apply(axis, -1);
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
    if (ImGui::Button("Off##symoff", buttonSize("Off", fingerSized()))) {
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
  if (rowOfLists_) ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(ImGui::GetStyle().WindowPadding.x, 6.0f));
  ImGui::Begin("##toolbars", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (rowOfLists_) ImGui::PopStyleVar();  // Begin has taken it; the lists keep the usual padding
  // Toolbar groups flow like words: a group that would not fit (by its width last frame)
  // starts a new row.
  int groupIndex = 0;
  const float gap = rowOfLists_ ? 6.0f : 18.0f;
  // A group `onlyIfRoom` is left out rather than start a row of its own (a phone's one row).
  // A group not `shown` keeps its place in the count (each group's width is remembered by it).
  auto group = [&](auto&& controls, bool onlyIfRoom = false, bool shown = true) {
    if (!shown) {
      ++groupIndex;
      return;
    }
    if (groupIndex > 0) {
      const float used = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x;
      const float need = rowOfLists_ ? gap : 2 * gap + 8.0f;
      const bool fits = used + need + toolbarGroupWidth_[groupIndex] <= ImGui::GetWindowContentRegionMax().x;
      if (!fits && onlyIfRoom) {
        ++groupIndex;
        return;
      }
      if (fits) {
        ImGui::SameLine(0, gap);
        if (!rowOfLists_) {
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
  if (rowOfLists_) {
    // A phone or tablet: Add, Select and Move open their controls in a list below their button.
    // Narrower padding keeps the row on a 390 px screen (the buttons stay 44 px high).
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
    // One row where it fits (Build and Extrude start a second on the narrowest phones, or beside
    // a long Select label); post-processing leaves out the modelling tools it cannot use. What
    // has no room is in Edit too (Symmetry, Entity cube).
    group([&] { buildButtons(); }, false, modelling);
    group([&] {
      dropdown("Paint", "toolbar.paint", "##paintmenu", "Paint brush, fill, eyedropper and the palette", modelling, paintList);
      markTool();
    }, true, !paintInSelect && modelling);
    group([&] { undoRedoButtons(); }, false, undoInToolbar_);
    group([&] { symmetryDropdown(true); }, true, modelling);
    group([&] { entityDropdown(); }, true, modelling);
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
      ImGui::SameLine(0, 6);
      entityDropdown();
    });
    group([&] { paintToolButtons(); });
    // Undo / Redo, on a touch screen (no Ctrl+Z there; a two-finger tap undoes too).
    if (touchScreen_) group([&] { undoRedoButtons(); });
  }
  toolbarBottom_ = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y;
  ImGui::End();
}

void EditorUi::addCubeControls(bool stacked) {
  // x y z, Add, then Batch and its counts (shown greyed out until Batch is on): turning Batch on
  // or off moves no control. In a list (stacked) Batch and the counts take a second row.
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
  if (ImGui::Button("Add", buttonSize("Add", fingerSized()))) {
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
  if (!stacked) ImGui::SameLine();
  toggleButton("Batch", &batch_);
  record("addcube.batch");
  tipText(batch_ ? "Batch on: Add places nx x ny x nz cubes from x y z; click to add one cube again"
                 : "Batch mode: add nx x ny x nz cubes from x y z");
  ScopedDisabled countsOff(!batch_);
  const char* counts[3] = {"nx", "ny", "nz"};
  for (int i = 0; i < 3; ++i) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(field);
    intField("##count", (std::string("addcube.") + counts[i]).c_str(), &batchCount_[i], true);
    batchCount_[i] = std::clamp(batchCount_[i], 1, 1000);
    tipText("Number of cubes along this axis (with Batch on)");
  }
}

namespace {
bool modeAvailable(int mode, bool modelling) {
  return !(modelling && mode == int(SelectMode::Edge)) && !(!modelling && mode == int(SelectMode::Body));
}
const char* const kModeTips[6] = {
    "Orbit only: a click selects nothing and the selection stays as it is (Select none clears it)   [1]",
    "Select vertices (in modelling: shows a corner's coordinates)   [2]",
    "Select edges (post-processing)   [3]",
    "Select faces; Ctrl+click adds, drag a rectangle   [4]",
    "Select whole cubes (modelling)   [5]",
    "Select the whole model   [6]"};
const char* const kThroughTip = "Through: a rectangle selects everything inside it, hidden behind or inside the model too";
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
  ImGui::SameLine(0, 8);
  if (ImGui::Button("Select none")) run({{"op", "selectNone"}});
  record("mode.select_none");
  tip("selectNone");
  ImGui::SameLine(0, 2);
  toggleButton("Through", &rectThrough_);
  record("mode.through");
  tipText(kThroughTip);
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
  if (ImGui::MenuItem("Select none")) run({{"op", "selectNone"}});
  record("mode.select_none");
  tip("selectNone");
  ImGui::MenuItem("Through (rectangle)", nullptr, &rectThrough_);
  record("mode.through");
  tipText(kThroughTip);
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
    if (ImGui::Button(dirLabels[d], buttonSize(dirLabels[d], fingerSized()))) run({{"op", "move"}, {"direction", dirs[d]}, {"distance", moveDistance_}});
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
  // The custom colour: the picker of the current colour.
  colourSwatch("Current colour", "palette.custom", editor().newCubeAttr().color,
               "The current colour (brush, fill and the next cube): tap for a picker with any colour and transparency",
               [this](const Rgba& c) { run({{"op", "setNewCube"}, {"color", {c.r, c.g, c.b, c.a}}}); }, false);
  paletteSwatches(inPopup);
}

void EditorUi::paletteSwatches(bool inPopup, float width) {
  const Rgba current = editor().newCubeAttr().color;
  if (!stroke_.active && modelColorsRevision_ != editor().revision()) {
    modelColors_ = colorsInUse(editor().grid(), 48);
    modelColorsRevision_ = editor().revision();
  }
  // Swatches as big as a button: a finger's 44 px, a mouse's frame height.
  const float size = ImGui::GetFrameHeight();
  const float spacing = 4.0f;
  const float right = width > 0 ? ImGui::GetCursorScreenPos().x + width
                      : inPopup ? ImGui::GetCursorScreenPos().x + std::max(6 * (size + spacing), ImGui::GetContentRegionAvail().x)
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
  if (editor().recentColors().empty()) {
    if (inPopup) ImGui::TextDisabled("(colours painted or picked come here)");
    else hintText("(colours painted or picked come here)");
  }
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

}  // namespace bl::ui
