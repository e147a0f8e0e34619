#include "core/subdiv/live_surface.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>

#include "core/stopwatch.h"

namespace bl {

namespace {
// Serials are unique across all surfaces: a view that meets a new surface at the address of
// an old one (the preview's editor is made anew) never takes it for the one it drew.
uint64_t nextSerial() {
  static uint64_t last = 0;
  return ++last;
}
// Rings longer than this mean broken twins; stop instead of looping (never happens on a shell).
constexpr uint32_t kMaxValence = 64;
}  // namespace

void LiveSurface::allocate(const Shell& shell, int level) {
  level_ = level;
  levels_.assign(size_t(level) + 1, Level());
  // Room to grow before the layout must be rebuilt (slots of added faces come after the live ones).
  // An eighth more: past that the next edit rebuilds (tens of milliseconds at 10k cubes).
  levels_[0].faceCap = uint32_t(shell.faceSlotCount() + shell.faceSlotCount() / 8 + 64);
  levels_[0].vertCap = uint32_t(shell.vertexSlotCount() + shell.vertexSlotCount() / 8 + 64);
  for (int k = 1; k <= level; ++k) {
    levels_[k].faceCap = 4 * levels_[k - 1].faceCap;
    levels_[k].vertCap = levels_[k - 1].vertCap + 5 * levels_[k - 1].faceCap;
  }
  for (size_t k = 0; k < levels_.size(); ++k) {
    Level& l = levels_[k];
    if (k == 0 || int(k) < level) {  // the top level's topology is derived (vertAt, twinAt, vertCornerAt)
      l.cornerVert.assign(4 * size_t(l.faceCap), 0);
      l.twin.assign(4 * size_t(l.faceCap), kNone);
      l.vertCorner.assign(l.vertCap, kNone);
    }
    if (k + 1 == levels_.size())
      l.posF.assign(l.vertCap, glm::vec3(0.0f));
    else if (k > 0)  // level 0's are the shell's (refineFaces)
      l.pos.assign(l.vertCap, glm::dvec3(0.0));
  }
  const uint32_t cap = levels_[0].faceCap;
  baseAlive_.assign(cap, 0);
  baseSmooth_.assign(cap, 0);
  baseData_.assign(cap, FaceData());
  baseFrame_.assign(cap, TileFrame());
  faceArea_.assign(top().faceCap, glm::vec3(0.0f));
  slotFigures_.assign(cap, SlotFigures());
  aliveBase_ = 0;
}

void LiveSurface::setBaseFace(const Shell& shell, const CubeGrid& grid, uint32_t slot) {
  Level& l0 = levels_[0];
  const bool alive = slot < shell.faceSlotCount() && shell.faceAlive(slot);
  aliveBase_ += uint32_t(alive) - uint32_t(baseAlive_[slot]);
  baseAlive_[slot] = alive;
  if (!alive) {
    for (int i = 0; i < 4; ++i) l0.twin[4 * slot + i] = kNone;
    return;
  }
  const auto& verts = shell.faceVerts(slot);
  for (int i = 0; i < 4; ++i) {
    l0.cornerVert[4 * slot + i] = verts[i];
    if (level_ == 0) l0.posF[verts[i]] = glm::vec3(shell.vertexPoint(verts[i]));  // (else read from the shell)
  }
  baseData_[slot] = shell.faceData(grid, slot);
  baseFrame_[slot] = shell.tileFrame(slot);
  baseSmooth_[slot] = baseData_[slot].smooth;
}

void LiveSurface::build(const Shell& shell, const CubeGrid& grid, int level) {
  beginBuild(shell, level);
  continueBuild(shell, grid, std::numeric_limits<double>::infinity());
}

void LiveSurface::beginBuild(const Shell& shell, int level) {
  allocate(shell, level);
  job_ = BuildJob();
  job_.stage = BuildJob::kBaseFaces;
  job_.faces.reserve(shell.faceCount());
  // Work items, for the progress: the shell's slots (faces), its faces (twins), four
  // passes over the faces of every level below the top, the top's faces (normals), the
  // layout's slots (figures).
  const double slots = double(shell.faceSlotCount()), faces = double(shell.faceCount());
  double work = slots + faces + double(baseAlive_.size()), levelFaces = faces;
  for (int k = 0; k < level; ++k, levelFaces *= 4) work += 4 * levelFaces;
  job_.total = work + levelFaces;
}

bool LiveSurface::continueBuild(const Shell& shell, const CubeGrid& grid, double budgetMs) {
  // Items between two looks at the clock: about a tenth of a millisecond of work.
  constexpr size_t kChunk = 2048;
  const Stopwatch clock;
  BuildJob& j = job_;
  Level& l0 = levels_[0];
  while (j.stage != BuildJob::kNone) {
    switch (j.stage) {
      case BuildJob::kBaseFaces: {
        const size_t end = std::min(shell.faceSlotCount(), j.cursor + kChunk);
        for (uint32_t s = uint32_t(j.cursor); s < end; ++s) {
          setBaseFace(shell, grid, s);
          if (baseAlive_[s]) j.faces.push_back(s);
        }
        j.done += double(end - j.cursor);
        j.cursor = end;
        if (end == shell.faceSlotCount()) j.next(BuildJob::kTwins);
        break;
      }
      case BuildJob::kTwins: {
        const size_t end = std::min(j.faces.size(), j.cursor + kChunk);
        for (size_t n = j.cursor; n < end; ++n)
          for (uint32_t i = 0; i < 4; ++i) {
            const uint32_t c = 4 * j.faces[n] + i;
            l0.twin[c] = shell.cornerFromTo(l0.cornerVert[next(c)], l0.cornerVert[c]);
            l0.vertCorner[l0.cornerVert[c]] = c;
          }
        j.done += double(end - j.cursor);
        j.cursor = end;
        if (end == j.faces.size()) j.next(level_ > 0 ? BuildJob::kRefine : BuildJob::kNormals);
        break;
      }
      case BuildJob::kRefine: {
        // Four passes per level (face, edge and vertex points, then the children's topology),
        // each over every face: a pass reads only what the passes before it wrote.
        const size_t end = std::min(j.faces.size(), j.cursor + kChunk);
        refineFaces(shell, j.level, {j.faces.data() + j.cursor, j.faces.data() + end}, RefinePass(j.pass), nullptr);
        j.done += double(end - j.cursor);
        j.cursor = end;
        if (end < j.faces.size()) break;
        j.cursor = 0;
        if (++j.pass < 4) break;
        j.pass = 0;
        std::vector<uint32_t> children;
        children.reserve(j.faces.size() * 4);
        for (uint32_t f : j.faces)
          for (uint32_t i = 0; i < 4; ++i) children.push_back(4 * f + i);
        j.faces.swap(children);
        if (++j.level == level_) j.next(BuildJob::kNormals);
        break;
      }
      case BuildJob::kNormals: {
        const size_t end = std::min(j.faces.size(), j.cursor + kChunk);
        computeFaceNormals({j.faces.data() + j.cursor, j.faces.data() + end});
        j.done += double(end - j.cursor);
        j.cursor = end;
        if (end == j.faces.size()) {
          j.faces = std::vector<uint32_t>();
          j.next(BuildJob::kFigures);
        }
        break;
      }
      case BuildJob::kFigures: {
        const size_t end = std::min(baseAlive_.size(), j.cursor + std::max<size_t>(1, kChunk >> (2 * level_)));
        if (j.cursor == 0) changedBase_.reserve(baseAlive_.size());
        changedBase_.resize(end);
        for (size_t s = j.cursor; s < end; ++s) changedBase_[s] = uint32_t(s);
        updateSlotFigures({changedBase_.data() + j.cursor, changedBase_.data() + end});
        j.done += double(end - j.cursor);
        j.cursor = end;
        if (end < baseAlive_.size()) break;
        lastWasBuild_ = true;
        buildSerial_ = serial_ = journalFrom_ = nextSerial();
        journal_.clear();
        journalSlots_ = 0;
        j = BuildJob();
        return true;
      }
      case BuildJob::kNone: break;
    }
    if (clock.elapsedMs() >= budgetMs) return false;
  }
  return true;
}

double LiveSurface::buildProgress() const {
  if (job_.stage == BuildJob::kNone) return 1.0;
  return std::min(job_.done / std::max(job_.total, 1.0), 0.999);
}

LiveSurface::Changes LiveSurface::changesSince(uint64_t serial) const {
  Changes out;
  if (serial == serial_) return out;
  // Serials are shared by all surfaces: one from before our last build, from before what the
  // journal still holds, or from another surface made after ours means: redo everything.
  if (serial < buildSerial_ || serial < journalFrom_ || serial > serial_) {
    out.everything = true;
    return out;
  }
  for (const auto& [when, slots] : journal_)
    if (when > serial) out.slots.insert(out.slots.end(), slots.begin(), slots.end());
  std::sort(out.slots.begin(), out.slots.end());
  out.slots.erase(std::unique(out.slots.begin(), out.slots.end()), out.slots.end());
  return out;
}

void LiveSurface::update(const Shell& shell, const CubeGrid& grid) {
  if (!built() || shell.faceSlotCount() > levels_[0].faceCap || shell.vertexSlotCount() > levels_[0].vertCap) {
    build(shell, grid, built() ? level_ : 0);
    return;
  }
  lastWasBuild_ = false;
  for (Level& l : levels_)
    if (l.faceMark.empty()) {
      l.faceMark.assign(l.faceCap, 0);
      l.vertMark.assign(l.vertCap, 0);
    }
  if (stamp_ > UINT32_MAX - 8) {
    stamp_ = 0;
    for (Level& l : levels_) {
      std::fill(l.faceMark.begin(), l.faceMark.end(), 0);
      std::fill(l.vertMark.begin(), l.vertMark.end(), 0);
    }
  }
  ++stamp_;
  // At each level: `topo` are the faces whose corners, twins or rules changed (the changed
  // shell faces and their edge neighbours, then their children); `faces` are those plus every
  // face with a vertex that moved. Only `faces` are refined. A vertex moved when its recomputed
  // position differs from the old one, so the region grows no further than the change reaches.
  Level& l0 = levels_[0];
  std::vector<uint32_t> topo, faces, moved, dead;
  auto add = [&](Level& l, std::vector<uint32_t>& list, uint32_t f) {
    if (l.faceMark[f] != stamp_) {
      l.faceMark[f] = stamp_;
      list.push_back(f);
    }
  };
  for (uint32_t s : shell.changedFaceSlots()) {
    setBaseFace(shell, grid, s);
    if (baseAlive_[s])
      add(l0, topo, s);
    else
      dead.push_back(s);
  }
  // Twins both ways (a new face relinks its old neighbours), and a live corner for every vertex
  // whose ring changed: every live vertex of a removed face is a vertex of some added face.
  const size_t changedAlive = topo.size();
  for (size_t j = 0; j < changedAlive; ++j)
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t c = 4 * topo[j] + i, v = l0.cornerVert[c];
      const uint32_t t = shell.cornerFromTo(l0.cornerVert[next(c)], v);
      l0.twin[c] = t;
      l0.vertCorner[v] = c;
      if (t == kNone) continue;
      l0.twin[t] = c;
      add(l0, topo, t >> 2);
    }
  faces = topo;
  for (int k = 0; k < level_; ++k) {
    refineFaces(shell, k, faces, &moved);
    Level& child = levels_[k + 1];
    std::vector<uint32_t> childTopo;
    childTopo.reserve(topo.size() * 4);
    for (uint32_t f : topo)
      for (uint32_t i = 0; i < 4; ++i) add(child, childTopo, 4 * f + i);
    topo.swap(childTopo);
    faces = topo;
    addRingFaces(k + 1, moved, faces);
  }
  // `faces` changed shape or topology; shading normals change at every vertex of theirs.
  computeFaceNormals(faces);
  Level& t = levels_.back();
  ++stamp_;
  std::vector<uint32_t> verts;
  for (uint32_t f : faces) {
    t.faceMark[f] = stamp_;
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t v = vertAt(level_, 4 * f + i);
      if (t.vertMark[v] != stamp_) {
        t.vertMark[v] = stamp_;
        verts.push_back(v);
      }
    }
  }
  addRingFaces(level_, verts, faces);
  markChangedSlots(faces, dead);
  updateSlotFigures(changedBase_);
  journal_.emplace_back(serial_ = nextSerial(), changedBase_);
  journalSlots_ += changedBase_.size();
  // Past a few dozen edits (or a fair part of the model) a view redraws everything anyway.
  while (journal_.size() > 64 || (journal_.size() > 1 && journalSlots_ > baseAlive_.size() / 2)) {
    journalSlots_ -= journal_.front().second.size();
    journalFrom_ = journal_.front().first;
    journal_.pop_front();
  }
}

