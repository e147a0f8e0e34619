#include "core/edit/entities.h"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

#include <glm/common.hpp>

namespace bl {

namespace {

std::string sizeText(const glm::ivec3& n) {
  return std::to_string(n.x) + " x " + std::to_string(n.y) + " x " + std::to_string(n.z);
}

}  // namespace

std::vector<uint32_t> entitiesOf(const CubeGrid& grid, const std::vector<glm::ivec3>& cells) {
  std::set<uint32_t> ids;
  for (const glm::ivec3& cell : cells)
    if (const Cube* c = grid.find(cell); c && c->entity) ids.insert(c->entity);
  return {ids.begin(), ids.end()};
}

Result<std::vector<CubeChange>> mergeChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& given) {
  std::set<CellKey> unique;
  std::vector<glm::ivec3> cells;
  for (const glm::ivec3& c : given)
    if (unique.insert(CubeGrid::key(c)).second) cells.push_back(c);
  if (cells.size() < 2) return Status::fail("Merge needs at least two cubes that fill a box (select them in Body mode)");
  glm::ivec3 lo = cells.front(), hi = lo;
  for (const glm::ivec3& c : cells) {
    const Cube* cube = grid.find(c);
    if (!cube) return Status::fail("no cube at " + cellText(c));
    if (cube->entity) return Status::fail("the cube at " + cellText(c) + " already belongs to an entity cube: split it first");
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }
  const glm::ivec3 n = hi - lo + glm::ivec3(1);
  const size_t volume = size_t(n.x) * size_t(n.y) * size_t(n.z);
  if (volume != cells.size())
    return Status::fail("the " + std::to_string(cells.size()) + " selected cubes do not fill a box: their bounding box " + sizeText(n) +
                        " holds " + std::to_string(volume) + " cells");
  const uint32_t id = grid.freeEntityId();
  if (!id) return Status::fail("every entity id is in use");
  const Cube& corner = *grid.find(lo);
  std::vector<CubeChange> changes;
  changes.reserve(cells.size());
  for (const glm::ivec3& c : cells) {
    const Cube& before = *grid.find(c);
    Cube after = before;
    after.entity = id;
    after.faces = corner.faces;
    changes.push_back({c, before, after});
  }
  return changes;
}

Result<std::vector<CubeChange>> splitChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& cells) {
  const std::vector<uint32_t> ids = entitiesOf(grid, cells);
  if (ids.empty()) return Status::fail("Split needs a selected entity cube (the selection holds unit cubes only)");
  std::vector<CubeChange> changes;
  for (uint32_t id : ids)
    for (const glm::ivec3& c : grid.entityCells(id)) {
      const Cube& before = *grid.find(c);
      Cube after = before;
      after.entity = 0;
      changes.push_back({c, before, after});
    }
  return changes;
}

Result<std::vector<CubeChange>> scaleChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& cells, int axis, int by,
                                             bool atMax) {
  const std::vector<uint32_t> ids = entitiesOf(grid, cells);
  if (ids.empty()) return Status::fail("Scale of Cube needs a selected entity cube (merge cubes into one first)");
  if (ids.size() > 1) return Status::fail("Scale of Cube works on one entity cube at a time; " + std::to_string(ids.size()) + " are selected");
  if (by == 0) return Status::fail("scale by a whole number of cubes other than 0");
  const uint32_t id = ids.front();
  if (!grid.entityIsSolid(id)) return Status::fail("Scale of Cube needs a whole entity cube; this one has cells deleted from it");
  const CubeGrid::EntityBox box = *grid.entityBox(id);
  const glm::ivec3 n = box.size();
  if (n[axis] + by < 1)
    return Status::fail("the entity cube is " + std::to_string(n[axis]) + " long on that axis: it can shrink by " + std::to_string(n[axis] - 1) +
                        " at most");
  // The slab that is added or removed, as cells lo..hi.
  glm::ivec3 lo = box.lo, hi = box.hi;
  if (by > 0) {
    if (atMax) lo[axis] = box.hi[axis] + 1, hi[axis] = box.hi[axis] + by;
    else hi[axis] = box.lo[axis] - 1, lo[axis] = box.lo[axis] - by;
  } else {
    if (atMax) lo[axis] = box.hi[axis] + by + 1;
    else hi[axis] = box.lo[axis] - by - 1;
  }
  const glm::ivec3 m = hi - lo + glm::ivec3(1);
  const size_t slab = size_t(m.x) * size_t(m.y) * size_t(m.z);
  if (by > 0 && grid.size() + slab > CubeGrid::kMaxCubes) return Status::fail("the model would exceed the maximum number of cubes");
  const Cube& model = *grid.find(box.lo);  // an entity's sides are the same in all its cells
  std::vector<CubeChange> changes;
  changes.reserve(slab);
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const glm::ivec3 c(x, y, z);
        if (by > 0) {
          if (!CubeGrid::inBounds(c)) return Status::fail("the entity cube would reach outside the grid at " + cellText(c));
          if (grid.occupied(c)) return Status::fail("cell " + cellText(c) + " is occupied: the entity cube cannot grow into it");
          Cube after = model;
          after.cell = c;
          changes.push_back({c, std::nullopt, after});
        } else {
          changes.push_back({c, *grid.find(c), std::nullopt});
        }
      }
  return changes;
}

void spreadEntitySides(std::vector<CubeChange>& changes, const CubeGrid& grid) {
  if (!grid.hasEntities() && std::none_of(changes.begin(), changes.end(), [](const CubeChange& c) { return c.after && c.after->entity; }))
    return;
  // (entity, side) -> the attributes a change gives it. Cells joining an entity (merge, scale)
  // bring the entity's own, so only a change within the same entity counts.
  std::map<std::pair<uint32_t, int>, FaceAttr> sides;
  for (const CubeChange& ch : changes) {
    if (!ch.before || !ch.after || !ch.after->entity || ch.before->entity != ch.after->entity) continue;
    for (int d = 0; d < kDirCount; ++d)
      if (ch.before->faces[d] != ch.after->faces[d]) sides.try_emplace({ch.after->entity, d}, ch.after->faces[d]);
  }
  if (sides.empty()) return;
  std::unordered_map<CellKey, size_t> changeOf;
  for (size_t i = 0; i < changes.size(); ++i) changeOf[CubeGrid::key(changes[i].cell)] = i;
  std::set<uint32_t> ids;
  for (const auto& [key, attr] : sides) ids.insert(key.first);
  for (uint32_t id : ids)
    for (const glm::ivec3& cell : grid.entityCells(id)) {
      auto it = changeOf.find(CubeGrid::key(cell));
      CubeChange* ch = nullptr;
      if (it != changeOf.end()) {
        ch = &changes[it->second];
        if (!ch->after || ch->after->entity != id) continue;  // the change takes it elsewhere
      }
      Cube updated = ch ? *ch->after : *grid.find(cell);
      for (int d = 0; d < kDirCount; ++d)
        if (auto s = sides.find({id, d}); s != sides.end()) updated.faces[d] = s->second;
      if (ch) {
        ch->after = updated;
      } else if (updated != *grid.find(cell)) {
        changeOf[CubeGrid::key(cell)] = changes.size();
        changes.push_back({cell, *grid.find(cell), updated});
      }
    }
}

}  // namespace bl
