#include "core/edit/selection.h"

namespace bl {

static const char* kModeNames[] = {"none", "vertex", "edge", "face", "body", "all"};

const char* selectModeName(SelectMode m) { return kModeNames[int(m)]; }

std::optional<SelectMode> selectModeFromName(const std::string& name) {
  for (int i = 0; i < 6; ++i)
    if (name == kModeNames[i]) return SelectMode(i);
  return std::nullopt;
}

}  // namespace bl
