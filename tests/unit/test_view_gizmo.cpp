#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include "render/gizmo.h"
#include "render/view.h"

using namespace bl;
using namespace bl::render;

namespace {

Camera cameraAt(float yaw, float pitch, float distance, glm::vec3 target = glm::vec3(0.0f)) {
  Camera c;
  c.viewport = {1280, 800};
  c.yaw = yaw;
  c.pitch = pitch;
  c.distance = distance;
  c.target = target;
  return c;
}

glm::vec2 pixelOf(const Camera& c, const glm::vec3& p) { return glm::vec2(c.project(p)); }

glm::vec3 along(int axis, float s) {
  glm::vec3 v(0.0f);
  v[axis] = s;
  return v;
}

}  // namespace

TEST_CASE("gizmo: a drag between the pixels of two axis points measures their distance, from any camera", "[view][gizmo]") {
  const glm::vec3 centre(1.5f, 0.5f, -2.5f);
  struct Pose {
    float yaw, pitch, distance;
  };
  for (const Pose pose : {Pose{0.7f, 0.5f, 12.0f}, Pose{-2.0f, 0.2f, 5.0f}, Pose{3.0f, -0.6f, 30.0f}, Pose{0.0f, 1.2f, 8.0f}}) {
    const Camera cam = cameraAt(pose.yaw, pose.pitch, pose.distance, centre);
    const GizmoLayout layout = layoutGizmo(cam, centre, 90.0f, false);
    for (int axis = 0; axis < 3; ++axis) {
      if (!layout.axisShown[axis]) continue;  // points at the viewer from this pose
      // Grab at the handle's middle, drag to where 3 units further along the axis is drawn.
      const float grab = layout.worldLength * 0.6f;
      const auto start = axisParameter(cam, centre, axis, pixelOf(cam, centre + along(axis, grab)));
      const auto end = axisParameter(cam, centre, axis, pixelOf(cam, centre + along(axis, grab + 3.0f)));
      REQUIRE(start);
      REQUIRE(end);
      CHECK(*start == Approx(grab).margin(1e-3));
      CHECK(*end - *start == Approx(3.0f).margin(1e-3));
      // Backwards, through the centre.
      const auto back = axisParameter(cam, centre, axis, pixelOf(cam, centre + along(axis, -1.25f)));
      REQUIRE(back);
      CHECK(*back == Approx(-1.25f).margin(1e-3));
    }
  }
}

TEST_CASE("gizmo: a pointer that strays off the arrow still counts the distance along it", "[view][gizmo]") {
  // Looking straight down -z at the origin: x runs right on screen, y up.
  const Camera cam = cameraAt(0.0f, 0.0f, 10.0f);
  const glm::vec2 at2 = pixelOf(cam, glm::vec3(2, 0, 0));
  const auto above = axisParameter(cam, glm::vec3(0.0f), 0, at2 + glm::vec2(0, -40));  // 40 px above the line
  REQUIRE(above);
  // Not exactly 2: the ray through a pixel above the line meets the line's nearest point at a
  // slant (perspective), a few thousandths nearer the eye's foot.
  CHECK(*above == Approx(2.0f).margin(0.01));
  // The view ray along the z axis itself meets it nowhere in particular.
  CHECK_FALSE(axisParameter(cam, glm::vec3(0.0f), 2, pixelOf(cam, glm::vec3(0.0f))));
}

TEST_CASE("gizmo: handles keep their size on screen at any zoom", "[view][gizmo]") {
  const glm::vec3 centre(0.5f);
  for (float distance : {3.0f, 12.0f, 80.0f}) {
    const Camera cam = cameraAt(0.0f, 0.0f, distance, centre);
    const GizmoLayout layout = layoutGizmo(cam, centre, 100.0f, false);
    REQUIRE(layout.visible);
    // x is at right angles to this view: drawn exactly 100 px long.
    CHECK(glm::length(layout.arrowEnd[0] - layout.centrePixel) == Approx(100.0f).margin(0.5));
    CHECK(layout.worldLength == Approx(100.0f * 2.0f * distance * std::tan(cam.fovY * 0.5f) / 800.0f).epsilon(1e-4));
    CHECK(layout.axisShown[0]);
    CHECK(layout.axisShown[1]);
    CHECK_FALSE(layout.axisShown[2]);  // z points at the viewer: no handle to drag along it
  }
}

