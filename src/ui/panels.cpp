// The side panel (next-cube preview, Face form / Colour / Post-processing tabs), the 3D view
// window and its context menu, and drawing both views with the renderer.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <imgui.h>
#include <imgui_internal.h>

#include "core/edit/commands.h"
#include "core/mesh/mesh_ops.h"
#include "core/subdiv/refine.h"
#include "render/gl.h"
#include "ui/editor_ui.h"
#include "ui/widgets.h"

namespace bl::ui {

namespace {

const ImVec4 kWarnColor(1.0f, 0.75f, 0.2f, 1.0f);

Json colorJson(const Rgba& c) { return Json::array({c.r, c.g, c.b, c.a}); }
Json factorsJson(const FaceFactors& f) { return {{"face", f.face}, {"edge", f.edge}, {"vertex", f.vertex}}; }

// The first cube touched by the selection (modelling), to show its values in the forms.
const Cube* firstSelectedCube(const Editor& ed, int* dir) {
  const Selection& sel = ed.selection();
  *dir = -1;
  if (!sel.faces.empty()) {
    const uint64_t k = *sel.faces.begin();
    *dir = faceSelDir(k);
    return ed.grid().find(faceSelCell(k));
  }
  if (!sel.cubes.empty()) return ed.grid().find(CubeGrid::cellOf(*sel.cubes.begin()));
  return nullptr;
}

// ImGui 1.86 has no SeparatorText.
void sectionTitle(const char* text) {
  ImGui::Spacing();
  ImGui::TextDisabled("%s", text);
  ImGui::Separator();
}

}  // namespace

// ---------------------------------------------------------------- side panel

void EditorUi::sidePanel() {
  if (panelRect_.w < 1.0f || panelRect_.h < 1.0f) {  // folded away on a phone
    previewRect_ = {0, 0, 0, 0};
    return;
  }
  ImGui::SetNextWindowPos(ImVec2(panelRect_.x, panelRect_.y));
  ImGui::SetNextWindowSize(ImVec2(panelRect_.w, panelRect_.h));
  // Scrolls (with a scrollbar) when its content is taller than the window, e.g. on an 800 px
  // high screen in post-processing.
  ImGui::Begin("##side", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  previewPanel();
  ImGui::Spacing();

  // Draw mode (the thesis' polygon-mode combo box), also in the View menu.
  const int mode = int(settings_.mode);
  const char* modes[3] = {"Solid", "Wireframe", "Bounding box"};
  const char* modeIds[3] = {"view.mode.solid", "view.mode.wireframe", "view.mode.bbox"};
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.5f);
  if (beginList("Draw mode", "view.mode", modes[mode])) {
    for (int m = 0; m < 3; ++m)
      if (listRow(modes[m], m == mode, modeIds[m])) settings_.mode = render::DrawMode(m);
    endList();
  }
  tipText("How the model is drawn: solid faces, edges only, or its bounding box");

  refreshForm();
  // Entering or leaving post-processing brings up the tab that works in that phase.
  const Phase phase = editor().phase();
  const bool phaseChanged = phase != shownPhase_;
  shownPhase_ = phase;
  const ImGuiTabItemFlags showPost = phaseChanged && phase == Phase::PostProcessing ? ImGuiTabItemFlags_SetSelected : 0;
  const ImGuiTabItemFlags showForm = phaseChanged && phase == Phase::Modelling ? ImGuiTabItemFlags_SetSelected : 0;
  // Four tabs: where their names do not fit the panel (a tablet's finger-sized text, a phone),
  // shorter ones (the ids after ### keep each tab's identity).
  const char* const longNames[4] = {"Face form", "Colour", "Paint", "Post-processing"};
  float namesWidth = 0.0f;
  for (const char* name : longNames)
    namesWidth += ImGui::CalcTextSize(name).x + 2 * ImGui::GetStyle().FramePadding.x + ImGui::GetStyle().ItemInnerSpacing.x;
  const bool shortNames = namesWidth > ImGui::GetContentRegionAvail().x;
  if (ImGui::BeginTabBar("tabs")) {
    const bool faceForm = ImGui::BeginTabItem(shortNames ? "Form###faceform" : "Face form###faceform", nullptr, showForm);
    record("tab.faceform");
    tipText("Shape factors of each face of the selected cubes");
    if (faceForm) {
      faceFormTab();
      ImGui::EndTabItem();
    }
    const bool colour = ImGui::BeginTabItem("Colour###colour");
    record("tab.colour");
    tipText("Colour and transparency of the selected faces");
    if (colour) {
      colourTab();
      ImGui::EndTabItem();
    }
    const bool paintOpen = ImGui::BeginTabItem("Paint###paint");
    record("tab.paint");
    tipText("Paint brush, fill, eyedropper and the palette: the model's colours and the recent ones");
    if (paintOpen) {
      paintTab();
      ImGui::EndTabItem();
    }
    const bool post = ImGui::BeginTabItem(shortNames ? "Post###post" : "Post-processing###post", nullptr, showPost);
    record("tab.post");
    tipText("Free mesh editing: position, scale, subdivision");
    if (post) {
      postProcessingTab();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::Dummy(ImVec2(0, ImGui::GetFrameHeight()));  // room below the last control
  ImGui::End();
}

void EditorUi::previewPanel() {
  const FaceAttr attr = editor().newCubeAttr();
  const bool modelling = editor().phase() == Phase::Modelling;
  const float width = ImGui::GetContentRegionAvail().x;
  // In a phone's bottom sheet the picture leaves room for the controls.
  const ImVec2 size(width, std::round(std::min(width * 0.55f, compact_ ? panelRect_.h * 0.3f : width)));
  const ImVec2 at = ImGui::GetCursorScreenPos();
  previewRect_ = {at.x, at.y, size.x, size.y};
  if (previewTarget_.texture()) {
    // GL textures start at the bottom row: flip v.
    ImGui::Image((ImTextureID)(intptr_t)previewTarget_.texture(), size, ImVec2(0, 1), ImVec2(1, 0));
  } else {
    ImGui::Dummy(size);
  }
  record("preview.image");
  tipText(swapped_ ? "The model (drag to rotate); the main view shows the next cube"
                   : "The next cube at the current subdivision level (drag to rotate)");
  if (ImGui::IsItemHovered() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)) drag_ = Drag::PreviewOrbit;
  if (drag_ == Drag::PreviewOrbit) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const ImVec2 d = ImGui::GetIO().MouseDelta;
      render::Camera& cam = swapped_ ? camera_ : previewCamera_;
      cam.orbit(-d.x * 0.01f, d.y * 0.01f);
    } else {
      drag_ = Drag::None;
    }
  }

