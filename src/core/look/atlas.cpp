#include "core/look/atlas.h"

#include <algorithm>
#include <cmath>
#include <cstring>

// PNG decoding and encoding through stb (Debian's libstb-dev, header-only: the same code in the
// native and the wasm build). Only PNG is compiled in; stb answers a broken file with a message.
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_MAX_DIMENSIONS 16384
#include <stb/stb_image.h>
#define STBIW_NO_STDIO  // (not honoured by every version: the file functions stay unused)
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace bl {

namespace {
constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* p = static_cast<const uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}
}  // namespace

std::string tileSizeProblem(int tileSize) {
  if (tileSize < kMinTileSize || tileSize > kMaxTileSize)
    return "the tile size must be " + std::to_string(kMinTileSize) + " to " + std::to_string(kMaxTileSize) + " pixels, got " +
           std::to_string(tileSize);
  return {};
}

Result<TextureAtlas> atlasFromPng(const uint8_t* data, size_t size, int tileSize) {
  using R = Result<TextureAtlas>;
  if (std::string p = tileSizeProblem(tileSize); !p.empty()) return R::fail(p);
  if (size < 8 || std::memcmp(data, kPngSignature, 8) != 0) return R::fail("not a PNG image (its first bytes are not PNG's signature)");
  if (size > size_t(1) << 30) return R::fail("the PNG is too large (more than 1 GB)");
  int w = 0, h = 0, channels = 0;
  // The size first, from the header alone: a huge image is refused before its pixels are allocated.
  if (!stbi_info_from_memory(data, int(size), &w, &h, &channels))
    return R::fail(std::string("a broken PNG: ") + stbi_failure_reason());
  if (w > kMaxAtlasPixels || h > kMaxAtlasPixels)
    return R::fail("the image is " + std::to_string(w) + " x " + std::to_string(h) + " pixels; an atlas may have at most " +
                   std::to_string(kMaxAtlasPixels) + " x " + std::to_string(kMaxAtlasPixels));
  if (w % tileSize != 0 || h % tileSize != 0)
    return R::fail("tiles of " + std::to_string(tileSize) + " pixels do not divide the " + std::to_string(w) + " x " +
                   std::to_string(h) + " image");
  stbi_uc* pixels = stbi_load_from_memory(data, int(size), &w, &h, &channels, 4);
  if (!pixels) return R::fail(std::string("a broken PNG: ") + stbi_failure_reason());
  TextureAtlas atlas;
  atlas.tileSize = tileSize;
  atlas.width = w;
  atlas.height = h;
  atlas.rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
  stbi_image_free(pixels);
  atlas.png.assign(data, data + size);
  return atlas;
}

Result<TextureAtlas> blankAtlas(int columns, int rows, int tileSize) {
  using R = Result<TextureAtlas>;
  if (std::string p = tileSizeProblem(tileSize); !p.empty()) return R::fail(p);
  if (columns < 1 || rows < 1) return R::fail("an atlas has at least one column and one row");
  if (columns * tileSize > kMaxAtlasPixels || rows * tileSize > kMaxAtlasPixels)
    return R::fail(std::to_string(columns) + " x " + std::to_string(rows) + " tiles of " + std::to_string(tileSize) +
                   " pixels exceed " + std::to_string(kMaxAtlasPixels) + " x " + std::to_string(kMaxAtlasPixels));
  TextureAtlas atlas;
  atlas.tileSize = tileSize;
  atlas.width = columns * tileSize;
  atlas.height = rows * tileSize;
  atlas.rgba.assign(size_t(atlas.width) * size_t(atlas.height) * 4, 255);
  return atlas;
}

std::vector<uint8_t> TextureAtlas::pngBytes() const {
  if (!png.empty() || empty()) return png;
  std::vector<uint8_t> out;
  stbi_write_png_to_func(appendBytes, &out, width, height, 4, rgba.data(), width * 4);
  return out;
}

std::string tileText(const FaceTile& t) { return "[" + std::to_string(t.column) + ", " + std::to_string(t.row) + "]"; }