// The lowest corner in the ring around the start vertex of `corner`: sums start there, so that
// a local update adds in the same order as a build and both agree to the last bit.
uint32_t LiveSurface::lowestCornerAround(int k, uint32_t corner) const {
  uint32_t lowest = corner, walk = corner, n = 0;
  do {
    lowest = std::min(lowest, walk);
    walk = next(twinAt(k, walk));
  } while (walk != corner && ++n < kMaxValence);
  return lowest;
}

void LiveSurface::addRingFaces(int k, const std::vector<uint32_t>& verts, std::vector<uint32_t>& faces) {
  Level& l = levels_[k];
  for (uint32_t v : verts) {
    const uint32_t c0 = vertCornerAt(k, v);
    uint32_t c = c0, n = 0;
    do {
      const uint32_t f = c >> 2;
      if (l.faceMark[f] != stamp_) {
        l.faceMark[f] = stamp_;
        faces.push_back(f);
      }
      c = next(twinAt(k, c));
    } while (c != c0 && ++n < kMaxValence);
  }
}

void LiveSurface::refineFaces(const Shell& shell, int k, const std::vector<uint32_t>& faces, std::vector<uint32_t>* recomputed) {
  if (recomputed) recomputed->clear();
  const FaceSpan all{faces.data(), faces.data() + faces.size()};
  for (RefinePass pass : {RefinePass::FacePoints, RefinePass::EdgePoints, RefinePass::VertexPoints, RefinePass::Topology})
    refineFaces(shell, k, all, pass, recomputed);
}