  ImGui::BeginDisabled(!modelling);
  const std::optional<Preset> preset = presetOf(attr.factors);
  const float third = (width - 2 * ImGui::GetStyle().ItemSpacing.x) / 3.0f;
  const char* presetIds[3] = {"block", "sphere", "octahedron"};
  // "Octahedron" does not fit a narrow panel.
  const bool narrow = third < ImGui::CalcTextSize("Octahedron").x + 2 * ImGui::GetStyle().FramePadding.x;
  const char* presetLabels[3] = {"Block", "Sphere", narrow ? "Octa" : "Octahedron"};
  for (int p = 0; p < 3; ++p) {
    if (p) ImGui::SameLine();
    if (activeButton(presetLabels[p], preset && int(*preset) == p, ImVec2(third, 0)))
      run({{"op", "setNewCube"}, {"preset", presetIds[p]}});
    record((std::string("preview.") + presetIds[p]).c_str());
    tipText("Ready-made shape of the next cube (sets the three factors)");
  }
  FaceFactors f = attr.factors;
  bool changed = false;
  // Sliders take what their labels leave.
  const float sliderWidth = std::max(60.0f, width - ImGui::CalcTextSize("Vertex factor").x - ImGui::GetStyle().ItemInnerSpacing.x - 4.0f);
  const float zero = 0.0f, one = 1.0f;
  ImGui::SetNextItemWidth(sliderWidth);
  changed |= valueSlider("Face factor", "preview.face", ImGuiDataType_Float, &f.face, &zero, &one, "%.2f");
  tipText("Face point: from the cube centre (0) to the face centroid (1)");
  ImGui::SetNextItemWidth(sliderWidth);
  changed |= valueSlider("Edge factor", "preview.edge", ImGuiDataType_Float, &f.edge, &zero, &one, "%.2f");
  tipText("Edge point: from the mean of the face points (0) to the edge midpoint (1)");
  ImGui::SetNextItemWidth(sliderWidth);
  changed |= valueSlider("Vertex factor", "preview.vertex", ImGuiDataType_Float, &f.vertex, &zero, &one, "%.2f");
  tipText("New vertex: from the face-point average F (0) to the old vertex V (1)");
  if (changed) run({{"op", "setNewCube"}, {"factors", factorsJson(f)}});  // not undoable: live while dragging

  bool smooth = attr.smooth;
  if (ImGui::Checkbox("Smooth", &smooth)) run({{"op", "setNewCube"}, {"smooth", smooth}});
  record("preview.smooth");
  tipText("Smooth: Catmull-Clark with the factors; off: subdivide without changing the shape");
  ImGui::SameLine();
  colourSwatch("Colour##next", "preview.color", attr.color, "Colour and transparency of the next cube: tap for a picker and the palette",
               [this](const Rgba& c) { run({{"op", "setNewCube"}, {"color", colorJson(c)}}); }, true);
  ImGui::EndDisabled();

  // Swap views on the same row where it fits, else on the next.
  sameLineIfFits(buttonWidth("Swap views"));
  if (ImGui::Button("Swap views")) swapped_ = !swapped_;
  record("preview.swap");
  tipText("Show the next cube in the main view and the model here (and back)");

  int level = editor().subdivLevel();
  ImGui::BeginDisabled(!modelling);  // post-processing subdivides with "Apply subdivision"
  ImGui::SetNextItemWidth(sliderWidth);
  const int minLevel = 0, maxLevel = kMaxSubdivLevel;
  if (valueSlider("Subdivision", "preview.level", ImGuiDataType_S32, &level, &minLevel, &maxLevel, "%d"))
    run({{"op", "setSubdivLevel"}, {"level", level}});
  tip("setSubdivLevel");
  ImGui::EndDisabled();
  if (editor().subdivLevel() >= 4)
    ImGui::TextColored(kWarnColor, "Level 4: 256 faces per cube face - slow for big models");
}

void EditorUi::refreshForm() {
  if (ImGui::IsAnyItemActive()) return;  // do not fight a slider being dragged
  const Editor& ed = session_.editor;
  if (ed.revision() == formRevision_ && ed.selectionRevision() == formSelectionRevision_) return;
  formRevision_ = ed.revision();
  formSelectionRevision_ = ed.selectionRevision();
  if (ed.phase() == Phase::Modelling) {
    int dir;
    const Cube* cube = firstSelectedCube(ed, &dir);
    const FaceAttr& shown = cube ? cube->faces[dir < 0 ? Top : dir] : ed.newCubeAttr();
    for (int d = 0; d < kDirCount; ++d) formFactors_[d] = cube ? cube->faces[d].factors : ed.newCubeAttr().factors;
    formColor_ = shown.color;
    formSmooth_ = shown.smooth;
  } else {
    const Selection& sel = ed.selection();
    const PolyMesh& m = ed.postMesh();
    if (!sel.faces.empty() && *sel.faces.begin() < m.faceCount()) {
      const FaceData& d = m.faces[*sel.faces.begin()];
      formColor_ = d.color;
      formSmooth_ = d.smooth;
    }
  }
}

