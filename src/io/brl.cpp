// BRL, Bricklayer's own format (thesis 5.3, Figures 5.7 and 5.8).
//   type 1: "cube x y z" + six faces (bottom, front, right, back, left, top), each
//           "r g b a fF fE fV smooth": the keyword and 51 numbers, which may wrap over lines.
//   type 1.1: type 1 with entity cubes: a cube line may end in "entity N", the id (1 or more) of
//           the entity cube the cell belongs to. Readers that know type 1 only refuse the file at
//           its type line instead of opening the entity cubes as unit cubes.
//   type 1.2: type 1.1 with the model's look: "texture TILESIZE PNG-AS-BASE64" (at most once),
//           "material ID NAME r g b a metallic roughness er eg eb strength transmission" records
//           before the cubes, and cube lines that may end in "look D COLUMN ROW ROTATION MIRROR
//           MATERIAL" for each face D (0-5) with a tile (column -1: none) or a material (0: none).
//   type 2: "v x y z", "e a b" (0-based vertex ids), "f v0..vn-1 e0..en-1 r g b a smooth"
//           where edge i joins vertex i and i+1.
// The reader works on tokens, not lines; '#' starts a comment that runs to the end of the line.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <tuple>
#include <unordered_map>

#include "io/format.h"

#include "core/base64.h"
#include "core/stopwatch.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

using detail::fmtDouble;

struct Token {
  const char* p = nullptr;
  size_t n = 0;
  size_t line = 0;
  bool eof() const { return p == nullptr; }
  bool is(const char* s) const { return !eof() && n == std::strlen(s) && std::memcmp(p, s, n) == 0; }
};

class Lexer {
 public:
  explicit Lexer(const Bytes& b)
      : p_(reinterpret_cast<const char*>(b.data())), end_(p_ + b.size()) {}
  const Token& peek() {
    if (!hasPeek_) {
      peek_ = scan();
      hasPeek_ = true;
    }
    return peek_;
  }
  Token next() {
    Token t = peek();
    hasPeek_ = false;
    return t;
  }
  // How often `word` occurs in what is left to read, a token looked at but not taken included:
  // an upper bound of the records to come.
  size_t occurrencesLeft(std::string_view word) const {
    size_t n = 0;
    const char* from = hasPeek_ && !peek_.eof() ? peek_.p : p_;
    for (std::string_view rest(from, size_t(end_ - from));;) {
      const size_t at = rest.find(word);
      if (at == std::string_view::npos) return n;
      ++n;
      rest.remove_prefix(at + word.size());
    }
  }
  size_t line() const { return line_; }
  // Takes the text s..s+n if it comes next (after white space, within a line's tokens: it holds
  // no newline or comment) as whole tokens; false, and nothing taken, otherwise.
  bool takeRepeat(const char* s, size_t n) {
    if (hasPeek_) return false;
    const char* q = p_;
    size_t lines = 0;
    for (; q < end_ && space(*q); ++q) lines += *q == '\n';
    if (size_t(end_ - q) < n || std::memcmp(q, s, n) != 0) return false;
    if (q + n < end_ && !space(q[n]) && q[n] != '#') return false;
    p_ = q + n;
    line_ += lines;
    return true;
  }

 private:
  static bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
  Token scan() {
    while (p_ < end_) {
      char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (space(c)) {
        ++p_;
      } else if (c == '#') {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        break;
      }
    }
    Token t;
    t.line = line_;
    if (p_ >= end_) return t;
    t.p = p_;
    while (p_ < end_ && !space(*p_) && *p_ != '#') ++p_;
    t.n = size_t(p_ - t.p);
    return t;
  }
  const char* p_;
  const char* end_;
  size_t line_ = 1;
  Token peek_;
  bool hasPeek_ = false;
};

constexpr uint32_t kMaxEntityId = CubeGrid::kMaxEntityId;

std::string at(size_t line) { return "line " + std::to_string(line) + ": "; }