void LiveSurface::refineFaces(const Shell& shell, int k, FaceSpan faces, RefinePass pass, std::vector<uint32_t>* recomputed) {
  const Level& p = levels_[k];
  Level& c = levels_[k + 1];
  // Level 0's positions are the shell's lattice points, read from it (not kept a second time).
  auto parentPos = [&](uint32_t v) { return k == 0 ? glm::dvec3(shell.vertexPoint(v)) : p.pos[v]; };
  const uint32_t edgeBase = p.vertCap, faceBase = p.vertCap + 4 * p.faceCap;
  // Writes child vertex v (rounded to floats at the top level); in an update, a vertex whose
  // position changed is listed once.
  const bool top = k + 1 == level_;
  auto store = [&](uint32_t v, const glm::dvec3& p) {
    if (top) {
      const glm::vec3 rounded(p);
      if (recomputed && c.posF[v] != rounded) recomputed->push_back(v);
      c.posF[v] = rounded;
      return;
    }
    if (recomputed && c.pos[v] != p) recomputed->push_back(v);
    c.pos[v] = p;
  };
  auto facePoint = [&](uint32_t f) { return top ? glm::dvec3(c.posF[faceBase + f]) : c.pos[faceBase + f]; };
  // Face points (4.13), as refine(): the centroid, pulled toward the cube centre by fF.
  if (pass == RefinePass::FacePoints)
  for (uint32_t f : faces) {
    const uint32_t* cv = &p.cornerVert[4 * size_t(f)];
    glm::dvec3 centroid = parentPos(cv[0]);
    for (int i = 1; i < 4; ++i) centroid += parentPos(cv[i]);
    centroid /= 4.0;
    const FaceRule r = ruleOf(f, k);
    store(faceBase + f, r.useCentre ? r.face * centroid + (1.0 - r.face) * r.centre : centroid);
    if (!c.vertCorner.empty()) c.vertCorner[faceBase + f] = 4 * (4 * f) + 2;
  }
  // Edge points (4.11 with 6.1).
  if (pass == RefinePass::EdgePoints)
  for (uint32_t f : faces)
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t corner = 4 * f + i, twin = p.twin[corner], e = std::min(corner, twin);
      // Each edge once: a build meets it from both sides, an update may too (stamped).
      if (recomputed ? c.vertMark[edgeBase + e] == stamp_ : corner != e) continue;
      if (recomputed) c.vertMark[edgeBase + e] = stamp_;
      const glm::dvec3 mid = 0.5 * (parentPos(p.cornerVert[corner]) + parentPos(p.cornerVert[next(corner)]));
      const uint32_t g = twin >> 2;
      const glm::dvec3 faceMean = 0.5 * (facePoint(f) + facePoint(g));
      const double fE = 0.5 * (ruleOf(f, k).edge + ruleOf(g, k).edge);
      store(edgeBase + e, fE * mid + (1.0 - fE) * faceMean);
      if (!c.vertCorner.empty()) c.vertCorner[edgeBase + e] = 4 * e + 1;
    }
  // Vertex points: each face's contribution on F -> CC -> V by its vertex factor (refine()).
  // The ring is summed from its lowest corner, so a local update and a build agree to the bit.
  if (pass == RefinePass::VertexPoints)
  for (uint32_t f : faces)
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t v = p.cornerVert[4 * f + i];
      // Once per vertex: stamped in an update; in a build, from the corner the vertex keeps.
      if (recomputed ? c.vertMark[v] == stamp_ : p.vertCorner[v] != 4 * f + i) continue;
      if (recomputed) c.vertMark[v] = stamp_;
      const uint32_t start = lowestCornerAround(k, p.vertCorner[v]);
      const glm::dvec3 V = parentPos(v);
      glm::dvec3 F(0.0), R(0.0);
      VertexWeights w;
      w.V = 0.0;
      uint32_t valence = 0, walk = start;
      do {
        const uint32_t g = walk >> 2;
        F += facePoint(g);
        R += 0.5 * (V + parentPos(p.cornerVert[next(walk)]));
        const VertexWeights fw = vertexWeights(ruleOf(g, k).vertex);
        w.F += fw.F;
        w.CC += fw.CC;
        w.V += fw.V;
        ++valence;
        walk = next(p.twin[walk]);
      } while (walk != start && valence < kMaxValence);
      const double n = double(valence);
      F /= n;
      R /= n;
      const glm::dvec3 cc = (F + 2.0 * R + (n - 3.0) * V) / n;
      store(v, (1.0 / n) * (w.F * F + w.CC * cc + w.V * V));
      if (!c.vertCorner.empty()) c.vertCorner[v] = 4 * p.vertCorner[v];
    }
  // Child topology: corner c's quad is (V'_c, E_c, F, E_prev(c)) (at the top level, derived).
  if (pass != RefinePass::Topology || c.cornerVert.empty()) return;
  for (uint32_t f : faces)
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t corner = 4 * f + i, pc = prev(corner);
      const uint32_t twin = p.twin[corner], twinPrev = p.twin[pc];
      uint32_t* cv = &c.cornerVert[4 * size_t(corner)];
      uint32_t* ct = &c.twin[4 * size_t(corner)];
      cv[0] = p.cornerVert[corner];
      cv[1] = edgeBase + std::min(corner, twin);
      cv[2] = faceBase + f;
      cv[3] = edgeBase + std::min(pc, twinPrev);
      ct[0] = 4 * next(twin) + 3;
      ct[1] = 4 * next(corner) + 2;
      ct[2] = 4 * pc + 1;
      ct[3] = 4 * twinPrev + 0;
    }
}

