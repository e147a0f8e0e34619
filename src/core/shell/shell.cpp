#include "core/shell/shell.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "core/stopwatch.h"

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

// Fans around a lattice point P. The 8 cells around P are octants o = bx + 2by + 4bz,
// cell = P - 1 + (bx, by, bz). An exposed face at P is a slot (octant o occupied, axis a) whose
// neighbour o ^ (1 << a) is empty. At each of P's six half-edges the exposed faces around it are
// paired; the faces linked by pairs form cycles, and each cycle is one fan: one shell vertex.
// Pairing at a half-edge (axis b, side s: the four cells whose bit b is s):
//  - a cell with two exposed faces there pairs its own two (a convex edge), and the two remaining
//    single faces pair (flat or concave edge);
//  - where two cubes touch only along the edge (diagonal occupancy) each cube keeps its own faces
//    ("split"), unless the cubes are joined around both ends of the edge anyway: then splitting
//    would give two edges between the same two vertices, so the faces that border the same empty
//    cell pair instead ("join"). That choice depends on both ends, see Shell::fanAt.
struct PointFans {
  int8_t fan[8][3];
};

// Half-edges are numbered b * 2 + s.
PointFans buildFans(int mask, int joinHalfEdges) {
  auto occ = [&](int o) { return (mask >> o) & 1; };
  auto exposed = [&](int o, int a) { return occ(o) && !occ(o ^ (1 << a)); };
  int parent[24];
  std::iota(parent, parent + 24, 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto join = [&](int x, int y) { parent[find(x)] = find(y); };
  for (int b = 0; b < 3; ++b)
    for (int s = 0; s < 2; ++s) {
      int a1 = (b + 1) % 3, a2 = (b + 2) % 3;
      if ((joinHalfEdges >> (b * 2 + s)) & 1) {
        // Diagonal edge joined: each empty cell's two faces (one from each cube) pair.
        for (int u = 0; u < 2; ++u)
          for (int v = 0; v < 2; ++v) {
            int e = (s << b) | (u << a1) | (v << a2);
            if (occ(e)) continue;
            join((e ^ (1 << a1)) * 3 + a1, (e ^ (1 << a2)) * 3 + a2);
          }
        continue;
      }
      int singles[4], count = 0;
      for (int u = 0; u < 2; ++u)
        for (int v = 0; v < 2; ++v) {
          int o = (s << b) | (u << a1) | (v << a2);
          if (!occ(o)) continue;
          bool e1 = exposed(o, a1), e2 = exposed(o, a2);
          if (e1 && e2)
            join(o * 3 + a1, o * 3 + a2);
          else if (e1)
            singles[count++] = o * 3 + a1;
          else if (e2)
            singles[count++] = o * 3 + a2;
        }
      if (count == 2) join(singles[0], singles[1]);
    }
  PointFans out;
  int label[24];
  std::fill(label, label + 24, -1);
  int next = 0;
  for (int o = 0; o < 8; ++o)
    for (int a = 0; a < 3; ++a) {
      out.fan[o][a] = -1;
      if (!exposed(o, a)) continue;
      int r = find(o * 3 + a);
      if (label[r] < 0) label[r] = next++;
      out.fan[o][a] = int8_t(label[r]);
    }
  return out;
}

// The two occupied octants of a diagonal half-edge (b, s), or -1 if it is not diagonal.
void diagonalCubes(int mask, int b, int s, int& oA, int& oB) {
  int a1 = (b + 1) % 3, a2 = (b + 2) % 3;
  int base = s << b;
  int c00 = base, c11 = base | (1 << a1) | (1 << a2), c10 = base | (1 << a1), c01 = base | (1 << a2);
  auto occ = [&](int o) { return (mask >> o) & 1; };
  oA = oB = -1;
  if (occ(c00) && occ(c11) && !occ(c10) && !occ(c01)) {
    oA = c00;
    oB = c11;
  } else if (occ(c10) && occ(c01) && !occ(c00) && !occ(c11)) {
    oA = c10;
    oB = c01;
  }
}

// Fans of every mask with every diagonal edge split, and which masks have a diagonal edge at all.
struct FanTable {
  PointFans split[256];
  uint8_t diagonalHalfEdges[256];  // bit b * 2 + s
  FanTable() {
    for (int mask = 0; mask < 256; ++mask) {
      split[mask] = buildFans(mask, 0);
      diagonalHalfEdges[mask] = 0;
      for (int b = 0; b < 3; ++b)
        for (int s = 0; s < 2; ++s) {
          int oA, oB;
          diagonalCubes(mask, b, s, oA, oB);
          if (oA >= 0) diagonalHalfEdges[mask] |= uint8_t(1 << (b * 2 + s));
        }
    }
  }
};

const FanTable& fanTable() {
  static const FanTable table;
  return table;
}

int occupancyMask(const Occupancy& occupied, const glm::ivec3& p) {
  int mask = 0;
  for (int o = 0; o < 8; ++o) {
    glm::ivec3 cell = p - glm::ivec3(1) + glm::ivec3(o & 1, (o >> 1) & 1, (o >> 2) & 1);
    if (occupied(cell)) mask |= 1 << o;
  }
  return mask;
}

// Whether the diagonal half-edge (b, s) at a point with `mask` joins its two cubes in one split fan.
bool cubesShareSplitFan(int mask, int b, int s) {
  int oA, oB;
  diagonalCubes(mask, b, s, oA, oB);
  int a = (b + 1) % 3;  // both cubes expose their faces across both other axes at this edge
  const PointFans& f = fanTable().split[mask];
  return f.fan[oA][a] == f.fan[oB][a];
}

// Fan of slot (octant, axis) at lattice point p, whose occupancy mask is `mask`.
int fanAt(const Occupancy& occupied, const glm::ivec3& p, int mask, int octant, int axis) {
  const FanTable& table = fanTable();
  int diagonal = table.diagonalHalfEdges[mask];
  if (!diagonal) return table.split[mask].fan[octant][axis];
  int joins = 0;
  for (int b = 0; b < 3; ++b)
    for (int s = 0; s < 2; ++s) {
      int he = b * 2 + s;
      if (!((diagonal >> he) & 1) || !cubesShareSplitFan(mask, b, s)) continue;
      glm::ivec3 q = p;
      q[b] += s ? 1 : -1;
      if (cubesShareSplitFan(occupancyMask(occupied, q), b, 1 - s)) joins |= 1 << he;
    }
  if (!joins) return table.split[mask].fan[octant][axis];
  return buildFans(mask, joins).fan[octant][axis];
}

}  // namespace

