// Symmetry (mirror) mode of the modelling phase, as in MagicaVoxel and Goxel: while it is on,
// every cube edit of a mirrored command (see kMirroredCommands in commands.cpp) also happens
// reflected in the chosen planes, as one undo step with the original.
//
// A plane is x, y or z = P where P is a whole or a half number:
//  - whole (P = 0): a lattice plane between two layers of cells; cell i and cell 2P - 1 - i are
//    each other's mirror, so a cube and its mirror are always two cubes;
//  - half (P = 0.5): the plane through the centres of the layer of cells i = P - 0.5; those
//    cells are their own mirror, so a cube there stays one cube (its sides trade faces).
// With several axes on, an edit is repeated by every combination of their reflections (x and z:
// four copies, as MagicaVoxel's mirror in x and z).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "core/edit/history.h"
#include "core/grid/cube_grid.h"
#include "core/result.h"

namespace bl {

struct Symmetry {
  // Per axis, twice the plane's coordinate (whole numbers only: odd values are the half-integer
  // planes through cell centres); none where that axis is not mirrored.
  std::array<std::optional<int>, 3> twicePlane;
  bool on() const { return twicePlane[0] || twicePlane[1] || twicePlane[2]; }
  bool operator==(const Symmetry& o) const { return twicePlane == o.twicePlane; }
  bool operator!=(const Symmetry& o) const { return !(*this == o); }
  // The plane's coordinate on an axis that is on (0.5 for a twice-plane of 1).
  double plane(int axis) const { return *twicePlane[axis] * 0.5; }
};

// The reflection that mirrors every axis of `axes` (a bit mask: 1 x, 2 y, 4 z), each in its plane
// of `symmetry` (all those axes must be on).
glm::ivec3 mirrorCell(const glm::ivec3& cell, int axes, const Symmetry& symmetry);
int mirrorDir(int dir, int axes);
// The cube moved to its mirrored cell, each face attribute on the reflected side (a face facing
// +x becomes the face facing -x when mirroring in x).
Cube mirrorCube(const Cube& cube, int axes, const Symmetry& symmetry);

struct MirroredChanges {
  std::vector<CubeChange> changes;  // the originals first, then the mirrored changes
  size_t mirrored = 0;              // how many of them are mirrored ones
};

// A change list with its mirror images under `symmetry`, merged into one list of distinct cells.
// What a change does is mirrored, not the state it leaves: an added cube is added in its mirrored
// cell if that is empty, a removed cube removed there if one is, a face attribute set on the
// mirrored face of the cube there. Where the original and a mirror touch the same cell the
// original wins, face by face, so a change whose mirror is itself (a cube on a centre plane) is
// not doubled, and its unchanged mirrored side takes the change. Fails (a message) when a mirrored
// cell lies outside the grid or the model would get too many cubes.
Result<MirroredChanges> withMirroredChanges(const std::vector<CubeChange>& changes, const Symmetry& symmetry,
                                            const CubeGrid& grid);

// "x = 0, z = 0.5", or "off".
std::string symmetryText(const Symmetry& symmetry);
// {"x": 0, "z": 0.5} (the axes that are on), as setSymmetry takes it; {} when off.
nlohmann::json symmetryJson(const Symmetry& symmetry);

}  // namespace bl