void LiveSurface::computeFaceNormals(FaceSpan faces) {
  const Level& t = top();
  for (uint32_t f : faces) {
    uint32_t cv[4];
    for (uint32_t i = 0; i < 4; ++i) cv[i] = vertAt(level_, 4 * f + i);
    glm::dvec3 n(0.0);
    for (int i = 0; i < 4; ++i) n += glm::cross(glm::dvec3(t.posF[cv[i]]), glm::dvec3(t.posF[cv[(i + 1) & 3]]));
    faceArea_[f] = glm::vec3(0.5 * n);
  }
}

glm::vec3 LiveSurface::cornerNormal(uint32_t corner) const {
  // As cornerNormals(): a smooth corner sums the area vectors of the smooth faces around its
  // vertex that meet its own face within the crease angle.
  static const float cosCrease = float(std::cos(kCreaseDegrees * M_PI / 180.0));
  auto unit = [&](uint32_t f) {
    const float len = glm::length(faceArea_[f]);
    return len > 0 ? faceArea_[f] / len : glm::vec3(0.0f);
  };
  const uint32_t f = corner >> 2;
  const glm::vec3 own = unit(f);
  if (!baseSmooth_[baseSlotOf(f)]) return own;
  const uint32_t start = lowestCornerAround(level_, corner);
  glm::vec3 sum(0.0f);
  uint32_t walk = start, n = 0;
  do {
    const uint32_t g = walk >> 2;
    if (baseSmooth_[baseSlotOf(g)] && glm::dot(own, unit(g)) >= cosCrease) sum += faceArea_[g];
    walk = next(twinAt(level_, walk));
  } while (walk != start && ++n < kMaxValence);
  const float len = glm::length(sum);
  return len > 0 ? sum / len : own;
}

