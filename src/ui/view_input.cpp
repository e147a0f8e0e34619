// The main view's mouse and touch input: orbit / pan / zoom (Blender- and Goxel-like), click and
// rectangle selection, build mode, hover highlight. Picking casts rays against the display mesh
// as drawn and maps the hit back to what the select command takes.
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <glm/geometric.hpp>
#include <imgui.h>
#include <imgui_internal.h>  // closing the long press's menu when the finger drags on

#include "core/edit/entities.h"
#include "core/edit/paint.h"
#include "core/shell/shell.h"
#include "ui/editor_ui.h"

namespace bl::ui {

// What is under a pixel, ready for the select command and the hover overlay.
struct EditorUi::PickTarget {
  bool hit = false;
  uint32_t displayFace = 0;
  glm::vec3 point{0.0f};
  // Modelling: the cube face hit.
  glm::ivec3 cell{0};
  int dir = -1;
  Json select;  // {"faces": [...]} etc.; null when the mode picks nothing
  uint32_t body = 0;  // an entity cube picked whole: select lists one of its cells, a click all
  render::Highlight highlight;
};

namespace {

Json cellJson(const glm::ivec3& c) { return Json::array({c.x, c.y, c.z}); }

// The twelve edges of the unit cube at a cell: where build mode will place the next cube.
std::vector<std::pair<glm::vec3, glm::vec3>> cubeOutline(const glm::ivec3& cell) {
  return render::boxEdges(glm::vec3(cell), glm::vec3(cell) + glm::vec3(1.0f));
}

// Build mode without a face under the pointer: the ground cell (y = 0) the ray meets.
std::optional<glm::ivec3> groundCell(const render::Camera& camera, glm::vec2 viewPixel) {
  glm::vec3 origin, dir;
  camera.ray(viewPixel, origin, dir);
  if (std::fabs(dir.y) < 1e-6f) return std::nullopt;
  const float t = -origin.y / dir.y;
  if (t <= 0) return std::nullopt;
  const glm::vec3 p = origin + dir * t;
  return glm::ivec3(int(std::floor(p.x)), 0, int(std::floor(p.z)));
}

float pointSegmentDistance(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

}  // namespace

glm::vec2 EditorUi::toViewPixel(float x, float y) const {
  return glm::vec2(x - viewRect_.x, y - viewRect_.y) * pixelScale_;
}

// Modelling: the display faces of the shell faces of a cube.
std::vector<uint32_t> EditorUi::displayFacesOfCell(const glm::ivec3& cell) const {
  std::vector<uint32_t> faces;
  for (int d = 0; d < kDirCount; ++d) {
    const uint32_t slot = editor().shell().faceSlot(cell, d);
    if (slot == Shell::kNone) continue;
    const std::vector<uint32_t> some = mainView_.facesOfSlot(slot);
    faces.insert(faces.end(), some.begin(), some.end());
  }
  return faces;
}

EditorUi::PickTarget EditorUi::pick(glm::vec2 viewPixel) {
  PickTarget target;
  if (swapped_ || !mainView_.hasGeometry()) return target;
  glm::vec3 origin, dir;
  camera_.ray(viewPixel, origin, dir);
  const auto hit = mainView_.raycast(origin, dir);
  if (!hit) return target;
  target.hit = true;
  target.displayFace = hit->face;
  target.point = hit->point;

  const SelectMode mode = editor().selectMode();
  const uint32_t f = hit->face;
  auto screen = [&](const glm::vec3& p) { return glm::vec2(camera_.project(p)); };

  if (mainView_.modelling()) {
    const uint32_t slot = mainView_.baseSlotOf(f);
    if (slot >= editor().shell().faceSlotCount() || !editor().shell().faceAlive(slot)) return target;
    const Shell& shell = editor().shell();
    const Shell::FaceSource src = shell.faceSource(slot);
    target.cell = src.cell;
    target.dir = src.dir;
    const uint32_t entity = shell.faceEntity(slot);
    if (entity) {
      // An entity cube's rectangle: the unit cell under the pointer is where the flat rectangle
      // behind the rounded surface meets the ray (clamped to the rectangle), so that a click adds
      // or paints at the unit the user points at.
      const int axis = dirNormal(target.dir).x ? 0 : dirNormal(target.dir).y ? 1 : 2;
      const glm::ivec3 span = shell.faceSpan(slot);
      const float plane = float(src.cell[axis] + (dirNormal(target.dir)[axis] > 0 ? 1 : 0));
      const float t = std::abs(dir[axis]) > 1e-6f ? (plane - origin[axis]) / dir[axis] : 0.0f;
      const glm::vec3 onPlane = t > 0 ? origin + dir * t : hit->point;
      for (int a = 0; a < 3; ++a)
        if (a != axis) target.cell[a] = std::clamp(int(std::floor(onPlane[a])), src.cell[a], src.cell[a] + span[a] - 1);
    }
    switch (mode) {
      case SelectMode::Face:
        // A rectangle is selected by its anchor (the select command would map any of its units there).
        target.select = {{"faces", Json::array({Json::array({src.cell.x, src.cell.y, src.cell.z, dirName(target.dir)})})}};
        target.highlight.faces = mainView_.facesOfSlot(slot);
        break;
      case SelectMode::Body:
      case SelectMode::All:
        if (entity) {
          // An entity cube is one body: a click selects all its cells (listed only then, not on
          // every hover).
          target.body = entity;
          target.select = {{"cubes", Json::array({cellJson(src.cell)})}};
          for (uint32_t s : shell.entityFaceSlots(entity)) {
            const std::vector<uint32_t> some = mainView_.facesOfSlot(s);
            target.highlight.faces.insert(target.highlight.faces.end(), some.begin(), some.end());
          }
          break;
        }
        target.select = {{"cubes", Json::array({cellJson(target.cell)})}};
        target.highlight.faces = displayFacesOfCell(target.cell);
        break;
      case SelectMode::Vertex: {
        // The corner of the cube face (or entity rectangle) nearest to the pointer on screen.
        float best = INFINITY;
        glm::ivec3 bestPoint{0};
        for (uint32_t v : shell.faceVerts(slot)) {
          const glm::ivec3 p = shell.vertexPoint(v);
          const float d = glm::length(screen(glm::vec3(p)) - viewPixel);
          if (d < best) best = d, bestPoint = p;
        }
        target.select = {{"vertices", Json::array({cellJson(bestPoint)})}};
        target.highlight.points = {glm::vec3(bestPoint)};
        break;
      }
      default:
        break;
    }
    return target;
  }

  // Post-processing: indices of the free mesh (drawn as it is).
  const PolyMesh& mesh = mainView_.mesh();
  const uint32_t n = mesh.faceSize(f);
  const uint32_t* corners = mesh.faceCorners(f);
  switch (mode) {
    case SelectMode::Face:
    case SelectMode::All:
      target.select = {{"faces", Json::array({f})}};
      target.highlight.faces = {f};
      break;
    case SelectMode::Vertex: {
      float best = INFINITY;
      uint32_t bestVertex = corners[0];
      for (uint32_t i = 0; i < n; ++i) {
        const float d = glm::length(screen(glm::vec3(mesh.positions[corners[i]])) - viewPixel);
        if (d < best) best = d, bestVertex = corners[i];
      }
      target.select = {{"vertices", Json::array({bestVertex})}};
      target.highlight.points = {glm::vec3(mesh.positions[bestVertex])};
      break;
    }
    case SelectMode::Edge: {
      float best = INFINITY;
      uint32_t a = corners[0], b = corners[1 % n];
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t u = corners[i], v = corners[(i + 1) % n];
        const float d = pointSegmentDistance(viewPixel, screen(glm::vec3(mesh.positions[u])), screen(glm::vec3(mesh.positions[v])));
        if (d < best) best = d, a = u, b = v;
      }
      target.select = {{"edges", Json::array({Json::array({a, b})})}};
      target.highlight.lines = {{glm::vec3(mesh.positions[a]), glm::vec3(mesh.positions[b])}};
      break;
    }
    default:
      break;
  }
  return target;
}

void EditorUi::selectAt(glm::vec2 viewPixel, bool additive) { clickSelect(pick(viewPixel), additive); }

void EditorUi::clickSelect(const PickTarget& target, bool additive) {
  const SelectMode mode = editor().selectMode();
  if (mode == SelectMode::None) return;
  if (mode == SelectMode::All) {
    run({{"op", "selectAll"}});
    return;
  }
  if (!target.hit || target.select.is_null()) {
    if (!additive) run({{"op", "selectNone"}});  // a click into empty space clears, like Blender
    return;
  }
  Json cmd = target.select;
  cmd["op"] = "select";
  if (target.body) {
    Json cells = Json::array();
    for (const glm::ivec3& c : editor().grid().entityCells(target.body)) cells.push_back(cellJson(c));
    cmd["cubes"] = cells;
  }
  if (additive) cmd["toggle"] = true;
  run(cmd);
  if (editor().phase() == Phase::Modelling && mode == SelectMode::Vertex) {
    const Json& p = target.select["vertices"][0];
    setStatus("Vertex (" + std::to_string(p[0].get<int>()) + ", " + std::to_string(p[1].get<int>()) + ", " +
              std::to_string(p[2].get<int>()) + ")");
  }
}

void EditorUi::rectSelect(glm::vec2 a, glm::vec2 b, bool additive) {
  const SelectMode mode = editor().selectMode();
  if (mode == SelectMode::None || swapped_) return;
  if (mode == SelectMode::All) {
    run({{"op", "selectAll"}});
    return;
  }
  const glm::vec2 lo = glm::min(a, b), hi = glm::max(a, b);
  auto inside = [&](const glm::vec3& world) {
    const glm::vec3 p = camera_.project(world);
    return p.z >= 0.0f && p.z <= 1.0f && p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
  };
  // In solid mode only what is seen counts, unless Through is on; in wireframe and box mode
  // hidden elements too.
  const bool needVisible = settings_.mode == render::DrawMode::Solid && !rectThrough_;
  const glm::vec3 eye = camera_.eye();
  auto faceVisible = [&](uint32_t f, const glm::vec3& c) {
    if (!needVisible) return true;
    const glm::vec3 d = c - eye;
    const float len = glm::length(d);
    const auto hit = mainView_.raycast(eye, d / len, len * 1.001f + 1e-4f);
    return !hit || hit->face == f || hit->t >= len * 0.999f - 1e-4f;
  };
  auto pointVisible = [&](const glm::vec3& p) { return !needVisible || mainView_.visible(eye, p, 2e-3f); };

  Json list = Json::array();
  const char* key = "faces";
  if (mainView_.modelling()) {
    const Shell& shell = editor().shell();
    const LiveSurface& surface = *mainView_.surface();
    if (mode == SelectMode::Vertex) {
      key = "vertices";
      // A shell vertex keeps its index at every level (vertex points first), so display vertex
      // v is where lattice point v of the shell ended up: use it for visibility.
      std::set<uint64_t> seen;
      for (uint32_t v = 0; v < shell.vertexSlotCount(); ++v) {
        if (!shell.vertexAlive(v)) continue;
        const glm::ivec3 p = shell.vertexPoint(v);
        if (!inside(glm::vec3(p)) || !pointVisible(surface.position(v))) continue;
        if (seen.insert(CubeGrid::key(p)).second) list.push_back(cellJson(p));
      }
    } else {
      std::set<uint32_t> slotsIn;
      for (uint32_t f = 0; f < mainView_.faceSlots(); ++f) {
        if (!mainView_.faceAlive(f) || slotsIn.count(mainView_.baseSlotOf(f))) continue;
        const glm::vec3 c = mainView_.faceCentroid(f);
        if (inside(c) && faceVisible(f, c)) slotsIn.insert(mainView_.baseSlotOf(f));
      }
      std::set<uint64_t> cells;
      // Through the model: every cube whose centre lies inside, also those with no face outside.
      if (mode == SelectMode::Body && rectThrough_) {
        key = "cubes";
        for (const Cube& cube : editor().grid().cubes())
          if (inside(glm::vec3(cube.cell) + glm::vec3(0.5f)) && cells.insert(CubeGrid::key(cube.cell)).second) list.push_back(cellJson(cube.cell));
      }
      for (uint32_t slot : slotsIn) {
        const Shell::FaceSource s = shell.faceSource(slot);
        if (mode == SelectMode::Body) {
          key = "cubes";
          if (cells.insert(CubeGrid::key(s.cell)).second) list.push_back(cellJson(s.cell));
        } else {
          list.push_back(Json::array({s.cell.x, s.cell.y, s.cell.z, dirName(s.dir)}));
        }
      }
    }
  } else {
    const PolyMesh& mesh = mainView_.mesh();
    if (mode == SelectMode::Vertex) {
      key = "vertices";
      for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const glm::vec3 p(mesh.positions[v]);
        if (inside(p) && pointVisible(p)) list.push_back(v);
      }
    } else if (mode == SelectMode::Edge) {
      key = "edges";
      std::set<uint64_t> seen;
      for (uint32_t f = 0; f < mesh.faceCount(); ++f) {
        const uint32_t n = mesh.faceSize(f);
        const uint32_t* c = mesh.faceCorners(f);
        for (uint32_t i = 0; i < n; ++i) {
          const uint32_t u = c[i], w = c[(i + 1) % n];
          const glm::vec3 pu(mesh.positions[u]), pw(mesh.positions[w]);
          if (!inside(pu) || !inside(pw) || !seen.insert(edgeKey(u, w)).second) continue;
          if (pointVisible((pu + pw) * 0.5f)) list.push_back(Json::array({u, w}));
        }
      }
    } else {
      for (uint32_t f = 0; f < mesh.faceCount(); ++f) {
        const glm::vec3 c(mesh.centroid(f));
        if (inside(c) && faceVisible(f, c)) list.push_back(f);
      }
    }
  }
  Json cmd = {{"op", "select"}, {key, list}};
  if (additive) cmd["add"] = true;
  const Json result = run(cmd);
  if (result.value("ok", false))
    setStatus("Rectangle: " + std::to_string(list.size()) + " " + key +
              (rectThrough_ ? " (through the model)" : needVisible ? " (the ones in sight; Through takes hidden ones too)" : ""));
}

