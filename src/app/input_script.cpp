#include "app/input_script.h"

#include <cstdio>
#include <cstdlib>

namespace bl {

namespace {
bool parsePoint(const std::string& text, float& x, float& y) { return std::sscanf(text.c_str(), "%f,%f", &x, &y) == 2; }
}  // namespace

bool InputScript::isOption(const std::string& o) {
  return o == "--click" || o == "--rclick" || o == "--ctrl-click" || o == "--hover" || o == "--drag" ||
         o == "--mdrag" || o == "--rdrag" || o == "--alt-drag" || o == "--key" || o == "--type" || o == "--wheel" || o == "--wait";
}

void InputScript::click(const std::string& where, int button, bool ctrl) {
  steps_.push_back(make(Step::Move, where, button, ctrl));
  steps_.push_back(make(Step::Press, "", button, ctrl));
  steps_.push_back(make(Step::Release, "", button, ctrl));
  steps_.push_back(make(Step::Wait));
  steps_.push_back(make(Step::Wait));
}

bool InputScript::addOption(const std::string& o, const std::string& v, std::string& error) {
  float x, y;
  const bool pointOk = (!v.empty() && v[0] == '@') || parsePoint(v, x, y);
  if (o == "--click" || o == "--rclick" || o == "--ctrl-click" || o == "--hover") {
    if (!pointOk) return error = o + " wants X,Y or @widget.id", false;
    if (o == "--hover") {
      steps_.push_back(make(Step::Move, v));
      steps_.push_back(make(Step::Wait));
    } else {
      click(v, o == "--rclick" ? 1 : 0, o == "--ctrl-click");
    }
    return true;
  }
  if (o == "--drag" || o == "--mdrag" || o == "--rdrag" || o == "--alt-drag") {
    float x0, y0, x1, y1;
    if (std::sscanf(v.c_str(), "%f,%f,%f,%f", &x0, &y0, &x1, &y1) != 4) return error = o + " wants X1,Y1,X2,Y2", false;
    const int button = o == "--mdrag" ? 2 : o == "--rdrag" ? 1 : 0;
    const bool alt = o == "--alt-drag";
    auto at = [](float px, float py) { return std::to_string(px) + "," + std::to_string(py); };
    steps_.push_back(make(Step::Move, at(x0, y0), button));
    Step press = make(Step::Press, "", button);
    press.alt = alt;
    steps_.push_back(press);
    for (int i = 1; i <= 10; ++i) {
      Step move = make(Step::Move, at(x0 + (x1 - x0) * i / 10.0f, y0 + (y1 - y0) * i / 10.0f), button);
      move.alt = alt;
      steps_.push_back(move);
    }
    steps_.push_back(make(Step::Release, "", button));
    steps_.push_back(make(Step::Wait));
    return true;
  }
  if (o == "--key") {
    Step s = make(Step::Key);
    s.key = v;
    steps_.push_back(s);
    steps_.push_back(make(Step::Wait));
    return true;
  }
  if (o == "--type") {
    Step s = make(Step::Type);
    s.key = v;
    steps_.push_back(s);
    steps_.push_back(make(Step::Wait));
    return true;
  }
  if (o == "--wheel") {
    Step s = make(Step::Wheel);
    s.amount = float(std::atof(v.c_str()));
    steps_.push_back(s);
    steps_.push_back(make(Step::Wait));
    return true;
  }
  if (o == "--wait") {
    for (int i = 0, n = std::atoi(v.c_str()); i < n; ++i) steps_.push_back(make(Step::Wait));
    return true;
  }
  return error = "unknown option " + o, false;
}

const ui::SyntheticInput& InputScript::advance(const std::vector<ui::WidgetRect>& rects,
                                               std::optional<ui::KeyPress>& key, std::string& error) {
  state_.wheel = 0;
  state_.text = nullptr;
  if (finished()) return state_;
  const Step& s = steps_[next_++];
  switch (s.kind) {
    case Step::Move:
      if (!s.where.empty() && s.where[0] == '@') {
        const std::string id = s.where.substr(1);
        bool found = false;
        for (const ui::WidgetRect& r : rects)
          if (r.id == id) {
            state_.x = r.x + r.w * 0.5f;
            state_.y = r.y + r.h * 0.5f;
            found = true;
            break;
          }
        if (!found) error = "no widget '" + id + "' in the last frame";
      } else {
        parsePoint(s.where, state_.x, state_.y);
      }
      state_.alt = s.alt;
      break;
    case Step::Press:
      state_.down[s.button] = true;
      state_.ctrl = s.ctrl;
      state_.alt = s.alt;
      break;
    case Step::Release:
      state_.down[s.button] = false;
      break;
    case Step::Key: {
      // "Ctrl+Shift+Z" -> the parts of a KeyPress.
      ui::KeyPress press;
      std::string rest = s.key;
      for (;;) {
        const size_t plus = rest.find('+');
        if (plus == std::string::npos || plus + 1 == rest.size()) break;
        const std::string mod = rest.substr(0, plus);
        if (mod == "Ctrl" || mod == "Cmd") press.ctrl = true;
        else if (mod == "Shift") press.shift = true;
        else if (mod == "Alt") press.alt = true;
        rest = rest.substr(plus + 1);
      }
      press.key = rest;
      key = press;
      break;
    }
    case Step::Wheel:
      state_.wheel = s.amount;
      break;
    case Step::Type:
      state_.text = s.key.c_str();  // the step outlives the frame
      break;
    case Step::Wait:
      state_.ctrl = state_.alt = false;
      break;
  }
  return state_;
}

}  // namespace bl
