// The transform gizmo on the selection (thesis 6.3: moving and scaling by hand instead of form
// fields): three axis arrows from the selection's centre, x red, y green, z blue, and in the
// post-processing phase a scale box at each arrow's end. A drag along a handle shows where the
// selection will land and runs ONE command when let go (`move` snapped to whole cubes, `ppMove`
// relative snapped to the Drag snap step, `ppScale`), so undo, the JS API and the tests see one
// step. The maths (layout, picking, drag -> distance) is render/gizmo.*, GL-free and unit-tested.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <glm/geometric.hpp>
#include <imgui.h>

#include "ui/editor_ui.h"

namespace bl::ui {

namespace {

const char* const kAxisNames[3] = {"x", "y", "z"};

// The view's own axis colours (the orientation gizmo, the mirror planes).
ImU32 axisColour(int axis, bool hot) {
  static const ImU32 plain[3] = {IM_COL32(230, 60, 60, 255), IM_COL32(70, 200, 70, 255), IM_COL32(70, 110, 240, 255)};
  static const ImU32 lit[3] = {IM_COL32(255, 170, 160, 255), IM_COL32(180, 255, 170, 255), IM_COL32(170, 195, 255, 255)};
  return hot ? lit[axis] : plain[axis];
}

// A move of the post-processing phase as the command gets it: the snapped value without the
// float's tail (0.30000001 -> 0.3).
double tidy(double value) { return std::round(value * 1e6) / 1e6; }

}  // namespace

const EditorUi::GizmoTarget& EditorUi::gizmoTarget() {
  const Editor& e = editor();
  if (gizmoTargetRevision_ == e.revision() && gizmoTargetSelection_ == e.selectionRevision() && gizmoTargetPhase_ == e.phase())
    return gizmoTarget_;
  gizmoTargetRevision_ = e.revision();
  gizmoTargetSelection_ = e.selectionRevision();
  gizmoTargetPhase_ = e.phase();
  gizmoTarget_ = GizmoTarget();
  if (e.phase() == Phase::Modelling) {
    // What `move` moves: the selected cubes and the cubes of selected faces.
    const std::set<CellKey> cells = e.selectedCubeCells();
    for (CellKey k : cells) {
      const glm::vec3 lo(CubeGrid::cellOf(k));
      gizmoTarget_.lo = gizmoTarget_.any ? glm::min(gizmoTarget_.lo, lo) : lo;
      gizmoTarget_.hi = gizmoTarget_.any ? glm::max(gizmoTarget_.hi, lo + glm::vec3(1.0f)) : lo + glm::vec3(1.0f);
      gizmoTarget_.any = true;
    }
    gizmoTarget_.centre = (gizmoTarget_.lo + gizmoTarget_.hi) * 0.5f;
  } else {
    // What ppMove and ppScale move; ppScale scales about the mean of these vertices.
    const std::vector<uint32_t> verts = e.selectedPostVertices();
    const PolyMesh& mesh = e.postMesh();
    glm::dvec3 sum(0.0);
    for (uint32_t v : verts) {
      const glm::vec3 p(mesh.positions[v]);
      sum += mesh.positions[v];
      gizmoTarget_.lo = gizmoTarget_.any ? glm::min(gizmoTarget_.lo, p) : p;
      gizmoTarget_.hi = gizmoTarget_.any ? glm::max(gizmoTarget_.hi, p) : p;
      gizmoTarget_.any = true;
    }
    if (!verts.empty()) gizmoTarget_.centre = glm::vec3(sum / double(verts.size()));
  }
  return gizmoTarget_;
}

float EditorUi::gizmoLengthPx() const { return (touchScreen_ || fingerSized() ? 120.0f : 90.0f) * pixelScale_; }

// Within this of a handle the pointer grabs it: a finger's contact is about 44 px across.
float EditorUi::gizmoGrabPx(bool finger) const { return (finger ? 24.0f : 9.0f) * pixelScale_; }

// No handles while a click means something else: build mode places cubes, the paint tools colour
// faces (a stroke that starts on an arrow paints).
render::GizmoLayout EditorUi::gizmoLayout() {
  if (swapped_ || buildMode_ || paintTool_ != PaintTool::None || !mainView_.hasGeometry() || surfaceOnItsWay()) return {};
  const GizmoTarget& target = gizmoTarget();
  if (!target.any) return {};
  return render::layoutGizmo(camera_, target.centre, gizmoLengthPx(), editor().phase() == Phase::PostProcessing);
}

bool EditorUi::startGizmoDrag(glm::vec2 viewPixel, bool byTouch, int64_t finger) {
  const render::GizmoLayout layout = gizmoLayout();
  const render::GizmoPick handle = render::pickGizmo(layout, viewPixel, gizmoGrabPx(byTouch));
  if (!handle) return false;
  const auto param = render::axisParameter(camera_, layout.centre, handle.axis, viewPixel);
  if (!param) return false;
  gizmoDrag_ = GizmoDrag();
  gizmoDrag_.active = true;
  gizmoDrag_.byTouch = byTouch;
  gizmoDrag_.finger = finger;
  gizmoDrag_.handle = handle;
  gizmoDrag_.target = gizmoTarget();
  gizmoDrag_.worldLength = layout.worldLength;
  gizmoDrag_.startParam = *param;
  gizmoDrag_.amount = handle.part == render::GizmoPart::Scale ? 1.0f : 0.0f;
  gizmoDrag_.startPixel = viewPixel;
  drag_ = Drag::Gizmo;
  dragByTouch_ = byTouch;
  gizmoHover_ = handle;
  return true;
}

void EditorUi::updateGizmoDrag(glm::vec2 viewPixel) {
  if (!gizmoDrag_.active) return;
  gizmoDrag_.furthestPx = std::max(gizmoDrag_.furthestPx, glm::length(viewPixel - gizmoDrag_.startPixel));
  // Where the pointer's ray passes nearest the axis line: exact under perspective, and a
  // pointer that strays sideways off the arrow still counts along it.
  const auto param = render::axisParameter(camera_, gizmoDrag_.target.centre, gizmoDrag_.handle.axis, viewPixel);
  if (!param) return;  // the ray runs along the axis: keep the last value
  const float moved = std::clamp(*param - gizmoDrag_.startParam, -1.0e4f, 1.0e4f);
  if (gizmoDrag_.handle.part == render::GizmoPart::Scale) {
    const bool snap = ppDragSnap_ > 0.0f;
    gizmoDrag_.amount = render::scaleFactor(gizmoDrag_.startParam, *param, snap ? 0.1f : 0.0f, snap ? 0.1f : 0.01f);
  } else if (editor().phase() == Phase::Modelling) {
    gizmoDrag_.amount = render::snapToStep(moved, 1.0f);  // `move` takes whole cubes
  } else {
    gizmoDrag_.amount = render::snapToStep(moved, ppDragSnap_);
  }
}

void EditorUi::finishGizmoDrag(bool commit) {
  if (!gizmoDrag_.active) return;
  const GizmoDrag d = gizmoDrag_;
  gizmoDrag_ = GizmoDrag();
  drag_ = Drag::None;
  dragButton_ = -1;
  if (!commit) {
    setStatus("Drag cancelled: nothing changed");
    return;
  }
  // A tap or click that did not drag is meant for what lies under the handle (the arrows are
  // long, and lie over the faces beside the selection): it selects there as in the view.
  // (A finger wobbles; a mouse that moved at all meant to drag.)
  if (d.furthestPx < (d.byTouch ? kTouchSlopPx : 2.5f) * pixelScale_) {
    const ImGuiIO& io = ImGui::GetIO();
    selectAt(d.startPixel, multiSelect_ || (!d.byTouch && (io.KeyCtrl || io.KeySuper)));
    return;
  }
  const std::string axis = kAxisNames[d.handle.axis];
  if (d.handle.part == render::GizmoPart::Scale) {
    if (d.amount == 1.0f) return setStatus("Not scaled: drag the box away from the centre or towards it");
    run({{"op", "ppScale"}, {axis, tidy(d.amount)}});
  } else if (editor().phase() == Phase::Modelling) {
    const int distance = int(d.amount);
    if (distance == 0) return setStatus("Not moved: drag the arrow at least half a cube along " + axis);
    run({{"op", "move"}, {"direction", (distance > 0 ? "+" : "-") + axis}, {"distance", std::abs(distance)}});
  } else {
    if (d.amount == 0.0f) return setStatus("Not moved: drag the arrow further along " + axis);
    run({{"op", "ppMove"}, {"mode", "relative"}, {axis, tidy(d.amount)}});
  }
}

std::string EditorUi::gizmoDragLabel() const {
  const GizmoDrag& d = gizmoDrag_;
  char text[64];
  if (d.handle.part == render::GizmoPart::Scale)
    std::snprintf(text, sizeof text, "%s x %.2f", kAxisNames[d.handle.axis], d.amount);
  else if (editor().phase() == Phase::Modelling)
    std::snprintf(text, sizeof text, "%+d %s", int(d.amount), kAxisNames[d.handle.axis]);
  else
    std::snprintf(text, sizeof text, "%+.2f %s", d.amount, kAxisNames[d.handle.axis]);
  return text;
}

std::string EditorUi::gizmoTip(const render::GizmoPick& handle) const {
  const std::string axis = kAxisNames[handle.axis];
  if (handle.part == render::GizmoPart::Scale)
    return "Drag to scale the selection along " + axis + " about its centre" +
           (ppDragSnap_ > 0 ? "; snaps to steps of 0.1" : "");
  if (editor().phase() == Phase::Modelling) return "Drag to move along " + axis + "; snaps to whole cubes";
  char step[96];
  if (ppDragSnap_ > 0) std::snprintf(step, sizeof step, "; snaps to %g (Post-processing tab: Drag snap)", ppDragSnap_);
  else std::snprintf(step, sizeof step, "; moves freely (Post-processing tab: Drag snap)");
  return "Drag to move along " + axis + step;
}

void EditorUi::drawGizmo() {
  if (!gizmoShown_.visible && !gizmoDrag_.active) return;
  const GizmoDrag& d = gizmoDrag_;
  const bool post = editor().phase() == Phase::PostProcessing;
  // While a move is dragged the handles go with the selection to where it will land.
  render::GizmoLayout layout = gizmoShown_;
  glm::vec3 ghostLo = d.target.lo, ghostHi = d.target.hi;
  if (d.active) {
    glm::vec3 centre = d.target.centre;
    const int a = d.handle.axis;
    if (d.handle.part == render::GizmoPart::Scale) {
      ghostLo[a] = centre[a] + (ghostLo[a] - centre[a]) * d.amount;
      ghostHi[a] = centre[a] + (ghostHi[a] - centre[a]) * d.amount;
    } else {
      centre[a] += d.amount;
      ghostLo[a] += d.amount;
      ghostHi[a] += d.amount;
    }
    layout = render::layoutGizmo(camera_, centre, gizmoLengthPx(), post);
    // The dragged scale box goes with the pointer: at the factor times its distance from the centre.
    if (d.handle.part == render::GizmoPart::Scale && layout.visible) {
      const glm::vec3 box = camera_.project(layout.axisPoint(a, render::kScaleBoxAt * d.amount));
      if (box.z >= 0 && box.z <= 1) layout.scaleBox[a] = glm::vec2(box);
    }
  }
  ImDrawList* dl = ImGui::GetWindowDrawList();
  auto ui = [&](glm::vec2 p) { return ImVec2(viewRect_.x + p.x / pixelScale_, viewRect_.y + p.y / pixelScale_); };
  const bool finger = touchScreen_ || fingerSized();
  const float size = finger ? 1.35f : 1.0f;
  const ImU32 outline = IM_COL32(10, 10, 14, 200);

  // Where the selection will land: its box, in the dragged axis' colour.
  if (d.active) {
    const ImU32 ghost = (axisColour(d.handle.axis, true) & ~IM_COL32_A_MASK) | IM_COL32(0, 0, 0, 230);
    for (const auto& [a, b] : render::boxEdges(ghostLo, ghostHi)) {
      const glm::vec3 pa = camera_.project(a), pb = camera_.project(b);
      if (pa.z < 0 || pa.z > 1 || pb.z < 0 || pb.z > 1) continue;
      dl->AddLine(ui(glm::vec2(pa)), ui(glm::vec2(pb)), ghost, 2.0f);
    }
  }
  if (!layout.visible) return;

  // Far axes first, so the near ones are drawn over them.
  int order[3] = {0, 1, 2};
  float depth[3];
  for (int a = 0; a < 3; ++a) depth[a] = camera_.project(layout.axisPoint(a, 1.0f)).z;
  std::sort(order, order + 3, [&](int a, int b) { return depth[a] > depth[b]; });
  for (int a : order) {
    if (!layout.axisShown[a]) continue;
    const render::GizmoPick& hot = d.active ? d.handle : gizmoHover_;
    const bool moveHot = hot.axis == a && hot.part == render::GizmoPart::Move;
    const bool scaleHot = hot.axis == a && hot.part == render::GizmoPart::Scale;
    const ImVec2 from = ui(layout.shaftStart[a]), tip = ui(layout.arrowEnd[a]);
    ImVec2 dir(tip.x - from.x, tip.y - from.y);
    const float len = std::sqrt(dir.x * dir.x + dir.y * dir.y);
    if (len < 1.0f) continue;
    dir = ImVec2(dir.x / len, dir.y / len);
    const ImVec2 normal(-dir.y, dir.x);
    const float thick = (moveHot ? 5.0f : 3.0f) * size, head = std::min(16.0f * size, len * 0.6f), half = 7.0f * size * (moveHot ? 1.2f : 1.0f);
    const ImVec2 base(tip.x - dir.x * head, tip.y - dir.y * head);
    const ImVec2 left(base.x + normal.x * half, base.y + normal.y * half), right(base.x - normal.x * half, base.y - normal.y * half);
    const ImU32 colour = axisColour(a, moveHot);
    dl->AddLine(from, base, outline, thick + 2.5f);
    dl->AddLine(from, base, colour, thick);
    dl->AddTriangleFilled(tip, left, right, colour);
    dl->AddTriangle(tip, left, right, outline, 1.5f);
    ImVec2 end = tip;
    if (layout.withScale) {
      const ImVec2 box = ui(layout.scaleBox[a]);
      const float r = (scaleHot ? 8.0f : 6.5f) * size;
      dl->AddLine(tip, box, outline, 3.5f);
      dl->AddLine(tip, box, axisColour(a, scaleHot), 1.5f);
      dl->AddRectFilled(ImVec2(box.x - r, box.y - r), ImVec2(box.x + r, box.y + r), axisColour(a, scaleHot));
      dl->AddRect(ImVec2(box.x - r, box.y - r), ImVec2(box.x + r, box.y + r), outline, 0.0f, 0, 1.5f);
      end = box;
    }
    // The axis' letter just beyond its end.
    const ImVec2 textSize = ImGui::CalcTextSize(kAxisNames[a]);
    const ImVec2 at(end.x + dir.x * 14.0f * size - textSize.x * 0.5f, end.y + dir.y * 14.0f * size - textSize.y * 0.5f);
    dl->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 255), kAxisNames[a]);
    dl->AddText(at, colour, kAxisNames[a]);
  }
  const ImVec2 c = ui(layout.centrePixel);
  dl->AddCircleFilled(c, 4.5f * size, IM_COL32(245, 245, 245, 255));
  dl->AddCircle(c, 4.5f * size, outline, 0, 1.5f);

  // The move or factor it will commit, beside the pointer (above a finger, which hides it).
  if (d.active) {
    const std::string label = gizmoDragLabel();
    const ImVec2 pointer = ImGui::GetIO().MousePos;
    const ImVec2 textSize = ImGui::CalcTextSize(label.c_str());
    ImVec2 at = d.byTouch ? ImVec2(pointer.x - textSize.x * 0.5f, pointer.y - 70.0f) : ImVec2(pointer.x + 18.0f, pointer.y - 28.0f);
    at.x = std::clamp(at.x, viewRect_.x + 4.0f, viewRect_.x + viewRect_.w - textSize.x - 8.0f);
    at.y = std::clamp(at.y, viewRect_.y + 4.0f, viewRect_.y + viewRect_.h - textSize.y - 8.0f);
    dl->AddRectFilled(ImVec2(at.x - 5, at.y - 3), ImVec2(at.x + textSize.x + 5, at.y + textSize.y + 3), IM_COL32(20, 20, 24, 220), 4.0f);
    dl->AddText(at, axisColour(d.handle.axis, true), label.c_str());
  }
}