void EditorUi::buildAt(glm::vec2 viewPixel) {
  const PickTarget target = pick(viewPixel);
  if (target.hit && target.dir >= 0) {
    run({{"op", "extrude"},
         {"faces", Json::array({Json::array({target.cell.x, target.cell.y, target.cell.z, dirName(target.dir)})})}});
    return;
  }
  // Nothing under the pointer: place the cube on the ground grid (y = 0) where the ray meets it.
  if (const auto cell = groundCell(camera_, viewPixel))
    run({{"op", "addCube"}, {"x", cell->x}, {"y", cell->y}, {"z", cell->z}});
}

// ---- painting ----

void EditorUi::paintToolAt(glm::vec2 viewPixel) {
  const PickTarget t = pick(viewPixel);
  if (!t.hit || t.dir < 0) {
    setStatus(paintTool_ == PaintTool::Eyedropper ? "No face there to take a colour from" : "No face there to paint");
    return;
  }
  const Json face = Json::array({t.cell.x, t.cell.y, t.cell.z, dirName(t.dir)});
  if (paintTool_ == PaintTool::Brush) run({{"op", "paint"}, {"faces", Json::array({face})}});
  else if (paintTool_ == PaintTool::Fill) run({{"op", "fill"}, {"face", face}});
  else if (paintTool_ == PaintTool::Eyedropper) run({{"op", "pickColor"}, {"face", face}});
}