// The occupancy masks of a unit cube's eight corner points (index x | y << 1 | z << 2 of the
// corner), from one look at each of the 26 cells around it: a rebuild asked each corner of each
// face for its eight cells, about a hundred looks per cube of a sponge.
Shell::CornerMasks Shell::cubeCornerMasks(const Occupancy& occupied, const glm::ivec3& cell) {
  uint32_t near = 1u << 13;  // bit x + 3 y + 9 z: the cell at cell + (x, y, z) - 1; the cube itself
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x)
        if ((x != 1 || y != 1 || z != 1) && occupied(cell + glm::ivec3(x - 1, y - 1, z - 1)))
          near |= 1u << (x + 3 * y + 9 * z);
  // As occupancyMask(): octant o = x | y << 1 | z << 2 of corner k is the cell at the corner's
  // point - 1 + (x, y, z), bit (k's offset) + x + 3 y + 9 z of `near`: bits 0, 1, 3, 4, 9, 10,
  // 12, 13 from there, in pairs.
  CornerMasks masks;
  for (int k = 0; k < 8; ++k) {
    const uint32_t m = near >> ((k & 1) + 3 * ((k >> 1) & 1) + 9 * ((k >> 2) & 1));
    masks[k] = uint8_t((m & 0x3u) | ((m >> 1) & 0xcu) | ((m >> 5) & 0x30u) | ((m >> 6) & 0xc0u));
  }
  return masks;
}

namespace {

}  // namespace

// A bit per cell of the model's box, when that box is not much bigger than the model (a
// rebuild asks for each shell vertex's 8 cells and often their neighbours': tens of millions
// of lookups for a 100k-cube model); else the grid's own index.
Occupancy::Occupancy(const CubeGrid& grid, bool dense) : grid_(&grid) {
  if (!dense || grid.empty()) return;
  glm::ivec3 lo(INT32_MAX), hi(INT32_MIN);
  for (const Cube& c : grid.cubes()) {
    lo = glm::min(lo, c.cell);
    hi = glm::max(hi, c.cell);
  }
  int64_t cells = 1;
  for (int a = 0; a < 3; ++a) cells *= int64_t(hi[a]) - lo[a] + 1;
  if (cells > (int64_t(1) << 27) || cells > 512 * int64_t(grid.size()) + (int64_t(1) << 20)) return;
  lo_ = lo;
  size_ = hi - lo + glm::ivec3(1);
  bits_.assign(size_t((cells + 63) / 64), 0);
  for (const Cube& c : grid.cubes()) {
    const size_t i = index(c.cell);
    bits_[i >> 6] |= uint64_t(1) << (i & 63);
  }
}

bool Occupancy::operator()(const glm::ivec3& cell) const {
  if (bits_.empty()) return grid_->occupied(cell);
  const glm::ivec3 d = cell - lo_;
  if (uint32_t(d.x) >= uint32_t(size_.x) || uint32_t(d.y) >= uint32_t(size_.y) || uint32_t(d.z) >= uint32_t(size_.z))
    return false;
  const size_t i = index(cell);
  return (bits_[i >> 6] >> (i & 63)) & 1;
}

