#include "core/shell/shell.h"

#include <algorithm>
#include <numeric>
#include <unordered_set>

namespace bl {

namespace {

const std::array<glm::ivec3, 4> kCorners[kDirCount] = {
    {{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}},  // bottom -y
    {{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}},  // front +z
    {{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}},  // right +x
    {{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}},  // back -z
    {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}},  // left -x
    {{{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}}},  // top +y
};

int axisOfDir(int dir) {
  const glm::ivec3& n = dirNormal(dir);
  return n.x ? 0 : (n.y ? 1 : 2);
}

// Fan table. Around a lattice point P lie 8 cells, octant o = bx + 2by + 4bz, cell = P - 1 + (bx, by, bz).
// An exposed face at P is a slot (octant o occupied, axis a) whose neighbour o ^ (1 << a) is empty.
// Two slots are in the same fan when they meet at one of P's six half-edges and are paired there:
// a cell with two exposed faces at the edge pairs its own (a convex edge, also when two cubes touch
// only along that edge); otherwise the two single faces pair (flat or concave edge).
struct FanTable {
  int8_t fan[256][8][3];
  FanTable() {
    for (int mask = 0; mask < 256; ++mask) {
      auto occ = [&](int o) { return (mask >> o) & 1; };
      auto exposed = [&](int o, int a) { return occ(o) && !occ(o ^ (1 << a)); };
      int parent[24];
      std::iota(parent, parent + 24, 0);
      auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      auto join = [&](int x, int y) { parent[find(x)] = find(y); };
      // Half-edge along axis b on side s (cells whose bit b equals s).
      for (int b = 0; b < 3; ++b)
        for (int s = 0; s < 2; ++s) {
          int a1 = (b + 1) % 3, a2 = (b + 2) % 3;
          std::vector<int> singles;
          for (int u = 0; u < 2; ++u)
            for (int v = 0; v < 2; ++v) {
              int o = (s << b) | (u << a1) | (v << a2);
              if (!occ(o)) continue;
              bool e1 = exposed(o, a1), e2 = exposed(o, a2);
              if (e1 && e2)
                join(o * 3 + a1, o * 3 + a2);
              else if (e1)
                singles.push_back(o * 3 + a1);
              else if (e2)
                singles.push_back(o * 3 + a2);
            }
          if (singles.size() == 2) join(singles[0], singles[1]);
        }
      int label[24];
      std::fill(label, label + 24, -1);
      int next = 0;
      for (int o = 0; o < 8; ++o)
        for (int a = 0; a < 3; ++a) {
          fan[mask][o][a] = -1;
          if (!exposed(o, a)) continue;
          int r = find(o * 3 + a);
          if (label[r] < 0) label[r] = next++;
          fan[mask][o][a] = int8_t(label[r]);
        }
    }
  }
};

const FanTable& fanTable() {
  static const FanTable table;
  return table;
}

int occupancyMask(const CubeGrid& grid, const glm::ivec3& p) {
  int mask = 0;
  for (int o = 0; o < 8; ++o) {
    glm::ivec3 cell = p - glm::ivec3(1) + glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1);
    if (grid.occupied(cell)) mask |= 1 << o;
  }
  return mask;
}

}  // namespace

const std::array<glm::ivec3, 4>& faceCornerOffsets(int dir) { return kCorners[dir]; }

void Shell::rebuild(const CubeGrid& grid) {
  faces_.clear();
  freeFaces_.clear();
  faceSlotOf_.clear();
  verts_.clear();
  freeVerts_.clear();
  vertexSlotOf_.clear();
  vertexKeys_.clear();
  faceSlotOf_.reserve(grid.size() * 2);
  vertexSlotOf_.reserve(grid.size() * 2);
  for (const Cube& c : grid.cubes())
    for (int d = 0; d < kDirCount; ++d)
      if (!grid.occupied(c.cell + dirNormal(d))) addFace(grid, c.cell, d);
}

