// The command registry (after Goxel's action registry): every command's name, label, help
// text, default shortcut and undo behaviour. Menus, toolbars, shortcuts, the JS API and the
// tests all read it; Editor::run dispatches through it.
//
// Every command, its arguments (`args`, the defaults of optional ones) and its help text are in
// the registry in commands.cpp; `bricklayer-cli help commands` prints them (`--json` for scripts).
// A command is a JSON object, e.g. {"op": "addCube", "x": 0, "y": 0, "z": 0}. Every successful
// command's result carries "message": what it did, for the status bar ("Extruded 2 faces: 2 cubes
// added", "Deleted 3 cubes", "Undo: Move").
#pragma once
#include <string>
#include <vector>

#include "core/edit/editor.h"

namespace bl {

struct CommandInfo {
  const char* name;
  const char* label;     // for menus and buttons
  const char* help;      // status-bar tip
  const char* shortcut;  // e.g. "Ctrl+Z", "" for none
  bool undoable;
  // The arguments in JSON, "name=default" for optional ones; "none" when it takes none.
  const char* args = "";
};

const std::vector<CommandInfo>& commands();
const CommandInfo* findCommand(const std::string& name);

}  // namespace bl