void LiveSurface::cornerNormals(uint32_t first, uint32_t count, glm::vec3* out) const {
  // The arithmetic of cornerNormal(), in its order (from the lowest corner around), so that both
  // give the same bits.
  static const float cosCrease = float(std::cos(kCreaseDegrees * M_PI / 180.0));
  std::vector<uint8_t> done(count, 0);
  uint32_t ring[kMaxValence];
  glm::vec3 unit[kMaxValence];
  bool smooth[kMaxValence];
  for (uint32_t c = first; c < first + count; ++c) {
    if (done[c - first] || !faceAlive(c >> 2)) continue;
    // The corners starting at c's vertex, walking around it from its lowest.
    uint32_t n = 0, walk = c, lowest = 0;
    do {
      ring[n] = walk;
      if (walk < ring[lowest]) lowest = n;
      ++n;
      walk = next(twinAt(level_, walk));
    } while (walk != c && n < kMaxValence);
    if (walk != c) {  // not a closed fan within kMaxValence: as cornerNormal() walks it
      out[c - first] = cornerNormal(c);
      done[c - first] = 1;
      continue;
    }
    std::rotate(ring, ring + lowest, ring + n);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t g = ring[i] >> 2;
      const float len = glm::length(faceArea_[g]);
      unit[i] = len > 0 ? faceArea_[g] / len : glm::vec3(0.0f);
      smooth[i] = baseSmooth_[baseSlotOf(g)];
    }
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t r = ring[j];
      if (r < first || r >= first + count) continue;
      done[r - first] = 1;
      if (!smooth[j]) {
        out[r - first] = unit[j];
        continue;
      }
      glm::vec3 sum(0.0f);
      for (uint32_t i = 0; i < n; ++i)
        if (smooth[i] && glm::dot(unit[j], unit[i]) >= cosCrease) sum += faceArea_[ring[i] >> 2];
      const float len = glm::length(sum);
      out[r - first] = len > 0 ? sum / len : unit[j];
    }
  }
}

