// STL, binary and ASCII: triangles only (quads cut along the shorter diagonal, other polygons
// fanned), facet normals from the triangle by the right-hand rule (faces are CCW from outside).
// Export: +Z up by default and numbers in millimetres, as slicers and Blender's importer read
// STL; the turn to +Z up is a rotation, so the winding stays outward.
// Import: binary when the size is exactly 84 + 50 n for the n in its header (a binary file may
// well start with "solid"), else ASCII when it starts with "solid"; positions are +Z up (printing)
// and turned to the model's +Y up; equal positions are welded; the facet normals are ignored.
#include <cctype>

#include <glm/vec3.hpp>

#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

struct Tri {
  glm::vec3 n, v[3];
  uint32_t vertex[3];  // the mesh vertices of v
};

template <class Fn>
void forEachTriangle(const PolyMesh& m, const ExportOptions& o, Fn&& fn) {
  const double scale = fileUnitsPerCube(o, LengthUnit::Millimetre);
  const UpAxis up = o.up.value_or(UpAxis::Z);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const uint32_t* c = m.faceCorners(f);
    glm::dvec3 faceN = toFileAxes(detail::faceUnitNormal(m, f), up);
    detail::forEachFaceTriangle(m, f, [&](uint32_t a, uint32_t b, uint32_t d) {
      const uint32_t corner[3] = {a, b, d};
      Tri tri;
      glm::dvec3 p[3];
      for (int k = 0; k < 3; ++k) {
        tri.vertex[k] = c[corner[k]];
        p[k] = toFileAxes(m.positions[tri.vertex[k]] * scale, up);
        tri.v[k] = glm::vec3(p[k]);
      }
      tri.n = glm::vec3(detail::unitOr(glm::cross(p[1] - p[0], p[2] - p[0]), faceN));
      fn(tri);
    });
  }
}

using R = Result<LoadedModel>;

std::string atByte(size_t off) { return "stl: byte " + std::to_string(off) + ": "; }

R finish(PolyMesh&& mesh) { return detail::loadedMesh(std::move(mesh), "stl", "no triangles with an area in the file"); }

glm::dvec3 modelPoint(const glm::dvec3& filePoint) { return fromFileAxes(filePoint, UpAxis::Z); }

R readBinary(const Bytes& b, uint32_t n) {
  PolyMesh mesh;
  mesh.reserve(size_t(n) / 2 + 3, n, size_t(3) * n);  // a closed triangle mesh has about n / 2 vertices
  detail::TriangleWelder weld(mesh);
  const FaceData fd = detail::triangleFace(Rgba{}, false);
  for (uint32_t t = 0; t < n; ++t) {
    const size_t at = 84 + size_t(t) * 50;
    uint32_t v[3];
    for (int k = 0; k < 3; ++k) {
      float f[3];
      std::memcpy(f, b.data() + at + 12 + 12 * k, 12);  // after the facet normal
      if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2]))
        return R::fail(atByte(at + 12 + 12 * k) + "triangle " + std::to_string(t) + " has a coordinate that is not a finite number");
      v[k] = weld.vertex(modelPoint(glm::dvec3(f[0], f[1], f[2])));
    }
    weld.triangle(v[0], v[1], v[2], fd);
  }
  return finish(std::move(mesh));
}