const std::array<glm::ivec3, 4>& faceCornerOffsets(int dir) { return kCorners[dir]; }

PolyMesh shellMeshOf(const CubeGrid& grid) {
  Shell shell;
  shell.rebuild(grid);
  PolyMesh mesh;
  std::vector<Shell::FaceSource> sources;
  shell.buildMesh(grid, mesh, sources);
  return mesh;
}

void Shell::rebuild(const CubeGrid& grid) {
  beginRebuild(grid);
  continueRebuild(grid, std::numeric_limits<double>::infinity());
}

void Shell::beginRebuild(const CubeGrid& grid) {
  faces_.clear();
  freeFaces_.clear();
  faceSlotOf_.clear();
  verts_.clear();
  freeVerts_.clear();
  vertexSlotOf_.clear();
  vertexKeys_.clear();
  firstOut_.clear();
  nextOut_.clear();
  changed_.clear();
  entityUnitFaces_.clear();
  entityFaces_.clear();
  entityBoxes_.clear();
  entityGroupOf_.clear();
  rebuildOccupancy_ = std::make_unique<const Occupancy>(grid, true);
  // Room for the whole shell at once: a sponge has about three faces per cube, and growing the
  // maps step by step (rehashes of fresh memory) cost a sixth of opening a 100k-cube one in the
  // browser. Counting the unit faces is a bit test per side. A closed quad shell has about as
  // many vertices as faces, and four directed edges per face; entity rectangles are fewer than
  // the unit faces of their sides, so grid.size() bounds their share.
  size_t faces = 0;
  for (const Cube& c : grid.cubes())
    if (!c.entity)
      for (int d = 0; d < kDirCount; ++d) faces += !(*rebuildOccupancy_)(c.cell + dirNormal(d));
  if (grid.hasEntities()) faces += grid.size();
  // Every per-vertex array too: grown by doubling, they touched twice their memory, fresh each
  // time (12 MB more for a 100k-cube sponge, at a few milliseconds a megabyte in the browser).
  const size_t vertices = faces + faces / 8 + 64;
  faceSlotOf_.reserve(faces);
  vertexSlotOf_.reserve(vertices);
  verts_.reserve(vertices);
  vertexKeys_.reserve(vertices);
  firstOut_.reserve(vertices);
  nextOut_.reserve(4 * faces);
  faces_.reserve(faces);
  rebuildNext_ = 0;
  rebuildCount_ = grid.size();
  rebuildEntities_ = grid.entityIds();
  rebuildEntityNext_ = 0;
}

bool Shell::continueRebuild(const CubeGrid& grid, double budgetMs) {
  if (!rebuildOccupancy_) return true;
  const Occupancy& occupied = *rebuildOccupancy_;
  const std::vector<Cube>& cubes = grid.cubes();
  const Stopwatch clock;
  constexpr size_t kCubesPerCheck = 4096;  // the clock is read between runs of cubes
  while (rebuildNext_ < cubes.size()) {
    const size_t end = std::min(cubes.size(), rebuildNext_ + kCubesPerCheck);
    for (; rebuildNext_ < end; ++rebuildNext_) {
      const Cube& c = cubes[rebuildNext_];
      if (c.entity) continue;  // entity cubes below, a rectangle per block of a side
      int open = 0;
      for (int d = 0; d < kDirCount; ++d) open |= int(!occupied(c.cell + dirNormal(d))) << d;
      if (!open) continue;
      const CornerMasks masks = cubeCornerMasks(occupied, c.cell);
      for (int d = 0; d < kDirCount; ++d)
        if ((open >> d) & 1) addFace(occupied, c.cell, d, 0, glm::ivec3(1), &masks);
    }
    if (rebuildNext_ < cubes.size() && clock.elapsedMs() >= budgetMs) return false;
  }
  // Then the entity cubes, a group of touching ones at a time between looks at the clock.
  while (rebuildEntityNext_ < rebuildEntities_.size()) {
    const uint32_t id = rebuildEntities_[rebuildEntityNext_++];
    if (entityGroupOf_.count(id)) continue;  // done with an earlier one of its group
    const std::vector<uint32_t> group = entityGroup(grid, id);
    for (auto& [member, rects] : groupRects(grid, occupied, group)) {
      addEntityFaces(occupied, member, rects);
      entityBoxes_[member] = *grid.entityBox(member);
      entityGroupOf_[member] = group;
    }
    if (rebuildEntityNext_ < rebuildEntities_.size() && clock.elapsedMs() >= budgetMs) return false;
  }
  rebuildEntities_.clear();
  rebuildOccupancy_.reset();
  changed_.reserve(faces_.size());
  for (uint32_t s = 0; s < faces_.size(); ++s)
    if (faces_[s].dir >= 0) changed_.push_back(s);
  return true;
}