void LiveSurface::markChangedSlots(const std::vector<uint32_t>& topFaces, const std::vector<uint32_t>& deadSlots) {
  changedBase_ = deadSlots;
  for (uint32_t f : topFaces) changedBase_.push_back(baseSlotOf(f));
  std::sort(changedBase_.begin(), changedBase_.end());
  changedBase_.erase(std::unique(changedBase_.begin(), changedBase_.end()), changedBase_.end());
}

void LiveSurface::updateSlotFigures(FaceSpan slots) {
  const uint32_t per = facesPerBaseSlot();
  for (uint32_t slot : slots) {
    SlotFigures fig;
    if (baseAlive_[slot]) {
      fig.lo = fig.hi = cornerPosition(4 * slot * per);
      for (uint32_t f = slot * per; f < (slot + 1) * per; ++f) {
        const glm::dvec3 a(cornerPosition(4 * f)), b(cornerPosition(4 * f + 1)), c(cornerPosition(4 * f + 2)),
            d(cornerPosition(4 * f + 3));
        fig.volume += glm::dot(a, glm::cross(b, c)) + glm::dot(a, glm::cross(c, d));  // as analyze(): fan of the quad
        for (uint32_t i = 0; i < 4; ++i) {
          fig.lo = glm::min(fig.lo, cornerPosition(4 * f + i));
          fig.hi = glm::max(fig.hi, cornerPosition(4 * f + i));
        }
      }
    }
    slotFigures_[slot] = fig;
  }
}