// ASCII: "solid name", then per facet "facet normal x y z / outer loop / vertex x y z (3x) /
// endloop / endfacet", then "endsolid name"; several solids in one file are read as one mesh.
R readAscii(const Bytes& b) {
  const char* p = reinterpret_cast<const char*>(b.data());
  const char* end = p + b.size();
  size_t line = 1;
  auto at = [&]() { return "stl: line " + std::to_string(line) + ": "; };
  // The next whitespace-separated word (empty at the end of the file).
  auto word = [&]() -> std::string_view {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == '\f' || *p == '\v')) {
      if (*p == '\n') ++line;
      ++p;
    }
    const char* s = p;
    while (p < end && !(*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == '\f' || *p == '\v')) ++p;
    return std::string_view(s, size_t(p - s));
  };
  auto restOfLine = [&]() {
    while (p < end && *p != '\n') ++p;
  };
  auto quote = [](std::string_view w) { return w.empty() ? std::string("the end of the file") : detail::quoteToken(w.data(), w.size()); };
  auto expect = [&](const char* want) -> std::string {
    std::string_view w = word();
    if (w == want) return {};
    return at() + "expected '" + want + "', found " + quote(w);
  };
  auto number = [&](double& out) -> std::string {
    std::string_view w = word();
    if (!detail::parseNumber(w.data(), w.size(), out) || !std::isfinite(out)) return at() + "expected a number, found " + quote(w);
    if (!std::isfinite(float(out))) return at() + "number beyond the float range: " + quote(w);
    return {};
  };

  PolyMesh mesh;
  detail::TriangleWelder weld(mesh);
  const FaceData fd = detail::triangleFace(Rgba{}, false);
  size_t solids = 0;
  for (;;) {
    std::string_view w = word();
    if (w.empty()) break;
    if (w != "solid") return R::fail(at() + "expected 'solid', found " + quote(w));
    ++solids;
    restOfLine();  // the solid's name
    for (;;) {
      w = word();
      if (w == "endsolid") {
        restOfLine();
        break;
      }
      if (w != "facet") return R::fail(at() + "expected 'facet' or 'endsolid', found " + quote(w));
      std::string e = expect("normal");
      double d;
      for (int k = 0; k < 3 && e.empty(); ++k) e = number(d);
      if (e.empty()) e = expect("outer");
      if (e.empty()) e = expect("loop");
      uint32_t v[3];
      for (int i = 0; i < 3 && e.empty(); ++i) {
        e = expect("vertex");
        glm::dvec3 q;
        for (int k = 0; k < 3 && e.empty(); ++k) e = number(q[k]);
        if (e.empty()) v[i] = weld.vertex(modelPoint(q));
      }
      if (e.empty()) e = expect("endloop");
      if (e.empty()) e = expect("endfacet");
      if (!e.empty()) return R::fail(e);
      if (mesh.faceCount() >= kMaxMeshFaces) return R::fail(at() + "too many triangles (at most " + std::to_string(kMaxMeshFaces) + ")");
      if (weld.tooManyVertices()) return R::fail(at() + "too many vertices (at most " + std::to_string(kMaxMeshVertices) + ")");
      weld.triangle(v[0], v[1], v[2], fd);
    }
  }
  if (solids == 0) return R::fail("stl: line 1: expected 'solid', found the end of the file");
  return finish(std::move(mesh));
}

bool startsWithSolid(const Bytes& b) {
  size_t i = 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  return b.size() - i >= 5 && std::memcmp(b.data() + i, "solid", 5) == 0 &&
         (b.size() - i == 5 || std::isspace(b[i + 5]));
}

}  // namespace

size_t countStlFaces(const Bytes& b) {
  uint32_t n = 0;
  if (b.size() >= 84) std::memcpy(&n, b.data() + 80, 4);
  if (b.size() >= 84 && 84 + uint64_t(n) * 50 == b.size()) return n;
  // ASCII: one "endfacet" per triangle.
  static const char kEnd[] = "endfacet";
  size_t faces = 0;
  const uint8_t* p = b.data();
  const uint8_t* end = b.data() + b.size();
  while (p + 8 <= end) {
    const void* hit = std::memchr(p, 'e', size_t(end - p));
    if (!hit) break;
    p = static_cast<const uint8_t*>(hit);
    if (p + 8 <= end && std::memcmp(p, kEnd, 8) == 0) ++faces;
    ++p;
  }
  return faces;
}

