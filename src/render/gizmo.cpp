#include "render/gizmo.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

namespace bl::render {

namespace {

glm::vec3 unitAxis(int axis) {
  glm::vec3 a(0.0f);
  a[axis] = 1.0f;
  return a;
}

float pointSegmentDistance(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

bool inDepthRange(const glm::vec3& projected) { return projected.z >= 0.0f && projected.z <= 1.0f; }

}  // namespace

glm::vec3 GizmoLayout::axisPoint(int axis, float fraction) const {
  return centre + unitAxis(axis) * (worldLength * fraction);
}

GizmoLayout layoutGizmo(const Camera& camera, const glm::vec3& centre, float lengthPx, bool withScale) {
  GizmoLayout g;
  g.centre = centre;
  g.withScale = withScale;
  // World units per pixel at the centre's depth: the handles keep their screen size at any zoom.
  const glm::mat4 view = camera.view();
  const float depth = -(view * glm::vec4(centre, 1.0f)).z;
  if (!(depth > camera.distance * 0.01f)) return g;  // behind or at the near plane
  const float worldPerPixel = 2.0f * depth * std::tan(camera.fovY * 0.5f) / std::max(camera.viewport.y, 1.0f);
  g.worldLength = lengthPx * worldPerPixel;
  const glm::vec3 c = camera.project(centre);
  if (!inDepthRange(c)) return g;
  g.visible = true;
  g.centrePixel = glm::vec2(c);
  const float arrowEnd = withScale ? kArrowEndWithScale : kArrowEnd;
  for (int axis = 0; axis < 3; ++axis) {
    const glm::vec3 start = camera.project(g.axisPoint(axis, kShaftStart));
    const glm::vec3 end = camera.project(g.axisPoint(axis, arrowEnd));
    const glm::vec3 box = camera.project(g.axisPoint(axis, kScaleBoxAt));
    const glm::vec3 full = camera.project(g.axisPoint(axis, 1.0f));
    if (!inDepthRange(start) || !inDepthRange(end) || !inDepthRange(box)) continue;
    g.shaftStart[axis] = glm::vec2(start);
    g.arrowEnd[axis] = glm::vec2(end);
    g.scaleBox[axis] = glm::vec2(box);
    g.axisShown[axis] = glm::length(glm::vec2(full) - g.centrePixel) >= kMinAxisScreenShare * lengthPx;
  }
  return g;
}

GizmoPick pickGizmo(const GizmoLayout& layout, glm::vec2 pixel, float grabRadiusPx) {
  GizmoPick best;
  if (!layout.visible) return best;
  float bestDistance = grabRadiusPx;
  for (int axis = 0; axis < 3; ++axis) {
    if (!layout.axisShown[axis]) continue;
    const float shaft = pointSegmentDistance(pixel, layout.shaftStart[axis], layout.arrowEnd[axis]);
    if (shaft <= bestDistance) bestDistance = shaft, best = {axis, GizmoPart::Move};
    if (!layout.withScale) continue;
    const float box = glm::length(pixel - layout.scaleBox[axis]);
    if (box <= bestDistance) bestDistance = box, best = {axis, GizmoPart::Scale};
  }
  return best;
}

std::optional<float> axisParameter(const Camera& camera, const glm::vec3& origin, int axis, glm::vec2 pixel) {
  glm::vec3 eye, ray;
  camera.ray(pixel, eye, ray);
  // Nearest points of the lines origin + s*a and eye + t*ray (both directions unit length).
  const glm::vec3 a = unitAxis(axis), w = origin - eye;
  const float b = glm::dot(a, ray), d = glm::dot(a, w), e = glm::dot(ray, w);
  const float denom = 1.0f - b * b;
  if (denom < 1e-6f) return std::nullopt;
  const float s = (b * e - d) / denom;
  const float t = (e - b * d) / denom;
  if (t <= 0.0f) return std::nullopt;
  return s;
}

float snapToStep(float distance, float step) {
  if (!(step > 0.0f)) return distance;
  return std::round(distance / step) * step;
}

float scaleFactor(float startParam, float nowParam, float step, float minFactor) {
  if (std::fabs(startParam) < 1e-9f) return 1.0f;
  const float factor = snapToStep(nowParam / startParam, step);
  return std::clamp(factor, minFactor, 100.0f);
}

}  // namespace bl::render
