// File > Export...: format, subdivision level, the size of one cube, the up axis where the format
// leaves it open, linear MTL colours for OBJ, the selection only, a file name. It exports through
// Session::exportFiles and PlatformFiles::save, as the quick exports and the JS API do, and keeps
// its choices across visits (the setting "export", in the JS API's export options).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "core/subdiv/refine.h"
#include "ui/editor_ui.h"
#include "ui/widgets.h"

namespace bl::ui {
namespace {

bool isGltf(const std::string& format) { return format == "glb" || format == "gltf"; }
// glTF is +Y up by its specification; BRL is the document itself, in the editor's own axes.
bool upIsOpen(const std::string& format) { return !isGltf(format) && format != "brl"; }
bool printing(const std::string& format) { return format == "stl" || format == "stl-ascii" || format == "3mf"; }
// MTL and FBX colours have no colour space, and their readers disagree (Blender: linear).
bool hasLinearChoice(const std::string& format) { return format == "obj" || format == "fbx"; }
io::UpAxis defaultUp(const std::string& format) { return printing(format) ? io::UpAxis::Z : io::UpAxis::Y; }
// The unit a file's numbers are in when no unit is asked for (OBJ has none: its numbers read as metres).
io::LengthUnit fileUnit(const std::string& format) { return printing(format) ? io::LengthUnit::Millimetre : io::LengthUnit::Metre; }

}  // namespace

ExportRequest EditorUi::requestWithChoices(const std::string& format) const {
  ExportRequest r;
  r.format = format;
  if (format == "brl") return r;  // the document: no size, no axes
  const ExportChoices& c = exportChoices_;
  r.scale = c.scale;
  if (c.unit >= 0) r.unit = io::LengthUnit(c.unit);
  if (c.up >= 0 && upIsOpen(format)) r.up = io::UpAxis(c.up);
  r.linearColours = hasLinearChoice(format) && c.linearColours;
  return r;
}

// The choices as the JS API's export options plus "format", so that one parser
// (exportRequestFromJson) checks them when they come back.
void EditorUi::storeExportChoices() const {
  if (!files_.storeSetting) return;
  const ExportChoices& c = exportChoices_;
  Json j = {{"format", c.format}, {"subdiv", c.level}, {"scale", c.scale}, {"linearColours", c.linearColours},
            {"selection", c.selectionOnly}};
  if (c.unit >= 0) j["unit"] = io::lengthUnitName(io::LengthUnit(c.unit));
  if (c.up >= 0) j["up"] = io::upAxisName(io::UpAxis(c.up));
  files_.storeSetting("export", j.dump());
}

// A stored value that does not parse, names a format this build lacks or has a bad option
// (another version's, or edited by hand) is ignored as a whole: the defaults stay.
void EditorUi::restoreExportChoices() {
  if (!files_.loadSetting) return;
  const Json j = Json::parse(files_.loadSetting("export"), nullptr, false);
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string()) return;
  const auto r = exportRequestFromJson(j["format"].get<std::string>(), j);
  if (!r.ok() || !std::isfinite(float(r->scale))) return;
  ExportChoices& c = exportChoices_;
  c.format = r->format;
  c.level = r->subdiv;
  c.scale = float(r->scale);
  c.unit = r->unit ? int(*r->unit) : -1;
  c.up = r->up ? int(*r->up) : -1;
  c.linearColours = r->linearColours;
  c.selectionOnly = r->selectionOnly;
}

