// Scripted mouse and keys for native runs (--click, --drag, --key ...): how screenshots and
// tests drive the real UI without a display server. Each step lasts one frame.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "ui/imgui_host.h"
#include "ui/shortcuts.h"
#include "ui/widget_rects.h"

namespace bl {

class InputScript {
 public:
  // Adds the steps of one command-line option; false if it is not one or its value is bad.
  // Positions are "X,Y" in UI points or "@widget.id" (the centre of that widget last frame).
  bool addOption(const std::string& option, const std::string& value, std::string& error);
  static bool isOption(const std::string& option);
  bool empty() const { return steps_.empty(); }
  bool finished() const { return next_ >= steps_.size(); }

  // The input of this frame (and a key to press, if the step is one); advances one step.
  const ui::SyntheticInput& advance(const std::vector<ui::WidgetRect>& rects, std::optional<ui::KeyPress>& key,
                                    std::string& error);

 private:
  struct Step {
    enum Kind { Move, Press, Release, Key, Wheel, Type, Wait } kind = Wait;
    std::string where;  // position or @id (Move)
    int button = 0;
    bool ctrl = false, shift = false, alt = false;
    float amount = 0;  // wheel
    std::string key;
  };
  static Step make(Step::Kind kind, std::string where = "", int button = 0, bool ctrl = false) {
    Step s;
    s.kind = kind;
    s.where = std::move(where);
    s.button = button;
    s.ctrl = ctrl;
    return s;
  }
  void click(const std::string& where, int button, bool ctrl);
  std::vector<Step> steps_;
  size_t next_ = 0;
  ui::SyntheticInput state_;
};

}  // namespace bl