Result<LoadedModel> readStl(const Bytes& b) {
  if (b.size() > kMaxFileBytes) return R::fail("stl: file is too large (more than 512 MiB)");
  const bool canBeBinary = b.size() >= 84;
  uint32_t n = 0;
  if (canBeBinary) std::memcpy(&n, b.data() + 80, 4);
  const uint64_t binarySize = 84 + uint64_t(n) * 50;
  if (canBeBinary && binarySize == b.size()) return readBinary(b, n);
  if (startsWithSolid(b)) {
    if (const void* nul = std::memchr(b.data(), 0, b.size()))
      return R::fail(atByte(size_t(static_cast<const uint8_t*>(nul) - b.data())) +
                     "NUL byte in an ASCII STL (and the size is not that of a binary STL)");
    return readAscii(b);
  }
  if (!canBeBinary)
    return R::fail("stl: truncated at byte " + std::to_string(b.size()) + ": a binary STL starts with an 84-byte header");
  if (binarySize > b.size())
    return R::fail("stl: truncated at byte " + std::to_string(b.size()) + ": the header announces " + std::to_string(n) +
                   " triangles, " + std::to_string(binarySize) + " bytes");
  return R::fail(atByte(binarySize) + std::to_string(b.size() - binarySize) + " bytes after the " + std::to_string(n) +
                 " triangles the header announces");
}

Result<std::vector<OutputFile>> writeStlBinary(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  const size_t triCount = detail::triangleCount(m);
  if (triCount > 0xffffffffu) return R::fail("export: too many triangles for STL");
  OutputFile file{o.baseName + ".stl", {}};
  // 80-byte header, the count, then 50 bytes per triangle: the size is known, so the bytes are
  // allocated once and written in place.
  detail::ByteWriter w(file.bytes, 84 + triCount * 50);
  std::string header = "Bricklayer STL " + o.baseName;
  header.resize(80, ' ');
  w.bytes(header.data(), header.size());
  w.put(uint32_t(triCount));
  static_assert(sizeof(glm::vec3) == 12, "a vec3 is STL's three floats");
  forEachTriangle(m, o, [&](const Tri& t) {
    w.put(t.n);
    for (const glm::vec3& v : t.v) w.put(v);
    w.put(uint16_t(0));  // attribute byte count
  });
  return detail::outputFiles(std::move(file));
}

Result<std::vector<OutputFile>> writeStlAscii(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  OutputFile file{o.baseName + ".stl", {}};
  std::string name = o.baseName.empty() ? std::string("model") : o.baseName;
  for (char& c : name)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  const size_t triCount = detail::triangleCount(*in.mesh);
  file.bytes.reserve(name.size() * 2 + 32 + triCount * 260);
  // Each vertex's "x y z" is formatted once (a vertex is in about six triangles) and copied
  // into its facets. The numbers are those forEachTriangle() gives, made the same way.
  const PolyMesh& m = *in.mesh;
  const double scale = fileUnitsPerCube(o, LengthUnit::Millimetre);
  const UpAxis up = o.up.value_or(UpAxis::Z);
  Bytes vertexText;
  std::vector<size_t> textStart(m.vertexCount() + 1, 0);
  {
    vertexText.reserve(m.vertexCount() * 30);
    detail::TextWriter text(vertexText);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
      const glm::vec3 p(toFileAxes(m.positions[v] * scale, up));
      text.room(3 * detail::kNumberChars + 2);
      text << p.x << ' ' << p.y << ' ' << p.z;
      textStart[v + 1] = text.size();
    }
  }
  {
    detail::TextWriter out(file.bytes);
    out.room(name.size() + 8);
    out << "solid " << name << '\n';
    constexpr size_t kFacetChars = 12 * detail::kNumberChars + 128;  // 12 numbers and the words
    forEachTriangle(m, o, [&](const Tri& t) {
      out.room(kFacetChars);
      out << "  facet normal " << t.n.x << ' ' << t.n.y << ' ' << t.n.z << "\n    outer loop\n";
      for (uint32_t v : t.vertex) {
        const char* text = reinterpret_cast<const char*>(vertexText.data());
        out << "      vertex " << std::string_view(text + textStart[v], textStart[v + 1] - textStart[v]) << '\n';
      }
      out << "    endloop\n  endfacet\n";
    });
    out.room(name.size() + 11);
    out << "endsolid " << name << '\n';
  }
  return detail::outputFiles(std::move(file));
}

}  // namespace bl::io
