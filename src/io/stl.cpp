// STL, binary and ASCII: triangles only (quads cut along the shorter diagonal, other polygons
// fanned), facet normals from the triangle by the right-hand rule (faces are CCW from outside).
// +Z up by default and numbers in millimetres, as slicers and Blender's importer read STL; the
// turn to +Z up is a rotation, so the winding stays outward.
#include <glm/vec3.hpp>

#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

struct Tri {
  glm::vec3 n, v[3];
};

template <class Fn>
void forEachTriangle(const PolyMesh& m, const ExportOptions& o, Fn&& fn) {
  const double scale = fileUnitsPerCube(o, LengthUnit::Millimetre);
  const UpAxis up = o.up.value_or(UpAxis::Z);
  std::vector<uint32_t> tris;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    detail::triangulateFace(m, f, tris);
    const uint32_t* c = m.faceCorners(f);
    glm::dvec3 faceN = toFileAxes(detail::faceUnitNormal(m, f), up);
    for (size_t t = 0; t + 2 < tris.size(); t += 3) {
      Tri tri;
      glm::dvec3 p[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = toFileAxes(m.positions[c[tris[t + k]]] * scale, up);
        tri.v[k] = glm::vec3(p[k]);
      }
      tri.n = glm::vec3(detail::unitOr(glm::cross(p[1] - p[0], p[2] - p[0]), faceN));
      fn(tri);
    }
  }
}

void putF32(Bytes& out, float f) {
  uint8_t b[4];
  std::memcpy(b, &f, 4);  // STL is little-endian, as are all targets we build for
  out.insert(out.end(), b, b + 4);
}

}  // namespace

Result<std::vector<OutputFile>> writeStlBinary(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  size_t triCount = 0;
  for (size_t f = 0; f < m.faceCount(); ++f) triCount += m.faceSize(f) - 2;
  if (triCount > 0xffffffffu) return R::fail("export: too many triangles for STL");
  OutputFile file{o.baseName + ".stl", {}};
  Bytes& b = file.bytes;
  b.reserve(84 + triCount * 50);
  std::string header = "Bricklayer STL " + o.baseName;
  header.resize(80, ' ');
  b.insert(b.end(), header.begin(), header.end());
  uint32_t n = uint32_t(triCount);
  for (int i = 0; i < 4; ++i) b.push_back(uint8_t(n >> (8 * i)));
  forEachTriangle(m, o, [&](const Tri& t) {
    for (int k = 0; k < 3; ++k) putF32(b, t.n[k]);
    for (const glm::vec3& v : t.v)
      for (int k = 0; k < 3; ++k) putF32(b, v[k]);
    b.push_back(0);
    b.push_back(0);
  });
  return std::vector<OutputFile>{std::move(file)};
}

Result<std::vector<OutputFile>> writeStlAscii(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  OutputFile file{o.baseName + ".stl", {}};
  std::string name = o.baseName.empty() ? std::string("model") : o.baseName;
  for (char& c : name)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  detail::TextOut out(file.bytes);
  out << "solid " << name << '\n';
  size_t triCount = 0;
  for (size_t f = 0; f < in.mesh->faceCount(); ++f) triCount += in.mesh->faceSize(f) - 2;
  out.reserve(triCount * 260);
  auto f3 = [&](const glm::vec3& v) { out << v.x << ' ' << v.y << ' ' << v.z; };
  forEachTriangle(*in.mesh, o, [&](const Tri& t) {
    out << "  facet normal ";
    f3(t.n);
    out << "\n    outer loop\n";
    for (const glm::vec3& v : t.v) {
      out << "      vertex ";
      f3(v);
      out << '\n';
    }
    out << "    endloop\n  endfacet\n";
  });
  out << "endsolid " << name << '\n';
  return std::vector<OutputFile>{std::move(file)};
}

}  // namespace bl::io
