// The model's texture atlas: one RGBA image cut into square tiles, which faces show (FaceTile).
// The thesis's "Color and Texture" tab left texture unfinished (4.4, 6.3); Minecraft's blocks
// are the model: a tile of 4 to 64 pixels, repeated once per unit cell, pixels sharp.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/types.h"

namespace bl {

constexpr int kMinTileSize = 4, kMaxTileSize = 64, kDefaultTileSize = 16;
constexpr int kMaxAtlasPixels = 4096;  // per side

struct TextureAtlas {
  int tileSize = kDefaultTileSize;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, rows from the top, not premultiplied
  // The PNG it was read from, while no pixel has changed since: written as it came (a file's
  // atlas round-trips byte for byte, and exports carry the user's own image). Empty after an edit.
  std::vector<uint8_t> png;

  int columns() const { return tileSize > 0 ? width / tileSize : 0; }
  int rows() const { return tileSize > 0 ? height / tileSize : 0; }
  bool empty() const { return width == 0; }
  bool holds(const FaceTile& t) const { return t.has() && t.column < columns() && t.row < rows(); }
  // Pixel (x, y) from the top left, 4 bytes.
  uint8_t* pixel(int x, int y) { return rgba.data() + (size_t(y) * size_t(width) + size_t(x)) * 4; }
  const uint8_t* pixel(int x, int y) const { return rgba.data() + (size_t(y) * size_t(width) + size_t(x)) * 4; }
  // The image as PNG bytes: the original ones while unchanged, else newly encoded.
  std::vector<uint8_t> pngBytes() const;
  size_t memoryBytes() const { return rgba.size() + png.size() + sizeof(TextureAtlas); }
  bool samePixels(const TextureAtlas& o) const { return tileSize == o.tileSize && width == o.width && height == o.height && rgba == o.rgba; }
};

// A PNG's bytes as an atlas of `tileSize` tiles; refused with a message when it is not a PNG,
// is truncated or broken, is larger than 4096 x 4096, or the tile size does not divide it.
Result<TextureAtlas> atlasFromPng(const uint8_t* data, size_t size, int tileSize);
// A blank atlas (every pixel opaque white, so that tiles show their faces' colours until drawn).
Result<TextureAtlas> blankAtlas(int columns, int rows, int tileSize);
// Why `tileSize` is no tile size, or empty.
std::string tileSizeProblem(int tileSize);

// Where a tile is ("[2, 0]"), and why it is not in the atlas (empty when it is).
std::string tileText(const FaceTile& t);
std::string tileProblem(const TextureAtlas& atlas, const FaceTile& t);

// A cube face's own coordinates (s, t), each 0..1 over one unit cell, seen from outside: s to the
// right and t up; the four sides upright (t along +y), the top with t towards -z (away from the
// front), the bottom with t towards +z. `u` and `v` are the axes s and t run along.
void cubeFaceAxes(int dir, glm::ivec3& u, glm::ivec3& v);
// (s, t) of point p on face `dir` of a unit cell, p relative to the cell's lowest corner.
void cubeFaceCoords(int dir, const glm::vec3& p, float& s, float& t);

// A shell face's corners in its own (s, t), in cells: corner 0 and the opposite corner 2, and
// whether s runs along the edge from corner 0 to corner 1 (else along corner 0 to corner 3). A
// unit face spans one cell; an entity cube's side spans several, and shows a tile per cell (the
// fractions of s and t). Views and exports place every point of the face's subdivisions by it.
struct TileFrame {
  int16_t s0 = 0, t0 = 0, s2 = 1, t2 = 1;
  bool sAlongFirstEdge = true;
  // The tile coordinates of the face's point at `place` ((a, b) in [0, 1]^2: a along the edge from
  // corner 0 to corner 1, b from corner 0 to corner 3).
  glm::vec2 at(const glm::vec2& place) const {
    const glm::vec2 p = sAlongFirstEdge ? place : glm::vec2(place.y, place.x);
    return {float(s0) + p.x * float(s2 - s0), float(t0) + p.y * float(t2 - t0)};
  }
};

// Where the point (s, t) of a face finds its texel in the tile (0..1 each, v from the tile's
// top): the tile turned by its quarter turns counter-clockwise, mirrored left to right first.
void tileCoords(const FaceTile& t, float s, float tt, float& u, float& v);
// The same in the atlas (0..1 over the whole image, v from the top): what exports write per
// corner and the view samples.
void tileUv(const TextureAtlas& atlas, const FaceTile& t, float s, float tt, float& atlasU, float& atlasV);
// The tile a face shows after the cube is reflected across `axis` (mirror, symmetry mode): the
// reflected face (now of direction mirrorDir) shows the mirror image of what it showed.
FaceTile reflectedTile(const FaceTile& t, int dir, int axis);

}  // namespace bl
