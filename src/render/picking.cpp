#include "render/picking.h"

#include "core/stopwatch.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

#include "core/stopwatch.h"

namespace bl::render {

namespace {

constexpr uint32_t kLeafSize = 4;
constexpr uint32_t kSpatialSplitFaces = 65536;  // nodes above this split in one pass (buildNode)

bool rayBox(const glm::vec3& o, const glm::vec3& invDir, const glm::vec3& lo, const glm::vec3& hi, float tMax) {
  float t0 = 0.0f, t1 = tMax;
  for (int i = 0; i < 3; ++i) {
    float a = (lo[i] - o[i]) * invDir[i], b = (hi[i] - o[i]) * invDir[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Möller-Trumbore, two-sided.
bool rayTriangle(const glm::vec3& o, const glm::vec3& d, const glm::vec3& a, const glm::vec3& b,
                 const glm::vec3& c, float& t) {
  const glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  const float det = glm::dot(e1, p);
  if (std::fabs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const glm::vec3 s = o - a;
  const float u = glm::dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  const glm::vec3 q = glm::cross(s, e1);
  const float v = glm::dot(d, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  t = glm::dot(e2, q) * inv;
  return t > 0.0f;
}

// Nearest hit in a BVH whose nodes have lo, hi, first, count (leaf when count > 0), left and
// right. testLeaf(node, ray) tests the leaf's items and calls ray.hit(face, t) for each hit.
struct Ray {
  glm::vec3 origin, dir, invDir;
  float bestT;
  std::optional<RayHit> best;
  void triangle(uint32_t face, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    float t;
    if (rayTriangle(origin, dir, a, b, c, t) && t < bestT) {
      bestT = t;
      best = RayHit{face, t, origin + dir * t};
    }
  }
};

template <class Node, class TestLeaf>
std::optional<RayHit> raycastBvh(const std::vector<Node>& nodes, const glm::vec3& origin, const glm::vec3& dir, float tMax,
                                 TestLeaf testLeaf) {
  if (nodes.empty()) return std::nullopt;
  Ray ray{origin, dir, glm::vec3(1.0f / dir.x, 1.0f / dir.y, 1.0f / dir.z), tMax, std::nullopt};
  uint32_t stack[128];  // depth <= 2*log2(n): 128 entries cover any mesh that fits in memory
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes[stack[--top]];
    if (!rayBox(origin, ray.invDir, node.lo, node.hi, ray.bestT)) continue;
    if (node.count > 0) {
      testLeaf(node, ray);
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return ray.best;
}

// Fits node `index`'s box: a leaf's around its items order[first, first + count) (boxOf(item,
// lo, hi)), an inner node's around its children's.
template <class Node, class BoxOf>
void fitNodeBox(std::vector<Node>& nodes, const std::vector<uint32_t>& order, uint32_t index, const BoxOf& boxOf) {
  Node& n = nodes[index];
  n.lo = glm::vec3(INFINITY);
  n.hi = glm::vec3(-INFINITY);
  if (n.count > 0) {
    for (uint32_t i = n.first; i < n.first + n.count; ++i) {
      glm::vec3 lo, hi;
      boxOf(order[i], lo, hi);
      n.lo = glm::min(n.lo, lo);
      n.hi = glm::max(n.hi, hi);
    }
  } else {
    n.lo = glm::min(nodes[n.left].lo, nodes[n.right].lo);
    n.hi = glm::max(nodes[n.left].hi, nodes[n.right].hi);
  }
}

// Whether `point` is seen from `eye`: nothing is hit before it, except within `slack`.
template <class Bvh>
bool visibleIn(const Bvh& bvh, const glm::vec3& eye, const glm::vec3& point, float slack) {
  const glm::vec3 d = point - eye;
  const float len = glm::length(d);
  if (len <= slack) return true;
  return !bvh.raycast(eye, d / len, len - slack * std::max(1.0f, len)).has_value();
}

}  // namespace

void MeshBvh::build(const PolyMesh& mesh) {
  beginBuild(std::shared_ptr<const PolyMesh>(std::shared_ptr<void>(), &mesh));  // held only in here
  continueBuild(std::numeric_limits<double>::infinity());
}

void MeshBvh::beginBuild(std::shared_ptr<const PolyMesh> mesh) {
  clear();
  if (mesh && mesh->faceCount() > 0) source_ = std::move(mesh);
}

double MeshBvh::buildProgress() const {
  if (!building()) return 1.0;
  if (source_) {  // the copy as the first half
    const double items = double(source_->vertexCount() + source_->faceCount());
    return 0.5 * double(copied_) / std::max(items, 1.0);
  }
  return 0.5 + 0.5 * double(placed_) / double(order_.size());
}

bool MeshBvh::continueBuild(double budgetMs) {
  const Stopwatch clock;
  if (source_) {
    // The copy, a piece between two looks at the clock: vertices, then faces (their corners and
    // boxes). The arrays grow a piece at a time too: fresh memory costs more than the copying.
    constexpr size_t kChunk = size_t(1) << 15;
    const PolyMesh& mesh = *source_;
    const size_t nv = mesh.vertexCount(), nf = mesh.faceCount();
    while (copied_ < nv + nf) {
      if (copied_ == 0) {
        pos_.reserve(nv);
        faceStart_.reserve(nf + 1);
        faceStart_.push_back(0);
        corners_.reserve(mesh.corners.size());
        centroids_.reserve(nf);
        boxes_.reserve(2 * nf);
      }
      if (copied_ < nv) {
        const size_t end = std::min(nv, copied_ + kChunk);
        for (size_t v = copied_; v < end; ++v) pos_.push_back(glm::vec3(mesh.positions[v]));
        copied_ = end;
      } else {
        const uint32_t first = uint32_t(copied_ - nv), last = uint32_t(std::min(nv + nf, copied_ + kChunk) - nv);
        faceStart_.insert(faceStart_.end(), mesh.faceStart.begin() + first + 1, mesh.faceStart.begin() + last + 1);
        corners_.insert(corners_.end(), mesh.corners.begin() + mesh.faceStart[first], mesh.corners.begin() + mesh.faceStart[last]);
        boxes_.resize(2 * size_t(last));
        for (uint32_t f = first; f < last; ++f) {
          faceBox(f, boxes_[2 * f], boxes_[2 * f + 1]);
          centroids_.push_back(0.5f * (boxes_[2 * f] + boxes_[2 * f + 1]));
        }
        copied_ = nv + last;
      }
      if (copied_ < nv + nf && clock.elapsedMs() >= budgetMs) return false;
    }
    source_.reset();
    // Built over the face order, partitioned in place, a node at a time from a stack (depth
    // first, so that a node's index is above its parent's, as refit() needs).
    order_.resize(nf);
    std::iota(order_.begin(), order_.end(), 0u);
    nodes_.reserve(4 * nf / kLeafSize + 1);  // leaves hold from half to all of kLeafSize faces
    nodes_.push_back({});
    jobs_.push_back({0, 0, uint32_t(nf)});
  }
  while (!jobs_.empty()) {
    const Job job = jobs_.back();
    jobs_.pop_back();
    buildNode(job);
    if (!jobs_.empty() && clock.elapsedMs() >= budgetMs) return false;
  }
  if (centroids_.empty()) return true;  // finished before
  std::vector<glm::vec3>().swap(centroids_);
  std::vector<glm::vec3>().swap(boxes_);
  leafOf_.resize(order_.size());
  parent_.assign(nodes_.size(), 0);
  for (uint32_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    if (node.count > 0)
      for (uint32_t i = node.first; i < node.first + node.count; ++i) leafOf_[order_[i]] = n;
    else
      parent_[node.left] = parent_[node.right] = n;
  }
  return true;
}

void MeshBvh::faceBox(uint32_t f, glm::vec3& lo, glm::vec3& hi) const {
  lo = glm::vec3(INFINITY);
  hi = glm::vec3(-INFINITY);
  for (uint32_t c = faceStart_[f]; c < faceStart_[f + 1]; ++c) {
    lo = glm::min(lo, pos_[corners_[c]]);
    hi = glm::max(hi, pos_[corners_[c]]);
  }
}

void MeshBvh::refit(const PolyMesh& mesh, const std::vector<uint32_t>& faces) {
  std::vector<uint32_t> dirty;
  dirty.reserve(faces.size());
  for (uint32_t f : faces) {
    for (uint32_t c = faceStart_[f]; c < faceStart_[f + 1]; ++c) pos_[corners_[c]] = glm::vec3(mesh.positions[corners_[c]]);
    dirty.push_back(leafOf_[f]);
  }
  // Leaves first, then each ancestor once, deepest first: a node's index is above its parent's
  // (the build numbers them depth first), so descending order refits children before parents.
  for (size_t i = 0, n = dirty.size(); i < n; ++i)
    for (uint32_t node = dirty[i]; node != 0;) {
      node = parent_[node];
      dirty.push_back(node);
    }
  std::sort(dirty.begin(), dirty.end(), std::greater<uint32_t>());
  dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  for (uint32_t n : dirty)
    fitNodeBox(nodes_, order_, n, [&](uint32_t f, glm::vec3& lo, glm::vec3& hi) { faceBox(f, lo, hi); });
}

void MeshBvh::buildNode(const Job& job) {
  glm::vec3 lo(INFINITY), hi(-INFINITY), clo(INFINITY), chi(-INFINITY);
  for (uint32_t i = job.begin; i < job.end; ++i) {
    const uint32_t id = order_[i];
    lo = glm::min(lo, boxes_[2 * id]);
    hi = glm::max(hi, boxes_[2 * id + 1]);
    clo = glm::min(clo, centroids_[id]);
    chi = glm::max(chi, centroids_[id]);
  }
  Node& node = nodes_[job.node];
  node.lo = lo;
  node.hi = hi;
  const glm::vec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  if (job.end - job.begin <= kLeafSize || ext[axis] <= 0.0f) {
    node.first = job.begin;
    node.count = job.end - job.begin;
    placed_ += node.count;
    return;
  }
  // Median split on the longest axis of the centroids: balanced depth whatever the distribution.
  // Nodes of many faces split at the middle of the centroids' extent instead (one pass where the
  // median's selection took several: the root of a 400k-face mesh held a frame for 0.1 s on the
  // web); the median still where that leaves one side empty.
  uint32_t mid = job.begin + (job.end - job.begin) / 2;
  const auto first = order_.begin() + job.begin, last = order_.begin() + job.end;
  bool split = false;
  if (job.end - job.begin > kSpatialSplitFaces) {
    const float middle = 0.5f * (clo[axis] + chi[axis]);
    const auto at = std::partition(first, last, [&](uint32_t x) { return centroids_[x][axis] < middle; });
    split = at != first && at != last;
    if (split) mid = uint32_t(at - order_.begin());
  }
  if (!split) std::nth_element(first, order_.begin() + mid, last, [&](uint32_t x, uint32_t y) { return centroids_[x][axis] < centroids_[y][axis]; });
  node.count = 0;
  node.left = uint32_t(nodes_.size());
  node.right = node.left + 1;
  jobs_.push_back({node.left + 1, mid, job.end});  // the left half first (on top)
  jobs_.push_back({node.left, job.begin, mid});
  nodes_.push_back({});  // (`node` is not used after this: nodes_ may reallocate)
  nodes_.push_back({});
}

std::optional<RayHit> MeshBvh::raycast(const glm::vec3& origin, const glm::vec3& dir, float tMax) const {
  if (building()) return std::nullopt;
  return raycastBvh(nodes_, origin, dir, tMax, [&](const Node& node, Ray& ray) {
    for (uint32_t i = node.first; i < node.first + node.count; ++i) {
      const uint32_t f = order_[i], start = faceStart_[f], n = faceStart_[f + 1] - start;
      const glm::vec3& a = pos_[corners_[start]];
      for (uint32_t k = 1; k + 1 < n; ++k) ray.triangle(f, a, pos_[corners_[start + k]], pos_[corners_[start + k + 1]]);
    }
  });
}

bool MeshBvh::visible(const glm::vec3& eye, const glm::vec3& point, float slack) const {
  return visibleIn(*this, eye, point, slack);
}

// ---------------------------------------------------------------- SurfaceBvh

void SurfaceBvh::slotBox(uint32_t slot, glm::vec3& lo, glm::vec3& hi) const {
  lo = glm::vec3(INFINITY);
  hi = glm::vec3(-INFINITY);
  if (surface_->baseAlive(slot)) {
    // The surface's own bounds of the slot (of the float corners the rays test): no corner is
    // read twice.
    surface_->slotBounds(slot, lo, hi);
  }
}

void SurfaceBvh::fitNode(uint32_t index) {
  fitNodeBox(nodes_, order_, index, [&](uint32_t slot, glm::vec3& lo, glm::vec3& hi) { slotBox(slot, lo, hi); });
}

void SurfaceBvh::build(const LiveSurface& surface) {
  beginBuild(surface);
  continueBuild(std::numeric_limits<double>::infinity());
}

void SurfaceBvh::beginBuild(const LiveSurface& surface) {
  clear();
  surface_ = &surface;
  const uint32_t slots = uint32_t(surface.baseSlots());
  leafOf_.assign(slots, kNone);
  order_.resize(slots);
  job_.active = slots > 0;
  nodes_.reserve(std::max<size_t>(slots, 1));  // leaves of two to four slots: fewer than n nodes, never a regrowth
  if (slots > 0) job_.ranges.push_back({0, slots, kNone, true});
}

double SurfaceBvh::buildProgress() const {
  if (!job_.active) return 1.0;
  // The boxes are about half the work, the splits the other half (about one range per slot).
  const double slots = std::max<double>(double(order_.size()), 1.0);
  return 0.5 * double(job_.nextSlot) / slots + 0.5 * std::min(1.0, double(job_.rangesDone) / slots);
}

namespace {

// The bits of v (10 used) spread to every third bit.
uint32_t spreadBits(uint32_t v) {
  v = (v | (v << 16)) & 0x030000FFu;
  v = (v | (v << 8)) & 0x0300F00Fu;
  v = (v | (v << 4)) & 0x030C30C3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

void SurfaceBvh::sortSlotsAlongCurve() {
  // Slots in the order of their box centres along a Morton curve (10 bits per axis over the
  // centres' bounds), dead slots last: splitting that order at its middle gives as good a tree
  // for picking as splitting each range along its longest axis, without an nth_element per
  // range (the build's main cost).
  const uint32_t slots = uint32_t(order_.size());
  auto centre = [&](uint32_t s) {
    glm::vec3 lo, hi;
    slotBox(s, lo, hi);
    return 0.5f * (lo + hi);
  };
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (uint32_t s = 0; s < slots; ++s)
    if (surface_->baseAlive(s)) {
      const glm::vec3 c = centre(s);
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
  const glm::vec3 scale = 1023.0f / glm::max(hi - lo, glm::vec3(1e-30f));
  std::vector<uint32_t> key(slots, 0xFFFFFFFFu);
  for (uint32_t s = 0; s < slots; ++s)
    if (surface_->baseAlive(s)) {
      const glm::vec3 q = glm::clamp((centre(s) - lo) * scale, 0.0f, 1023.0f);
      key[s] = (spreadBits(uint32_t(q.x)) << 2) | (spreadBits(uint32_t(q.y)) << 1) | spreadBits(uint32_t(q.z));
    }
  // LSD radix sort of the slots by key, 11 bits a pass (stable: equal keys keep slot order),
  // between order_ and leafOf_ (filled later): no memory of its own but the keys.
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<uint32_t>*from = &order_, *to = &leafOf_;
  for (int shift = 0; shift < 32; shift += 11) {
    uint32_t count[2049] = {};
    for (uint32_t s : *from) ++count[((key[s] >> shift) & 2047u) + 1];
    for (int i = 0; i < 2048; ++i) count[i + 1] += count[i];
    for (uint32_t s : *from) (*to)[count[(key[s] >> shift) & 2047u]++] = s;
    std::swap(from, to);
  }
  if (from != &order_) order_.swap(leafOf_);
  std::fill(leafOf_.begin(), leafOf_.end(), kNone);
}

bool SurfaceBvh::continueBuild(double budgetMs) {
  if (!job_.active) return true;
  const Stopwatch clock;
  const uint32_t slots = uint32_t(order_.size());
  if (job_.nextSlot < slots) {
    sortSlotsAlongCurve();
    job_.nextSlot = slots;
    if (clock.elapsedMs() > budgetMs) return false;
  }
  for (size_t n = 0; !job_.ranges.empty(); ++n) {
    const Range r = job_.ranges.back();
    job_.ranges.pop_back();
    splitRange(r);
    ++job_.rangesDone;
    if ((n & 255) == 255 && clock.elapsedMs() > budgetMs) return false;
  }
  // Inner nodes enclose their children, which come after them.
  for (size_t i = nodes_.size(); i-- > 0;)
    if (nodes_[i].count == 0) fitNode(uint32_t(i));
  job_ = BuildJob();
  return true;
}

void SurfaceBvh::splitRange(const Range& r) {
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.push_back({});
  nodes_[index].parent = r.parent;
  if (r.parent != kNone) (r.left ? nodes_[r.parent].left : nodes_[r.parent].right) = index;
  if (r.end - r.begin <= kLeafSlots) {
    nodes_[index].first = r.begin;
    nodes_[index].count = r.end - r.begin;
    for (uint32_t i = r.begin; i < r.end; ++i) leafOf_[order_[i]] = index;
    fitNode(index);
    return;
  }
  const uint32_t mid = r.begin + (r.end - r.begin) / 2;
  nodes_[index].count = 0;  // inner: fitted once its children are
  job_.ranges.push_back({mid, r.end, index, false});
  job_.ranges.push_back({r.begin, mid, index, true});  // popped first: the left subtree comes next
}

void SurfaceBvh::refit(const LiveSurface& surface, const std::vector<uint32_t>& slots) {
  surface_ = &surface;
  for (uint32_t s : slots) {
    if (s >= leafOf_.size()) continue;
    for (uint32_t n = leafOf_[s]; n != kNone; n = nodes_[n].parent) fitNode(n);
  }
  refitted_ += slots.size();
}

std::optional<RayHit> SurfaceBvh::raycast(const glm::vec3& origin, const glm::vec3& dir, float tMax) const {
  if (empty()) return std::nullopt;
  const uint32_t per = surface_->facesPerBaseSlot();
  return raycastBvh(nodes_, origin, dir, tMax, [&](const Node& node, Ray& ray) {
    for (uint32_t i = node.first; i < node.first + node.count; ++i) {
      const uint32_t slot = order_[i];
      if (!surface_->baseAlive(slot)) continue;
      glm::vec3 lo, hi;
      slotBox(slot, lo, hi);
      if (!rayBox(origin, ray.invDir, lo, hi, ray.bestT)) continue;
      for (uint32_t f = slot * per; f < (slot + 1) * per; ++f) {
        const glm::vec3 a(surface_->cornerPosition(4 * f)), b(surface_->cornerPosition(4 * f + 1)),
            c(surface_->cornerPosition(4 * f + 2)), d(surface_->cornerPosition(4 * f + 3));
        ray.triangle(f, a, b, c);  // the two triangles the renderer draws
        ray.triangle(f, a, c, d);
      }
    }
  });
}

bool SurfaceBvh::visible(const glm::vec3& eye, const glm::vec3& point, float slack) const {
  return visibleIn(*this, eye, point, slack);
}

}  // namespace bl::render
