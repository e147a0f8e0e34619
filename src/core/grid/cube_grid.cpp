#include "core/grid/cube_grid.h"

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
  if (inserted)
    cubes_.push_back(cube);
  else
    cubes_[index] = cube;
}

void CubeGrid::remove(const glm::ivec3& cell) {
  const uint32_t slot = index_.find(key(cell));
  if (slot == FlatMap64::kNone) return;
  index_.erase(key(cell));
  if (slot + 1 != cubes_.size()) {
    cubes_[slot] = cubes_.back();
    index_.set(key(cubes_[slot].cell), slot);
  }
  cubes_.pop_back();
}

void CubeGrid::clear() {
  cubes_.clear();
  index_.clear();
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