MeshStats LiveSurface::stats() const {
  MeshStats st;
  const Level& l0 = levels_[0];
  const size_t f0 = aliveBase_;
  std::vector<uint32_t> cornersAt(l0.vertCap, 0), parent(l0.vertCap);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  bool closed = true, oriented = true, manifold = true;
  bool first = true;
  double volume = 0;
  for (uint32_t s = 0; s < baseAlive_.size(); ++s) {
    if (!baseAlive_[s]) continue;
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t c = 4 * s + i, v = l0.cornerVert[c], t = l0.twin[c];
      ++cornersAt[v];
      parent[root(v)] = root(l0.cornerVert[4 * s]);
      if (t == kNone || !baseAlive_[t >> 2]) {
        closed = oriented = manifold = false;
        continue;
      }
      oriented &= l0.twin[t] == c && l0.cornerVert[t] == l0.cornerVert[next(c)];
    }
    const SlotFigures& fig = slotFigures_[s];
    volume += fig.volume;
    st.bboxMin = first ? glm::dvec3(fig.lo) : glm::min(st.bboxMin, glm::dvec3(fig.lo));
    st.bboxMax = first ? glm::dvec3(fig.hi) : glm::max(st.bboxMax, glm::dvec3(fig.hi));
    first = false;
  }
  size_t v0 = 0;
  for (uint32_t v = 0; v < l0.vertCap; ++v) {
    if (!cornersAt[v]) continue;
    ++v0;
    if (root(v) == v) ++st.shells;
    // One fan per vertex: the ring from its corner meets every corner at it.
    if (closed) {
      uint32_t walk = l0.vertCorner[v], n = 0;
      do {
        ++n;
        walk = next(l0.twin[walk]);
      } while (walk != l0.vertCorner[v] && n <= cornersAt[v]);
      manifold &= n == cornersAt[v];
    }
  }
  st.faces = aliveFaceCount();
  st.triangles = 2 * st.faces;
  st.edges = 2 * st.faces;                  // closed quads: four edges each, each shared by two
  st.vertices = v0 + st.faces - f0;         // V - E + F is the shell's at every level
  st.closed = closed;
  st.manifold = manifold && closed;
  st.oriented = oriented && closed;
  st.volume = volume / 6.0;
  return st;
}

void LiveSurface::bounds(glm::dvec3& lo, glm::dvec3& hi) const {
  lo = hi = glm::dvec3(0.0);
  bool first = true;
  for (uint32_t s = 0; s < baseAlive_.size(); ++s) {
    if (!baseAlive_[s]) continue;
    const SlotFigures& fig = slotFigures_[s];
    lo = first ? glm::dvec3(fig.lo) : glm::min(lo, glm::dvec3(fig.lo));
    hi = first ? glm::dvec3(fig.hi) : glm::max(hi, glm::dvec3(fig.hi));
    first = false;
  }
}

size_t LiveSurface::memoryBytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  size_t total = bytes(baseAlive_) + bytes(baseSmooth_) + bytes(baseData_) + bytes(baseFrame_) + bytes(faceArea_) + bytes(slotFigures_) + bytes(changedBase_);
  for (const Level& l : levels_)
    total += bytes(l.cornerVert) + bytes(l.twin) + bytes(l.vertCorner) + bytes(l.pos) + bytes(l.posF) + bytes(l.faceMark) + bytes(l.vertMark);
  return total;
}