void Shell::update(const CubeGrid& grid, const std::vector<glm::ivec3>& changedCells) {
  // Every lattice point at a corner of a changed cell may have a new fan structure, so every
  // face with a corner there is redone: those are the faces of the 4x4x4 cells around each change.
  std::unordered_set<CellKey> cells;
  for (const glm::ivec3& c : changedCells)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          glm::ivec3 n = c + glm::ivec3(dx, dy, dz);
          if (CubeGrid::inBounds(n)) cells.insert(CubeGrid::key(n));
        }
  for (CellKey k : cells) {
    glm::ivec3 cell = CubeGrid::cellOf(k);
    for (int d = 0; d < kDirCount; ++d) removeFace(faceKey(cell, d));
  }
  for (CellKey k : cells) {
    glm::ivec3 cell = CubeGrid::cellOf(k);
    if (!grid.occupied(cell)) continue;
    for (int d = 0; d < kDirCount; ++d)
      if (!grid.occupied(cell + dirNormal(d))) addFace(grid, cell, d);
  }
}

void Shell::removeFace(uint64_t key) {
  auto it = faceSlotOf_.find(key);
  if (it == faceSlotOf_.end()) return;
  FaceSlot& f = faces_[it->second];
  for (uint32_t v : f.verts) releaseVertex(v);
  f.dir = -1;
  freeFaces_.push_back(it->second);
  faceSlotOf_.erase(it);
}

void Shell::addFace(const CubeGrid& grid, const glm::ivec3& cell, int dir) {
  FaceSlot slot;
  slot.cell = cell;
  slot.dir = int8_t(dir);
  int axis = axisOfDir(dir);
  const FanTable& table = fanTable();
  for (int i = 0; i < 4; ++i) {
    glm::ivec3 off = kCorners[dir][i];
    glm::ivec3 p = cell + off;
    int octant = (1 - off.x) | ((1 - off.y) << 1) | ((1 - off.z) << 2);
    int fan = table.fan[occupancyMask(grid, p)][octant][axis];
    slot.verts[i] = acquireVertex(p, fan);
  }
  uint32_t index;
  if (!freeFaces_.empty()) {
    index = freeFaces_.back();
    freeFaces_.pop_back();
    faces_[index] = slot;
  } else {
    index = uint32_t(faces_.size());
    faces_.push_back(slot);
  }
  faceSlotOf_[faceKey(cell, dir)] = index;
}

uint32_t Shell::acquireVertex(const glm::ivec3& point, int fan) {
  uint64_t key = vertexKey(point, fan);
  auto [it, inserted] = vertexSlotOf_.try_emplace(key, 0u);
  if (!inserted) {
    ++verts_[it->second].refs;
    return it->second;
  }
  uint32_t index;
  if (!freeVerts_.empty()) {
    index = freeVerts_.back();
    freeVerts_.pop_back();
  } else {
    index = uint32_t(verts_.size());
    verts_.emplace_back();
    vertexKeys_.push_back(0);
  }
  verts_[index] = {point, 1};
  vertexKeys_[index] = key;
  it->second = index;
  return index;
}

void Shell::releaseVertex(uint32_t slot) {
  if (--verts_[slot].refs == 0) {
    vertexSlotOf_.erase(vertexKeys_[slot]);
    freeVerts_.push_back(slot);
  }
}

void Shell::buildMesh(const CubeGrid& grid, PolyMesh& out, std::vector<FaceSource>& sources) const {
  out.clear();
  sources.clear();
  out.reserve(vertexSlotOf_.size(), faceSlotOf_.size(), faceSlotOf_.size() * 4);
  sources.reserve(faceSlotOf_.size());
  std::vector<uint32_t> remap(verts_.size(), UINT32_MAX);
  for (const FaceSlot& f : faces_) {
    if (f.dir < 0) continue;
    uint32_t v[4];
    for (int i = 0; i < 4; ++i) {
      uint32_t& r = remap[f.verts[i]];
      if (r == UINT32_MAX) r = out.addVertex(glm::dvec3(verts_[f.verts[i]].point));
      v[i] = r;
    }
    const Cube* cube = grid.find(f.cell);
    FaceData data;
    if (cube) {
      const FaceAttr& a = cube->faces[f.dir];
      data.color = a.color;
      data.factors = a.factors;
      data.smooth = a.smooth;
    }
    data.hasCube = true;
    data.cubeCentre = glm::dvec3(f.cell) + glm::dvec3(0.5);
    data.source = int32_t(sources.size());
    out.addFace(v, 4, data);
    sources.push_back({f.cell, f.dir});
  }
}

}  // namespace bl
