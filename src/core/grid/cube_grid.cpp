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
  entityCellIndex_.clear();
}

void CubeGrid::entityCellAdded(uint32_t id, const glm::ivec3& cell) {
  auto [it, fresh] = entities_.try_emplace(id);
  EntityEntry& e = it->second;
  if (fresh) {
    e.box.lo = e.box.hi = cell;
  } else {
    e.box.lo = glm::min(e.box.lo, cell);
    e.box.hi = glm::max(e.box.hi, cell);
  }
  entityCellIndex_.set(key(cell), uint32_t(e.cells.size()));
  e.cells.push_back(cell);
  e.box.cells = e.cells.size();
}

void CubeGrid::entityCellRemoved(uint32_t id, const glm::ivec3& cell) {
  auto it = entities_.find(id);
  if (it == entities_.end()) return;
  EntityEntry& e = it->second;
  const uint32_t at = entityCellIndex_.find(key(cell));
  if (at == FlatMap64::kNone) return;
  entityCellIndex_.erase(key(cell));
  if (at + 1 != e.cells.size()) {
    e.cells[at] = e.cells.back();
    entityCellIndex_.set(key(e.cells[at]), at);
  }
  e.cells.pop_back();
  e.box.cells = e.cells.size();
  if (e.cells.empty()) {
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
    // A border cell went: the box is found again from the entity's own cells.
    e.box.lo = e.box.hi = e.cells.front();
    for (const glm::ivec3& c : e.cells) {
      e.box.lo = glm::min(e.box.lo, c);
      e.box.hi = glm::max(e.box.hi, c);
    }
    e.stale = false;
  }
  return &e.box;
}

const std::vector<glm::ivec3>& CubeGrid::entityCells(uint32_t id) const {
  static const std::vector<glm::ivec3> none;
  auto it = entities_.find(id);
  return it == entities_.end() ? none : it->second.cells;
}

uint32_t CubeGrid::freeEntityId() const {
  if (entities_.empty()) return 1;
  if (entities_.rbegin()->first < kMaxEntityId) return entities_.rbegin()->first + 1;
  uint32_t next = 1;  // the ids run up to the limit (a file's): the first gap
  for (const auto& [id, e] : entities_) {
    if (id != next) return next;
    ++next;
  }
  return 0;
}

bool CubeGrid::entityIsSolid(uint32_t id) const {
  const EntityBox* b = entityBox(id);
  return b && b->volume() == double(b->cells);
}

std::string CubeGrid::checkEntities() const {
  for (const auto& [id, e] : entities_) {
    if (id > kMaxEntityId) return "entity id " + std::to_string(id) + " is above " + std::to_string(kMaxEntityId);
    const EntityBox& b = *entityBox(id);
    if (b.volume() > double(kMaxCubes)) {
      const glm::ivec3 n = b.size();
      return "entity " + std::to_string(id) + " spans " + std::to_string(n.x) + " x " + std::to_string(n.y) + " x " + std::to_string(n.z) +
             " cells, more than " + std::to_string(kMaxCubes);
    }
  }
  return "";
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
