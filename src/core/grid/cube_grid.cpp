#include "core/grid/cube_grid.h"

#include <glm/common.hpp>

namespace bl {

namespace {
constexpr int kBits = 20;
constexpr uint64_t kMask = (uint64_t(1) << kBits) - 1;
constexpr int kOffset = 1 << 19;
}  // namespace

bool CubeGrid::inBounds(const glm::ivec3& c) {
  return c.x >= -kCoordLimit && c.x < kCoordLimit && c.y >= -kCoordLimit && c.y < kCoordLimit &&
         c.z >= -kCoordLimit && c.z < kCoordLimit;
}

CellKey CubeGrid::key(const glm::ivec3& c) {
  return (uint64_t(uint32_t(c.x + kOffset)) & kMask) | ((uint64_t(uint32_t(c.y + kOffset)) & kMask) << kBits) |
         ((uint64_t(uint32_t(c.z + kOffset)) & kMask) << (2 * kBits));
}

glm::ivec3 CubeGrid::cellOf(CellKey k) {
  return {int(k & kMask) - kOffset, int((k >> kBits) & kMask) - kOffset, int((k >> (2 * kBits)) & kMask) - kOffset};
}

const Cube* CubeGrid::find(const glm::ivec3& cell) const {
  const uint32_t i = index_.find(key(cell));
  return i == FlatMap64::kNone ? nullptr : &cubes_[i];
}

void CubeGrid::put(const Cube& cube) {
  auto [index, inserted] = index_.tryEmplace(key(cube.cell), uint32_t(cubes_.size()));
  if (inserted) {
    cubes_.push_back(cube);
  } else {
    if (cubes_[index].entity == cube.entity) {
      cubes_[index] = cube;
      return;
    }
    if (cubes_[index].entity) entityCellRemoved(cubes_[index].entity, cube.cell);
    cubes_[index] = cube;
  }
  if (cube.entity) entityCellAdded(cube.entity, cube.cell);
}

void CubeGrid::remove(const glm::ivec3& cell) {
  const uint32_t slot = index_.find(key(cell));
  if (slot == FlatMap64::kNone) return;
  index_.erase(key(cell));
  if (cubes_[slot].entity) entityCellRemoved(cubes_[slot].entity, cell);
  if (slot + 1 != cubes_.size()) {
    cubes_[slot] = cubes_.back();
    index_.set(key(cubes_[slot].cell), slot);
  }
  cubes_.pop_back();
}

void CubeGrid::clear() {
  cubes_.clear();
  index_.clear();
  entities_.clear();
}

void CubeGrid::entityCellAdded(uint32_t id, const glm::ivec3& cell) {
  auto [it, fresh] = entities_.try_emplace(id);
  EntityBox& b = it->second.box;
  if (fresh) {
    b.lo = b.hi = cell;
  } else {
    b.lo = glm::min(b.lo, cell);
    b.hi = glm::max(b.hi, cell);
  }
  ++b.cells;
}

void CubeGrid::entityCellRemoved(uint32_t id, const glm::ivec3& cell) {
  auto it = entities_.find(id);
  if (it == entities_.end()) return;
  EntityEntry& e = it->second;
  if (--e.box.cells == 0) {
    entities_.erase(it);
    return;
  }
  for (int a = 0; a < 3; ++a)
    if (cell[a] == e.box.lo[a] || cell[a] == e.box.hi[a]) e.stale = true;
}

std::vector<uint32_t> CubeGrid::entityIds() const {
  std::vector<uint32_t> ids;
  ids.reserve(entities_.size());
  for (const auto& [id, e] : entities_) ids.push_back(id);
  return ids;
}

const CubeGrid::EntityBox* CubeGrid::entityBox(uint32_t id) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) return nullptr;
  EntityEntry& e = it->second;
  if (e.stale) {
    // A border cell went: the box is found again from the cells (rare: deletes on an entity's border).
    bool first = true;
    for (const Cube& c : cubes_) {
      if (c.entity != id) continue;
      e.box.lo = first ? c.cell : glm::min(e.box.lo, c.cell);
      e.box.hi = first ? c.cell : glm::max(e.box.hi, c.cell);
      first = false;
    }
    e.stale = false;
  }
  return &e.box;
}

uint32_t CubeGrid::freeEntityId() const { return entities_.empty() ? 1 : entities_.rbegin()->first + 1; }

bool CubeGrid::entityIsSolid(uint32_t id) const {
  const EntityBox* b = entityBox(id);
  if (!b) return false;
  const glm::ivec3 n = b->size();
  return size_t(n.x) * size_t(n.y) * size_t(n.z) == b->cells;
}

bool CubeGrid::sameModel(const CubeGrid& other) const {
  if (size() != other.size()) return false;
  for (const Cube& c : cubes_) {
    const Cube* o = other.find(c.cell);
    if (!o || *o != c) return false;
  }
  return true;
}

}  // namespace bl
