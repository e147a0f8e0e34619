// 3MF (3D Manufacturing Format, core specification 1.2): an OPC package (a zip of
// [Content_Types].xml, _rels/.rels and 3D/3dmodel.model) holding one object of type "model"
// and a build item that places it. The mesh keeps the PolyMesh's vertices (shared between
// triangles; split contact vertices stay split, so every edge has exactly two triangles),
// quads are cut into triangles, counter-clockwise from outside as 3MF requires. Colours are
// core base materials, one per distinct face colour, named by each triangle's pid/p1: the
// core specification's own way, which every 3MF reader must handle, rather than the materials
// extension's colour groups, which a core-only reader skips (lib3mf 1.8.1 reads both alike).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <unordered_map>

#include "io/format.h"
#include "io/io_util.h"
#include "io/zip_writer.h"

namespace bl::io {
namespace {

constexpr std::string_view kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Types xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\">\n"
    " <Default Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>\n"
    " <Default Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/>\n"
    "</Types>\n";

constexpr std::string_view kRelationships =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<Relationships xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\">\n"
    " <Relationship Target=\"/3D/3dmodel.model\" Id=\"rel0\" "
    "Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>\n"
    "</Relationships>\n";

const char* unitName(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre: return "millimeter";
    case LengthUnit::Centimetre: return "centimeter";
    case LengthUnit::Metre: return "meter";
  }
  return "millimeter";
}

// sRGB as 3MF writes it, #RRGGBBAA.
uint32_t rgba8(const Rgba& c) {
  auto byte = [](float v) { return uint32_t(std::lround(std::clamp(double(v), 0.0, 1.0) * 255.0)); };
  return byte(c.r) << 24 | byte(c.g) << 16 | byte(c.b) << 8 | byte(c.a);
}

std::string hexColour(uint32_t rgba) {
  char s[10];
  std::snprintf(s, sizeof s, "#%08X", unsigned(rgba));
  return s;
}

// Text for an XML attribute value.
std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += (unsigned char)c < 32 ? ' ' : c;
    }
  }
  return out;
}

}  // namespace

Result<std::vector<OutputFile>> writeThreeMf(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  const size_t triCount = detail::triangleCount(m);
  if (triCount > kMaxMeshFaces)
    return R::fail("export: " + std::to_string(triCount) + " triangles are too many for 3MF (at most " +
                   std::to_string(kMaxMeshFaces) + ")");

  // The file's unit is the one asked for (millimetres by default), so a cube is `scale` of them.
  const LengthUnit unit = o.unit.value_or(LengthUnit::Millimetre);
  const double perCube = fileUnitsPerCube(o, unit);
  const UpAxis up = o.up.value_or(UpAxis::Z);

  // Base materials: one per distinct colour, in order of first use.
  std::unordered_map<uint32_t, uint32_t> materialOf;
  std::vector<uint32_t> materials;
  std::vector<uint32_t> faceMaterial(m.faceCount());
  for (size_t f = 0; f < m.faceCount(); ++f) {
    if (f > 0 && m.faces[f].color == m.faces[f - 1].color) {  // runs of one colour: no lookup
      faceMaterial[f] = faceMaterial[f - 1];
      continue;
    }
    auto [it, fresh] = materialOf.emplace(rgba8(m.faces[f].color), uint32_t(materials.size()));
    if (fresh) materials.push_back(it->first);
    faceMaterial[f] = it->second;
  }
  // Vertices that some face uses, renumbered in their order.
  std::vector<uint32_t> fileIndex(m.vertexCount(), UINT32_MAX);
  for (uint32_t c : m.corners) fileIndex[c] = 0;
  uint32_t used = 0;
  for (uint32_t& i : fileIndex)
    if (i == 0) i = used++;

  ZipWriter zip;
  zip.add("[Content_Types].xml", kContentTypes);
  zip.add("_rels/.rels", kRelationships);
  {
    Bytes& model = zip.begin("3D/3dmodel.model");
    // Generous (a vertex line is about 60 characters, a triangle's 70): unused room is never
    // touched, while outgrowing the reserve would move the whole text.
    model.reserve(model.size() + size_t(used) * 100 + triCount * 90 + materials.size() * 64 + 2048);
    detail::TextWriter out(model);
    out.room(1024 + o.baseName.size() * 6);  // the header lines: the name may grow six-fold as XML
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model unit=\"" << unitName(unit)
        << "\" xml:lang=\"en-US\" xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\">\n"
        << " <resources>\n  <basematerials id=\"1\">\n";
    for (uint32_t c : materials) {
      const std::string hex = hexColour(c);
      out.room(64);
      out << "   <base name=\"" << std::string_view(hex).substr(1) << "\" displaycolor=\"" << hex << "\"/>\n";
    }
    out.room(1024 + o.baseName.size() * 6);
    out << "  </basematerials>\n  <object id=\"2\" type=\"model\" pid=\"1\" pindex=\"" << faceMaterial[0] << "\" name=\""
        << xmlEscape(o.baseName) << "\">\n   <mesh>\n    <vertices>\n";
    constexpr size_t kVertexChars = 3 * detail::kNumberChars + 32;
    for (size_t v = 0; v < m.vertexCount(); ++v) {
      if (fileIndex[v] == UINT32_MAX) continue;
      const glm::dvec3 p = toFileAxes(m.positions[v], up) * perCube;
      const float x = float(p.x), y = float(p.y), z = float(p.z);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        return R::fail("export: the scale makes coordinates too large for 3MF (beyond " + detail::fmtFloat(FLT_MAX) + ")");
      out.room(kVertexChars);
      out << "     <vertex x=\"" << x << "\" y=\"" << y << "\" z=\"" << z << "\"/>\n";
    }
    out.room(64);
    out << "    </vertices>\n    <triangles>\n";
    constexpr size_t kTriangleChars = 4 * detail::TextWriter::kIntChars + 64;
    for (size_t f = 0; f < m.faceCount(); ++f) {
      const uint32_t* c = m.faceCorners(f);
      detail::forEachFaceTriangle(m, f, [&](uint32_t a, uint32_t b, uint32_t d) {
        out.room(kTriangleChars);
        out << "     <triangle v1=\"" << fileIndex[c[a]] << "\" v2=\"" << fileIndex[c[b]] << "\" v3=\"" << fileIndex[c[d]]
            << "\" pid=\"1\" p1=\"" << faceMaterial[f] << "\"/>\n";
      });
    }
    out.room(256);
    out << "    </triangles>\n   </mesh>\n  </object>\n </resources>\n <build>\n  <item objectid=\"2\"/>\n </build>\n</model>\n";
  }

  Result<Bytes> archive = zip.finish();
  if (!archive.ok()) return R::fail("export: " + archive.error());
  return detail::outputFiles(OutputFile{o.baseName + ".3mf", std::move(archive.value())});
}

}  // namespace bl::io