void EditorUi::exportDialog() {
  if (wantExport_) {
    wantExport_ = false;
    exportError_.clear();
    std::snprintf(exportName_, sizeof exportName_, "%s", session_.documentName.c_str());
    ImGui::OpenPopup("Export");
  }
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal("Export", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) return;
  ExportChoices& c = exportChoices_;
  const std::string& format = c.format;
  const ImGuiStyle& style = ImGui::GetStyle();
  // Labels in a column, controls beside them; narrow enough for a 390 px phone with finger-sized text.
  const float labelW = ImGui::CalcTextSize("One cube =").x + style.ItemSpacing.x * 2;
  const float fieldW = std::min(ImGui::GetFontSize() * 15.0f, display.x - labelW - style.WindowPadding.x * 2 - 24.0f);
  // The next widget, `width` wide, beside the last where the screen has room, else under it in
  // the controls' column (a phone).
  auto besideIfFits = [&](float width) {
    if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + width <= display.x - style.WindowPadding.x - 8.0f) ImGui::SameLine();
    else ImGui::SetCursorPosX(labelW);
  };
  auto label = [&](const char* text) {
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(text);
    ImGui::SameLine(labelW);
  };

  label("Format");
  const io::FileFormat* current = io::formatById(format);
  ImGui::SetNextItemWidth(fieldW);
  // The format's whole name where it fits; else without its extension, else its short name (a phone).
  std::string shownFormat = current ? current->label : format;
  const float formatRoom = fieldW - ImGui::GetFrameHeight() - 2 * style.FramePadding.x;
  if (current && ImGui::CalcTextSize(shownFormat.c_str()).x > formatRoom) {
    shownFormat = shownFormat.substr(0, shownFormat.rfind(" ("));
    if (ImGui::CalcTextSize(shownFormat.c_str()).x > formatRoom) shownFormat = io::shortName(*current);
  }
  if (beginList("##format", "export.format", shownFormat.c_str())) {
    for (const io::FileFormat& f : io::formats()) {
      if (!f.write) continue;  // formats added later appear by themselves
      if (listRow(f.label, format == f.id, ("export.format." + std::string(f.id)).c_str())) c.format = f.id;
    }
    endList();
  }

  label("Level");
  const std::string shownLevel = "As shown (" + std::to_string(editor().subdivLevel()) + ")";
  ImGui::SetNextItemWidth(fieldW);
  if (beginList("##level", "export.level", c.level < 0 ? shownLevel.c_str() : std::to_string(c.level).c_str())) {
    for (int level = -1; level <= kMaxSubdivLevel; ++level) {
      const std::string text = level < 0 ? shownLevel : std::to_string(level);
      if (listRow(text.c_str(), c.level == level, ("export.level." + (level < 0 ? std::string("shown") : std::to_string(level))).c_str()))
        c.level = level;
    }
    endList();
  }

  {
    const ScopedDisabled noSize(format == "brl");
    label("One cube =");
    ImGui::SetNextItemWidth(fieldW);
    floatField("##scale", "export.scale", &c.scale, 1.0f, 10.0f);
    ImGui::NewLine();
    ImGui::SameLine(labelW);
    const int shownUnit = c.unit >= 0 ? c.unit : int(fileUnit(format));
    for (io::LengthUnit u : {io::LengthUnit::Millimetre, io::LengthUnit::Centimetre, io::LengthUnit::Metre}) {
      const char* name = io::lengthUnitName(u);
      if (ImGui::RadioButton(name, shownUnit == int(u))) c.unit = int(u);
      record((std::string("export.unit_") + name).c_str());
      ImGui::SameLine();
    }
    ImGui::NewLine();
  }

  {
    const bool open = upIsOpen(format);
    const ScopedDisabled fixed(!open);
    label("Up");
    const int shownUp = open && c.up >= 0 ? c.up : int(defaultUp(format));
    if (ImGui::RadioButton("+Y", shownUp == int(io::UpAxis::Y))) c.up = int(io::UpAxis::Y);
    record("export.up_y");
    ImGui::SameLine();
    if (ImGui::RadioButton("+Z", shownUp == int(io::UpAxis::Z))) c.up = int(io::UpAxis::Z);
    record("export.up_z");
    const char* note = isGltf(format) ? "(glTF: always +Y)" : format == "brl" ? "(the editor's)" : "";
    if (note[0]) {
      besideIfFits(ImGui::CalcTextSize(note).x);
      ImGui::TextDisabled("%s", note);
    }
  }

  if (hasLinearChoice(format)) {
    ImGui::Checkbox("Colours for Blender (linear)", &c.linearColours);
    record("export.linear_colours");
    tipText(format == "obj" ? "Blender reads MTL colours as linear values; three.js and most others as sRGB (the default)"
                            : "Blender reads FBX material colours as linear values; three.js as sRGB (the default)");
  }

  label("Export");
  if (ImGui::RadioButton("Whole model", !c.selectionOnly)) c.selectionOnly = false;
  record("export.whole");
  besideIfFits(ImGui::GetFrameHeight() + style.ItemInnerSpacing.x + ImGui::CalcTextSize("Selection only").x);
  if (ImGui::RadioButton("Selection only", c.selectionOnly)) c.selectionOnly = true;
  record("export.selection");

  label("File name");
  ImGui::SetNextItemWidth(fieldW);
  const bool enter = textField("##name", "export.name", exportName_, sizeof exportName_, true);

  if (!exportError_.empty()) {
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + labelW + fieldW);
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", exportError_.c_str());
    ImGui::PopTextWrapPos();
  }
  if (ImGui::Button("Export") || enter) {
    ExportRequest r = requestWithChoices(format);
    r.subdiv = c.level;
    r.selectionOnly = c.selectionOnly;
    r.baseName = exportName_;
    // "chair.stl" names the file chair.stl, not chair.stl.stl; no folders in a download's name.
    const std::string ext = current ? current->extension : "";
    if (r.baseName.size() > ext.size() && r.baseName.compare(r.baseName.size() - ext.size(), ext.size(), ext) == 0)
      r.baseName.resize(r.baseName.size() - ext.size());
    std::replace(r.baseName.begin(), r.baseName.end(), '/', '_');
    std::replace(r.baseName.begin(), r.baseName.end(), '\\', '_');
    Json result = exportRequest(r);
    if (result.value("ok", false)) {
      storeExportChoices();
      ImGui::CloseCurrentPopup();
    } else {
      exportError_ = result.value("error", std::string("export failed"));
    }
  }
  record("export.ok");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  record("export.cancel");
  ImGui::EndPopup();
}

}  // namespace bl::ui