// Reads the numbers after a keyword (until the next token that is not a number). Stores at
// most `cap` of them (values and tokens) and returns how many there were.
size_t readNumbers(Lexer& lx, std::vector<double>& vals, std::vector<Token>& toks, size_t cap) {
  vals.clear();
  toks.clear();
  size_t count = 0;
  for (;;) {
    const Token& t = lx.peek();
    double v;
    if (t.eof() || !detail::parseNumber(t.p, t.n, v)) break;
    if (count < cap) {
      vals.push_back(v);
      toks.push_back(t);
    }
    ++count;
    lx.next();
  }
  return count;
}

// Appends up to `want` numbers to vals and toks; returns how many it took (fewer: a token that is
// not a number comes next).
size_t appendNumbers(Lexer& lx, std::vector<double>& vals, std::vector<Token>& toks, size_t want) {
  size_t taken = 0;
  for (; taken < want; ++taken) {
    const Token& t = lx.peek();
    double v;
    if (t.eof() || !detail::parseNumber(t.p, t.n, v)) break;
    vals.push_back(v);
    toks.push_back(t);
    lx.next();
  }
  return taken;
}

// The numbers after 'cube', as readNumbers(lx, vals, toks, 51) reads them: the cell, then 8 per
// face. A face written exactly as the one before it (writers give a cube's faces one text when
// they are alike) takes that face's values without reading its numbers again: a third of
// opening a big file went into reading the same eight numbers six times.
size_t readCubeNumbers(Lexer& lx, std::vector<double>& vals, std::vector<Token>& toks) {
  constexpr size_t kFace = 8, kAll = 3 + 6 * kFace;
  vals.clear();
  toks.clear();
  size_t count = appendNumbers(lx, vals, toks, 3 + kFace);
  if (count < 3 + kFace) return count;
  for (size_t face = 1; face < 6; ++face) {
    const size_t from = 3 + (face - 1) * kFace;
    const char* text = toks[from].p;
    const size_t n = size_t(toks[from + kFace - 1].p + toks[from + kFace - 1].n - text);
    const bool oneLine = std::find_if(text, text + n, [](char c) { return c == '\n' || c == '#'; }) == text + n;
    if (oneLine && lx.takeRepeat(text, n)) {
      for (size_t i = 0; i < kFace; ++i) {
        vals.push_back(vals[from + i]);
        Token t = toks[from + i];
        t.line = lx.line();  // the repeat's own line (it holds no newline)
        toks.push_back(t);
      }
      count += kFace;
      continue;
    }
    const size_t taken = appendNumbers(lx, vals, toks, kFace);
    count += taken;
    if (taken < kFace) return count;
  }
  std::vector<double> noVals;
  std::vector<Token> noToks;
  return kAll + readNumbers(lx, noVals, noToks, 0);  // more numbers than a cube takes: an error
}

std::string unknownKeyword(const Token& t, const char* expected) {
  double v;
  if (detail::parseNumber(t.p, t.n, v))
    return at(t.line) + "unexpected number " + detail::quoteToken(t.p, t.n) + " (expected " + expected + ")";
  return at(t.line) + "unknown keyword " + detail::quoteToken(t.p, t.n) + " (expected " + expected + ")";
}

