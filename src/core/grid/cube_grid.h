// The cube model (thesis 4.2.1, 5.1): unit cubes on an integer grid, six faces each.
// A cube at cell (x, y, z) occupies [x, x+1] x [y, y+1] x [z, z+1].
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/flat_map.h"
#include "core/types.h"

namespace bl {

struct Cube {
  glm::ivec3 cell{0};
  std::array<FaceAttr, kDirCount> faces{};
  // 0: a unit cube. Otherwise the id of the entity cube this cell belongs to (thesis 6.2.3): the
  // cells with one id form one box that the shell draws and subdivides as one big cube, and
  // every cell of it keeps the box's side attributes in its faces (see Editor::commitCubeChanges).
  uint32_t entity = 0;
  bool operator==(const Cube& o) const { return cell == o.cell && faces == o.faces && entity == o.entity; }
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

  // ---- entity cubes ----
  // The box of an entity's cells: cells lo..hi inclusive (the bounding box of the cells that
  // carry its id; cells deleted inside it leave holes, see Shell).
  struct EntityBox {
    glm::ivec3 lo{0}, hi{0};
    size_t cells = 0;
    glm::ivec3 size() const { return hi - lo + glm::ivec3(1); }
    double volume() const { return double(size().x) * size().y * size().z; }
  };
  // Ids are 1..kMaxEntityId (BRL's limit); a box spans at most kMaxCubes cells (what a merge can
  // make: the editor never exceeds it, a file that does is refused).
  static constexpr uint32_t kMaxEntityId = 0x7fffffff;
  bool hasEntities() const { return !entities_.empty(); }
  // The ids in use, ascending.
  std::vector<uint32_t> entityIds() const;
  // The box of entity id, or nullptr if no cell carries it.
  const EntityBox* entityBox(uint32_t id) const;
  // The cells of entity id (in no particular order; empty if none carries it).
  const std::vector<glm::ivec3>& entityCells(uint32_t id) const;
  // An id no cell carries (the lowest above the ones in use, else the lowest free one), or 0 when
  // every id is taken.
  uint32_t freeEntityId() const;
  // Whether the entity's cells fill its box (no holes).
  bool entityIsSolid(uint32_t id) const;
  // "" when every entity's id and box are within the limits above, else why not (for readers of
  // files and jobs: a box of billions of cells would stall the shell).
  std::string checkEntities() const;

 private:
  void entityCellAdded(uint32_t id, const glm::ivec3& cell);
  void entityCellRemoved(uint32_t id, const glm::ivec3& cell);

  std::vector<Cube> cubes_;
  FlatMap64 index_;  // cell key -> index in cubes_
  // Entity id -> its box and cells. A removed cell on the box's border makes the box stale until
  // it is asked for again (found from its cells then).
  struct EntityEntry {
    EntityBox box;
    std::vector<glm::ivec3> cells;
    bool stale = false;
  };
  mutable std::map<uint32_t, EntityEntry> entities_;
  FlatMap64 entityCellIndex_;  // cell key of an entity's cell -> its index in that entity's cells
};

}  // namespace bl
