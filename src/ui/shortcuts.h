// Keyboard shortcuts as text ("Ctrl+Shift+Z", "Delete", "E") matched against key presses.
// The app turns its key events into KeyPress values, so the UI needs no SDL.
#pragma once
#include <string>

namespace bl::ui {

struct KeyPress {
  std::string key;  // "A".."Z", "0".."9", "Delete", "Backspace", "Escape", "Enter", "F1".., "Tab"
  bool ctrl = false, shift = false, alt = false;  // ctrl also stands for Cmd on macOS
};

// True if the press is the shortcut, e.g. matches("Ctrl+Shift+Z", press).
bool matches(const std::string& shortcut, const KeyPress& press);

}  // namespace bl::ui