void EditorUi::strokeTo(glm::vec2 to) {
  if (surfaceOnItsWay()) return;  // the view picks nothing meanwhile
  const glm::vec2 from = stroke_.active ? stroke_.last : to;
  stroke_.active = true;
  stroke_.last = to;
  // Faces between this frame's pointer and the last one's count too: a fast drag skips none.
  const float step = 3.0f * pixelScale_;
  const int samples = std::max(1, int(std::ceil(glm::length(to - from) / step)));
  Json faces = Json::array();
  for (int i = 0; i <= samples; ++i) {
    const PickTarget t = pick(from + (to - from) * (float(i) / float(samples)));
    if (!t.hit || t.dir < 0) continue;
    if (stroke_.faces.insert(faceSelKey(t.cell, t.dir)).second)
      faces.push_back(Json::array({t.cell.x, t.cell.y, t.cell.z, dirName(t.dir)}));
  }
  if (faces.empty()) return;
  // The first command begins the stroke's undo step, the others add to it.
  run({{"op", "paint"}, {"faces", faces}, {"continue", stroke_.sent}});
  stroke_.sent = true;
}

void EditorUi::endStroke() { stroke_ = Stroke(); }

void EditorUi::updateHover(glm::vec2 viewPixel, bool inside) {
  const bool same = viewPixel == lastHoverPixel_ && hoverGeneration_ == mainView_.meshGeneration() &&
                    hoverMode_ == editor().selectMode() && hoverBuild_ == buildMode_ && hoverTool_ == paintTool_;
  if (same) return;
  lastHoverPixel_ = viewPixel;
  hoverGeneration_ = mainView_.meshGeneration();
  hoverMode_ = editor().selectMode();
  hoverBuild_ = buildMode_;
  hoverTool_ = paintTool_;
  hoverWhat_.clear();
  if (!inside) {
    mainView_.setHover({});
    return;
  }
  PickTarget target = pick(viewPixel);
  hoverWhat_ = describe(target);
  if (buildMode_ && editor().phase() == Phase::Modelling) {
    // Show the face the new cube will stand on and the outline of that cube.
    render::Highlight h;
    if (target.hit && target.dir >= 0) {
      h.faces = mainView_.facesOfSlot(mainView_.baseSlotOf(target.displayFace));
      h.lines = cubeOutline(target.cell + dirNormal(target.dir));
    } else if (!target.hit) {
      if (const auto cell = groundCell(camera_, viewPixel)) h.lines = cubeOutline(*cell);
    }
    mainView_.setHover(h);
    return;
  }
  if (paintTool_ != PaintTool::None && editor().phase() == Phase::Modelling) {
    // The face the tool acts on; for a fill, every face it will colour (up to a bound: the
    // highlight of a huge region would cost more than it says).
    render::Highlight h;
    if (target.hit && target.dir >= 0) {
      const uint32_t slot = mainView_.baseSlotOf(target.displayFace);
      if (paintTool_ == PaintTool::Fill) {
        const std::vector<uint32_t> region = sameColorRegion(editor().shell(), editor().grid(), slot);
        for (size_t i = 0; i < region.size() && i < 20000; ++i) {
          const std::vector<uint32_t> some = mainView_.facesOfSlot(region[i]);
          h.faces.insert(h.faces.end(), some.begin(), some.end());
        }
      } else {
        h.faces = mainView_.facesOfSlot(slot);
      }
    }
    mainView_.setHover(h);
    return;
  }
  mainView_.setHover(target.hit ? target.highlight : render::Highlight());
}