// Type 1.2's records before the cubes: the texture and the materials.
Status readLookRecords(Lexer& lx, std::optional<TextureAtlas>& atlas, MaterialLibrary& materials) {
  std::vector<MaterialLibrary::Entry> entries;
  for (;;) {
    if (lx.peek().is("texture")) {
      const Token kw = lx.next();
      if (atlas) return Status::fail(at(kw.line) + "a second 'texture'");
      std::vector<double> size;
      std::vector<Token> sizeTok;
      if (readNumbers(lx, size, sizeTok, 1) != 1 || size[0] != std::floor(size[0]))
        return Status::fail(at(kw.line) + "'texture' takes the tile size and the PNG (base64)");
      const Token png = lx.next();
      if (png.eof()) return Status::fail(at(kw.line) + "'texture' takes the tile size and the PNG (base64)");
      Result<std::vector<uint8_t>> bytes = base64Decode(std::string_view(png.p, png.n));
      if (!bytes.ok()) return Status::fail(at(png.line) + "texture: " + bytes.error());
      Result<TextureAtlas> a = atlasFromPng(bytes->data(), bytes->size(), int(size[0]));
      if (!a.ok()) return Status::fail(at(png.line) + "texture: " + a.error());
      atlas = std::move(*a);
      continue;
    }
    if (lx.peek().is("material")) {
      const Token kw = lx.next();
      std::vector<double> id;
      std::vector<Token> idTok;
      if (readNumbers(lx, id, idTok, 1) != 1 || id[0] < 1 || id[0] > 65535 || id[0] != std::floor(id[0]))
        return Status::fail(at(kw.line) + "'material' takes an id from 1 to 65535, a name and 11 numbers");
      const Token name = lx.next();
      Material m;
      m.name = name.eof() ? std::string() : std::string(name.p, name.n);
      if (std::string p = materialNameProblem(m.name); !p.empty()) return Status::fail(at(kw.line) + p);
      std::vector<double> v;
      std::vector<Token> vTok;
      if (readNumbers(lx, v, vTok, 11) != 11)
        return Status::fail(at(kw.line) + "'material' takes an id, a name and 11 numbers: r g b a metallic roughness er eg eb strength transmission");
      for (size_t i = 0; i < 11; ++i) {
        const bool strength = i == 9;
        if (!(v[i] >= 0.0 && v[i] <= (strength ? 1000.0 : 1.0)))
          return Status::fail(at(vTok[i].line) + "material " + m.name + ": " + fmtDouble(v[i]) + " is outside [0, " + (strength ? "1000" : "1") + "]");
      }
      auto f = [&](size_t i) { return detail::toFloat(v[i], vTok[i].p, vTok[i].n); };
      m.baseColor = {f(0), f(1), f(2), f(3)};
      m.metallic = f(4);
      m.roughness = f(5);
      m.emissive = {f(6), f(7), f(8)};
      m.emissiveStrength = f(9);
      m.transmission = f(10);
      for (const auto& e : entries)
        if (e.id == MaterialId(id[0]) || e.material.name == m.name)
          return Status::fail(at(kw.line) + "material " + m.name + " (id " + fmtDouble(id[0]) + ") is defined twice");
      if (entries.size() >= MaterialLibrary::kMaxMaterials) return Status::fail(at(kw.line) + "too many materials");
      entries.push_back({MaterialId(id[0]), m});
      continue;
    }
    break;
  }
  materials.restore(std::move(entries));
  return Status::success();
}

