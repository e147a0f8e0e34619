#include "core/edit/paint.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace bl {

std::vector<uint32_t> sameColorRegion(const Shell& shell, const CubeGrid& grid, uint32_t startSlot) {
  std::vector<uint32_t> region;
  if (startSlot >= shell.faceSlotCount() || !shell.faceAlive(startSlot)) return region;
  auto colorOf = [&](uint32_t slot) {
    const Shell::FaceSource s = shell.faceSource(slot);
    return grid.find(s.cell)->faces[s.dir].color;
  };
  const Rgba target = colorOf(startSlot);
  std::vector<uint8_t> seen(shell.faceSlotCount(), 0);
  seen[startSlot] = 1;
  region.push_back(startSlot);
  for (size_t next = 0; next < region.size(); ++next) {
    const std::array<uint32_t, 4>& v = shell.faceVerts(region[next]);
    for (int i = 0; i < 4; ++i) {
      // The face on the other side of edge v[i] -> v[i+1] runs along it the other way.
      const uint32_t corner = shell.cornerFromTo(v[(i + 1) % 4], v[i]);
      if (corner == Shell::kNone) continue;
      const uint32_t slot = corner / 4;
      if (seen[slot] || !shell.faceAlive(slot)) continue;
      seen[slot] = 1;
      if (colorOf(slot) == target) region.push_back(slot);
    }
  }
  return region;
}

uint32_t colorKey(const Rgba& c) {
  auto byte = [](float v) { return uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return byte(c.r) << 24 | byte(c.g) << 16 | byte(c.b) << 8 | byte(c.a);
}

namespace {

// Where a colour goes in the palette: greys (little saturation) first by lightness, then by hue
// in twelve steps, then by lightness; the key breaks ties.
struct PaletteOrder {
  int group;
  float lightness;
  uint32_t key;
  bool operator<(const PaletteOrder& o) const {
    if (group != o.group) return group < o.group;
    if (lightness != o.lightness) return lightness < o.lightness;
    return key < o.key;
  }
};

PaletteOrder paletteOrder(const Rgba& c, uint32_t key) {
  const float hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
  const float lightness = 0.5f * (hi + lo), chroma = hi - lo;
  if (chroma < 0.08f) return {0, lightness, key};
  float hue;  // 0..6
  if (hi == c.r) hue = std::fmod((c.g - c.b) / chroma + 6.0f, 6.0f);
  else if (hi == c.g) hue = (c.b - c.r) / chroma + 2.0f;
  else hue = (c.r - c.g) / chroma + 4.0f;
  return {1 + std::min(11, int(hue * 2.0f)), lightness, key};
}

bool lessRgba(const Rgba& a, const Rgba& b) {
  if (a.r != b.r) return a.r < b.r;
  if (a.g != b.g) return a.g < b.g;
  if (a.b != b.b) return a.b < b.b;
  return a.a < b.a;
}

}  // namespace

std::vector<Rgba> colorsInUse(const CubeGrid& grid, size_t limit) {
  // One colour per key: the smallest of the exact colours behind it, so the result does not
  // depend on the order the cubes are stored in.
  std::map<uint32_t, Rgba> byKey;
  uint32_t lastKey = 0;
  const Rgba* last = nullptr;
  for (const Cube& cube : grid.cubes())
    for (const FaceAttr& face : cube.faces) {
      if (last && face.color == *last) continue;  // neighbouring faces mostly share a colour
      last = &face.color;
      lastKey = colorKey(face.color);
      auto [it, inserted] = byKey.try_emplace(lastKey, face.color);
      if (!inserted && lessRgba(face.color, it->second)) it->second = face.color;
    }
  std::vector<std::pair<PaletteOrder, Rgba>> ordered;
  ordered.reserve(byKey.size());
  for (const auto& [key, color] : byKey) ordered.push_back({paletteOrder(color, key), color});
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Rgba> out;
  for (size_t i = 0; i < ordered.size() && out.size() < limit; ++i) out.push_back(ordered[i].second);
  return out;
}

}  // namespace bl
