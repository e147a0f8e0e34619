#include "core/subdiv/topology.h"

#include <algorithm>

namespace bl {

namespace {
// Counting sort into CSR form.
void buildCsr(size_t buckets, const std::vector<uint32_t>& bucketOf, std::vector<uint32_t>& start,
              std::vector<uint32_t>& items, const std::vector<uint32_t>* values = nullptr) {
  start.assign(buckets + 1, 0);
  for (uint32_t b : bucketOf) ++start[b + 1];
  for (size_t i = 0; i < buckets; ++i) start[i + 1] += start[i];
  items.resize(bucketOf.size());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (uint32_t i = 0; i < bucketOf.size(); ++i) items[fill[bucketOf[i]]++] = values ? (*values)[i] : i;
}
}  // namespace

Topology Topology::build(const PolyMesh& m) {
  Topology t;
  const size_t nc = m.corners.size();
  t.cornerEdge.resize(nc);
  t.cornerFace.resize(nc);
  struct Key {
    uint64_t key;
    uint32_t corner;
  };
  std::vector<Key> keys(nc);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint32_t base = m.faceStart[f], n = m.faceSize(f);
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t a = m.corners[base + i], b = m.corners[base + (i + 1) % n];
      keys[base + i] = {(uint64_t(std::min(a, b)) << 32) | std::max(a, b), base + i};
      t.cornerFace[base + i] = uint32_t(f);
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) { return x.key < y.key || (x.key == y.key && x.corner < y.corner); });
  t.edgeVerts.reserve(nc / 2 + 1);
  for (size_t i = 0; i < nc; ++i) {
    if (i == 0 || keys[i].key != keys[i - 1].key)
      t.edgeVerts.push_back({uint32_t(keys[i].key >> 32), uint32_t(keys[i].key & 0xffffffffu)});
    t.cornerEdge[keys[i].corner] = uint32_t(t.edgeVerts.size() - 1);
  }
  buildCsr(t.edgeVerts.size(), t.cornerEdge, t.edgeCornerStart, t.edgeCorners);

  std::vector<uint32_t> edgeEnds, edgeIds;
  edgeEnds.reserve(t.edgeVerts.size() * 2);
  edgeIds.reserve(t.edgeVerts.size() * 2);
  for (uint32_t e = 0; e < t.edgeVerts.size(); ++e)
    for (uint32_t v : t.edgeVerts[e]) {
      edgeEnds.push_back(v);
      edgeIds.push_back(e);
    }
  buildCsr(m.vertexCount(), edgeEnds, t.vertEdgeStart, t.vertEdges, &edgeIds);
  buildCsr(m.vertexCount(), m.corners, t.vertCornerStart, t.vertCorners);
  return t;
}

}  // namespace bl