Result<LoadedModel> readType1(Lexer& lx, bool entities, bool look) {
  std::optional<TextureAtlas> atlas;
  MaterialLibrary materials;
  if (look)
    if (Status s = readLookRecords(lx, atlas, materials); !s.ok()) return Result<LoadedModel>::fail(s.error);
  CubeGrid grid;
  std::vector<double> vals;
  std::vector<Token> toks;
  vals.reserve(52);
  toks.reserve(52);
  // Room for every cube at once: growing the grid's arrays step by step cost a third of opening
  // a 100k-cube file in the browser (copies and rehashes of fresh memory).
  const size_t expected = std::min(lx.occurrencesLeft("cube"), CubeGrid::kMaxCubes);
  grid.reserve(expected);
  std::vector<uint32_t> lineOf;  // per cube in reading order (the grid's storage order), its line
  lineOf.reserve(expected);
  for (;;) {
    Token kw = lx.next();
    if (kw.eof()) break;
    if (!kw.is("cube")) return Result<LoadedModel>::fail(unknownKeyword(kw, "'cube'"));
    size_t count = readCubeNumbers(lx, vals, toks);
    if (count != 51)
      return Result<LoadedModel>::fail(at(kw.line) + "expected 51 numbers after 'cube', got " + std::to_string(count));
    glm::ivec3 cell;
    for (int a = 0; a < 3; ++a) {
      double v = vals[a];
      if (v != std::floor(v) || std::fabs(v) > double(CubeGrid::kCoordLimit))
        return Result<LoadedModel>::fail(at(toks[a].line) + "cube coordinate " + fmtDouble(v) +
                                         " is not an integer within the grid");
      cell[a] = int(v);
    }
    if (!CubeGrid::inBounds(cell))
      return Result<LoadedModel>::fail(at(kw.line) + "cube outside the grid (coordinates must lie in [" +
                                       std::to_string(-CubeGrid::kCoordLimit) + ", " +
                                       std::to_string(CubeGrid::kCoordLimit) + "))");
    Cube cube;
    cube.cell = cell;
    if (lx.peek().is("entity")) {
      const Token ek = lx.next();
      if (!entities) return Result<LoadedModel>::fail(at(ek.line) + "'entity' needs a file of type 1.1");
      std::vector<double> id;
      std::vector<Token> idTok;
      double v = 0;
      if (readNumbers(lx, id, idTok, 1) != 1 || (v = id[0]) < 1 || v != std::floor(v) || v > double(kMaxEntityId))
        return Result<LoadedModel>::fail(at(ek.line) + "'entity' takes one whole number from 1 to " + std::to_string(kMaxEntityId));
      cube.entity = uint32_t(v);
    }
    std::array<std::optional<std::array<double, 6>>, kDirCount> looks;
    while (lx.peek().is("look")) {
      const Token lk = lx.next();
      if (!look) return Result<LoadedModel>::fail(at(lk.line) + "'look' needs a file of type 1.2");
      std::vector<double> nums;
      std::vector<Token> numToks;
      if (readNumbers(lx, nums, numToks, 6) != 6)
        return Result<LoadedModel>::fail(at(lk.line) + "'look' takes six numbers: face, column, row, rotation, mirror, material");
      for (double x : nums)
        if (x != std::floor(x)) return Result<LoadedModel>::fail(at(lk.line) + "'look' takes whole numbers");
      const double d = nums[0], col = nums[1], row = nums[2], rot = nums[3], mir = nums[4], mat = nums[5];
      if (d < 0 || d > 5) return Result<LoadedModel>::fail(at(lk.line) + "'look' face must be 0 to 5");
      if (looks[size_t(d)]) return Result<LoadedModel>::fail(at(lk.line) + "a second 'look' for the " + dirName(int(d)) + " face");
      if (col < -1 || row < -1 || col > 4095 || row > 4095 || (col < 0) != (row < 0))
        return Result<LoadedModel>::fail(at(lk.line) + "'look' tile column and row are from 0 (or both -1: no tile)");
      if (rot < 0 || rot > 3 || (mir != 0 && mir != 1))
        return Result<LoadedModel>::fail(at(lk.line) + "'look' rotation is 0 to 3 and mirror 0 or 1");
      if (mat < 0 || mat > 65535 || (mat > 0 && !materials.find(MaterialId(mat))))
        return Result<LoadedModel>::fail(at(lk.line) + "'look' names material " + fmtDouble(mat) + ", which the file does not define");
      looks[size_t(d)] = std::array<double, 6>{d, col, row, rot, mir, mat};
    }
    for (int d = 0; d < kDirCount; ++d) {
      const size_t base = 3 + size_t(d) * 8;
      for (int i = 0; i < 7; ++i) {
        double v = vals[base + i];
        if (!(v >= 0.0 && v <= 1.0))
          return Result<LoadedModel>::fail(at(toks[base + i].line) + (i < 4 ? "colour" : "subdivision factor") +
                                           " of the " + dirName(d) + " face is " + fmtDouble(v) +
                                           ", must be in [0, 1]");
      }
      double s = vals[base + 7];
      if (s != 0.0 && s != 1.0)
        return Result<LoadedModel>::fail(at(toks[base + 7].line) + "smooth flag of the " + dirName(d) +
                                         " face is " + fmtDouble(s) + ", must be 0 or 1");
      FaceAttr& fa = cube.faces[d];
      auto f = [&](size_t i) { return detail::toFloat(vals[i], toks[i].p, toks[i].n); };
      fa.color = {f(base), f(base + 1), f(base + 2), f(base + 3)};
      fa.factors = {f(base + 4), f(base + 5), f(base + 6)};
      fa.smooth = s == 1.0;
      if (const auto& l = looks[size_t(d)]) {
        fa.tile.column = int16_t((*l)[1]);
        fa.tile.row = int16_t((*l)[2]);
        fa.tile.rotation = (*l)[1] < 0 ? 0 : uint8_t((*l)[3]);
        fa.tile.mirror = (*l)[1] >= 0 && (*l)[4] == 1.0;
        fa.material = MaterialId((*l)[5]);
      }
    }
    if (const Cube* first = grid.find(cell))
      return Result<LoadedModel>::fail(at(kw.line) + "duplicate cube at " + std::to_string(cell.x) + " " +
                                       std::to_string(cell.y) + " " + std::to_string(cell.z) +
                                       " (first on line " + std::to_string(lineOf[size_t(first - grid.cubes().data())]) + ")");
    if (grid.size() >= CubeGrid::kMaxCubes)
      return Result<LoadedModel>::fail(at(kw.line) + "too many cubes (at most " +
                                       std::to_string(CubeGrid::kMaxCubes) + ")");
    grid.put(cube);
    lineOf.push_back(uint32_t(kw.line));
  }
  // An entity's box is what the shell works through when it draws it: bound it, so that two
  // cells far apart with one id cannot make a box of billions of cells.
  if (std::string why = grid.checkEntities(); !why.empty()) return Result<LoadedModel>::fail(why);
  LoadedModel m;
  m.cubes = std::move(grid);
  m.atlas = std::move(atlas);
  m.materials = std::move(materials);
  return m;
}

