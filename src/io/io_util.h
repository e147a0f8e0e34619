// Helpers shared by the format files (not part of the io interface).
#pragma once
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <fast_float/fast_float.h>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "core/mesh/normals.h"
#include "io/format.h"

namespace bl::io::detail {

// Numbers as text: {fmt} writes the shortest decimal that reads back as exactly the same
// float / double (Dragonbox; header-only, FMT_HEADER_ONLY in src/io/CMakeLists.txt), e.g. "0.8",
// "1e-20", "3e+38"; negative zero is written "0". fast_float reads them (correctly rounded,
// as strtod, without the locale and without copying the token).
constexpr size_t kNumberChars = 32;  // longest: "-2.2250738585072014e-308" (24)

// Writes v (float or double) at p (at least kNumberChars free) and returns the end.
template <class T>
inline char* putNumber(char* p, T v) {
  if (v == 0) {
    *p = '0';
    return p + 1;
  }
  return fmt::format_to(p, FMT_COMPILE("{}"), v);
}
inline char* putFloat(char* p, float v) { return putNumber(p, v); }
inline char* putDouble(char* p, double v) { return putNumber(p, v); }
inline std::string fmtFloat(float v) {
  char buf[kNumberChars];
  return std::string(buf, putFloat(buf, v));
}
inline std::string fmtDouble(double v) {
  char buf[kNumberChars];
  return std::string(buf, putDouble(buf, v));
}

// Text output straight into the file's bytes (the writers' hot loops: no temporary strings).
class TextOut {
 public:
  explicit TextOut(Bytes& b) : b_(b) {}
  TextOut& operator<<(char c) {
    b_.push_back(uint8_t(c));
    return *this;
  }
  TextOut& operator<<(std::string_view s) { return raw(s.data(), s.data() + s.size()); }
  TextOut& operator<<(float v) {
    char buf[kNumberChars];
    return raw(buf, putFloat(buf, v));
  }
  TextOut& operator<<(double v) {
    char buf[kNumberChars];
    return raw(buf, putDouble(buf, v));
  }
  template <class Int, std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, char> && !std::is_same_v<Int, bool>, int> = 0>
  TextOut& operator<<(Int v) {
    char buf[24];
    return raw(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  }
  void reserve(size_t more) { b_.reserve(b_.size() + more); }

 private:
  TextOut& raw(const char* p, const char* e) {
    b_.insert(b_.end(), reinterpret_cast<const uint8_t*>(p), reinterpret_cast<const uint8_t*>(e));
    return *this;
  }
  Bytes& b_;
};

inline void append(Bytes& out, const std::string& s) { out.insert(out.end(), s.begin(), s.end()); }

// Text written in place, for the writers' hot loops: numbers are formatted where they land,
// with no size check or copy per token. Before each piece of output, room(n) makes sure that
// n more characters fit (the caller's bound for that piece). While the writer lives, the buffer
// is longer than the text (spare room, grown a chunk at a time); when it ends, the buffer has
// the text's size again.
class TextWriter {
 public:
  explicit TextWriter(Bytes& b) : b_(b) { p_ = end_ = reinterpret_cast<char*>(b.data()) + b.size(); }
  ~TextWriter() { b_.resize(size()); }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  void room(size_t n) {
    if (size_t(end_ - p_) < n) grow(n);
  }
  size_t size() const { return size_t(p_ - reinterpret_cast<const char*>(b_.data())); }

  TextWriter& operator<<(char c) {
    *p_++ = c;
    return *this;
  }
  TextWriter& operator<<(std::string_view s) {
    std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
    return *this;
  }
  TextWriter& operator<<(float v) {
    p_ = putFloat(p_, v);
    return *this;
  }
  TextWriter& operator<<(double v) {
    p_ = putDouble(p_, v);
    return *this;
  }
  template <class Int, std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, char> && !std::is_same_v<Int, bool>, int> = 0>
  TextWriter& operator<<(Int v) {
    p_ = std::to_chars(p_, p_ + kIntChars, v).ptr;
    return *this;
  }
  static constexpr size_t kIntChars = 20;  // "-9223372036854775808"