double Shell::rebuildProgress() const {
  return rebuildOccupancy_ && rebuildCount_ > 0 ? double(rebuildNext_) / double(rebuildCount_) : 1.0;
}

void Shell::update(const CubeGrid& grid, const std::vector<glm::ivec3>& changedCells) {
  continueRebuild(grid, std::numeric_limits<double>::infinity());  // a rebuild under way ends first
  // A changed cell changes the masks of its 8 corners; the fans of those points, and (through
  // the split/join choice of diagonal edges) of the points next to them, may change. Every face
  // with a corner there is looked at again: the faces of the 5x5x5 cells around each change.
  // A face that still exists with the same corners keeps its slot, so that what is built on
  // the shell (the live subdivision, the GPU buffers) redoes only what really changed.
  std::unordered_set<CellKey> cells, edited;
  glm::ivec3 changedLo(INT32_MAX), changedHi(INT32_MIN);
  for (const glm::ivec3& c : changedCells) {
    edited.insert(CubeGrid::key(c));
    changedLo = glm::min(changedLo, c);
    changedHi = glm::max(changedHi, c);
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          glm::ivec3 n = c + glm::ivec3(dx, dy, dz);
          if (CubeGrid::inBounds(n)) cells.insert(CubeGrid::key(n));
        }
  }
  changed_.clear();
  const Occupancy occupied(grid, false);
  // Entity cubes whose box (as it was, or as it is now) lies within two cells of a change: their
  // cuts or their corners' fans may have changed, so their rectangles are worked out again.
  std::set<uint32_t> entities;
  auto near = [&](uint32_t id, const CubeGrid::EntityBox& b) {
    const glm::ivec3 lo = b.lo - glm::ivec3(2), hi = b.hi + glm::ivec3(2);
    if (glm::any(glm::lessThan(changedHi, lo)) || glm::any(glm::greaterThan(changedLo, hi))) return;
    for (const glm::ivec3& c : changedCells)
      if (glm::all(glm::greaterThanEqual(c, lo)) && glm::all(glm::lessThanEqual(c, hi))) {
        entities.insert(id);
        return;
      }
  };
  if (!changedCells.empty()) {
    for (const auto& [id, box] : entityBoxes_) near(id, box);
    for (uint32_t id : grid.entityIds()) near(id, *grid.entityBox(id));
  }
  // Touching entities share their cuts (groupRects): an entity redone redoes its group, as it
  // was and as it is now, and so on through the groups of those.
  std::vector<uint32_t> queue(entities.begin(), entities.end());
  std::map<uint32_t, std::vector<uint32_t>> groupNow;
  while (!queue.empty()) {
    const uint32_t id = queue.back();
    queue.pop_back();
    std::vector<uint32_t> linked;
    if (auto was = entityGroupOf_.find(id); was != entityGroupOf_.end()) linked = was->second;
    if (grid.entityBox(id) && !groupNow.count(id)) {
      const std::vector<uint32_t> group = entityGroup(grid, id);
      for (uint32_t member : group) groupNow[member] = group;
      linked.insert(linked.end(), group.begin(), group.end());
    }
    for (uint32_t other : linked)
      if (entities.insert(other).second) queue.push_back(other);
  }
  std::map<uint32_t, std::vector<Rect>> entityRedo;
  for (const auto& [id, group] : groupNow)
    if (id == group.front())
      for (auto& [member, rects] : groupRects(grid, occupied, group)) entityRedo[member] = std::move(rects);
  for (uint32_t id : entities) {
    std::vector<Rect>& rects = entityRedo[id];  // none for an entity that is gone
    // A new box moves the centre every face of the entity is pulled toward: all of them change.
    const CubeGrid::EntityBox* now = grid.entityBox(id);
    const auto was = entityBoxes_.find(id);
    const bool boxMoved = !now || was == entityBoxes_.end() || was->second.lo != now->lo || was->second.hi != now->hi;
    dropStaleEntityFaces(occupied, id, rects, boxMoved ? nullptr : &edited);
  }
  struct Redo {
    glm::ivec3 cell;
    int dir;
  };
  std::vector<Redo> toAdd;
  for (CellKey k : cells) {
    const glm::ivec3 cell = CubeGrid::cellOf(k);
    const Cube* cube = grid.find(cell);
    for (int d = 0; d < kDirCount; ++d) {
      const uint32_t slot = faceSlotOf_.find(faceKey(cell, d));
      const bool exists = slot != kNone;
      if (exists && faces_[slot].entity) continue;  // an entity's rectangle, redone above if need be
      const bool wanted = cube && !cube->entity && !occupied(cell + dirNormal(d));
      if (!wanted && !exists) continue;
      if (wanted && exists) {
        const std::array<uint64_t, 4> keys = cornerKeys(occupied, cell, d);
        const FaceSlot& f = faces_[slot];
        bool same = true;
        for (int i = 0; i < 4; ++i) same &= vertexKeys_[f.verts[i]] == keys[i];
        if (same) {
          if (edited.count(k)) changed_.push_back(slot);  // same corners, new attributes
          continue;
        }
      }
      if (exists) {
        changed_.push_back(slot);
        removeFace(faceKey(cell, d));
      }
      if (wanted) toAdd.push_back({cell, d});
    }
  }
  for (const Redo& r : toAdd) changed_.push_back(addFace(occupied, r.cell, r.dir));
  for (auto& [id, rects] : entityRedo) {
    addEntityFaces(occupied, id, rects);
    if (const CubeGrid::EntityBox* b = grid.entityBox(id)) {
      entityBoxes_[id] = *b;
      entityGroupOf_[id] = groupNow[id];
    } else {
      entityBoxes_.erase(id);
      entityGroupOf_.erase(id);
    }
  }
  std::sort(changed_.begin(), changed_.end());
  changed_.erase(std::unique(changed_.begin(), changed_.end()), changed_.end());
}