bool asIndex(double v, uint32_t& out) {
  if (!(v >= 0.0) || v != std::floor(v) || v > 4294967295.0) return false;
  out = uint32_t(v);
  return true;
}

Result<LoadedModel> readType2(Lexer& lx) {
  PolyMesh mesh;
  std::vector<std::array<uint32_t, 2>> edges;
  std::vector<size_t> edgeLine, faceLine;
  std::vector<uint32_t> faceEdges;  // per corner, the edge id
  std::vector<double> vals;
  std::vector<Token> toks;
  std::vector<uint32_t> ids;
  auto fail = [](size_t line, const std::string& msg) { return Result<LoadedModel>::fail(at(line) + msg); };
  for (;;) {
    Token kw = lx.next();
    if (kw.eof()) break;
    if (kw.is("v")) {
      size_t count = readNumbers(lx, vals, toks, 3);
      if (count != 3) return fail(kw.line, "expected 3 numbers after 'v', got " + std::to_string(count));
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(vals[a])) return fail(toks[a].line, "vertex coordinate is not a finite number");
      if (mesh.positions.size() >= kMaxMeshVertices)
        return fail(kw.line, "too many vertices (at most " + std::to_string(kMaxMeshVertices) + ")");
      mesh.addVertex({vals[0], vals[1], vals[2]});
    } else if (kw.is("e")) {
      size_t count = readNumbers(lx, vals, toks, 2);
      if (count != 2) return fail(kw.line, "expected 2 numbers after 'e', got " + std::to_string(count));
      std::array<uint32_t, 2> e;
      for (int i = 0; i < 2; ++i)
        if (!asIndex(vals[i], e[i])) return fail(toks[i].line, "edge vertex id " + fmtDouble(vals[i]) + " is not a valid id");
      if (e[0] == e[1]) return fail(kw.line, "edge joins vertex " + std::to_string(e[0]) + " with itself");
      if (edges.size() >= 4 * kMaxMeshFaces)
        return fail(kw.line, "too many edges (at most " + std::to_string(4 * kMaxMeshFaces) + ")");
      edges.push_back(e);
      edgeLine.push_back(kw.line);
    } else if (kw.is("f")) {
      const size_t cap = 2 * kMaxFaceVertices + 5;
      size_t count = readNumbers(lx, vals, toks, cap);
      if (count < 11 || (count - 5) % 2 != 0)
        return fail(kw.line, "expected 2n+5 numbers after 'f' (n >= 3 vertex ids, n edge ids, r g b a smooth), got " +
                                 std::to_string(count));
      if (count > cap)
        return fail(kw.line, "face has more than " + std::to_string(kMaxFaceVertices) + " vertices");
      const size_t n = (count - 5) / 2;
      ids.resize(2 * n);
      for (size_t i = 0; i < 2 * n; ++i)
        if (!asIndex(vals[i], ids[i]))
          return fail(toks[i].line, std::string(i < n ? "vertex" : "edge") + " id " + fmtDouble(vals[i]) +
                                    " is not a valid id");
      for (size_t i = 0; i < n; ++i)
        for (size_t j = i + 1; j < n; ++j)
          if (ids[i] == ids[j]) {
            if (n > 64) break;  // long faces: checked below with a sort
            return fail(kw.line, "face uses vertex " + std::to_string(ids[i]) + " twice");
          }
      if (n > 64) {
        std::vector<uint32_t> s(ids.begin(), ids.begin() + n);
        std::sort(s.begin(), s.end());
        if (std::adjacent_find(s.begin(), s.end()) != s.end()) return fail(kw.line, "face uses a vertex twice");
      }
      const size_t c = 2 * n;
      for (size_t i = 0; i < 4; ++i)
        if (!(vals[c + i] >= 0.0 && vals[c + i] <= 1.0))
          return fail(toks[c + i].line, "face colour " + fmtDouble(vals[c + i]) + " must be in [0, 1]");
      if (vals[c + 4] != 0.0 && vals[c + 4] != 1.0)
        return fail(toks[c + 4].line, "face smooth flag " + fmtDouble(vals[c + 4]) + " must be 0 or 1");
      if (mesh.faces.size() >= kMaxMeshFaces)
        return fail(kw.line, "too many faces (at most " + std::to_string(kMaxMeshFaces) + ")");
      FaceData fd;
      auto f = [&](size_t i) { return detail::toFloat(vals[i], toks[i].p, toks[i].n); };
      fd.color = {f(c), f(c + 1), f(c + 2), f(c + 3)};
      fd.smooth = vals[c + 4] == 1.0;
      fd.factors = presetFactors(fd.smooth ? Preset::Sphere : Preset::Block);
      fd.hasCube = false;
      fd.source = int32_t(mesh.faces.size());
      mesh.addFace(ids.data(), uint32_t(n), fd);
      faceEdges.insert(faceEdges.end(), ids.begin() + n, ids.end());
      faceLine.push_back(kw.line);
    } else {
      return Result<LoadedModel>::fail(unknownKeyword(kw, "'v', 'e' or 'f'"));
    }
  }
  const size_t nv = mesh.positions.size();
  for (size_t e = 0; e < edges.size(); ++e)
    for (uint32_t v : edges[e])
      if (v >= nv)
        return fail(edgeLine[e], "edge " + std::to_string(e) + " uses vertex " + std::to_string(v) + ", but there are " +
                                     std::to_string(nv) + " vertices");
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    const uint32_t n = mesh.faceSize(f);
    const uint32_t* v = mesh.faceCorners(f);
    const uint32_t* fe = faceEdges.data() + mesh.faceStart[f];
    for (uint32_t i = 0; i < n; ++i)
      if (v[i] >= nv)
        return fail(faceLine[f], "face uses vertex " + std::to_string(v[i]) + ", but there are " + std::to_string(nv) +
                                     " vertices");
    for (uint32_t i = 0; i < n; ++i) {
      if (fe[i] >= edges.size())
        return fail(faceLine[f], "face uses edge " + std::to_string(fe[i]) + ", but there are " +
                                     std::to_string(edges.size()) + " edges");
      uint32_t a = v[i], b = v[(i + 1) % n];
      const auto& e = edges[fe[i]];
      if (!((e[0] == a && e[1] == b) || (e[0] == b && e[1] == a)))
        return fail(faceLine[f], "edge " + std::to_string(fe[i]) + " joins vertices " + std::to_string(e[0]) + " and " +
                                     std::to_string(e[1]) + ", but the face needs an edge from " + std::to_string(a) +
                                     " to " + std::to_string(b));
    }
  }
  if (mesh.faces.empty()) return fail(lx.line(), "no faces in the file");
  Status s = validateMesh(mesh);
  if (!s.ok()) return Result<LoadedModel>::fail(s.error);
  LoadedModel m;
  m.mesh = std::move(mesh);
  return m;
}

