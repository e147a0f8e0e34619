#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "render/view.h"

namespace bl::render {

const char* drawModeLabel(DrawMode m) {
  switch (m) {
    case DrawMode::Solid: return "Solid";
    case DrawMode::Wireframe: return "Wireframe";
    case DrawMode::BoundingBox: return "Bounding box";
  }
  return "?";
}

glm::vec3 Camera::eye() const {
  const float cp = std::cos(pitch);
  return target + distance * glm::vec3(cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw));
}

glm::mat4 Camera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera::projection() const {
  const float aspect = viewport.y > 0 ? viewport.x / viewport.y : 1.0f;
  // Near/far follow the distance so close-ups and whole-model views both keep depth precision.
  return glm::perspective(fovY, aspect, distance * 0.01f, distance * 50.0f + 100.0f);
}

void Camera::ray(glm::vec2 pixel, glm::vec3& origin, glm::vec3& dir) const {
  const glm::mat4 inv = glm::inverse(projection() * view());
  const float x = 2.0f * pixel.x / viewport.x - 1.0f;
  const float y = 1.0f - 2.0f * pixel.y / viewport.y;
  glm::vec4 n = inv * glm::vec4(x, y, -1.0f, 1.0f);
  glm::vec4 f = inv * glm::vec4(x, y, 1.0f, 1.0f);
  glm::vec3 nearP = glm::vec3(n) / n.w, farP = glm::vec3(f) / f.w;
  origin = eye();
  dir = glm::normalize(farP - nearP);
}

glm::vec3 Camera::project(const glm::vec3& world) const {
  const glm::vec4 clip = projection() * view() * glm::vec4(world, 1.0f);
  if (clip.w <= 0.0f) return {0, 0, -1};  // behind the eye
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(ndc.x + 1.0f) * 0.5f * viewport.x, (1.0f - ndc.y) * 0.5f * viewport.y, ndc.z * 0.5f + 0.5f};
}

void Camera::orbit(float dYaw, float dPitch) {
  yaw = std::remainder(yaw + dYaw, 2.0f * float(M_PI));
  pitch = std::clamp(pitch + dPitch, -1.55f, 1.55f);  // stop short of the poles: lookAt needs a defined up
}

void Camera::pan(glm::vec2 pixels) {
  const glm::mat4 v = view();
  const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
  const float worldPerPixel = 2.0f * distance * std::tan(fovY * 0.5f) / std::max(viewport.y, 1.0f);
  target += (-pixels.x * right + pixels.y * up) * worldPerPixel;
}

void Camera::zoom(float factor) { distance = std::clamp(distance * factor, 0.05f, 1.0e5f); }

void Camera::frame(const glm::vec3& bboxMin, const glm::vec3& bboxMax) {
  target = (bboxMin + bboxMax) * 0.5f;
  const float radius = std::max(0.5f * glm::length(bboxMax - bboxMin), 0.5f);
  const float aspect = viewport.y > 0 ? viewport.x / viewport.y : 1.0f;
  const float halfFov = std::min(fovY * 0.5f, std::atan(std::tan(fovY * 0.5f) * aspect));
  distance = std::clamp(radius / std::sin(halfFov) * 1.05f, 0.05f, 1.0e5f);
}

}  // namespace bl::render
