// Screen rectangles of the named widgets drawn in the last frame, in UI points (CSS pixels on
// the web). End-to-end tests click real widgets by id through the JS API.
#pragma once
#include <string>
#include <vector>

namespace bl::ui {

struct WidgetRect {
  std::string id;  // e.g. "menu.File", "file.export_glb", "addcube.x", "mode.face", "move.+x", "tab.colour"
  float x, y, w, h;
};

// The rectangles of the one editor window (defined by the app, which owns it).
const std::vector<WidgetRect>& lastFrameWidgetRects();

}  // namespace bl::ui
