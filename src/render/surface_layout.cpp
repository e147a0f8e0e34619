#include "render/surface_layout.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace bl::render::surface_layout {

// The numbers are the constants of the header: 2048 slots a row, 1/4096 a step, 4 bits of shift.
const char* const kGlsl = R"(
uniform int uSurface;
uniform highp isampler2D uSlotData;
uniform sampler2D uSlotTint;
uniform int uSlotBase;
uniform int uCornersPerSlot;
ivec2 surfaceSlotTexel() {
  int slot = uSlotBase + gl_VertexID / uCornersPerSlot;
  return ivec2(slot & 2047, slot >> 11);
}
vec3 surfacePosition(ivec4 slot, vec3 steps) {
  vec3 origin = vec3(float(slot.x & ~15), float(slot.y), float(slot.z));
  return (origin + steps * float(1 << (slot.x & 15))) * (1.0 / 4096.0);
}
vec4 surfaceColour(ivec4 slot) {
  return vec4(float(slot.w & 255), float((slot.w >> 8) & 255), float((slot.w >> 16) & 255), float((slot.w >> 24) & 255)) / 255.0;
}
)";

namespace {
uint32_t channelByte(float v) { return uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }
}  // namespace

uint32_t packColour(const Rgba& c) {
  return channelByte(c.r) | (channelByte(c.g) << 8) | (channelByte(c.b) << 16) | (channelByte(c.a) << 24);
}

SlotTexel slotTexel(const LiveSurface& s, uint32_t slot) {
  glm::dvec3 lo, hi;
  s.slotBounds(slot, lo, hi);
  // Origins within a million units (an int32 of steps); floats are coarser than a step far
  // before that anyway.
  const glm::dvec3 middle = glm::clamp((lo + hi) * (0.5 * kStepsPerUnit), glm::dvec3(-4e9), glm::dvec3(4e9));
  const glm::dvec3 half = (hi - lo) * (0.5 * kStepsPerUnit);
  const double reach = std::max({half.x, half.y, half.z}) + 64.0;  // x's low bits and the rounding
  int32_t shift = 0;
  while (shift < 15 && reach > std::ldexp(32000.0, shift)) ++shift;
  SlotTexel t;
  t.x = int32_t(std::llround(middle.x / 16.0) * 16) | shift;
  t.y = int32_t(std::llround(middle.y));
  t.z = int32_t(std::llround(middle.z));
  t.colour = packColour(s.faceData(slot * s.facesPerBaseSlot()).color);
  return t;
}

void positionSteps(const SlotTexel& t, const glm::dvec3& p, int16_t steps[3]) {
  const double origin[3] = {double(t.x & ~15), double(t.y), double(t.z)};
  const double perStep = 1.0 / double(1 << (t.x & 15));
  // Halves up, floor(x + 0.5): unlike rounding halves to even, it gives the same step count
  // from any integer origin (and floor is one wasm instruction, where llround is a libc call).
  for (int i = 0; i < 3; ++i) {
    const double counted = std::floor((p[i] * kStepsPerUnit - origin[i]) * perStep + 0.5);
    steps[i] = int16_t(std::clamp(counted, -32767.0, 32767.0));
  }
}

glm::vec3 decodePosition(const SlotTexel& t, const int16_t steps[3]) {
  const glm::vec3 origin(float(t.x & ~15), float(t.y), float(t.z));
  const glm::vec3 counted = glm::vec3(float(steps[0]), float(steps[1]), float(steps[2]));
  return (origin + counted * float(1 << (t.x & 15))) * (1.0f / 4096.0f);
}

}  // namespace bl::render::surface_layout
