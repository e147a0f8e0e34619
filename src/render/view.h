// What the 3D view shows and from where: shared by the renderer (draws it), the UI (changes it)
// and picking (reads it). Plain data, no GL.
#pragma once
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace bl::render {

enum class DrawMode { Solid, Wireframe, BoundingBox };
const char* drawModeLabel(DrawMode m);

struct ViewSettings {
  DrawMode mode = DrawMode::Solid;
  bool showGrid = true, showAxes = true;
  bool showCubeEdges = true;    // level-0 edges, black
  bool showSubdivEdges = true;  // edges made by subdivision, orange
  bool showSelection = true;    // the selected faces' stripes (off while a paint tool is on)
};

// Orbit camera around a target (Blender/Goxel-like): yaw/pitch/distance, y up.
struct Camera {
  glm::vec3 target{0.0f};
  float yaw = 0.7f, pitch = 0.5f, distance = 12.0f, fovY = 0.8f;
  glm::vec2 viewport{1280, 800};  // in framebuffer pixels
  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection() const;
  // Ray through a viewport pixel (origin, unit direction), pixel (0,0) = top-left.
  void ray(glm::vec2 pixel, glm::vec3& origin, glm::vec3& dir) const;
  // Viewport pixel of a world point; z < 0 or > 1 means outside the depth range.
  glm::vec3 project(const glm::vec3& world) const;
  void orbit(float dYaw, float dPitch);
  void pan(glm::vec2 pixels);  // drag the scene by this many pixels (x right, y down)
  void zoom(float factor);     // < 1 comes closer
  void frame(const glm::vec3& bboxMin, const glm::vec3& bboxMax);
};

// The twelve edges of an axis-aligned box (bounding box view, build-mode outline).
inline std::vector<std::pair<glm::vec3, glm::vec3>> boxEdges(const glm::vec3& lo, const glm::vec3& hi) {
  std::vector<std::pair<glm::vec3, glm::vec3>> edges;
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 4; ++k) {
      glm::vec3 a, b;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      a[axis] = lo[axis];
      b[axis] = hi[axis];
      a[u] = b[u] = (k & 1) ? hi[u] : lo[u];
      a[v] = b[v] = (k & 2) ? hi[v] : lo[v];
      edges.push_back({a, b});
    }
  return edges;
}

}  // namespace bl::render
