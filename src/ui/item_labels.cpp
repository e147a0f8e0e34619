#include "ui/item_labels.h"

#include <imgui_internal.h>

namespace bl::ui {
namespace {
ItemLabel last;
std::string active;
}

void enableItemLabels() {
  if (ImGuiContext* g = ImGui::GetCurrentContext()) g->TestEngineHookItems = true;
}

const ItemLabel& lastItemLabel() { return last; }
const std::string& activeItemLabel() { return active; }

}  // namespace bl::ui

// The hooks ImGui calls with IMGUI_ENABLE_TEST_ENGINE (imgui_internal.h). Only the label is kept.
// (The web build's ImGui is compiled with them; a native build against a packaged ImGui is not,
// and its widget table has no labels.)
#ifdef IMGUI_ENABLE_TEST_ENGINE
void ImGuiTestEngineHook_ItemAdd(ImGuiContext*, const ImRect&, ImGuiID) {}
void ImGuiTestEngineHook_ItemInfo(ImGuiContext* ctx, ImGuiID id, const char* label, ImGuiItemStatusFlags flags) {
  if (ctx->ActiveId == 0) bl::ui::active.clear();
  else if (id == ctx->ActiveId) bl::ui::active = label ? label : "";
  bl::ui::ItemLabel& l = bl::ui::last;
  l.id = id;
  const char* end = label ? ImGui::FindRenderedTextEnd(label) : nullptr;
  l.text.assign(label ? label : "", label ? end - label : 0);
  l.sizedToText = (flags & (ImGuiItemStatusFlags_Checkable | ImGuiItemStatusFlags_Openable)) != 0;
}
void ImGuiTestEngineHook_Log(ImGuiContext*, const char*, ...) {}
const char* ImGuiTestEngine_FindItemDebugLabel(ImGuiContext*, ImGuiID) { return nullptr; }
#endif  // IMGUI_ENABLE_TEST_ENGINE