// What cuts entity `id`: the coordinates (per axis, not yet clipped to its box) of the bounds of
// every cell that touches its box (a face, an edge or a corner contact) or lies inside it without
// belonging to it (a hole, another cube); in a mostly empty box, of those next to one of its
// cells (the work is the smaller of the box's volume and 26 lookups per cell). Cells of the
// entities in `group` outside the box do not cut: the group's cuts are shared (groupRects).
// `touching` gets the other entities among the cells that touch it.
void Shell::entityCuts(const CubeGrid& grid, uint32_t id, const std::vector<uint32_t>& group,
                       std::vector<int> (&cuts)[3], std::set<uint32_t>& touching) const {
  const CubeGrid::EntityBox* box = grid.entityBox(id);
  if (!box) return;
  const glm::ivec3 lo = box->lo, end = box->hi + glm::ivec3(1);
  for (int a = 0; a < 3; ++a) cuts[a].insert(cuts[a].end(), {lo[a], end[a]});
  auto inBox = [&](const glm::ivec3& c) { return glm::all(glm::greaterThanEqual(c, lo)) && glm::all(glm::lessThan(c, end)); };
  auto own = [&](const glm::ivec3& cell) {
    const Cube* c = grid.find(cell);
    return c && c->entity == id;
  };
  // Whether a cell lies next to one of the entity's cells (a face, edge or corner apart): then
  // their entities touch. Both see it so, so the groups come out the same from every member.
  auto nextToOwn = [&](const glm::ivec3& cell) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy || dz) && own(cell + glm::ivec3(dx, dy, dz))) return true;
    return false;
  };
  bool aroundCells = false;  // the cells considered are all next to one of the entity's
  auto consider = [&](const glm::ivec3& cell) {
    const Cube* c = grid.find(cell);
    if (c && c->entity == id) return;
    const bool inside = inBox(cell);
    if (!inside && !c) return;  // empty space around the box
    if (c && c->entity && (aroundCells || nextToOwn(cell))) {
      touching.insert(c->entity);
      if (!inside && std::binary_search(group.begin(), group.end(), c->entity)) return;
    }
    for (int a = 0; a < 3; ++a) cuts[a].insert(cuts[a].end(), {cell[a], cell[a] + 1});
  };
  const std::vector<glm::ivec3>& cells = grid.entityCells(id);
  if (box->volume() <= 26.0 * double(cells.size())) {
    for (int z = lo.z - 1; z <= end.z; ++z)
      for (int y = lo.y - 1; y <= end.y; ++y)
        for (int x = lo.x - 1; x <= end.x; ++x) consider({x, y, z});
  } else {
    aroundCells = true;
    // A hollow or sparse box (most of it deleted): a block holding one of its cells then still
    // holds no foreign one (between the two would lie a foreign cell next to one of its cells,
    // which cuts), so the blocks stay pure.
    for (const glm::ivec3& c : cells)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (dx || dy || dz) consider(c + glm::ivec3(dx, dy, dz));
  }
}

std::vector<uint32_t> Shell::entityGroup(const CubeGrid& grid, uint32_t id) const {
  std::set<uint32_t> group{id};
  std::vector<uint32_t> queue{id};
  const std::vector<uint32_t> none;
  while (!queue.empty()) {
    const uint32_t e = queue.back();
    queue.pop_back();
    std::vector<int> ignored[3];
    std::set<uint32_t> touching;
    entityCuts(grid, e, none, ignored, touching);
    for (uint32_t t : touching)
      if (group.insert(t).second) queue.push_back(t);
  }
  return {group.begin(), group.end()};
}