void appendFace(detail::TextOut& out, const FaceAttr& a) {
  for (float v : {a.color.r, a.color.g, a.color.b, a.color.a, a.factors.face, a.factors.edge, a.factors.vertex})
    out << ' ' << v;
  out << (a.smooth ? " 1" : " 0");
}

const char* kHeader = "# BRL File Saved from Bricklayer\n";

void appendCube(detail::TextOut& out, const Cube& c) {
  out << "cube " << c.cell.x << ' ' << c.cell.y << ' ' << c.cell.z;
  for (const FaceAttr& a : c.faces) appendFace(out, a);
  if (c.entity) out << " entity " << c.entity;
  for (int d = 0; d < kDirCount; ++d) {
    const FaceAttr& a = c.faces[d];
    if (!a.tile.has() && a.material == kNoMaterial) continue;
    out << " look " << d << ' ' << a.tile.column << ' ' << a.tile.row << ' ' << int(a.tile.rotation) << ' '
        << (a.tile.mirror ? 1 : 0) << ' ' << a.material;
  }
  out << '\n';
}

bool hasLook(const CubeGrid& grid, const TextureAtlas* atlas, const MaterialLibrary* materials) {
  if ((atlas && !atlas->empty()) || (materials && !materials->empty())) return true;
  for (const Cube& c : grid.cubes())
    for (const FaceAttr& a : c.faces)
      if (a.tile.has() || a.material != kNoMaterial) return true;
  return false;
}

