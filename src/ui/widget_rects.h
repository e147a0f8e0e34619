// Screen rectangles of the named widgets drawn in the last frame, in UI points (CSS pixels on
// the web). End-to-end tests click real widgets by id through the JS API.
#pragma once
#include <string>
#include <vector>

namespace bl::ui {

// Ids (a widget inside a closed menu or tab is not drawn, so it is absent until opened):
//  menus     menu.File menu.Edit menu.View menu.Help
//  File      file.new file.open file.save file.save_as file.import_obj file.export (submenu)
//            file.export_obj file.export_stl file.export_3mf file.export_glb
//  Edit      edit.undo edit.redo edit.extrude edit.delete edit.mirror (submenu) edit.mirror_x/_y/_z
//            edit.select_all edit.select_none edit.build_mode
//  View      view.solid view.wireframe view.bbox view.grid view.axes view.cube_edges view.subdiv_edges
//            view.frame view.frame_all view.swap; view.mode (draw-mode combo in the side panel)
//  Help      help.shortcuts help.about shortcuts.window
//  toolbars  addcube.x addcube.y addcube.z addcube.batch addcube.nx addcube.ny addcube.nz addcube.add
//            mode.none ("Orbit") mode.vertex mode.edge mode.face mode.body mode.all mode.select_none mode.through
//            move.distance move.+x move.-x move.+y move.-y move.+z move.-z build.toggle extrude
//  preview   preview.image preview.block preview.sphere preview.octahedron preview.face preview.edge
//            preview.vertex preview.smooth preview.color preview.swap preview.level
//  tabs      tab.faceform tab.colour tab.post
//  Face form face.<dir>.shape face.<dir>.face face.<dir>.edge face.<dir>.vertex (dir: bottom front
//            right back left top), face.all_block face.all_sphere face.all_octahedron
//  Colour    colour.picker colour.apply colour.smooth
//  Post      post.enter post.confirm post.cancel (confirm dialog) post.back post.subdivide post.subdivide_selected
//            post.x post.y post.z post.rel_x post.rel_y post.rel_z post.move
//            post.scale_x post.scale_y post.scale_z post.scale
//  view      view (the 3D view), context (its right-click menu) context.extrude context.delete
//            context.mirror context.mirror_x/_y/_z
//  dialogs   open.path open.ok (native Open), saveas.name saveas.ok; status (the status bar text)
//  phone     layout.panel (menu bar: the panel as a bottom sheet or drawer), toolbar.add toolbar.select
//            toolbar.move (the narrow toolbar's lists), toolbar.undo toolbar.redo, mode.multi
struct WidgetRect {
  std::string id;  // e.g. "menu.File", "file.export_glb", "addcube.x", "mode.face", "move.+x", "tab.colour"
  float x, y, w, h;
  // A field that takes typed text: "int" (signed), "count" (1 and up), "float" or "text"; the
  // page puts its own text field there for a finger (the on-screen keyboard). fieldW is the
  // width of the part that takes the text (steppers and the label follow it), value its text.
  std::string field = "";
  float fieldW = 0;
  std::string value = "";
  // The window that drew it (its root window's id): what lies above what is the windows' order.
  unsigned window = 0;
  // Filled in when the table is listed: the place of that window from the back (0) to the front,
  // and whether it is a popup (menu, list, dialog) drawn over the windows below it.
  int layer = 0;
  bool popup = false;
  // Whether it can be seen whole: `cut` when its window's edge cuts it at the side (a panel
  // scrolled up or down only hides it), and the text it shows inside itself (a button's label,
  // a list's choice) with its width and the room the widget leaves for it (room 0: not known).
  bool cut = false;
  bool partly = false;
  bool disabled = false;  // drawn greyed out: a press does nothing (and a field takes no typing)  // cut at the top or bottom: only part of it can be seen (scroll to it)
  std::string text = "";
  float textW = 0, room = 0;
};

// The table as JSON: [{"id": "...", "x": .., "y": .., "w": .., "h": .., "layer": .. [, "popup"] [, "cut"] [, "partly"] [, "disabled"]
//                      [, "text", "textW", "room"] [, "field", "fieldW", "value"]}, ...]
std::string widgetRectsJson(const std::vector<WidgetRect>& rects);

// The rectangles of the one editor window (defined by the app, which owns it), each with its
// window's layer and popup flag.
std::vector<WidgetRect> lastFrameWidgetRects();

// The text field that a tap at (x, y) would reach, or null: a field under a menu, a list or a
// dialog is not reached (web/bricklayer-keyboard.js opens the on-screen keyboard only over this).
const WidgetRect* fieldAtPoint(float x, float y);

// How the page's typing in a field stands: still typing, ended by leaving the field (a tap
// elsewhere, Escape), or ended by Enter / "Done" (which, like Enter in ImGui, also acts: the
// Export dialog's name field exports; leaving it must not).
enum class FieldEnd { Typing = 0, Left = 1, Enter = 2 };

// Text typed into the page's own field over the widget `id` (web/bricklayer-keyboard.js): the
// field takes it when it is next drawn.
void editFieldFromPage(const std::string& id, const std::string& text, FieldEnd end);

// For tests: the most time a frame gives to building a new surface (normally 25-100 ms), so
// that a browser test can press Cancel while a build is under way. 0 restores the default.
void setSurfaceBuildStepCapForTests(double ms);

// For tests: how long the editor goes on drawing after the last input or change (normally
// 150 ms, then at least four frames more); the control walk sets 0, so that each of its
// presses costs the frames ImGui needs and no more. A negative value restores the default.
void setSettleMsForTests(double ms);

// The size of the controls: 0 automatic (finger-sized where the main pointer is coarse), 1 mouse,
// 2 finger (View > Control size; the JS API's setControlSize).
void setControlSize(int kind);

}  // namespace bl::ui
