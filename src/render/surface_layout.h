// How the live surface is laid out on the GPU, without GL (the unit tests check it; MeshBuffers
// writes it, the meshes' vertex shaders read it through kGlsl).
//
// What is the same for all corners of a shell slot is stored once per slot, a texel of two
// textures 2048 slots wide: the slot's origin and colour (RGBA32I), its tint (R8). A vertex holds
// its position as whole steps of 1/4096 unit from the slot's origin in three 16-bit integers, and
// its normal: 12 bytes, where three floats and a colour took 20 (the largest part of opening a
// big model was the wait for the GPU process to take its vertices). A vertex two slots share has
// the same step count, round(4096 p), in both, and the shader adds integers and scales by a power
// of two, exactly: both land on the same float, so the surface has no cracks.
// A slot more than 16 units across (a big entity's side) counts in steps of 2^shift, the shift
// kept in the low 4 bits of its origin's x (a multiple of 16).
#pragma once
#include <cstdint>

#include <glm/vec3.hpp>

#include "core/subdiv/live_surface.h"

namespace bl::render::surface_layout {

constexpr double kStepsPerUnit = 4096.0;
constexpr uint32_t kTextureWidthLog2 = 11, kTextureWidth = 1u << kTextureWidthLog2;  // within any WebGL2's 2048

struct SlotTexel {
  int32_t x = 0, y = 0, z = 0;  // the origin in steps; x's low 4 bits: the step shift
  uint32_t colour = 0;          // RGBA8, red in the lowest byte
};

// RGBA8, red in the lowest byte (the byte order an RGBA8 attribute and surfaceColour() read).
uint32_t packColour(const Rgba& c);
inline bool translucentColour(uint32_t colour) { return (colour >> 24) < 255; }

// A live slot's texel: the origin at the middle of its bounds, the shift that fits its corners.
SlotTexel slotTexel(const LiveSurface& surface, uint32_t slot);
// A corner's position p in its slot's steps.
void positionSteps(const SlotTexel& slot, const glm::dvec3& p, int16_t steps[3]);
// What the vertex shader makes of them (surfacePosition() in kGlsl), in the same float arithmetic.
glm::vec3 decodePosition(const SlotTexel& slot, const int16_t steps[3]);

// The reading of this layout in a vertex shader: uniforms uSurface (1: the mesh is the live
// surface), uSlotData, uSlotTint, uSlotBase (the draw call's first slot), uCornersPerSlot, and
// surfaceSlotTexel(), surfacePosition(), surfaceColour().
extern const char* const kGlsl;

}  // namespace bl::render::surface_layout
