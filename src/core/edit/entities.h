// Entity cubes (thesis 6.2.3): boxes of whole units that the shell draws and subdivides as one
// big cube. An entity is a set of grid cells carrying one id (Cube::entity), so adding, deleting
// and picking keep working on unit cells; this file builds the change lists of Merge, Split and
// Scale of Cube, and keeps an entity's sides one set of attributes each.
#pragma once
#include <string>
#include <vector>

#include "core/edit/history.h"
#include "core/grid/cube_grid.h"
#include "core/result.h"

namespace bl {

// The entity ids among the cells (0, unit cubes, left out), ascending.
std::vector<uint32_t> entitiesOf(const CubeGrid& grid, const std::vector<glm::ivec3>& cells);

// Merge: the cells, unit cubes that fill their bounding box exactly (at least two), become one
// entity cube. Every side takes the attributes of that side of the box's minimum cell.
Result<std::vector<CubeChange>> mergeChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& cells);

// Split: every entity that one of the cells belongs to goes back to unit cubes (their faces keep
// the attributes they have).
Result<std::vector<CubeChange>> splitChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& cells);

// Scale of Cube: the one entity the cells belong to grows (by > 0) or shrinks (by < 0) by whole
// units along axis, at the side of its box's maximum (atMax) or minimum. Its box must be whole
// (no holes); cells it grows into must be empty; it keeps at least one unit along the axis.
Result<std::vector<CubeChange>> scaleChanges(const CubeGrid& grid, const std::vector<glm::ivec3>& cells, int axis, int by,
                                             bool atMax);

// An entity's sides carry one set of attributes each, kept in every cell of it. A change that
// gives a cell of an entity a new attribute on one side (a paint, setFaces, a fill) is extended to
// that side of all the entity's cells, so that what the rectangles show does not depend on where
// the cuts fall. Called on every committed change list.
void spreadEntitySides(std::vector<CubeChange>& changes, const CubeGrid& grid);

}  // namespace bl