Json EditorUi::gizmoDebug() const {
  const render::GizmoLayout& g = gizmoShown_;
  auto point = [&](glm::vec2 p) { return Json{{"x", viewRect_.x + p.x / pixelScale_}, {"y", viewRect_.y + p.y / pixelScale_}}; };
  auto world = [](const glm::vec3& p) { return Json::array({p.x, p.y, p.z}); };
  Json handles = Json::array();
  if (g.visible)
    for (int a = 0; a < 3; ++a) {
      if (!g.axisShown[a]) continue;
      // Where to grab each part: the arrow's middle and the scale box, on screen and in the world.
      const float middle = (render::kShaftStart + (g.withScale ? render::kArrowEndWithScale : render::kArrowEnd)) * 0.5f;
      Json h = {{"axis", kAxisNames[a]},
                {"move", point((g.shaftStart[a] + g.arrowEnd[a]) * 0.5f)},
                {"moveWorld", world(g.axisPoint(a, middle))}};
      if (g.withScale) {
        h["scale"] = point(g.scaleBox[a]);
        h["scaleWorld"] = world(g.axisPoint(a, render::kScaleBoxAt));
      }
      handles.push_back(h);
    }
  const render::GizmoPick& hot = gizmoDrag_.active ? gizmoDrag_.handle : gizmoHover_;
  return {{"shown", g.visible && !handles.empty()},
          {"centre", world(g.centre)},
          {"worldLength", g.worldLength},
          {"handles", handles},
          {"hot", hot ? Json(std::string(kAxisNames[hot.axis]) + (hot.part == render::GizmoPart::Scale ? " scale" : " move")) : Json(nullptr)},
          {"dragging", gizmoDrag_.active},
          {"amount", gizmoDrag_.amount},
          {"snap", tidy(ppDragSnap_)}};
}

}  // namespace bl::ui
