#include "core/edit/symmetry.h"

#include <unordered_map>

#include "core/look/atlas.h"

namespace bl {

glm::ivec3 mirrorCell(const glm::ivec3& cell, int axes, const Symmetry& symmetry) {
  glm::ivec3 m = cell;
  for (int axis = 0; axis < 3; ++axis)
    if (axes & (1 << axis)) m[axis] = *symmetry.twicePlane[axis] - 1 - cell[axis];  // centre c+0.5 -> 2P-(c+0.5)
  return m;
}

int mirrorDir(int dir, int axes) {
  glm::ivec3 n = dirNormal(dir);
  for (int axis = 0; axis < 3; ++axis)
    if (axes & (1 << axis)) n[axis] = -n[axis];
  for (int d = 0; d < kDirCount; ++d)
    if (dirNormal(d) == n) return d;
  return dir;  // unreachable: the six normals are closed under reflection
}

Cube mirrorCube(const Cube& cube, int axes, const Symmetry& symmetry) {
  Cube m;
  m.cell = mirrorCell(cube.cell, axes, symmetry);
  for (int d = 0; d < kDirCount; ++d) {
    FaceAttr f = cube.faces[d];
    int dir = d;
    for (int axis = 0; axis < 3; ++axis)  // the mirror image of its tile, one plane at a time
      if (axes & (1 << axis)) {
        f.tile = reflectedTile(f.tile, dir, axis);
        dir = mirrorDir(dir, 1 << axis);
      }
    m.faces[mirrorDir(d, axes)] = f;
  }
  return m;
}

namespace {

// One cell of the merged list, with what has been decided there already: the first decision
// wins (the originals are merged first).
struct MergedCell {
  CubeChange change;
  bool occupancyDecided = false;             // added or removed
  std::array<bool, kDirCount> faceDecided{};  // face attribute set
};

}  // namespace

Result<MirroredChanges> withMirroredChanges(const std::vector<CubeChange>& changes, const Symmetry& symmetry,
                                            const CubeGrid& grid) {
  MirroredChanges out;
  if (!symmetry.on() || changes.empty()) {
    out.changes = changes;
    return out;
  }
  std::vector<MergedCell> merged;
  std::unordered_map<CellKey, size_t> index;
  merged.reserve(changes.size() * 2);
  for (const CubeChange& c : changes) {
    MergedCell m;
    m.change = c;
    m.occupancyDecided = c.before.has_value() != c.after.has_value();
    for (int d = 0; d < kDirCount; ++d)
      m.faceDecided[d] = m.occupancyDecided || (c.before && c.after && c.before->faces[d] != c.after->faces[d]);
    index[CubeGrid::key(c.cell)] = merged.size();
    merged.push_back(std::move(m));
  }
  const size_t originals = merged.size();
  int enabled = 0;
  for (int axis = 0; axis < 3; ++axis)
    if (symmetry.twicePlane[axis]) enabled |= 1 << axis;
  // Every combination of the enabled reflections (x, z, then both).
  for (int axes = 1; axes < 8; ++axes) {
    if ((axes & enabled) != axes) continue;
    for (size_t i = 0; i < originals; ++i) {
      const CubeChange& o = merged[i].change;
      const glm::ivec3 cell = mirrorCell(o.cell, axes, symmetry);
      if (!CubeGrid::inBounds(cell))
        return Result<MirroredChanges>::fail("the mirror of cell " + cellText(o.cell) + " would be " + cellText(cell) +
                                             ", outside the grid: move the symmetry plane or turn symmetry off");
      auto [it, fresh] = index.try_emplace(CubeGrid::key(cell), merged.size());
      if (fresh) {
        MergedCell m;
        m.change.cell = cell;
        if (const Cube* cube = grid.find(cell)) m.change.before = m.change.after = *cube;
        merged.push_back(std::move(m));
      }
      // Not a reference kept across push_back: merged may have grown above.
      MergedCell& target = merged[it->second];
      std::optional<Cube>& state = target.change.after;
      const bool added = !o.before && o.after, removed = o.before && !o.after;
      if (added || removed) {
        // An occupied mirror cell keeps its cube (an add never overwrites); an empty one stays empty.
        if (target.occupancyDecided || (added && state) || (removed && !state)) continue;
        state = added ? std::optional<Cube>(mirrorCube(*o.after, axes, symmetry)) : std::nullopt;
        target.occupancyDecided = true;
        target.faceDecided.fill(true);
      } else if (o.before && o.after && state) {
        for (int d = 0; d < kDirCount; ++d) {
          if (o.before->faces[d] == o.after->faces[d]) continue;
          const int md = mirrorDir(d, axes);
          if (target.faceDecided[md]) continue;
          state->faces[md] = o.after->faces[d];
          target.faceDecided[md] = true;
        }
      }
    }
  }
  long long cubeDelta = 0;
  for (size_t i = 0; i < merged.size(); ++i) {
    const CubeChange& c = merged[i].change;
    if (i >= originals && c.before == c.after) continue;  // a mirror that found nothing to do
    cubeDelta += int(c.after.has_value()) - int(c.before.has_value());
    out.changes.push_back(c);
    if (i >= originals) ++out.mirrored;
  }
  if (cubeDelta > 0 && grid.size() + size_t(cubeDelta) > CubeGrid::kMaxCubes)
    return Result<MirroredChanges>::fail("with its mirror images the model would exceed " + std::to_string(CubeGrid::kMaxCubes) +
                                         " cubes");
  return out;
}

std::string symmetryText(const Symmetry& symmetry) {
  std::string text;
  for (int axis = 0; axis < 3; ++axis) {
    if (!symmetry.twicePlane[axis]) continue;
    const int twice = *symmetry.twicePlane[axis];
    // Halves written out exactly: 0.5, -1.5, never "0.500000".
    std::string value = std::to_string(twice / 2);
    if (twice % 2 != 0) value = (twice < 0 && twice / 2 == 0 ? "-0" : std::to_string(twice / 2)) + ".5";
    text += (text.empty() ? "" : ", ") + std::string(1, "xyz"[axis]) + " = " + value;
  }
  return text.empty() ? "off" : text;
}

nlohmann::json symmetryJson(const Symmetry& symmetry) {
  nlohmann::json state = nlohmann::json::object();
  for (int axis = 0; axis < 3; ++axis)
    if (symmetry.twicePlane[axis]) state[std::string(1, "xyz"[axis])] = symmetry.plane(axis);
  return state;
}

}  // namespace bl