// The rectangles of each entity of a group of touching entities. Every entity of the group is
// cut along all the group's cuts that cross its box: the cells of one entity touching another
// then need not cut it at every unit, since the other's own cuts (its box, its holes, what
// touches it) are the group's too. Each block of an entity's box is then all its own or a single
// foreign cell, and each side of one of its blocks whose neighbour is empty is one rectangle.
// Every lattice point that another face of the shell uses on an entity's surface is a corner of
// a touching cell or of a rectangle of the group, so it lies on the cuts: rectangles and their
// neighbours conform. Because the cuts are per axis, the sides agree along the boxes' edges too.
std::map<uint32_t, std::vector<Shell::Rect>> Shell::groupRects(const CubeGrid& grid, const Occupancy& occupied,
                                                               const std::vector<uint32_t>& group) const {
  std::vector<int> all[3];
  std::set<uint32_t> touching;
  for (uint32_t id : group) entityCuts(grid, id, group, all, touching);
  for (auto& c : all) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  std::map<uint32_t, std::vector<Rect>> out;
  for (uint32_t id : group) {
    std::vector<Rect>& rects = out[id];
    const CubeGrid::EntityBox* box = grid.entityBox(id);
    if (!box) continue;
    const glm::ivec3 lo = box->lo, end = box->hi + glm::ivec3(1);
    std::vector<int> cuts[3];
    for (int a = 0; a < 3; ++a)
      for (auto v = std::lower_bound(all[a].begin(), all[a].end(), lo[a]); v != all[a].end() && *v <= end[a]; ++v) cuts[a].push_back(*v);
    auto own = [&](const glm::ivec3& cell) {
      const Cube* c = grid.find(cell);
      return c && c->entity == id;
    };
    for (size_t k = 0; k + 1 < cuts[2].size(); ++k)
      for (size_t j = 0; j + 1 < cuts[1].size(); ++j)
        for (size_t i = 0; i + 1 < cuts[0].size(); ++i) {
          const glm::ivec3 bLo(cuts[0][i], cuts[1][j], cuts[2][k]), bEnd(cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]);
          if (!own(bLo)) continue;  // a foreign cell (alone in its block) or a hole
          for (int d = 0; d < kDirCount; ++d) {
            const glm::ivec3& n = dirNormal(d);
            const int a = axisOfDir(d);
            glm::ivec3 anchor = bLo;
            if (n[a] > 0) anchor[a] = bEnd[a] - 1;
            if (occupied(anchor + n)) continue;
            glm::ivec3 span = bEnd - bLo;
            span[a] = 1;
            rects.push_back({anchor, d, span});
          }
        }
  }
  return out;
}

void Shell::dropStaleEntityFaces(const Occupancy& occupied, uint32_t id, std::vector<Rect>& wanted,
                                 const std::unordered_set<CellKey>* edited) {
  auto it = entityFaces_.find(id);
  if (it == entityFaces_.end()) return;
  std::unordered_map<uint64_t, size_t> wantedAt;
  for (size_t i = 0; i < wanted.size(); ++i) wantedAt[faceKey(wanted[i].anchor, wanted[i].dir)] = i;
  std::vector<uint8_t> kept(wanted.size(), 0);
  std::vector<uint32_t> stays;
  for (uint32_t slot : it->second) {
    const FaceSlot& f = faces_[slot];
    const auto w = wantedAt.find(faceKey(f.cell, f.dir));
    if (w != wantedAt.end() && wanted[w->second].span == f.span) {
      const std::array<uint64_t, 4> keys = cornerKeys(occupied, f.cell, f.dir, f.span);
      bool same = true;
      for (int i = 0; i < 4; ++i) same &= vertexKeys_[f.verts[i]] == keys[i];
      if (same) {
        // A side's attributes change in all its cells at once: the anchor tells (no `edited`:
        // every face changed).
        if (!edited || edited->count(CubeGrid::key(f.cell))) changed_.push_back(slot);
        kept[w->second] = 1;
        stays.push_back(slot);
        continue;
      }
    }
    changed_.push_back(slot);
    removeFace(faceKey(f.cell, f.dir));
  }
  std::vector<Rect> toAdd;
  for (size_t i = 0; i < wanted.size(); ++i)
    if (!kept[i]) toAdd.push_back(wanted[i]);
  wanted = std::move(toAdd);
  if (stays.empty())
    entityFaces_.erase(it);
  else
    it->second = std::move(stays);
}