void EditorUi::refreshPostFields() {
  // The absolute fields show where the selection is, following it as it changes (not while a
  // field is being typed into).
  const Editor& ed = session_.editor;
  if ((ed.revision() == ppFieldsRevision_ && ed.selectionRevision() == ppFieldsSelection_) || ImGui::IsAnyItemActive()) return;
  ppFieldsRevision_ = ed.revision();
  ppFieldsSelection_ = ed.selectionRevision();
  const std::vector<uint32_t> verts = ed.selectedPostVertices();
  const glm::dvec3 c = verts.empty() ? glm::dvec3(0.0) : centreOf(ed.postMesh(), verts);
  for (int i = 0; i < 3; ++i) {
    ppCentre_[i] = c[i];
    if (!ppRelative_[i]) ppPos_[i] = float(c[i]);
  }
}

void EditorUi::faceFormTab() {
  const bool modelling = editor().phase() == Phase::Modelling;
  if (!modelling) {
    ImGui::TextWrapped("The face form needs cubes: it is part of the modelling phase.");
    return;
  }
  if (editor().selection().faces.empty() && editor().selection().cubes.empty())
    hintText("Select faces or cubes to shape them.");
  ImGui::BeginDisabled(editor().selection().faces.empty() && editor().selection().cubes.empty());
  const char* shapes[4] = {"Block", "Sphere", "Octahedron", "Custom"};
  const char* presetIds[3] = {"block", "sphere", "octahedron"};
  // A finger's frames keep their height but less padding at the sides: five columns in a
  // tablet's panel.
  const ScopedStyleVar tight(fingerSized(), ImGuiStyleVar_FramePadding, ImVec2(4.0f, ImGui::GetStyle().FramePadding.y));
  const ImGuiStyle& style = ImGui::GetStyle();
  // Columns as wide as their text: the face's name, the shape list (without its arrow where
  // the panel is narrow, "Octahedron" shortened), then the three factors share the rest.
  const float w = ImGui::GetContentRegionAvail().x;
  const float nameW = ImGui::CalcTextSize("bottom").x + style.CellPadding.x * 2;
  const float factorW = ImGui::CalcTextSize("0.00").x + 2 * style.FramePadding.x + 2 * style.CellPadding.x + 2.0f;
  const float shapeRoom = w - nameW - 3 * factorW - 2 * style.CellPadding.x - 2 * style.FramePadding.x;
  // The list's arrow and "Octahedron" where they fit; the arrow before the long name; else neither.
  const float arrow = ImGui::GetFrameHeight(), longest = ImGui::CalcTextSize("Octahedron").x, shortest = ImGui::CalcTextSize("Custom").x;
  const bool longShapeNames = shapeRoom >= longest + arrow || (shapeRoom < shortest + arrow && shapeRoom >= longest);
  const bool roomForArrow = shapeRoom >= (longShapeNames ? longest : shortest) + arrow;
  const char* shapeLabels[4] = {"Block", "Sphere", longShapeNames ? "Octahedron" : "Octa", "Custom"};
  if (ImGui::BeginTable("faceform", 5, ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("Face", ImGuiTableColumnFlags_WidthFixed, nameW - 2 * style.CellPadding.x);
    ImGui::TableSetupColumn("Shape", ImGuiTableColumnFlags_WidthStretch);
    for (const char* name : {"F", "E", "V"}) ImGui::TableSetupColumn(name, ImGuiTableColumnFlags_WidthFixed, factorW - 2 * style.CellPadding.x);
    ImGui::TableHeadersRow();
    for (int d = 0; d < kDirCount; ++d) {
      ImGui::PushID(d);
      const std::string dir = dirName(d);
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::AlignTextToFramePadding();
      ImGui::TextUnformatted(dir.c_str());
      ImGui::TableSetColumnIndex(1);
      const std::optional<Preset> preset = presetOf(formFactors_[d]);
      const int shape = preset ? int(*preset) : 3;
      ImGui::SetNextItemWidth(-1);
      if (beginList("##shape", ("face." + dir + ".shape").c_str(), shapeLabels[shape], roomForArrow ? 0 : ImGuiComboFlags_NoArrowButton)) {
        for (int p = 0; p < 3; ++p)
          if (listRow(shapes[p], p == shape, ("face." + dir + ".shape." + presetIds[p]).c_str()))
            run({{"op", "setFaces"}, {"preset", presetIds[p]}, {"dir", dir}});
        endList();
      } else {
        tipText("Ready-made shape for this face of every selected cube");
      }
      float* values[3] = {&formFactors_[d].face, &formFactors_[d].edge, &formFactors_[d].vertex};
      const char* which[3] = {"face", "edge", "vertex"};
      for (int k = 0; k < 3; ++k) {
        ImGui::TableSetColumnIndex(2 + k);
        ImGui::SetNextItemWidth(-1);
        // A number to drag sideways or type (no slider handle to hide it in a narrow column);
        // one undo step per drag or typed value.
        if (factorField(("##" + std::string(which[k])).c_str(), ("face." + dir + "." + which[k]).c_str(), values[k]))
          run({{"op", "setFaces"}, {"factors", factorsJson(formFactors_[d])}, {"dir", dir}});
        tipText(k == 0 ? "Face factor of this face: drag sideways or type (0 to 1)"
                : k == 1 ? "Edge factor of this face: drag sideways or type (0 to 1)"
                         : "Vertex factor of this face: drag sideways or type (0 to 1)");
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("Whole cubes:");
  const float third = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3.0f;
  if (ImGui::Button("Block##all", ImVec2(third, 0))) run({{"op", "setFaces"}, {"preset", "block"}});
  record("face.all_block");
  tip("setFaces");
  ImGui::SameLine();
  if (ImGui::Button("Sphere##all", ImVec2(third, 0))) run({{"op", "setFaces"}, {"preset", "sphere"}});
  record("face.all_sphere");
  tip("setFaces");
  ImGui::SameLine();
  const bool narrow = third < ImGui::CalcTextSize("Octahedron").x + 2 * ImGui::GetStyle().FramePadding.x;
  if (ImGui::Button(narrow ? "Octa##all" : "Octahedron##all", ImVec2(third, 0))) run({{"op", "setFaces"}, {"preset", "octahedron"}});
  record("face.all_octahedron");
  tip("setFaces");
  ImGui::EndDisabled();
}

namespace {
std::string hexOf(const Rgba& c) {
  auto byte = [](float v) { return unsigned(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  char text[12];
  if (byte(c.a) == 255) std::snprintf(text, sizeof text, "#%02X%02X%02X", byte(c.r), byte(c.g), byte(c.b));
  else std::snprintf(text, sizeof text, "#%02X%02X%02X%02X", byte(c.r), byte(c.g), byte(c.b), byte(c.a));
  return text;
}
// "#RRGGBB" or "#RRGGBBAA" (the # optional, either case); anything else is no colour.
std::optional<Rgba> colourOfHex(const std::string& text) {
  std::string digits = text;
  digits.erase(std::remove_if(digits.begin(), digits.end(), [](char ch) { return ch == ' '; }), digits.end());
  if (!digits.empty() && digits[0] == '#') digits.erase(0, 1);
  if (digits.size() != 6 && digits.size() != 8) return std::nullopt;
  unsigned v[4] = {0, 0, 0, 255};
  for (size_t i = 0; i < digits.size(); i += 2) {
    char* end = nullptr;
    const std::string pair = digits.substr(i, 2);
    v[i / 2] = unsigned(std::strtoul(pair.c_str(), &end, 16));
    if (end != pair.c_str() + 2) return std::nullopt;
  }
  return Rgba{v[0] / 255.0f, v[1] / 255.0f, v[2] / 255.0f, v[3] / 255.0f};
}
}  // namespace

bool EditorUi::colourPicker(const char* id, Rgba& color, float width) {
  float c[4] = {color.r, color.g, color.b, color.a};
  ImGui::SetNextItemWidth(width);
  bool changed = ImGui::ColorPicker4((std::string("##") + id).c_str(), c,
                                     ImGuiColorEditFlags_AlphaBar | ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoSidePreview |
                                         ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_NoLabel);
  if (changed) color = {c[0], c[1], c[2], c[3]};
  record(id);
  // The colour as it is, and its hex code to type (the page's own field on a touch screen).
  const std::string hexId = std::string(id) + ".hex";
  auto& buffer = hexFields_[hexId];
  ImGui::PushID(hexId.c_str());
  const bool typing = ImGui::GetActiveID() == ImGui::GetID("##hex");
  ImGui::PopID();
  if (!typing) std::snprintf(buffer.data(), buffer.size(), "%s", hexOf(color).c_str());
  const float side = ImGui::GetFrameHeight();
  ImGui::ColorButton("##shown", ImVec4(color.r, color.g, color.b, color.a),
                     ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoDragDrop, ImVec2(side * 1.5f, side));
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::min(width - side * 1.5f - ImGui::GetStyle().ItemSpacing.x, ImGui::CalcTextSize("#DDDDDDDD").x * 1.6f));
  // A click selects the whole code, to type a new one over it.
  if (textField("##hex", hexId.c_str(), buffer.data(), buffer.size(), false, ImGuiInputTextFlags_AutoSelectAll))
    if (const std::optional<Rgba> typed = colourOfHex(buffer.data()); typed && *typed != color) {
      color = *typed;
      changed = true;
    }
  tipText("The colour as #RRGGBB, or #RRGGBBAA with its alpha (00 clear to FF opaque): type one");
  return changed;
}

void EditorUi::colourSwatch(const char* label, const char* id, const Rgba& color, const char* tipLine,
                            const std::function<void(const Rgba&)>& onPick, bool withPalette) {
  const float side = ImGui::GetFrameHeight();
  const std::string popup = std::string("##popup.") + id;
  if (ImGui::ColorButton((std::string("##") + id).c_str(), ImVec4(color.r, color.g, color.b, color.a),
                         ImGuiColorEditFlags_AlphaPreviewHalf | ImGuiColorEditFlags_NoTooltip, ImVec2(side, side)))
    ImGui::OpenPopup(popup.c_str());
  record(id);
  tipText(tipLine);
  const ImVec2 swatchMin = ImGui::GetItemRectMin(), swatchMax = ImGui::GetItemRectMax();
  const char* labelEnd = ImGui::FindRenderedTextEnd(label);
  if (labelEnd != label) {
    ImGui::SameLine(0, ImGui::GetStyle().ItemInnerSpacing.x);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(label, labelEnd);
  }
  // Below the swatch, kept on the screen: above it, or as low as fits, when there is no room.
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImVec2 at(swatchMin.x, swatchMax.y + 2.0f);
  const ImVec2 size(swatchPopupW_, swatchPopupH_);
  if (size.x > 0) {
    at.x = std::max(0.0f, std::min(at.x, display.x - size.x - 4.0f));
    if (at.y + size.y > display.y - 4.0f) at.y = swatchMin.y - 2.0f - size.y >= 4.0f ? swatchMin.y - 2.0f - size.y : std::max(0.0f, display.y - size.y - 4.0f);
  }
  ImGui::SetNextWindowPos(at);
  if (ImGui::BeginPopup(popup.c_str())) {
    if (at.x != swatchPopupX_ || at.y != swatchPopupY_) layoutSettling_ = true;
    swatchPopupX_ = at.x;
    swatchPopupY_ = at.y;
    const ImGuiStyle& style = ImGui::GetStyle();
    const float width = std::min(fingerSized() ? 300.0f : 240.0f, display.x - 2 * style.WindowPadding.x - 8.0f);
    Rgba c = color;
    if (colourPicker((std::string(id) + ".picker").c_str(), c, width)) onPick(c);
    if (withPalette) {
      ImGui::Separator();
      paletteSwatches(true, width);
    }
    swatchPopupW_ = ImGui::GetWindowSize().x;
    swatchPopupH_ = ImGui::GetWindowSize().y;
    ImGui::EndPopup();
  }
}

void EditorUi::colourTab() {
  const bool modelling = editor().phase() == Phase::Modelling;
  const bool hasFaces = !editor().selection().faces.empty() || (modelling && !editor().selection().cubes.empty());
  if (!hasFaces) hintText("Select faces (or cubes) to colour them.");
  ImGui::BeginDisabled(!hasFaces);
  if (colourPicker("colour.picker", formColor_, std::min(ImGui::GetContentRegionAvail().x, fingerSized() ? 320.0f : 260.0f)))
    colourPending_ = true;
  tip(modelling ? "setFaces" : "ppColor");
  // One undo step per pick: the colour is sent once the picker (any of its parts) is let go.
  if (colourPending_ && !ImGui::IsAnyItemActive()) {
    colourPending_ = false;
    if (modelling)
      run({{"op", "setFaces"}, {"color", colorJson(formColor_)}});
    else
      run({{"op", "ppColor"}, {"color", colorJson(formColor_)}});
  }
  if (ImGui::Button("Apply colour")) {
    if (modelling)
      run({{"op", "setFaces"}, {"color", colorJson(formColor_)}});
    else
      run({{"op", "ppColor"}, {"color", colorJson(formColor_)}});
  }
  record("colour.apply");
  tip(modelling ? "setFaces" : "ppColor");
  sameLineIfFits(ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize("Smooth faces").x);
  if (ImGui::Checkbox("Smooth faces", &formSmooth_)) {
    if (modelling)
      run({{"op", "setFaces"}, {"smooth", formSmooth_}});
    else
      run({{"op", "ppSmooth"}, {"smooth", formSmooth_}});
  }
  record("colour.smooth");
  tip(modelling ? "setFaces" : "ppSmooth");
  ImGui::EndDisabled();
  hintText("Alpha below 1 makes faces transparent.");
}

void EditorUi::paintTab() {
  if (editor().phase() != Phase::Modelling) {
    ImGui::TextWrapped("Painting colours cube faces: it is part of the modelling phase (post-processing colours "
                       "selected faces in the Colour tab).");
    return;
  }
  // The tools as buttons a third of the width each (finger-sized where the controls are).
  const float third = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3.0f;
  const struct {
    const char* label;
    const char* id;
    PaintTool tool;
    const char* tip;
  } tools[3] = {{"Brush", "paint.tab_brush", PaintTool::Brush, "Paint brush: drag over faces to colour them   [P]"},
                {"Fill", "paint.tab_fill", PaintTool::Fill, "Fill: a face and the faces of its colour joined to it   [Shift+P]"},
                {"Eyedropper", "paint.tab_eyedropper", PaintTool::Eyedropper, "Eyedropper: take a face's colour   [I]"}};
  const bool narrow = third < ImGui::CalcTextSize("Eyedropper").x + 2 * ImGui::GetStyle().FramePadding.x;
  for (int i = 0; i < 3; ++i) {
    if (i) ImGui::SameLine();
    if (activeButton(narrow && i == 2 ? "Pick" : tools[i].label, paintTool_ == tools[i].tool, ImVec2(third, 0)))
      togglePaintTool(tools[i].tool);
    record(tools[i].id);
    tipText(tools[i].tip);
  }
  paletteControls(false);
  hintText(touchScreen_ ? "One finger paints; two fingers orbit and zoom." : "Right or middle drag orbits while painting.");
}

void EditorUi::postProcessingTab() {
  const bool modelling = editor().phase() == Phase::Modelling;
  if (modelling) {
    ImGui::TextWrapped("Post-processing turns the cubes into a free mesh of vertices, edges and faces "
                       "(at the subdivision level shown) to move and scale them freely.");
    if (ImGui::Button("Enter post-processing...")) wantConfirmPost_ = true;
    record("post.enter");
    tip("enterPostProcessing");
    return;
  }
  // The way back: the cubes as post-processing began from them (its edits kept for Redo).
  const bool canGoBack = editor().stepsBackToModelling().has_value();
  ImGui::BeginDisabled(!canGoBack);
  if (ImGui::Button("Back to modelling")) run({{"op", "backToModelling"}});
  ImGui::EndDisabled();
  record("post.back");
  if (canGoBack) tip("backToModelling");
  else tipText("No cubes to go back to: the step that began post-processing is no longer in the history");
  if (ImGui::Button("Apply subdivision")) run({{"op", "ppSubdivide"}, {"level", 1}});
  record("post.subdivide");
  tip("ppSubdivide");
  sameLineIfFits(buttonWidth("Subdivide selected"));
  const bool noFaces = editor().selection().faces.empty();
  ImGui::BeginDisabled(noFaces);
  if (ImGui::Button("Subdivide selected")) run({{"op", "ppSubdivideSelected"}});
  ImGui::EndDisabled();
  record("post.subdivide_selected");
  if (noFaces) tipText("Select faces first (Face mode): only they are subdivided");
  else tip("ppSubdivideSelected");

  // The gizmo's arrows and boxes in the view: how far apart the places are where a drag lands.
  sectionTitle("Arrows in the view");
  static const float steps[] = {0.0f, 0.01f, 0.1f, 0.25f, 0.5f, 1.0f};
  static const char* const stepNames[] = {"off (free)", "0.01", "0.1", "0.25", "0.5", "1"};
  static const char* const stepIds[] = {"post.drag_snap.off", "post.drag_snap.0.01", "post.drag_snap.0.1",
                                         "post.drag_snap.0.25", "post.drag_snap.0.5", "post.drag_snap.1"};
  int current = 0;
  for (int i = 0; i < 6; ++i)
    if (steps[i] == ppDragSnap_) current = i;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
  if (beginList("drag snap", "post.drag_snap", stepNames[current])) {
    for (int i = 0; i < 6; ++i)
      if (listRow(stepNames[i], i == current, stepIds[i])) ppDragSnap_ = steps[i];
    endList();
  }
  tipText("Dragging an arrow moves the selection by multiples of this (off: freely); a box scales by steps of 0.1 "
          "unless off");

  sectionTitle("Position");
  const bool hasSelection = !editor().selection().empty();
  ImGui::BeginDisabled(!hasSelection);
  refreshPostFields();
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    ImGui::PushID(i);
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
    floatField(axes[i], (std::string("post.") + axes[i]).c_str(), &ppPos_[i], 0.1f, 1.0f);
    tipText(ppRelative_[i] ? "Relative: move the selection by this much along the axis"
                           : "Absolute: every selected vertex goes to this coordinate (shown: the selection's centre)");
    ImGui::SameLine();
    if (ImGui::Checkbox("relative", &ppRelative_[i]))
      ppPos_[i] = ppRelative_[i] ? 0.0f : float(ppCentre_[i]);  // an absolute field starts at the centre
    record((std::string("post.rel_") + axes[i]).c_str());
    tipText("Relative (keeps the shape) or absolute (flattens onto the coordinate)");
    ImGui::PopID();
  }
  if (hasSelection)
    ImGui::TextDisabled("Centre  %.2f  %.2f  %.2f", ppCentre_[0], ppCentre_[1], ppCentre_[2]);
  if (ImGui::Button("Move selection")) {
    // The command takes one mode for the axes it is given: relative and absolute axes go separately.
    Json relative = {{"op", "ppMove"}, {"mode", "relative"}}, absolute = {{"op", "ppMove"}, {"mode", "absolute"}};
    for (int i = 0; i < 3; ++i) {
      if (ppRelative_[i] && ppPos_[i] != 0.0f) relative[axes[i]] = ppPos_[i];
      if (!ppRelative_[i]) absolute[axes[i]] = ppPos_[i];
    }
    if (relative.size() > 2) run(relative);
    if (absolute.size() > 2) run(absolute);
    // The offsets are used up; the absolute fields show the new centre.
    for (int i = 0; i < 3; ++i)
      if (ppRelative_[i]) ppPos_[i] = 0.0f;
    ppFieldsRevision_ = 0;
  }
  record("post.move");
  tip("ppMove");

  sectionTitle("Scale");
  for (int i = 0; i < 3; ++i) {
    ImGui::PushID(10 + i);
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
    floatField(axes[i], (std::string("post.scale_") + axes[i]).c_str(), &ppScale_[i], 0.1f, 0.5f);
    tipText("Scale factor along this axis, about the selection's centre");
    ImGui::PopID();
  }
  if (ImGui::Button("Scale selection")) run({{"op", "ppScale"}, {"x", ppScale_[0]}, {"y", ppScale_[1]}, {"z", ppScale_[2]}});
  record("post.scale");
  tip("ppScale");
  ImGui::EndDisabled();
  if (!hasSelection) hintText("Select vertices, edges or faces to move or scale them.");

}

// ---------------------------------------------------------------- 3D view

void EditorUi::viewWindow() {
  ImGui::SetNextWindowPos(ImVec2(viewRect_.x, viewRect_.y));
  ImGui::SetNextWindowSize(ImVec2(viewRect_.w, viewRect_.h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("##view", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();  // Begin has taken it; the context menu and overlays keep the usual padding
  ImGui::InvisibleButton("##viewarea", ImVec2(viewRect_.w, viewRect_.h),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  record("view");
  const bool hovered = ImGui::IsItemHovered();
  if (hovered && hoverTip_.empty())
    hoverTip_ = buildMode_ ? "Build: click a face to place a cube against it; B leaves build mode"
                : paintTool_ == PaintTool::Brush
                    ? (touchScreen_ ? "Paint: one finger paints the faces it passes over; two fingers orbit and pinch zoom; P leaves"
                                    : "Paint: drag over faces to colour them; right or middle drag orbits, wheel zooms; P leaves")
                : paintTool_ == PaintTool::Fill ? "Fill: click a face to colour it and the faces of its colour joined to it; Shift+P leaves"
                : paintTool_ == PaintTool::Eyedropper ? "Eyedropper: click a face to take its colour; I leaves"
                : touchScreen_ ? "Tap selects; drag an arrow to move the selection; hold for the menu, hold and drag for a "
                                 "rectangle; one finger orbits, two zoom and pan"
                             // The arrows have a tip of their own when the pointer is on one.
                             : "Click selects, Ctrl+click adds, drag a rectangle; right/middle drag orbits, wheel zooms, "
                               "Shift+middle pans, F frames";
  handleViewInput(hovered);
  if (hovered && !hoverWhat_.empty()) hoverTip_ = hoverWhat_ + "   -   " + hoverTip_;
  if (gizmoDrag_.active)
    hoverTip_ = "Let go to " + std::string(gizmoDrag_.handle.part == render::GizmoPart::Scale ? "scale " : "move ") +
                gizmoDragLabel() + " (one undo step)" + (gizmoDrag_.byTouch ? "; a second finger cancels" : "; right click or Escape cancels");
  else if (hovered && gizmoHover_)
    hoverTip_ = gizmoTip(gizmoHover_);

  // Rubber band of a rectangle selection.
  if (drag_ == Drag::Rect) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 a(dragStart_.x, dragStart_.y), b(dragNow_.x, dragNow_.y);
    const ImVec2 lo(std::min(a.x, b.x), std::min(a.y, b.y)), hi(std::max(a.x, b.x), std::max(a.y, b.y));
    dl->AddRectFilled(lo, hi, IM_COL32(240, 60, 40, 40));
    dl->AddRect(lo, hi, IM_COL32(240, 80, 60, 220));
  }
  drawMirrorPreview();
  drawGizmo();
  frameTimesOverlay();
  surfaceBuildOverlay();
  backgroundExportOverlay();
  // Orientation gizmo, bottom-left: where x, y and z point from this camera.
  {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const render::Camera& cam = swapped_ ? previewCamera_ : camera_;
    const glm::mat4 view = cam.view();
    const ImVec2 centre(viewRect_.x + 42.0f, viewRect_.y + viewRect_.h - 42.0f);
    const ImU32 colours[3] = {IM_COL32(230, 60, 60, 255), IM_COL32(70, 200, 70, 255), IM_COL32(70, 110, 240, 255)};
    const char* names[3] = {"X", "Y", "Z"};
    int order[3] = {0, 1, 2};
    // Far axes first so the near ones are drawn over them.
    std::sort(order, order + 3, [&](int a, int b) { return view[a][2] < view[b][2]; });
    dl->AddCircleFilled(centre, 34.0f, IM_COL32(20, 20, 24, 110));
    for (int k : order) {
      const ImVec2 tip(centre.x + view[k][0] * 26.0f, centre.y - view[k][1] * 26.0f);
      dl->AddLine(centre, tip, colours[k], 2.0f);
      dl->AddCircleFilled(tip, 7.0f, colours[k]);
      const ImVec2 size = ImGui::CalcTextSize(names[k]);
      dl->AddText(ImVec2(tip.x - size.x * 0.5f, tip.y - size.y * 0.5f), IM_COL32(255, 255, 255, 255), names[k]);
    }
  }
  // An empty model says how to begin.
  if (!swapped_ && !mainView_.hasGeometry()) {
    // Each line centred; on a touch screen it names the buttons (and fits a phone's width).
    const char* lines[] = {"Empty model:", "Add (toolbar) places a cube at x y z,", "or press B and click the grid to build."};
    const char* touchLines[] = {"Empty model:", "Add places a cube at x y z,", "or tap Build, then the grid."};
    ImGui::SetCursorPosY(viewRect_.h * 0.25f);
    for (const char* line : touchScreen_ ? touchLines : lines) {
      ImGui::SetCursorPosX(std::max(4.0f, (viewRect_.w - ImGui::CalcTextSize(line).x) * 0.5f));
      ImGui::TextDisabled("%s", line);
    }
  }
  // View overlay: the mode of the mouse, top-left.
  ImGui::SetCursorPos(ImVec2(8, 6));
  if (buildMode_) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "BUILD MODE");
  else if (paintTool_ != PaintTool::None && !swapped_) {
    // The tool and, beside it, the colour it paints with.
    const char* name = paintTool_ == PaintTool::Brush ? "PAINT" : paintTool_ == PaintTool::Fill ? "FILL" : "EYEDROPPER";
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", name);
    const Rgba c = editor().newCubeAttr().color;
    ImGui::SameLine();
    ImGui::ColorButton("##toolcolour", ImVec4(c.r, c.g, c.b, c.a), ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_AlphaPreviewHalf,
                       ImVec2(ImGui::GetFontSize(), ImGui::GetFontSize()));
  } else if (swapped_) ImGui::TextDisabled("Next cube (swapped)");
  if (editor().phase() == Phase::Modelling && editor().symmetry().on())
    ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "SYMMETRY  %s", symmetryText(editor().symmetry()).c_str());
  contextMenu();
  ImGui::End();
}

void EditorUi::contextMenu() {
  if (wantContextMenu_) {
    ImGui::OpenPopup("viewcontext");
    wantContextMenu_ = false;
  }
  const FingerSpacing spacing(fingerSized());
  if (!ImGui::BeginPopup("viewcontext")) {
    contextAtFinger_ = false;
    return;
  }
  if (contextAtFinger_) {
    // Opened by a long press: beside the finger, so that lifting it presses no item (menu items
    // act on release). Beside it if the menu fits there, else below or above it; on the screen.
    const ImVec2 display = ImGui::GetIO().DisplaySize, size = ImGui::GetWindowSize();
    const float gap = 16.0f;
    const glm::vec2 f = contextFinger_;
    ImVec2 at;
    if (f.x + gap + size.x <= display.x || f.x - gap - size.x >= 0) {
      at.x = f.x + gap + size.x <= display.x ? f.x + gap : f.x - gap - size.x;
      at.y = std::clamp(f.y + gap, 0.0f, std::max(0.0f, display.y - size.y));
    } else {
      at.x = std::clamp(f.x - size.x * 0.5f, 0.0f, std::max(0.0f, display.x - size.x));
      at.y = f.y + gap + size.y <= display.y ? f.y + gap : std::max(0.0f, f.y - gap - size.y);
    }
    ImGui::SetWindowPos(at);
  }
  {  // the menu's whole box (its size is known from its second frame)
    const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    rects_.push_back({"context", at.x, at.y, size.x, size.y});
  }
  const bool modelling = editor().phase() == Phase::Modelling;
  const bool hasSelection = !editor().selection().empty();
  if (ImGui::MenuItem("Extrude", shortcut("extrude"), false, modelling && hasSelection)) run({{"op", "extrude"}});
  record("context.extrude");
  tip("extrude");
  if (ImGui::MenuItem("Delete", shortcut("delete"), false, modelling && hasSelection)) run({{"op", "delete"}});
  record("context.delete");
  tip("delete");
  const bool mirrorOpen = ImGui::BeginMenu("Mirror", modelling && hasSelection);
  record("context.mirror");
  if (mirrorOpen) {
    mirrorMenu("context.mirror_");
    ImGui::EndMenu();
  }
  const bool entityOpen = ImGui::BeginMenu("Entity cube", modelling && hasSelection);
  record("context.entity");
  if (entityOpen) {
    entityCubeItems("context.entity_");
    ImGui::EndMenu();
  }
  ImGui::Separator();
  if (ImGui::MenuItem("Select all", shortcut("selectAll"))) run({{"op", "selectAll"}});
  if (ImGui::MenuItem("Select none", shortcut("selectNone"))) run({{"op", "selectNone"}});
  if (ImGui::MenuItem("Frame selection", "F")) frameSelection();
  ImGui::EndPopup();
}

// ---------------------------------------------------------------- drawing

void EditorUi::syncPreview() {
  const FaceAttr& attr = editor().newCubeAttr();
  const int level = std::min(editor().subdivLevel(), kMaxSubdivLevel);
  if (previewEditor_ && attr == previewAttr_ && level == previewLevel_) return;
  previewAttr_ = attr;
  previewLevel_ = level;
  // The preview is an editor of its own holding one cube: the same shell and subdivision
  // code as the model, so what is previewed is what gets built.
  previewEditor_ = std::make_unique<Editor>();
  previewEditor_->run({{"op", "setNewCube"},
                       {"color", colorJson(attr.color)},
                       {"factors", factorsJson(attr.factors)},
                       {"smooth", attr.smooth}});
  previewEditor_->run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  previewEditor_->run({{"op", "setSubdivLevel"}, {"level", level}});
  previewEditor_->run({{"op", "setSelectMode"}, {"mode", "none"}});
  previewEditor_->run({{"op", "selectNone"}});
  previewView_.sync(*previewEditor_);
}

void EditorUi::renderViews(int fbWidth, int fbHeight) {
  if (!graphicsReady_) return;
  const float s = pixelScale_;
  syncMainView();
  syncPreview();
  camera_.viewport = glm::vec2(std::max(viewRect_.w * s, 1.0f), std::max(viewRect_.h * s, 1.0f));

  // The small window: into its texture.
  const int pw = int(std::lround(previewRect_.w * s)), ph = int(std::lround(previewRect_.h * s));
  if (pw > 0 && ph > 0) {
    previewTarget_.resize(pw, ph);
    previewTarget_.bind();
    render::Camera cam = swapped_ ? camera_ : previewCamera_;
    cam.viewport = glm::vec2(pw, ph);
    renderer_.beginView(0, 0, pw, ph, glm::vec4(0.20f, 0.21f, 0.23f, 1.0f));
    render::Scene scene = swapped_ ? mainView_.scene() : previewView_.scene();
    if (swapped_) scene.mirrorPlanes = symmetryPlanes();
    renderer_.drawScene(scene, cam, swapped_ ? settings_ : previewSettings_, s);
    renderer_.endView();
    render::RenderTarget::unbind();
  }

  // The main view: straight into the window, under the ImGui panels.
  glViewport(0, 0, fbWidth, fbHeight);
  glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const int vx = int(std::lround(viewRect_.x * s));
  const int vh = int(std::lround(viewRect_.h * s));
  const int vy = fbHeight - int(std::lround(viewRect_.y * s)) - vh;  // GL counts rows from the bottom
  const int vw = int(std::lround(viewRect_.w * s));
  renderer_.beginView(vx, vy, vw, vh);
  if (swapped_) {
    render::Camera cam = previewCamera_;
    cam.viewport = camera_.viewport;
    renderer_.drawScene(previewView_.scene(), cam, previewSettings_, s);
  } else {
    render::Scene scene = mainView_.scene();
    scene.mirrorPlanes = symmetryPlanes();  // the symmetry planes, where edits are mirrored
    // While a paint tool is on the faces show their colours, not the selection's stripes.
    render::ViewSettings settings = settings_;
    settings.showSelection = paintTool_ == PaintTool::None;
    renderer_.drawScene(scene, camera_, settings, s);
  }
  renderer_.endView();
}

}  // namespace bl::ui