// The type line and, for type 1.2, the texture and material records.
void appendCubeHeader(detail::TextOut& out, const CubeGrid& grid, const TextureAtlas* atlas, const MaterialLibrary* materials) {
  if (!hasLook(grid, atlas, materials)) {
    out << (grid.hasEntities() ? "type 1.1\n" : "type 1\n");
    return;
  }
  out << "type 1.2\n";
  if (atlas && !atlas->empty()) {
    const std::string png = base64Encode(atlas->pngBytes());
    out.reserve(png.size() + 64);
    out << "texture " << atlas->tileSize << ' ' << std::string_view(png) << '\n';
  }
  if (materials)
    for (const MaterialLibrary::Entry& e : materials->entries()) {
      const Material& m = e.material;
      out << "material " << e.id << ' ' << std::string_view(m.name);
      for (float v : {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a, m.metallic, m.roughness, m.emissive.x,
                      m.emissive.y, m.emissive.z, m.emissiveStrength, m.transmission})
        out << ' ' << v;
      out << '\n';
    }
}

}  // namespace

Result<LoadedModel> readBrl(const Bytes& bytes) {
  if (bytes.size() > kMaxFileBytes) return Result<LoadedModel>::fail("file is too large (more than 512 MiB)");
  Lexer lx(bytes);
  Token t = lx.next();
  if (t.eof()) return Result<LoadedModel>::fail(at(lx.line()) + "empty file (expected 'type 1' or 'type 2')");
  if (!t.is("type"))
    return Result<LoadedModel>::fail(at(t.line) + "expected 'type 1' or 'type 2', got " + detail::quoteToken(t.p, t.n));
  std::vector<double> vals;
  std::vector<Token> toks;
  size_t count = readNumbers(lx, vals, toks, 1);
  if (count != 1 || (vals[0] != 1.0 && vals[0] != 1.1 && vals[0] != 1.2 && vals[0] != 2.0))
    return Result<LoadedModel>::fail(at(t.line) + "expected 'type 1', 'type 1.1', 'type 1.2' or 'type 2'");
  return vals[0] == 2.0 ? readType2(lx) : readType1(lx, vals[0] >= 1.1, vals[0] == 1.2);
}

