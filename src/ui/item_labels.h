// The label of the widget ImGui added last (through its test-engine item hooks, which
// src/ui/imgui_config.h turns on): a button's, checkbox's, menu item's, list row's or tab's
// visible text, for the widget table's check that every label fits its widget.
#pragma once
#include <imgui.h>

#include <string>

namespace bl::ui {

struct ItemLabel {
  ImGuiID id = 0;
  std::string text;        // the visible part (before "##"); empty when it has none
  // A checkbox, a menu item or a menu: ImGui sizes it to its text (nothing to check there).
  bool sizedToText = false;
};

// Called once a frame before ImGui::NewFrame: the hooks report from then on.
void enableItemLabels();
const ItemLabel& lastItemLabel();
// The label of the item that has the mouse or keyboard now ("": none), for _debug().
const std::string& activeItemLabel();

}  // namespace bl::ui
