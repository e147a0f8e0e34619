// The cube model (thesis 4.2.1, 5.1): unit cubes on an integer grid, six faces each.
// A cube at cell (x, y, z) occupies [x, x+1] x [y, y+1] x [z, z+1].
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/flat_map.h"
#include "core/types.h"

namespace bl {

struct Cube {
  glm::ivec3 cell{0};
  std::array<FaceAttr, kDirCount> faces{};
  bool operator==(const Cube& o) const { return cell == o.cell && faces == o.faces; }
  bool operator!=(const Cube& o) const { return !(*this == o); }
};

// Cells (and lattice points) are packed into 60-bit keys, 20 bits per axis, so that a key
// shifted left by 3 (plus a face direction or fan number) still fits 64 bits.
using CellKey = uint64_t;

class CubeGrid {
 public:
  // Cells lie in [-kCoordLimit, kCoordLimit) on every axis; a model holds at most kMaxCubes.
  static constexpr int kCoordLimit = 1 << 18;
  static constexpr size_t kMaxCubes = 2'000'000;

  static bool inBounds(const glm::ivec3& cell);
  static CellKey key(const glm::ivec3& cell);
  static glm::ivec3 cellOf(CellKey key);

  size_t size() const { return cubes_.size(); }
  bool empty() const { return cubes_.empty(); }
  bool occupied(const glm::ivec3& cell) const { return index_.contains(key(cell)); }
  const Cube* find(const glm::ivec3& cell) const;
  // Cubes in storage order (not sorted; order depends on edit history).
  const std::vector<Cube>& cubes() const { return cubes_; }

  // Inserts or replaces the cube at cube.cell. The caller checks bounds and size.
  void put(const Cube& cube);
  // Removes the cube at cell if there is one.
  void remove(const glm::ivec3& cell);
  void clear();
  // Room for n cubes without growing (a reader that knows the count).
  void reserve(size_t n) {
    cubes_.reserve(n);
    index_.reserve(n);
  }

  // Same cubes with the same attributes, regardless of storage order.
  bool sameModel(const CubeGrid& other) const;

 private:
  std::vector<Cube> cubes_;
  FlatMap64 index_;  // cell key -> index in cubes_
};

}  // namespace bl