std::string EditorUi::describe(const PickTarget& target) const {
  if (!target.hit) return "";
  char text[160];
  auto vec = [](const Json& p) {
    char b[96];
    if (p[0].is_number_integer())
      std::snprintf(b, sizeof b, "(%d, %d, %d)", p[0].get<int>(), p[1].get<int>(), p[2].get<int>());
    else
      std::snprintf(b, sizeof b, "(%.2f, %.2f, %.2f)", p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    return std::string(b);
  };
  if (session_.editor.phase() == Phase::Modelling) {
    if (target.dir < 0) return "";
    if (target.select.contains("vertices"))
      return "Corner " + vec(target.select["vertices"][0]);
    const Cube* cube = session_.editor.grid().find(target.cell);
    const CubeGrid::EntityBox* box = cube && cube->entity ? session_.editor.grid().entityBox(cube->entity) : nullptr;
    if (box) {
      const glm::ivec3 n = box->size();
      std::snprintf(text, sizeof text, "Entity cube %d x %d x %d, %s face at (%d, %d, %d)", n.x, n.y, n.z, dirName(target.dir),
                    target.cell.x, target.cell.y, target.cell.z);
    } else {
      std::snprintf(text, sizeof text, "Cube (%d, %d, %d), %s face", target.cell.x, target.cell.y, target.cell.z, dirName(target.dir));
    }
    return text;
  }
  const PolyMesh& mesh = mainView_.mesh();
  if (target.select.contains("vertices")) {
    const uint32_t v = target.select["vertices"][0].get<uint32_t>();
    const glm::dvec3& p = mesh.positions[v];
    std::snprintf(text, sizeof text, "Vertex %u (%.2f, %.2f, %.2f)", v, p.x, p.y, p.z);
  } else if (target.select.contains("edges")) {
    std::snprintf(text, sizeof text, "Edge %u-%u", target.select["edges"][0][0].get<uint32_t>(),
                  target.select["edges"][0][1].get<uint32_t>());
  } else {
    std::snprintf(text, sizeof text, "Face %u (%u corners)", target.displayFace, mesh.faceSize(target.displayFace));
  }
  return text;
}

namespace {
constexpr double kTapSeconds = 0.6;        // a multi-finger tap is shorter than this
constexpr double kLongPressSeconds = 0.55; // a finger held still this long opens the menu
constexpr double kStrokeDelaySeconds = 0.15;  // a finger held this long with the brush begins a stroke
}  // namespace

void EditorUi::onFingers(const std::vector<Finger>& fingers) {
  touchScreen_ = true;
  const double now = ImGui::GetTime();
  const auto inViewRect = [&](const Finger& f) {
    return f.x >= viewRect_.x && f.x < viewRect_.x + viewRect_.w && f.y >= viewRect_.y && f.y < viewRect_.y + viewRect_.h;
  };
  // The gesture: begun by the first finger, ended by the last.
  if (fingers_.empty() && !fingers.empty()) {
    gesture_ = TouchGesture();
    gesture_.start = now;
    // In the view, and on it: not on a window over it (the colour picker, a menu, a list), whose
    // drags are that window's.
    const unsigned front = windowAt(fingers[0].x, fingers[0].y);
    const ImGuiWindow* view = ImGui::FindWindowByName("##view");
    gesture_.startedInView = inViewRect(fingers[0]) && !dialogOpen() && (front == 0 || (view && front == view->ID));
    // One finger coming down on a handle of the gizmo drags that handle instead of orbiting.
    if (gesture_.startedInView && fingers.size() == 1 && !swapped_ && drag_ == Drag::None &&
        startGizmoDrag(toViewPixel(fingers[0].x, fingers[0].y), true, fingers[0].id)) {
      gesture_.onGizmo = true;
      swallowTouchPress_ = true;
    }
  }
  if (gizmoDrag_.active && gizmoDrag_.byTouch) {
    if (fingers.empty()) {
      finishGizmoDrag(true);
    } else if (fingers.size() > 1) {
      finishGizmoDrag(false);  // a second finger: the gesture is a pinch after all
      gesture_.onGizmo = false;
    } else if (fingers[0].id == gizmoDrag_.finger) {
      updateGizmoDrag(toViewPixel(fingers[0].x, fingers[0].y));
    }
  }
  for (const Finger& f : fingers) {
    auto at = std::find_if(gesture_.down.begin(), gesture_.down.end(), [&](const Finger& d) { return d.id == f.id; });
    if (at == gesture_.down.end()) gesture_.down.push_back(f);
    else if (!gesture_.moved && glm::length(glm::vec2(f.x - at->x, f.y - at->y)) > kTouchSlopPx) {
      gesture_.moved = true;
      gesture_.vertical = std::fabs(f.y - at->y) > std::fabs(f.x - at->x);
    }
  }
  gesture_.maxFingers = std::max(gesture_.maxFingers, int(fingers.size()));
  // One finger that began over a panel and moves up or down: the panel scrolls under it (sideways
  // it drags the control it began on, a slider).
  if (!gesture_.startedInView && gesture_.moved && gesture_.vertical && gesture_.maxFingers == 1 && fingers.size() == 1 &&
      fingers_.size() == 1 && fingers_[0].id == fingers[0].id) {
    scrollPanelByFinger(fingers[0], fingers_[0]);
  }
  if (!fingers_.empty() && fingers.empty() && gesture_.startedInView && !gesture_.moved && !gesture_.onGizmo &&
      now - gesture_.start < kTapSeconds && !swapped_) {
    if (gesture_.maxFingers == 2) run({{"op", "undo"}});       // two-finger tap
    else if (gesture_.maxFingers == 3) run({{"op", "redo"}});  // three-finger tap
  }
  // Deltas between successive finger sets with the same ids.
  if (fingers.size() == fingers_.size() && !fingers.empty() && !swapped_) {
    bool sameIds = true;
    for (size_t i = 0; i < fingers.size(); ++i) sameIds &= fingers[i].id == fingers_[i].id;
    if (sameIds && gesture_.startedInView && inViewRect(fingers_[0]) && !gesture_.longPressed && !gesture_.onGizmo) {
      // With the brush one finger paints (handleViewInput), and two fingers orbit instead of
      // panning: orbiting stays a finger's gesture.
      const bool brush = paintTool_ == PaintTool::Brush;
      if (fingers.size() == 1) {
        if (!brush) camera_.orbit(-(fingers[0].x - fingers_[0].x) * 0.01f, (fingers[0].y - fingers_[0].y) * 0.01f);
      } else if (fingers.size() >= 2) {
        const glm::vec2 a0(fingers_[0].x, fingers_[0].y), b0(fingers_[1].x, fingers_[1].y);
        const glm::vec2 a1(fingers[0].x, fingers[0].y), b1(fingers[1].x, fingers[1].y);
        const float d0 = glm::length(b0 - a0), d1 = glm::length(b1 - a1);
        if (d0 > 1.0f && d1 > 1.0f) camera_.zoom(d0 / d1);
        const glm::vec2 shift = ((a1 + b1) - (a0 + b0)) * 0.5f;
        if (brush) camera_.orbit(-shift.x * 0.01f, shift.y * 0.01f);
        else camera_.pan(shift * pixelScale_);
      }
    }
  }
  fingers_ = fingers;
  // A finger orbits; it selects a rectangle only after a long press.
  if (!fingers_.empty() && drag_ == Drag::Rect && !gesture_.rectangle) drag_ = Drag::None;
}

void EditorUi::handleViewInput(bool hovered) {
  // While a new surface is being built, what the view shows no longer matches the shell: it
  // picks nothing (the progress window over it has a Cancel); nor while it is sent to the GPU.
  if (surfaceOnItsWay()) {
    hoverWhat_.clear();
    return;
  }
  ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse(io.MousePos.x, io.MousePos.y);
  const glm::vec2 pixel = toViewPixel(mouse.x, mouse.y);
  const bool touching = !fingers_.empty();

  // The gizmo's handles as they stand this frame. A mouse drag on one follows the pointer until
  // the button is let go (one command), a right click cancels it; a finger's drag is followed
  // in onFingers.
  gizmoShown_ = gizmoLayout();
  if (drag_ == Drag::Gizmo) {
    if (gizmoDrag_.byTouch && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) swallowTouchPress_ = false;  // its press came
    if (!gizmoDrag_.byTouch) {
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
        finishGizmoDrag(false);
      } else {
        updateGizmoDrag(pixel);
        if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) finishGizmoDrag(true);
      }
    }
    updateHover(pixel, false);
    return;
  }
  gizmoHover_ = hovered && !touching && !swapped_ ? render::pickGizmo(gizmoShown_, pixel, gizmoGrabPx(false)) : render::GizmoPick();

  // Swapped, the main view shows the next cube: it only turns and zooms.
  render::Camera& camera = swapped_ ? previewCamera_ : camera_;
  if (swapped_) camera.viewport = camera_.viewport;
  if (hovered && io.MouseWheel != 0.0f) {
    const float factor = std::pow(0.88f, io.MouseWheel);
    // Zoom towards the model point under the pointer (the eye and that point stay in line),
    // or towards the centre when the pointer is over empty space.
    glm::vec3 origin, dir;
    camera.ray(pixel, origin, dir);
    const auto hit = swapped_ ? std::nullopt : mainView_.raycast(origin, dir);
    if (hit) camera.target += (hit->point - camera.target) * (1.0f - factor);
    camera.zoom(factor);
  }

  // Start of a press in the view.
  if (hovered && drag_ == Drag::None && swallowTouchPress_ && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    swallowTouchPress_ = false;  // the emulated press of a finger that dragged a handle
  } else if (hovered && drag_ == Drag::None && !touching && gizmoHover_ && !io.KeyAlt &&
             ImGui::IsMouseClicked(ImGuiMouseButton_Left) && startGizmoDrag(pixel, false, 0)) {
    dragButton_ = 0;  // a press on a handle drags it: no click, no rectangle
  } else if (hovered && drag_ == Drag::None) {
    for (int button = 0; button < 3; ++button) {
      if (!ImGui::IsMouseClicked(button)) continue;
      dragButton_ = button;
      dragStart_ = dragNow_ = mouse;
      drag_ = Drag::Pending;
      dragByTouch_ = touching;
      // The brush paints from the press on (a finger's stroke is begun below, once it is
      // clearly one finger); Alt+left still orbits.
      if (button == 0 && paintTool_ == PaintTool::Brush && !touching && !io.KeyAlt && !swapped_) {
        drag_ = Drag::Paint;
        endStroke();
        strokeTo(pixel);
      }
      break;
    }
  }
  if (drag_ == Drag::Paint) {
    if (ImGui::IsMouseDown(0)) {
      dragNow_ = mouse;
      strokeTo(pixel);
    } else {
      endStroke();
      drag_ = Drag::None;
      dragButton_ = -1;
    }
  }
  // A finger's stroke with the brush: one finger in the view, once it moves or stays down a
  // moment (a second finger that follows at once makes a two-finger gesture instead). It paints
  // from where the finger came down.
  if (paintTool_ == PaintTool::Brush && !swapped_ && (touching || stroke_.byTouch)) {
    const bool oneFinger = touching && fingers_.size() == 1 && gesture_.maxFingers == 1 && gesture_.startedInView && !gesture_.down.empty();
    if (oneFinger && (stroke_.active || gesture_.moved || ImGui::GetTime() - gesture_.start >= kStrokeDelaySeconds)) {
      if (!stroke_.active) {
        endStroke();
        stroke_.byTouch = true;
        gesture_.painted = true;
        strokeTo(toViewPixel(gesture_.down[0].x, gesture_.down[0].y));
      }
      strokeTo(toViewPixel(fingers_[0].x, fingers_[0].y));
    } else if (stroke_.active) {
      endStroke();  // lifted, or a second finger came down
    }
  }

  // A long press of one finger held still: the context menu at the finger, acting on the face
  // under it when nothing is selected (a right click's behaviour). Its release is no click.
  if (touching && fingers_.size() == 1 && gesture_.maxFingers == 1 && gesture_.startedInView && !gesture_.moved &&
      !gesture_.longPressed && !gesture_.painted && !gesture_.onGizmo && !swapped_ && ImGui::GetTime() - gesture_.start >= kLongPressSeconds) {
    gesture_.longPressed = true;
    const glm::vec2 at = toViewPixel(fingers_[0].x, fingers_[0].y);
    if (editor().selection().empty()) {
      const PickTarget t = pick(at);
      if (t.hit && !t.select.is_null()) clickSelect(t, false);
    }
    wantContextMenu_ = true;
    contextAtFinger_ = true;
    contextFinger_ = glm::vec2(fingers_[0].x, fingers_[0].y);
    drag_ = Drag::None;
    dragButton_ = -1;
    setStatus("Choose from the menu, or drag on to select inside a rectangle");
  }
  // The held finger drags on: the menu goes and a rectangle selects, from where the finger was
  // held to where it lifts (a finger's left drag).
  if (touching && gesture_.longPressed && !gesture_.rectangle && fingers_.size() == 1 && !gesture_.down.empty() &&
      glm::length(glm::vec2(fingers_[0].x, fingers_[0].y) - contextFinger_) > kTouchSlopPx) {
    gesture_.rectangle = true;
    if (ImGui::GetCurrentContext()->OpenPopupStack.Size > 0) ImGui::ClosePopupToLevel(0, true);
    drag_ = Drag::Rect;
    dragButton_ = 0;
    dragStart_ = contextFinger_;
    dragByTouch_ = true;
  }

  if (drag_ == Drag::Pending || drag_ == Drag::Orbit || drag_ == Drag::Pan || drag_ == Drag::Rect) {
    dragNow_ = mouse;
    // A finger's rectangle lasts while the finger is down (its emulated press may be held back).
    const bool down = drag_ == Drag::Rect && gesture_.rectangle ? !fingers_.empty() : ImGui::IsMouseDown(dragButton_);
    if (drag_ == Drag::Pending && glm::length(mouse - dragStart_) > 4.0f) {
      // Which drag this is, decided once it moves (Blender/Goxel habits): a plain left drag
      // selects a rectangle; middle, right, Alt+left and touch orbit, with Shift they pan.
      const bool leftSelects = dragButton_ == 0 && !io.KeyAlt && !touching && !swapped_ && paintTool_ == PaintTool::None;
      drag_ = leftSelects ? Drag::Rect : io.KeyShift ? Drag::Pan : Drag::Orbit;
    }
    const glm::vec2 delta(io.MouseDelta.x, io.MouseDelta.y);
    if (drag_ == Drag::Orbit && !touching) camera.orbit(-delta.x * 0.008f, delta.y * 0.008f);
    if (drag_ == Drag::Pan && !touching) camera.pan(delta * pixelScale_);

    if (!down) {
      // A click (the swapped view has nothing to pick); a tap of several fingers is a gesture.
      if (drag_ == Drag::Pending && !swapped_ && !(dragByTouch_ && gesture_.maxFingers > 1)) {
        if (dragButton_ == 0) {
          if (paintTool_ != PaintTool::None) {
            if (!(dragByTouch_ && gesture_.painted)) paintToolAt(pixel);  // a finger's stroke has painted already
          } else if (buildMode_) buildAt(pixel);
          else clickSelect(pick(pixel), multiSelect_ || (!touching && (io.KeyCtrl || io.KeySuper)));
        } else if (dragButton_ == 1) {
          // Right click on a face with nothing selected: select it first, so the menu acts on it.
          if (editor().selection().empty()) {
            const PickTarget t = pick(pixel);
            if (t.hit && !t.select.is_null()) clickSelect(t, false);
          }
          wantContextMenu_ = true;
          contextAtFinger_ = false;  // under the pointer, as menus open
        }
      } else if (drag_ == Drag::Rect) {
        rectSelect(toViewPixel(dragStart_.x, dragStart_.y), pixel, multiSelect_ || io.KeyCtrl || io.KeySuper);
      }
      drag_ = Drag::None;
      dragButton_ = -1;
    }
  }

  const bool idle = drag_ == Drag::None || drag_ == Drag::Pending;
  // Over a handle the handle is what a press takes, not the face behind it.
  updateHover(pixel, hovered && idle && !touching && !gizmoHover_);
}

}  // namespace bl::ui
