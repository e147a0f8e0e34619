#include "ui/shortcuts.h"

#include <algorithm>
#include <cctype>

namespace bl::ui {

namespace {
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  return s;
}
}  // namespace

bool matches(const std::string& shortcut, const KeyPress& press) {
  if (shortcut.empty()) return false;
  bool ctrl = false, shift = false, alt = false;
  std::string key;
  size_t start = 0;
  while (start <= shortcut.size()) {
    size_t plus = shortcut.find('+', start);
    // A trailing "+" is the key itself ("Ctrl++").
    if (plus == start && plus + 1 == shortcut.size()) plus = std::string::npos;
    const std::string part = upper(shortcut.substr(start, plus == std::string::npos ? std::string::npos : plus - start));
    if (plus == std::string::npos) {
      key = part;
      break;
    }
    if (part == "CTRL" || part == "CMD") ctrl = true;
    else if (part == "SHIFT") shift = true;
    else if (part == "ALT") alt = true;
    start = plus + 1;
  }
  return key == upper(press.key) && ctrl == press.ctrl && shift == press.shift && alt == press.alt;
}

}  // namespace bl::ui