Result<std::vector<OutputFile>> writeBrl(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  OutputFile file{o.baseName + ".brl", {}};
  detail::TextOut out(file.bytes);
  out << kHeader;
  if (in.cubes) {
    // Type 1: cells are integers, so the scale does not apply. Entity cubes need type 1.1, a
    // texture, materials or faces using them type 1.2.
    appendCubeHeader(out, *in.cubes, in.atlas, in.materials);
    std::vector<const Cube*> cubes;
    cubes.reserve(in.cubes->size());
    for (const Cube& c : in.cubes->cubes()) cubes.push_back(&c);
    std::sort(cubes.begin(), cubes.end(), [](const Cube* a, const Cube* b) {
      return std::tie(a->cell.x, a->cell.y, a->cell.z) < std::tie(b->cell.x, b->cell.y, b->cell.z);
    });
    out.reserve(cubes.size() * 400);  // a cube with 8-bit colours and preset factors: ~300-450 bytes
    for (const Cube* c : cubes) appendCube(out, *c);
    return detail::outputFiles(std::move(file));
  }
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  out << "type 2\n";
  out.reserve(m.positions.size() * 40 + m.corners.size() * 20 + m.faceCount() * 40);
  for (const glm::dvec3& p : m.positions) out << "v " << p.x * o.scale << ' ' << p.y * o.scale << ' ' << p.z * o.scale << '\n';
  // Edges: unique undirected vertex pairs, numbered in the order the faces meet them.
  std::unordered_map<uint64_t, uint32_t> edgeId;
  edgeId.reserve(m.corners.size());
  std::vector<uint32_t> cornerEdge(m.corners.size());
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    for (uint32_t i = 0; i < n; ++i) {
      uint32_t a = v[i], b = v[(i + 1) % n];
      uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, fresh] = edgeId.emplace(key, uint32_t(edgeId.size()));
      if (fresh) out << "e " << a << ' ' << b << '\n';
      cornerEdge[m.faceStart[f] + i] = it->second;
    }
  }
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const uint32_t n = m.faceSize(f);
    const uint32_t* v = m.faceCorners(f);
    out << 'f';
    for (uint32_t i = 0; i < n; ++i) out << ' ' << v[i];
    for (uint32_t i = 0; i < n; ++i) out << ' ' << cornerEdge[m.faceStart[f] + i];
    const FaceData& d = m.faces[f];
    for (float c : {d.color.r, d.color.g, d.color.b, d.color.a}) out << ' ' << c;
    out << (d.smooth ? " 1\n" : " 0\n");
  }
  return detail::outputFiles(std::move(file));
}

// ---- BrlCubeWriter ----

void BrlCubeWriter::begin(const CubeGrid& grid, const TextureAtlas* atlas, const MaterialLibrary* materials) {
  cubes_ = grid.cubes();
  next_ = 0;
  writing_ = true;
  ++pass_;
  out_.clear();
  detail::TextOut out(out_);
  out << kHeader;
  appendCubeHeader(out, grid, atlas, materials);
}

bool BrlCubeWriter::step(double budgetMs, size_t maxBytes) {
  if (!writing_) return true;
  Stopwatch clock;
  detail::TextOut out(out_);
  Bytes scratch;
  while (next_ < cubes_.size()) {
    const Cube& c = cubes_[next_++];
    Line& line = lines_[CubeGrid::key(c.cell)];
    if (line.text.empty() || line.cube != c) {
      scratch.clear();
      detail::TextOut text(scratch);
      appendCube(text, c);
      line.cube = c;
      line.text.assign(scratch.begin(), scratch.end());
    }
    line.pass = pass_;
    out << std::string_view(line.text);
    if (out_.size() >= maxBytes || ((next_ & 15) == 0 && clock.elapsedMs() > budgetMs)) return false;
  }
  // Forget the lines of cubes that are gone, once they are many (a pass over all lines costs a
  // slice of its own).
  if (lines_.size() > cubes_.size() + cubes_.size() / 2 + 1024)
    for (auto it = lines_.begin(); it != lines_.end();) it = it->second.pass == pass_ ? std::next(it) : lines_.erase(it);
  writing_ = false;
  return true;
}

Bytes BrlCubeWriter::takeWritten() {
  Bytes piece;
  piece.swap(out_);
  return piece;
}

void BrlCubeWriter::takeWritten(Bytes& piece) {
  piece.clear();
  piece.swap(out_);
}

}  // namespace bl::io