void Shell::addEntityFaces(const Occupancy& occupied, uint32_t id, const std::vector<Rect>& rects) {
  if (rects.empty()) return;
  std::vector<uint32_t>& slots = entityFaces_[id];
  for (const Rect& r : rects) {
    const uint32_t slot = addFace(occupied, r.anchor, r.dir, id, r.span);
    slots.push_back(slot);
    changed_.push_back(slot);
  }
}

uint32_t Shell::faceSlot(const glm::ivec3& cell, int dir) const {
  const uint32_t slot = faceSlotOf_.find(faceKey(cell, dir));
  return slot != kNone || entityUnitFaces_.empty() ? slot : entityUnitFaces_.find(faceKey(cell, dir));
}

namespace {
// Calls fn(cell) for every unit cell of a face's rectangle.
template <class Fn>
void forEachSpanCell(const glm::ivec3& anchor, const glm::ivec3& span, Fn fn) {
  for (int z = 0; z < span.z; ++z)
    for (int y = 0; y < span.y; ++y)
      for (int x = 0; x < span.x; ++x) fn(anchor + glm::ivec3(x, y, z));
}
}  // namespace

const std::vector<uint32_t>& Shell::entityFaceSlots(uint32_t id) const {
  static const std::vector<uint32_t> none;
  auto it = entityFaces_.find(id);
  return it == entityFaces_.end() ? none : it->second;
}

uint32_t Shell::cornerFromTo(uint32_t a, uint32_t b) const {
  if (a >= firstOut_.size()) return kNone;
  // A fan has at most a dozen faces; a longer list would be a broken one: stop, never loop.
  uint32_t steps = 0;
  for (uint32_t c = firstOut_[a]; c != kNone && steps < 64; c = nextOut_[c], ++steps)
    if (faces_[c >> 2].verts[(c + 1) & 3] == b) return c;
  return kNone;
}

void Shell::linkCorners(uint32_t slot) {
  if (nextOut_.size() < 4 * faces_.size()) nextOut_.resize(4 * faces_.size(), kNone);
  for (uint32_t i = 0; i < 4; ++i) {
    const uint32_t c = 4 * slot + i, v = faces_[slot].verts[i];
    nextOut_[c] = firstOut_[v];
    firstOut_[v] = c;
  }
}

void Shell::unlinkCorners(uint32_t slot) {
  for (uint32_t i = 0; i < 4; ++i) {
    const uint32_t c = 4 * slot + i;
    uint32_t* link = &firstOut_[faces_[slot].verts[i]];
    for (uint32_t steps = 0; *link != c && *link != kNone && steps < 64; ++steps) link = &nextOut_[*link];
    if (*link == c) *link = nextOut_[c];
    nextOut_[c] = kNone;
  }
}

void Shell::removeFace(uint64_t key) {
  const uint32_t slot = faceSlotOf_.find(key);
  if (slot == kNone) return;
  FaceSlot& f = faces_[slot];
  if (f.entity)
    forEachSpanCell(f.cell, f.span, [&](const glm::ivec3& c) {
      if (c != f.cell) entityUnitFaces_.erase(faceKey(c, f.dir));
    });
  unlinkCorners(slot);  // while its vertices are still its own
  for (uint32_t v : f.verts) releaseVertex(v);
  f.dir = -1;
  freeFaces_.push_back(slot);
  faceSlotOf_.erase(key);
}

std::array<uint64_t, 4> Shell::cornerKeys(const Occupancy& occupied, const glm::ivec3& cell, int dir,
                                          const glm::ivec3& span, const CornerMasks* masks) const {
  std::array<uint64_t, 4> keys;
  const int axis = axisOfDir(dir);
  for (int i = 0; i < 4; ++i) {
    // A rectangle's corner is the same corner of the unit face in that corner of it.
    const glm::ivec3 off = kCorners[dir][i];
    const glm::ivec3 p = cell + off * (span - glm::ivec3(1)) + off;
    const int octant = (1 - off.x) | ((1 - off.y) << 1) | ((1 - off.z) << 2);
    const int mask = masks ? (*masks)[off.x | (off.y << 1) | (off.z << 2)] : occupancyMask(occupied, p);
    keys[i] = vertexKey(p, fanAt(occupied, p, mask, octant, axis));
  }
  return keys;
}

uint32_t Shell::addFace(const Occupancy& occupied, const glm::ivec3& cell, int dir, uint32_t entity, const glm::ivec3& span,
                        const CornerMasks* cornerMasks) {
  FaceSlot slot;
  slot.cell = cell;
  slot.dir = int8_t(dir);
  slot.entity = entity;
  slot.span = span;
  const std::array<uint64_t, 4> keys = cornerKeys(occupied, cell, dir, span, cornerMasks);
  for (int i = 0; i < 4; ++i) slot.verts[i] = acquireVertex(keys[i], cell + kCorners[dir][i] * span);
  uint32_t index;
  if (!freeFaces_.empty()) {
    index = freeFaces_.back();
    freeFaces_.pop_back();
    faces_[index] = slot;
  } else {
    index = uint32_t(faces_.size());
    faces_.push_back(slot);
  }
  faceSlotOf_.set(faceKey(cell, dir), index);
  linkCorners(index);
  if (entity)
    forEachSpanCell(cell, span, [&](const glm::ivec3& c) {
      if (c != cell) entityUnitFaces_.set(faceKey(c, dir), index);
    });
  return index;
}

