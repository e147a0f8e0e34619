#include "render/slot_grid.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace bl::render {

// Rounded with nearbyint (one wasm instruction, f32.nearest): lround is a libc call there, three
// per corner of every upload.
uint32_t packNormal(const glm::vec3& n) {
  auto q = [](float v) { return uint32_t(int32_t(std::nearbyint(std::clamp(v, -1.0f, 1.0f) * 511.0f))) & 0x3FFu; };
  return q(n.x) | (q(n.y) << 10) | (q(n.z) << 20);
}

SlotGrid::SlotGrid(const LiveSurface& s) {
  const uint32_t n = 4 * s.facesPerBaseSlot();
  cornerEdge.resize(n);
  for (uint32_t c = 0; c < n; ++c)
    cornerEdge[c] = s.cornerOnBaseEdge(c) ? kCubeEdge : c < s.innerTwin(c) ? kInnerEdge : kInnerEdgeOfTwin;
  // Across an inner edge, corner c's point is where its twin's edge ends (the twin's next
  // corner): the classes of that relation are the points.
  std::vector<uint32_t> root(n);
  for (uint32_t c = 0; c < n; ++c) root[c] = c;
  auto find = [&](uint32_t c) {
    while (root[c] != c) c = root[c] = root[root[c]];
    return c;
  };
  for (uint32_t c = 0; c < n; ++c) {
    if (cornerEdge[c] == kCubeEdge) continue;
    const uint32_t t = s.innerTwin(c), same = (t & ~3u) | ((t + 1) & 3u);
    const uint32_t a = find(c), b = find(same);
    root[std::max(a, b)] = std::min(a, b);
  }
  cornerVertex.assign(n, 0);
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t r = find(c);
    if (r == c) {
      cornerVertex[c] = uint16_t(vertexCorner.size());
      vertexCorner.push_back(uint16_t(c));
    } else {
      cornerVertex[c] = cornerVertex[r];  // r < c: numbered already
    }
  }
  vertexPlace.resize(vertexCorner.size());
  for (size_t k = 0; k < vertexCorner.size(); ++k) vertexPlace[k] = slotCornerPlace(vertexCorner[k], s.level());
}

bool SlotGrid::vertexNormals(const glm::vec3* normal, bool smooth, uint32_t* packed) const {
  const uint32_t n = corners(), points = vertices();
  bool differ = false;
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t k = cornerVertex[c], p = packNormal(normal[c]);
    if (vertexCorner[k] == c)  // the point's lowest corner: the first seen
      packed[k] = p;
    else
      differ |= packed[k] != p;
  }
  if (!differ) return false;
  bool faceted = !smooth;
  static const float cosApart = float(std::cos(kMeanNormalsDegrees * M_PI / 180.0));
  for (uint32_t c = 0; c < n && !faceted; ++c)
    faceted = glm::dot(normal[c], normal[vertexCorner[cornerVertex[c]]]) < cosApart;
  if (faceted) {
    std::fill(packed, packed + points, 0u);
    return true;
  }
  mean_.assign(points, glm::vec3(0.0f));
  for (uint32_t c = 0; c < n; ++c) mean_[cornerVertex[c]] += normal[c];
  for (uint32_t k = 0; k < points; ++k) {
    const float len = glm::length(mean_[k]);
    packed[k] = packNormal(len > 0 ? mean_[k] / len : normal[vertexCorner[k]]);
  }
  return false;
}

}  // namespace bl::render
