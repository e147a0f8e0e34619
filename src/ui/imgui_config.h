// Dear ImGui's user configuration (IMGUI_USER_CONFIG) of the web build: ImGui's own checks stay
// on in the shipped editor. A misuse (a pop without its push, an End without its Begin) then
// stops the editor with ImGui's message on the console and the page's "Bricklayer stopped"
// notice, instead of corrupting memory and freezing. The checks cost next to nothing.
#pragma once
#include <cstdio>
#include <cstdlib>

namespace bl::ui {
[[noreturn]] inline void imguiCheckFailed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "Dear ImGui check failed: %s (%s:%d)\n", expr, file, line);
  std::fflush(stderr);
  std::abort();
}
}  // namespace bl::ui

#define IM_ASSERT(expr) ((expr) ? (void)0 : ::bl::ui::imguiCheckFailed(#expr, __FILE__, __LINE__))

// ImGui's item hooks (meant for its test engine) are how the editor learns the label each
// widget draws: src/ui/item_labels.cpp keeps the last one, and the widget table
// (widget_rects.h) says whether that text fits its widget - the tests' "nothing clipped" check.
#define IMGUI_ENABLE_TEST_ENGINE