std::string tileProblem(const TextureAtlas& atlas, const FaceTile& t) {
  if (!t.has()) return {};
  if (atlas.empty()) return "the model has no texture: load one (loadTexture) or make one (newTexture) first";
  if (!atlas.holds(t))
    return "tile " + tileText(t) + " is outside the atlas (" + std::to_string(atlas.columns()) + " columns, " +
           std::to_string(atlas.rows()) + " rows, counted from 0)";
  return {};
}

void cubeFaceAxes(int dir, glm::ivec3& u, glm::ivec3& v) {
  switch (dir) {
    case Front: u = {1, 0, 0}; v = {0, 1, 0}; break;
    case Back: u = {-1, 0, 0}; v = {0, 1, 0}; break;
    case Right: u = {0, 0, -1}; v = {0, 1, 0}; break;
    case Left: u = {0, 0, 1}; v = {0, 1, 0}; break;
    case Top: u = {1, 0, 0}; v = {0, 0, -1}; break;
    default: u = {1, 0, 0}; v = {0, 0, 1}; break;  // bottom
  }
}

void cubeFaceCoords(int dir, const glm::vec3& p, float& s, float& t) {
  glm::ivec3 u, v;
  cubeFaceAxes(dir, u, v);
  auto along = [&](const glm::ivec3& axis) {
    for (int a = 0; a < 3; ++a)
      if (axis[a] != 0) return axis[a] > 0 ? p[a] : 1.0f - p[a];
    return 0.0f;
  };
  s = along(u);
  t = along(v);
}

void tileCoords(const FaceTile& tile, float s, float t, float& u, float& v) {
  // The image turned counter-clockwise by r quarter turns shows at (s, t) what the unturned one
  // shows at (s, t) turned clockwise r times; mirrored, at (1 - s, t).
  for (int i = 0; i < (tile.rotation & 3); ++i) {
    const float ns = t, nt = 1.0f - s;  // clockwise about the centre
    s = ns;
    t = nt;
  }
  if (tile.mirror) s = 1.0f - s;
  u = s;
  v = 1.0f - t;  // image rows run down, the face's t up
}

void tileUv(const TextureAtlas& atlas, const FaceTile& t, float s, float tt, float& atlasU, float& atlasV) {
  float u, v;
  tileCoords(t, s, tt, u, v);
  const float cols = float(std::max(atlas.columns(), 1)), rows = float(std::max(atlas.rows(), 1));
  atlasU = (float(t.column) + u) / cols;
  atlasV = (float(t.row) + v) / rows;
}

FaceTile reflectedTile(const FaceTile& tile, int dir, int axis) {
  if (!tile.has()) return tile;
  // The face's corners (s, t) = (0, 0), (1, 0), (0, 1) on the cell [0, 1]^3, reflected about the
  // cell's middle plane on `axis`, read in the reflected face's own coordinates; the turn and
  // mirror that put the same texels there (one of the eight) is the reflected tile.
  glm::ivec3 n = dirNormal(dir);
  n[axis] = -n[axis];
  const int mirrored = dirFromNormal(n);
  glm::ivec3 u, v;
  cubeFaceAxes(dir, u, v);
  const glm::vec3 normal(dirNormal(dir));
  const glm::vec3 centre = glm::vec3(0.5f) + 0.5f * normal;  // the face's centre
  auto pointAt = [&](float s, float t) { return centre + (s - 0.5f) * glm::vec3(u) + (t - 0.5f) * glm::vec3(v); };
  const float probes[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  for (int candidate = 0; candidate < 8; ++candidate) {
    FaceTile r = tile;
    r.rotation = uint8_t(candidate & 3);
    r.mirror = candidate >= 4;
    bool same = true;
    for (const auto& pr : probes) {
      glm::vec3 p = pointAt(pr[0], pr[1]);
      p[axis] = 1.0f - p[axis];
      float s2, t2, u1, v1, u2, v2;
      cubeFaceCoords(mirrored, p, s2, t2);
      tileCoords(tile, pr[0], pr[1], u1, v1);
      tileCoords(r, s2, t2, u2, v2);
      same &= std::abs(u1 - u2) < 1e-4f && std::abs(v1 - v2) < 1e-4f;
    }
    if (same) return r;
  }
  return tile;  // unreachable: a reflection maps the face's square onto the other's
}

}  // namespace bl