TEST_CASE("gizmo: picking a handle, a scale box, or nothing", "[view][gizmo]") {
  const Camera cam = cameraAt(0.7f, 0.5f, 12.0f);
  const glm::vec3 centre(0.0f);
  const GizmoLayout move = layoutGizmo(cam, centre, 90.0f, false);
  const GizmoLayout both = layoutGizmo(cam, centre, 90.0f, true);
  for (int axis = 0; axis < 3; ++axis) {
    REQUIRE(move.axisShown[axis]);
    const glm::vec2 middle = (move.shaftStart[axis] + move.arrowEnd[axis]) * 0.5f;
    const GizmoPick onShaft = pickGizmo(move, middle + glm::vec2(3, 2), 10.0f);
    CHECK(onShaft.axis == axis);
    CHECK(onShaft.part == GizmoPart::Move);
    // The end of the axis: with scale handles it is the scale box, without the arrow's head.
    CHECK(pickGizmo(both, both.scaleBox[axis], 10.0f).part == GizmoPart::Scale);
    CHECK(pickGizmo(both, both.scaleBox[axis], 10.0f).axis == axis);
    CHECK(pickGizmo(move, move.arrowEnd[axis], 10.0f).part == GizmoPart::Move);
    CHECK(pickGizmo(both, (both.shaftStart[axis] + both.arrowEnd[axis]) * 0.5f, 10.0f).part == GizmoPart::Move);
  }
  // Far from every handle: nothing; just outside the grab radius of a shaft's end: nothing.
  CHECK_FALSE(pickGizmo(move, move.centrePixel + glm::vec2(300, 300), 10.0f));
  const glm::vec2 dir = glm::normalize(move.arrowEnd[0] - move.shaftStart[0]);
  CHECK_FALSE(pickGizmo(move, move.arrowEnd[0] + dir * 14.0f, 10.0f));
  CHECK(pickGizmo(move, move.arrowEnd[0] + dir * 14.0f, 20.0f).axis == 0);  // a finger's larger radius reaches it
}

TEST_CASE("gizmo: a centre behind the camera shows no handles", "[view][gizmo]") {
  const Camera cam = cameraAt(0.0f, 0.0f, 10.0f);  // eye at z = 10 looking towards -z
  const GizmoLayout layout = layoutGizmo(cam, glm::vec3(0, 0, 20), 90.0f, true);
  CHECK_FALSE(layout.visible);
  CHECK_FALSE(pickGizmo(layout, layout.centrePixel, 50.0f));
}

TEST_CASE("gizmo: snapping a move and a scale", "[view][gizmo]") {
  CHECK(snapToStep(0.6f, 0.25f) == Approx(0.5f));
  CHECK(snapToStep(-0.13f, 0.25f) == Approx(-0.25f));
  CHECK(snapToStep(0.6f, 0.0f) == Approx(0.6f));  // off: free
  CHECK(snapToStep(2.49f, 1.0f) == Approx(2.0f));
  CHECK(snapToStep(-2.51f, 1.0f) == Approx(-3.0f));
  CHECK(snapToStep(0.349f, 0.1f) == Approx(0.3f));
  // To the nearest step, not down to it.
  CHECK(snapToStep(0.2f, 0.25f) == Approx(0.25f));
  CHECK(snapToStep(2.51f, 1.0f) == Approx(3.0f));
  CHECK(snapToStep(-0.1f, 0.25f) == Approx(0.0f).margin(1e-9));

  // The grabbed box at 2 dragged to 4: twice as long; through the centre it flattens, not flips.
  CHECK(scaleFactor(2.0f, 4.0f, 0.1f, 0.1f) == Approx(2.0f));
  CHECK(scaleFactor(2.0f, 3.07f, 0.1f, 0.1f) == Approx(1.5f));
  CHECK(scaleFactor(2.0f, 3.17f, 0.1f, 0.1f) == Approx(1.6f));
  CHECK(scaleFactor(2.0f, 3.07f, 0.0f, 0.01f) == Approx(1.535f));
  CHECK(scaleFactor(2.0f, -1.0f, 0.1f, 0.1f) == Approx(0.1f));
  CHECK(scaleFactor(0.0f, 1.0f, 0.1f, 0.1f) == Approx(1.0f));
}
