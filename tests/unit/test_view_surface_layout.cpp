// The live surface's GPU layout (render/surface_layout.h): positions in 16-bit steps from a
// per-slot origin, decoded as the vertex shader does. Each position comes back within half a step,
// and a vertex that several slots share comes back as the same float from every one of them (the
// drawn surface has no cracks), on random models with edge and corner contacts, mixed presets and
// factors, and on an entity cube whose long sides need coarser steps.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "core/subdiv/live_surface.h"
#include "core_test_util.h"
#include "render/surface_layout.h"

using namespace bl;
using namespace bl::test;
namespace layout = bl::render::surface_layout;

namespace {

struct LayoutCheck {
  size_t corners = 0, coarseSlots = 0;
};

// Every live corner through the layout: the decoded float within half a step (of the slot's
// size) of the position, the same float for a vertex from every single-step slot that holds it,
// and the slot's colour bytes.
LayoutCheck checkLayout(const LiveSurface& s) {
  LayoutCheck out;
  std::map<uint32_t, glm::vec3> decodedOf;  // vertex -> its float from the first slot that had it
  const uint32_t per = s.facesPerBaseSlot();
  for (uint32_t slot = 0; slot < s.baseSlots(); ++slot) {
    if (!s.baseAlive(slot)) continue;
    const layout::SlotTexel t = layout::slotTexel(s, slot);
    const int shift = t.x & 15;
    out.coarseSlots += shift > 0;
    const Rgba& c = s.faceData(slot * per).color;
    REQUIRE((t.colour & 255u) == uint32_t(std::lround(c.r * 255.0f)));
    REQUIRE((t.colour >> 24) == uint32_t(std::lround(c.a * 255.0f)));
    for (uint32_t corner = 4 * slot * per; corner < 4 * (slot + 1) * per; ++corner) {
      const glm::dvec3& p = s.cornerPosition(corner);
      int16_t steps[3];
      layout::positionSteps(t, p, steps);
      const glm::vec3 q = layout::decodePosition(t, steps);
      const double halfStep = std::ldexp(0.5, shift) / layout::kStepsPerUnit;
      for (int i = 0; i < 3; ++i) REQUIRE(std::abs(double(q[i]) - p[i]) <= halfStep * (1 + 1e-6) + 1e-6 * std::abs(p[i]));
      ++out.corners;
      if (shift) continue;  // coarser steps land near, not on, the neighbours' floats
      const auto [at, fresh] = decodedOf.emplace(s.cornerVertex(corner), q);
      if (!fresh) REQUIRE(at->second == q);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("the GPU layout of the live surface: positions to half a step, shared vertices to the same float",
          "[view][live][layout]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(-3, 3), presetPick(0, 2);
  std::uniform_real_distribution<float> factor(0.0f, 1.0f), channel(0.0f, 1.0f);
  CubeGrid grid;
  // A loose random sponge away from the origin (negative and positive coordinates), with edge
  // and corner contacts, every preset, intermediate factors and colours.
  for (int i = 0; i < 120; ++i) {
    const glm::ivec3 cell(coord(rng) + 200, coord(rng) - 37, coord(rng));
    if (grid.find(cell)) continue;
    Cube c = cubeWith(cell, Preset(presetPick(rng)), Rgba{channel(rng), channel(rng), channel(rng), 1.0f});
    for (FaceAttr& f : c.faces)
      if (factor(rng) < 0.3f) f.factors = {factor(rng), factor(rng), factor(rng)};
    grid.put(c);
  }
  Shell shell;
  shell.rebuild(grid);
  for (int level : {0, 1, 2}) {
    LiveSurface live;
    live.build(shell, grid, level);
    const LayoutCheck got = checkLayout(live);
    CHECK(got.corners == 4 * live.aliveFaceCount());
    CHECK(got.coarseSlots == 0);  // unit faces take single steps
  }
}

TEST_CASE("the GPU layout of the live surface: an entity's 40-unit sides take coarser steps, the cubes beside it single ones",
          "[view][live][layout][entity]") {
  CubeGrid grid;
  for (int x = 0; x < 40; ++x) {
    Cube c = cubeWith({x, 0, 0}, Preset::Sphere, Rgba{0.9f, 0.2f, 0.1f, 0.5f});
    c.entity = 1;
    grid.put(c);
  }
  grid.put(cubeWith({10, 1, 0}, Preset::Block));
  grid.put(cubeWith({-1, 0, 0}, Preset::Sphere));
  Shell shell;
  shell.rebuild(grid);
  for (int level : {1, 2}) {
    LiveSurface live;
    live.build(shell, grid, level);
    const LayoutCheck got = checkLayout(live);
    CHECK(got.corners == 4 * live.aliveFaceCount());
    CHECK(got.coarseSlots > 0);
  }
}