 private:
  void grow(size_t n) {
    const size_t at = size();
    b_.resize(at + std::max(n, size_t(1) << 16));  // past the capacity, resize() doubles it
    p_ = reinterpret_cast<char*>(b_.data()) + at;
    end_ = reinterpret_cast<char*>(b_.data()) + b_.size();
  }
  Bytes& b_;
  char* p_;
  char* end_;
};

// Binary output into bytes appended up front (the writers know their sizes): one resize, then
// each value is a plain store, little-endian as the files want (all our targets are).
class ByteWriter {
 public:
  ByteWriter(Bytes& b, size_t n) {
    const size_t at = b.size();
    b.resize(at + n);
    p_ = b.data() + at;
  }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::memcpy(p_, &v, sizeof v);
    p_ += sizeof v;
  }
  void bytes(const void* s, size_t n) {
    if (n) std::memcpy(p_, s, n);
    p_ += n;
  }
  void fill(uint8_t c, size_t n) {
    std::memset(p_, c, n);
    p_ += n;
  }
  uint8_t* at() const { return p_; }

 private:
  uint8_t* p_;
};

// The files a writer returns, moved into the list: a braced list, std::vector<OutputFile>{...},
// would copy every file's bytes (the elements of an initializer_list are const).
template <class... Files>
inline std::vector<OutputFile> outputFiles(Files&&... files) {
  std::vector<OutputFile> out;
  out.reserve(sizeof...(files));
  (out.push_back(std::move(files)), ...);
  return out;
}

// A token for an error message: at most 24 printable characters.
inline std::string quoteToken(const char* p, size_t n) {
  std::string s = "'";
  for (size_t i = 0; i < n && i < 24; ++i) {
    unsigned char c = static_cast<unsigned char>(p[i]);
    if (c >= 32 && c < 127) {
      s += char(c);
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      s += b;
    }
  }
  if (n > 24) s += "...";
  return s + "'";
}

// Parses a whole token as a number (decimal; no hex, no inf/nan). False if it is not one.
// Accepts what strtod accepts of such a token (also a leading '+'); out of range gives
// +-inf or (+-)0, as strtod does.
template <class T>
inline bool parseDecimal(const char* p, size_t n, T& out) {
  if (n == 0 || n > 64) return false;
  // Only characters of a decimal number: sign, digits, '.', exponent.
  bool digit = false;
  for (size_t i = 0; i < n; ++i) {
    char c = p[i];
    if (c >= '0' && c <= '9') digit = true;
    else if (!(c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E')) return false;
  }
  if (!digit) return false;
  const char* b = p;
  const char* e = p + n;
  if (*b == '+') {  // from_chars, as std::from_chars, takes no '+' (strtod does, once)
    ++b;
    if (b == e || *b == '+' || *b == '-') return false;
  }
  T v;
  auto r = fast_float::from_chars(b, e, v);
  if (r.ptr != e || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) return false;
  out = v;
  return true;
}
inline bool parseNumber(const char* p, size_t n, double& out) { return parseDecimal(p, n, out); }

// The float nearest to the number text p..p+n, given d, the double parseNumber made of it.
// float(d) rounds twice and is one off when d lies exactly halfway between two floats
// although the text does not (e.g. "7.038531e-26", the shortest text of the float 0x15ae43fd):
// then the text is read again, as a float.
inline float toFloat(double d, const char* p, size_t n) {
  float f = float(d);
  if (double(f) == d || !std::isfinite(f)) return f;
  float g = std::nextafter(f, d > double(f) ? HUGE_VALF : -HUGE_VALF);
  if ((double(f) + double(g)) * 0.5 != d) return f;  // exact in double: floats have 24-bit mantissas
  float exact = f;
  parseDecimal(p, n, exact);
  return exact;
}

// The sRGB transfer function: an editor colour (sRGB) as the linear value glTF and Blender read.
inline double srgbToLinear(float c) {
  double v = c;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

inline Status checkScale(const ExportOptions& o) {
  if (!std::isfinite(o.scale) || o.scale <= 0) return Status::fail("export: scale must be a finite number > 0");
  return Status::success();
}

// Area-weighted face normal (length = twice the area), Newell's method.
inline glm::dvec3 newell(const PolyMesh& m, size_t f) {
  glm::dvec3 nrm(0.0);
  uint32_t n = m.faceSize(f);
  const uint32_t* v = m.faceCorners(f);
  for (uint32_t i = 0; i < n; ++i) {
    const glm::dvec3& a = m.positions[v[i]];
    const glm::dvec3& b = m.positions[v[(i + 1) % n]];
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  return nrm;
}

inline glm::dvec3 unitOr(const glm::dvec3& v, const glm::dvec3& fallback) {
  double len = glm::length(v);
  if (!(len > 1e-300) || !std::isfinite(len)) return fallback;
  return v / len;
}

inline glm::dvec3 faceUnitNormal(const PolyMesh& m, size_t f) { return unitOr(newell(m, f), glm::dvec3(0, 1, 0)); }

// Shading normals per face corner, the same the renderer draws (core/mesh/normals.h: flat faces
// flat, smooth faces averaged over the smooth faces around the vertex within the crease angle),
// made safe for exporters: a corner without a usable normal (degenerate faces) gets its face's
// normal or +y, so every exported normal has unit length. `vc` is vertexCorners(m), for a
// writer that needs it too.
inline std::vector<glm::vec3> shadingNormals(const PolyMesh& m, const VertexCorners& vc) {
  std::vector<glm::vec3> n = cornerNormals(m, vc);
  for (size_t f = 0; f < m.faceCount(); ++f)
    for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) {
      double len = glm::length(glm::dvec3(n[c]));
      if (!(len > 0.99 && len < 1.01)) n[c] = glm::vec3(faceUnitNormal(m, f));
    }
  return n;
}
inline std::vector<glm::vec3> shadingNormals(const PolyMesh& m) { return shadingNormals(m, vertexCorners(m)); }

struct Vec3Key {
  uint32_t x, y, z;
  bool operator==(const Vec3Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
inline Vec3Key keyOf(const glm::vec3& v) {
  Vec3Key k;
  glm::vec3 c = v + glm::vec3(0.0f);  // -0 -> +0
  std::memcpy(&k.x, &c.x, 4);
  std::memcpy(&k.y, &c.y, 4);
  std::memcpy(&k.z, &c.z, 4);
  return k;
}
inline size_t hash3(uint64_t x, uint64_t y, uint64_t z) {
  uint64_t h = x * 0x9E3779B97F4A7C15ull;
  h ^= (h >> 29) + y * 0xBF58476D1CE4E5B9ull;
  h ^= (h >> 31) + z * 0x94D049BB133111EBull;
  return size_t(h ^ (h >> 32));
}
struct Vec3KeyHash {
  size_t operator()(const Vec3Key& k) const { return hash3(k.x, k.y, k.z); }
};

// Calls fn(a, b, c) for each triangle of face f, as corner indices into the face's corners:
// quads are cut along the shorter diagonal, other polygons fanned from corner 0.
template <class Fn>
inline void forEachFaceTriangle(const PolyMesh& m, size_t f, Fn&& fn) {
  uint32_t n = m.faceSize(f);
  const uint32_t* v = m.faceCorners(f);
  if (n == 4) {
    double d02 = glm::length(m.positions[v[2]] - m.positions[v[0]]);
    double d13 = glm::length(m.positions[v[3]] - m.positions[v[1]]);
    if (d13 < d02) {
      fn(1u, 2u, 3u);
      fn(1u, 3u, 0u);
    } else {
      fn(0u, 1u, 2u);
      fn(0u, 2u, 3u);
    }
    return;
  }
  for (uint32_t i = 1; i + 1 < n; ++i) fn(0u, i, i + 1);
}

// The same as a list of corner triples.
inline void triangulateFace(const PolyMesh& m, size_t f, std::vector<uint32_t>& tris) {
  tris.clear();
  forEachFaceTriangle(m, f, [&](uint32_t a, uint32_t b, uint32_t c) { tris.insert(tris.end(), {a, b, c}); });
}

// How many triangles triangulateFace() makes of all faces.
inline size_t triangleCount(const PolyMesh& m) {
  size_t n = 0;
  for (size_t f = 0; f < m.faceCount(); ++f) n += m.faceSize(f) - 2;
  return n;
}

// Face colours numbered in order of first use, one number per distinct RGBA (the exporters'
// materials). Neighbouring faces mostly share a colour: the map is only asked when it changes.
struct FaceColours {
  std::vector<Rgba> colours;  // by number
  std::vector<uint32_t> ofFace;
};
inline FaceColours faceColours(const PolyMesh& m) {
  FaceColours out;
  out.ofFace.resize(m.faceCount());
  std::map<std::tuple<float, float, float, float>, uint32_t> number;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const Rgba& c = m.faces[f].color;
    if (f > 0 && c == m.faces[f - 1].color) {  // as the map would say (false for NaN: then it asks)
      out.ofFace[f] = out.ofFace[f - 1];
      continue;
    }
    auto [it, fresh] = number.emplace(std::make_tuple(c.r, c.g, c.b, c.a), uint32_t(out.colours.size()));
    if (fresh) out.colours.push_back(c);
    out.ofFace[f] = it->second;
  }
  return out;
}

// The same by everything a face's material in a file depends on: its colour, its material and
// whether it shows a tile of the atlas (one the atlas holds).
struct FaceLook {
  Rgba color;
  MaterialId material = kNoMaterial;
  bool textured = false;
};
struct FaceLooks {
  std::vector<FaceLook> looks;  // by number, in order of first use
  std::vector<uint32_t> ofFace;
};
inline FaceLooks faceLooks(const PolyMesh& m, const TextureAtlas* atlas, const MaterialLibrary* materials) {
  FaceLooks out;
  out.ofFace.resize(m.faceCount());
  std::map<std::tuple<float, float, float, float, MaterialId, bool>, uint32_t> number;
  const bool tiles = atlas && !atlas->empty() && m.cornerTile.size() == m.corners.size();
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const FaceData& d = m.faces[f];
    if (f > 0) {  // neighbouring faces mostly look alike: the map is asked when the look changes
      const FaceData& p = m.faces[f - 1];
      if (d.color == p.color && d.material == p.material && (tiles && atlas->holds(d.tile)) == (tiles && atlas->holds(p.tile))) {
        out.ofFace[f] = out.ofFace[f - 1];
        continue;
      }
    }
    const MaterialId material = materials && materials->find(d.material) ? d.material : kNoMaterial;
    const bool textured = tiles && atlas->holds(d.tile);
    auto [it, fresh] = number.emplace(std::make_tuple(d.color.r, d.color.g, d.color.b, d.color.a, material, textured),
                                      uint32_t(out.looks.size()));
    if (fresh) out.looks.push_back({d.color, material, textured});
    out.ofFace[f] = it->second;
  }
  return out;
}

// Where a face's corner finds its texel in the atlas (0..1, v from the top): its tile coordinates
// within the cell the face lies in (the face's centre's), through the tile's turn and mirror. A
// face wider than a cell (an entity's side at a low level) has its tile stretched over it.
inline void cornerAtlasUv(const PolyMesh& m, const TextureAtlas& atlas, size_t f, float* uv) {
  const uint32_t start = m.faceStart[f], n = m.faceSize(f);
  glm::vec2 centre(0.0f);
  for (uint32_t i = 0; i < n; ++i) centre += m.cornerTile[start + i];
  const glm::vec2 cell = glm::floor(centre / float(n));
  for (uint32_t i = 0; i < n; ++i) {
    const glm::vec2 local = glm::clamp(m.cornerTile[start + i] - cell, glm::vec2(0.0f), glm::vec2(1.0f));
    tileUv(atlas, m.faces[f].tile, local.x, local.y, uv[2 * i], uv[2 * i + 1]);
  }
}

// Positions the readers accept: what the writers can write as floats.
inline bool finiteAsFloat(const glm::dvec3& p) {
  return std::isfinite(float(p.x)) && std::isfinite(float(p.y)) && std::isfinite(float(p.z));
}

// A mesh made of triangles given by their corner positions (the STL and glTF readers):
// corners at bit-equal positions become one vertex (-0 and +0 alike), so the triangles of a
// closed surface form a connected, closed mesh again. A triangle with two corners at one
// position has no area and is left out (counted in skipped).
class TriangleWelder {
 public:
  explicit TriangleWelder(PolyMesh& mesh) : mesh_(mesh) {}
  uint32_t vertex(const glm::dvec3& p) {
    Key k = keyOf(p);
    auto [it, fresh] = ids_.emplace(k, uint32_t(mesh_.positions.size()));
    if (fresh) mesh_.positions.push_back(p + glm::dvec3(0.0));
    return it->second;
  }
  bool tooManyVertices() const { return mesh_.positions.size() > kMaxMeshVertices; }
  void triangle(uint32_t a, uint32_t b, uint32_t c, const FaceData& fd) {
    if (a == b || b == c || a == c) {
      ++skipped;
      return;
    }
    const uint32_t v[3] = {a, b, c};
    FaceData d = fd;
    d.source = int32_t(mesh_.faceCount());
    mesh_.addFace(v, 3, d);
  }
  size_t skipped = 0;

 private:
  struct Key {
    uint64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const { return hash3(k.x, k.y, k.z); }
  };
  static Key keyOf(const glm::dvec3& v) {
    glm::dvec3 c = v + glm::dvec3(0.0);  // -0 -> +0
    Key k;
    std::memcpy(&k.x, &c.x, 8);
    std::memcpy(&k.y, &c.y, 8);
    std::memcpy(&k.z, &c.z, 8);
    return k;
  }
  PolyMesh& mesh_;
  std::unordered_map<Key, uint32_t, KeyHash> ids_;
};

// Faces of a mesh read from triangles: flat unless the file says smooth (the editor's Block
// preset, as OBJ faces without a smoothing group).
inline FaceData triangleFace(const Rgba& colour, bool smooth) {
  FaceData fd;
  fd.color = colour;
  fd.smooth = smooth;
  fd.factors = presetFactors(smooth ? Preset::Sphere : Preset::Block);
  fd.hasCube = false;
  return fd;
}

// What a mesh reader gives at the end: the mesh checked, or a message starting with `format`.
inline Result<LoadedModel> loadedMesh(PolyMesh&& mesh, const std::string& format, const char* whenEmpty) {
  if (mesh.faceCount() == 0) return Result<LoadedModel>::fail(format + ": " + whenEmpty);
  Status s = validateMesh(mesh);
  if (!s.ok()) return Result<LoadedModel>::fail(format + ": " + s.error);
  LoadedModel out;
  out.mesh = std::move(mesh);
  return out;
}

// A third-party parser's message on one line, at most 300 characters (tinygltf's may quote a
// whole data: URI).
inline std::string oneLine(std::string e, const char* fallback) {
  while (!e.empty() && (e.back() == '\n' || e.back() == '\r' || e.back() == ' ')) e.pop_back();
  for (char& c : e)
    if (c == '\n' || c == '\r') c = ' ';
  if (e.size() > 300) e = e.substr(0, 297) + "...";
  return e.empty() ? std::string(fallback) : e;
}

inline Status checkExportMesh(const ExportInput& in, const ExportOptions& o) {
  Status s = checkScale(o);
  if (!s.ok()) return s;
  if (!in.mesh) return Status::fail("export: no mesh given");
  s = validateMesh(*in.mesh);
  if (!s.ok()) return s;
  if (in.mesh->faceCount() == 0) return Status::fail("export: the model is empty");
  return Status::success();
}

}  // namespace bl::io::detail