uint32_t LiveSurface::innerTwin(uint32_t corner) const {
  // The child twin rules of refineFaces(), read backwards: corners 1 and 2 of a child quad pair
  // inside their parent; corners 0 and 3 lie on halves of a parent edge, inner as well.
  std::function<uint32_t(uint32_t, int)> twinAt = [&](uint32_t c, int k) -> uint32_t {
    const uint32_t i = c & 3u, p = c >> 2;
    if (k == 0) return kNone;  // a shell edge: not inner
    if (i == 1) return 4 * next(p) + 2;
    if (i == 2) return 4 * prev(p) + 1;
    if (i == 0) return 4 * next(twinAt(p, k - 1)) + 3;
    return 4 * twinAt(prev(p), k - 1) + 0;
  };
  return twinAt(corner, level_);
}

bool LiveSurface::cornerOnBaseEdge(uint32_t corner) const {
  for (int k = level_; k > 0; --k) {
    const uint32_t i = corner & 3u, parent = corner >> 2;
    if (i == 1 || i == 2) return false;  // inside the parent face
    corner = i == 3 ? prev(parent) : parent;
  }
  return true;
}

glm::vec2 slotCornerPlace(uint32_t corner, int level) {
  const uint32_t face = corner >> 2;
  glm::vec2 q[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int l = level - 1; l >= 0; --l) {
    const uint32_t d = (face >> (2 * l)) & 3u;
    const glm::vec2 centre = 0.25f * (q[0] + q[1] + q[2] + q[3]);
    const glm::vec2 child[4] = {q[d], 0.5f * (q[d] + q[(d + 1) & 3u]), centre, 0.5f * (q[(d + 3) & 3u] + q[d])};
    for (int i = 0; i < 4; ++i) q[i] = child[i];
  }
  return q[corner & 3u];
}

void LiveSurface::toPolyMesh(PolyMesh& out) const {
  out.clear();
  const Level& t = top();
  const uint32_t per = facesPerBaseSlot();
  out.reserve(0, aliveFaceCount(), aliveFaceCount() * 4);
  // Tile coordinates per corner, when some face has a tile (its slot's frame at the corner's place).
  bool tiles = false;
  for (uint32_t s = 0; s < baseAlive_.size() && !tiles; ++s) tiles = baseAlive_[s] && baseData_[s].tile.has();
  std::vector<glm::vec2> places;
  if (tiles) {
    out.cornerTile.reserve(aliveFaceCount() * 4);
    for (uint32_t c = 0; c < 4 * per; ++c) places.push_back(slotCornerPlace(c, level_));
  }
  std::vector<uint32_t> remap(t.vertCap, kNone);
  int32_t source = 0;
  for (uint32_t s = 0; s < baseAlive_.size(); ++s) {
    if (!baseAlive_[s]) continue;
    FaceData data = baseData_[s];
    data.source = source++;
    for (uint32_t f = s * per; f < (s + 1) * per; ++f) {
      uint32_t v[4];
      for (int i = 0; i < 4; ++i) {
        const uint32_t vertex = vertAt(level_, 4 * f + i);
        uint32_t& r = remap[vertex];
        if (r == kNone) r = out.addVertex(glm::dvec3(t.posF[vertex]));
        v[i] = r;
      }
      out.addFace(v, 4, data);
      for (int i = 0; i < 4; ++i) out.cornerOnBaseEdge[out.corners.size() - 4 + i] = cornerOnBaseEdge(4 * f + i);
      if (tiles)
        for (int i = 0; i < 4; ++i) out.cornerTile.push_back(baseFrame_[s].at(places[4 * (f - s * per) + uint32_t(i)]));
    }
  }
}

PolyMesh subdividedSurface(const Shell& shell, const CubeGrid& grid, int level) {
  PolyMesh out;
  if (level <= 0) {
    std::vector<Shell::FaceSource> sources;
    shell.buildMesh(grid, out, sources);
    return out;
  }
  LiveSurface surface;
  surface.build(shell, grid, level);
  surface.toPolyMesh(out);
  return out;
}

PolyMesh subdividedSurface(const CubeGrid& grid, int level) {
  Shell shell;
  shell.rebuild(grid);
  return subdividedSurface(shell, grid, level);
}

}  // namespace bl
