// Painting (after MagicaVoxel, Goxel and Blockbench): the faces a fill reaches and the colours a
// model uses, for the paint and fill commands and the palette.
#pragma once
#include <cstdint>
#include <vector>

#include "core/grid/cube_grid.h"
#include "core/shell/shell.h"

namespace bl {

// The shell face slots reached from `startSlot` across shell edges through faces of exactly the
// start face's colour, the start first. On the shell, not the grid: two cubes that touch only
// along an edge are apart there (each edge has exactly two faces), so a fill never leaks through
// such a contact, and it goes round convex and concave edges alike.
std::vector<uint32_t> sameColorRegion(const Shell& shell, const CubeGrid& grid, uint32_t startSlot);

// A colour rounded to 8 bits per channel (0xRRGGBBAA): colours that look the same share a key.
uint32_t colorKey(const Rgba& c);

// The colours the model's cube faces use (hidden faces too: they show when a neighbour goes),
// one per colorKey, at most `limit`, in an order that depends on the colours only (greys by
// lightness first, then by hue and lightness), so that painting never shuffles the palette.
std::vector<Rgba> colorsInUse(const CubeGrid& grid, size_t limit);

}  // namespace bl