uint32_t Shell::acquireVertex(uint64_t key, const glm::ivec3& point) {
  auto [stored, inserted] = vertexSlotOf_.tryEmplace(key, 0u);
  if (!inserted) {
    ++verts_[stored].refs;
    return stored;
  }
  uint32_t index;
  if (!freeVerts_.empty()) {
    index = freeVerts_.back();
    freeVerts_.pop_back();
  } else {
    index = uint32_t(verts_.size());
    verts_.emplace_back();
    vertexKeys_.push_back(0);
    firstOut_.push_back(kNone);
  }
  verts_[index] = {point, 1};
  vertexKeys_[index] = key;
  stored = index;
  return index;
}

void Shell::releaseVertex(uint32_t slot) {
  if (--verts_[slot].refs == 0) {
    vertexSlotOf_.erase(vertexKeys_[slot]);
    freeVerts_.push_back(slot);
  }
}

FaceData Shell::faceData(const CubeGrid& grid, uint32_t slot) const {
  const FaceSlot& f = faces_[slot];
  FaceData data;
  if (const Cube* cube = grid.find(f.cell)) {
    const FaceAttr& a = cube->faces[f.dir];
    data.color = a.color;
    data.factors = a.factors;
    data.smooth = a.smooth;
    data.tile = a.tile;
    data.material = a.material;
  }
  data.hasCube = true;
  data.cubeCentre = glm::vec3(f.cell) + glm::vec3(0.5f);
  // An entity cube's faces pull toward the centre of its box, so that it rounds as one big cube.
  if (f.entity)
    if (const CubeGrid::EntityBox* b = grid.entityBox(f.entity))
      data.cubeCentre = glm::vec3((glm::dvec3(b->lo) + glm::dvec3(b->hi) + glm::dvec3(1.0)) * 0.5);
  return data;
}

TileFrame Shell::tileFrame(uint32_t slot) const {
  const FaceSlot& f = faces_[slot];
  float s[4], t[4];
  for (int i = 0; i < 4; ++i)  // corners relative to the anchor cell's lowest corner, in cells
    cubeFaceCoords(f.dir, glm::vec3(verts_[f.verts[i]].point - f.cell), s[i], t[i]);
  TileFrame frame;
  frame.s0 = int16_t(std::lround(s[0]));
  frame.t0 = int16_t(std::lround(t[0]));
  frame.s2 = int16_t(std::lround(s[2]));
  frame.t2 = int16_t(std::lround(t[2]));
  frame.sAlongFirstEdge = std::lround(s[1]) != std::lround(s[0]);
  return frame;
}

void Shell::buildMesh(const CubeGrid& grid, PolyMesh& out, std::vector<FaceSource>& sources) const {
  out.clear();
  sources.clear();
  out.reserve(vertexSlotOf_.size(), faceSlotOf_.size(), faceSlotOf_.size() * 4);
  sources.reserve(faceSlotOf_.size());
  std::vector<uint32_t> remap(verts_.size(), UINT32_MAX);
  for (uint32_t slot = 0; slot < faces_.size(); ++slot) {
    const FaceSlot& f = faces_[slot];
    if (f.dir < 0) continue;
    uint32_t v[4];
    for (int i = 0; i < 4; ++i) {
      uint32_t& r = remap[f.verts[i]];
      if (r == UINT32_MAX) r = out.addVertex(glm::dvec3(verts_[f.verts[i]].point));
      v[i] = r;
    }
    FaceData data = faceData(grid, slot);
    data.source = int32_t(sources.size());
    out.addFace(v, 4, data);
    sources.push_back({f.cell, f.dir});
  }
  // Tile coordinates per corner, when some face has a tile (PolyMesh::cornerTile).
  bool tiles = false;
  for (const FaceData& d : out.faces) tiles |= d.tile.has();
  if (!tiles) return;
  out.cornerTile.reserve(out.corners.size());
  static const glm::vec2 kCorner[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (uint32_t slot = 0; slot < faces_.size(); ++slot) {
    if (faces_[slot].dir < 0) continue;
    const TileFrame frame = tileFrame(slot);
    for (const glm::vec2& c : kCorner) out.cornerTile.push_back(frame.at(c));
  }
}

}  // namespace bl
