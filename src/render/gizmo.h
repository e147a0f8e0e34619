// The transform gizmo's geometry and drag maths (no GL): three axis handles from the selection's
// centre, sized in screen pixels so they stay grabbable at any zoom, and the world distance a
// drag along one of them stands for. The UI draws them (ImGui) and turns a drag into one command.
// All pixels here are view pixels (Camera::viewport, top-left origin).
#pragma once
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/view.h"

namespace bl::render {

enum class GizmoPart { None, Move, Scale };

// Where along each axis the parts sit, as fractions of GizmoLayout::worldLength: the arrow's
// shaft starts a little off the centre (where the three axes crowd together), its head ends at
// kArrowEnd, or short of the scale box at the axis end when there are scale handles.
inline constexpr float kShaftStart = 0.2f;
inline constexpr float kArrowEnd = 1.0f;
inline constexpr float kArrowEndWithScale = 0.68f;
inline constexpr float kScaleBoxAt = 1.0f;
// An axis drawn shorter than this share of its full length points nearly at the viewer: a drag
// along it would be ill-defined, so it is neither drawn nor picked.
inline constexpr float kMinAxisScreenShare = 0.25f;

struct GizmoLayout {
  bool visible = false;       // the centre is in front of the camera
  glm::vec3 centre{0.0f};
  float worldLength = 0.0f;   // the world length of each axis handle
  bool withScale = false;     // scale boxes at the axis ends
  glm::vec2 centrePixel{0.0f};
  bool axisShown[3] = {false, false, false};
  glm::vec2 shaftStart[3], arrowEnd[3], scaleBox[3];  // view pixels
  // A point on screen along an axis: centre + axis * worldLength * fraction.
  glm::vec3 axisPoint(int axis, float fraction) const;
};

// lengthPx: how long an axis at right angles to the view is drawn.
GizmoLayout layoutGizmo(const Camera& camera, const glm::vec3& centre, float lengthPx, bool withScale);

struct GizmoPick {
  int axis = -1;
  GizmoPart part = GizmoPart::None;
  explicit operator bool() const { return axis >= 0; }
};
// The handle within grabRadiusPx of the pixel (the nearest if several are), or none.
GizmoPick pickGizmo(const GizmoLayout& layout, glm::vec2 pixel, float grabRadiusPx);

// The parameter s of the point origin + s * unit axis nearest to the ray through `pixel`: where
// along the axis line the pointer is. None when the ray runs along the axis or the nearest point
// is behind the eye. A drag moves by axisParameter(now) - axisParameter(at the press).
std::optional<float> axisParameter(const Camera& camera, const glm::vec3& origin, int axis, glm::vec2 pixel);

// A distance rounded to a multiple of step; step <= 0 leaves it free.
float snapToStep(float distance, float step);
// A scale drag: the grabbed point at startParam (from the centre) is dragged to nowParam. The
// factor is their ratio, snapped to step (<= 0: free) and kept within [minFactor, 100], so a drag
// through the centre flattens the selection instead of turning it inside out.
float scaleFactor(float startParam, float nowParam, float step, float minFactor);

}  // namespace bl::render
