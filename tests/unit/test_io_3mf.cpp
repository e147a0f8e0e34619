// 3MF export: the zip read back by a small reader here (end record, central directory, local
// headers), the model XML's unit, numbers, axes, vertices, triangles and colours.
// (tests/exports reads the files with lib3mf; this checks what lib3mf would hide: the exact
// numbers per unit and the package's bytes.)
#include <catch2/catch.hpp>

#include <map>
#include <regex>

#include "core_test_util.h"
#include "io/zip_writer.h"
#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

namespace {

uint32_t le(const io::Bytes& b, size_t at, int bytes) {
  REQUIRE(at + bytes <= b.size());
  uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | b[at + i];
  return v;
}

// The entries of a zip of stored entries, by name, after checking that the central directory
// and the local headers agree and every CRC-32 matches.
std::map<std::string, std::string> unzip(const io::Bytes& zip) {
  REQUIRE(zip.size() >= 22);
  const size_t end = zip.size() - 22;  // we write no comment
  REQUIRE(le(zip, end, 4) == 0x06054b50);
  const uint32_t count = le(zip, end + 10, 2);
  const uint32_t dirSize = le(zip, end + 12, 4);
  size_t at = le(zip, end + 16, 4);
  REQUIRE(at + dirSize == end);
  std::map<std::string, std::string> entries;
  for (uint32_t i = 0; i < count; ++i) {
    REQUIRE(le(zip, at, 4) == 0x02014b50);
    REQUIRE(le(zip, at + 10, 2) == 0);  // stored
    const uint32_t crc = le(zip, at + 16, 4), size = le(zip, at + 20, 4);
    REQUIRE(le(zip, at + 24, 4) == size);
    const uint32_t nameLen = le(zip, at + 28, 2), extra = le(zip, at + 30, 2), comment = le(zip, at + 32, 2);
    const size_t local = le(zip, at + 42, 4);
    const std::string name(zip.begin() + at + 46, zip.begin() + at + 46 + nameLen);
    at += 46 + nameLen + extra + comment;
    REQUIRE(le(zip, local, 4) == 0x04034b50);
    REQUIRE(le(zip, local + 14, 4) == crc);
    REQUIRE(le(zip, local + 18, 4) == size);
    REQUIRE(le(zip, local + 22, 4) == size);
    REQUIRE(std::string(zip.begin() + local + 30, zip.begin() + local + 30 + nameLen) == name);
    const size_t data = local + 30 + nameLen + le(zip, local + 28, 2);
    REQUIRE(data + size <= zip.size());
    REQUIRE(io::crc32(zip.data() + data, size) == crc);
    entries[name] = std::string(zip.begin() + data, zip.begin() + data + size);
  }
  REQUIRE(at == end);
  return entries;
}

std::string modelXml(const PolyMesh& m, const io::ExportOptions& o) {
  io::ExportInput in;
  in.mesh = &m;
  auto r = io::writeThreeMf(in, o);
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->size() == 1);
  REQUIRE(r->front().name == o.baseName + ".3mf");
  auto parts = unzip(r->front().bytes);
  REQUIRE(parts.count("3D/3dmodel.model") == 1);
  return parts["3D/3dmodel.model"];
}

std::string attribute(const std::string& xml, const std::string& element, const std::string& name) {
  std::smatch m;
  REQUIRE(std::regex_search(xml, m, std::regex("<" + element + "[^>]* " + name + "=\"([^\"]*)\"")));
  return m[1];
}

std::vector<glm::dvec3> vertices(const std::string& xml) {
  std::vector<glm::dvec3> v;
  std::regex re("<vertex x=\"([^\"]+)\" y=\"([^\"]+)\" z=\"([^\"]+)\"/>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])});
  return v;
}

struct Triangle {
  uint32_t v[3], material;
};
std::vector<Triangle> triangles(const std::string& xml) {
  std::vector<Triangle> t;
  std::regex re("<triangle v1=\"([0-9]+)\" v2=\"([0-9]+)\" v3=\"([0-9]+)\" pid=\"1\" p1=\"([0-9]+)\"/>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it)
    t.push_back({{uint32_t(std::stoul((*it)[1])), uint32_t(std::stoul((*it)[2])), uint32_t(std::stoul((*it)[3]))},
                 uint32_t(std::stoul((*it)[4]))});
  return t;
}

glm::dvec3 lowest(const std::vector<glm::dvec3>& v) {
  glm::dvec3 lo(1e300);
  for (const glm::dvec3& p : v) lo = glm::min(lo, p);
  return lo;
}
glm::dvec3 highest(const std::vector<glm::dvec3>& v) {
  glm::dvec3 hi(-1e300);
  for (const glm::dvec3& p : v) hi = glm::max(hi, p);
  return hi;
}

io::ExportOptions options(double scale, std::optional<io::LengthUnit> unit = std::nullopt) {
  io::ExportOptions o;
  o.scale = scale;
  o.unit = unit;
  return o;
}

}  // namespace

TEST_CASE("CRC-32 check values", "[io][3mf]") {
  const std::string nine = "123456789";  // the catalogue's check input
  REQUIRE(io::crc32(reinterpret_cast<const uint8_t*>(nine.data()), nine.size()) == 0xCBF43926u);
  REQUIRE(io::crc32(nullptr, 0) == 0);
  // A running value continues: two halves give the whole.
  const uint8_t* p = reinterpret_cast<const uint8_t*>(nine.data());
  REQUIRE(io::crc32(p + 4, 5, io::crc32(p, 4)) == 0xCBF43926u);
}

TEST_CASE("3MF package: the three OPC parts, the StartPart relationship, the core namespace", "[io][3mf]") {
  PolyMesh m = shellOf(loadExample("chair"));
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  o.baseName = "a <chair> & \"more\"";
  auto r = io::writeThreeMf(in, o);
  REQUIRE(r.ok());
  auto parts = unzip(r->front().bytes);
  REQUIRE(parts.size() == 3);
  REQUIRE(parts.count("[Content_Types].xml"));
  REQUIRE(parts["[Content_Types].xml"].find(
              "Extension=\"model\" ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"") !=
          std::string::npos);
  REQUIRE(parts["_rels/.rels"].find("Target=\"/3D/3dmodel.model\"") != std::string::npos);
  REQUIRE(parts["_rels/.rels"].find("Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"") !=
          std::string::npos);
  const std::string& xml = parts["3D/3dmodel.model"];
  REQUIRE(attribute(xml, "model", "xmlns") == "http://schemas.microsoft.com/3dmanufacturing/core/2015/02");
  REQUIRE(attribute(xml, "object", "type") == "model");
  REQUIRE(attribute(xml, "object", "name") == "a &lt;chair&gt; &amp; &quot;more&quot;");
  REQUIRE(attribute(xml, "item", "objectid") == attribute(xml, "object", "id"));
  // The same model gives the same bytes (no time stamps).
  REQUIRE(io::writeThreeMf(in, o)->front().bytes == r->front().bytes);
}

TEST_CASE("3MF units: the unit asked for, the numbers a cube's length in it", "[io][3mf]") {
  PolyMesh cube = shellOf(test::gridOf({{0, 0, 0}}));
  SECTION("default: millimetres, one cube = scale") {
    std::string xml = modelXml(cube, options(1.0));
    REQUIRE(attribute(xml, "model", "unit") == "millimeter");
    REQUIRE(highest(vertices(xml)) == glm::dvec3(1, 0, 1));
  }
  SECTION("one cube = 10 mm") {
    std::string xml = modelXml(cube, options(10.0, io::LengthUnit::Millimetre));
    REQUIRE(attribute(xml, "model", "unit") == "millimeter");
    REQUIRE(lowest(vertices(xml)) == glm::dvec3(0, -10, 0));
    REQUIRE(highest(vertices(xml)) == glm::dvec3(10, 0, 10));
  }
  SECTION("one cube = 1 cm") {
    std::string xml = modelXml(cube, options(1.0, io::LengthUnit::Centimetre));
    REQUIRE(attribute(xml, "model", "unit") == "centimeter");
    REQUIRE(highest(vertices(xml)) == glm::dvec3(1, 0, 1));
  }
  SECTION("one cube = 0.25 m") {
    std::string xml = modelXml(cube, options(0.25, io::LengthUnit::Metre));
    REQUIRE(attribute(xml, "model", "unit") == "meter");
    REQUIRE(highest(vertices(xml)) == glm::dvec3(0.25, 0, 0.25));
  }
}

TEST_CASE("3MF axes: +Z up by default, +Y up when asked; triangles counter-clockwise from outside", "[io][3mf]") {
  PolyMesh chair = shellOf(loadExample("chair"));  // 4 x 9 x 4 cubes, +Y up
  io::ExportOptions o;
  std::vector<glm::dvec3> v = vertices(modelXml(chair, o));
  REQUIRE(highest(v) - lowest(v) == glm::dvec3(4, 4, 9));
  o.up = io::UpAxis::Y;
  std::string xml = modelXml(chair, o);
  v = vertices(xml);
  REQUIRE(highest(v) - lowest(v) == glm::dvec3(4, 9, 4));
  // Outward: the signed volume of the triangles is the model's, 48 cubes.
  double volume = 0;
  for (const Triangle& t : triangles(xml))
    volume += glm::dot(v[t.v[0]], glm::cross(v[t.v[1]], v[t.v[2]])) / 6.0;
  REQUIRE(volume == Approx(48.0));
}

TEST_CASE("3MF mesh: vertices shared and each used one written once, quads cut in two", "[io][3mf]") {
  PolyMesh cube = shellOf(test::gridOf({{0, 0, 0}}));
  cube.addVertex({5, 5, 5});  // used by no face: not written, and the indices still fit
  cube.positions.insert(cube.positions.begin(), glm::dvec3(-7, -7, -7));
  for (uint32_t& c : cube.corners) ++c;
  std::string xml = modelXml(cube, io::ExportOptions{});
  std::vector<glm::dvec3> v = vertices(xml);
  std::vector<Triangle> t = triangles(xml);
  REQUIRE(v.size() == 8);
  REQUIRE(t.size() == 12);
  REQUIRE(lowest(v) == glm::dvec3(0, -1, 0));
  // Each directed edge once, its reverse once: closed and consistently oriented.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const Triangle& tri : t)
    for (int k = 0; k < 3; ++k) {
      REQUIRE(tri.v[k] < v.size());
      ++edges[{tri.v[k], tri.v[(k + 1) % 3]}];
    }
  REQUIRE(edges.size() == 36);
  for (const auto& [e, n] : edges) {
    REQUIRE(n == 1);
    REQUIRE(edges.count({e.second, e.first}) == 1);
  }
}

TEST_CASE("3MF colours: one base material per distinct colour, each triangle its face's", "[io][3mf]") {
  PolyMesh m = subdivide(shellOf(loadExample("chair")), 1);
  m.faces[0].color = Rgba{1.0f, 0.5f, 0.0f, 0.25f};  // a fourth colour, translucent
  std::string xml = modelXml(m, io::ExportOptions{});
  std::vector<std::string> bases;
  std::regex re("<base name=\"([0-9A-F]{8})\" displaycolor=\"(#[0-9A-F]{8})\"/>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    REQUIRE("#" + (*it)[1].str() == (*it)[2].str());
    bases.push_back((*it)[2]);
  }
  REQUIRE(bases.size() == 4);
  REQUIRE(std::set<std::string>(bases.begin(), bases.end()).size() == 4);
  REQUIRE(bases[0] == "#FF800040");  // 0.5 -> 128, 0.25 -> 64: rounded, not truncated
  std::vector<Triangle> t = triangles(xml);
  REQUIRE(t.size() == analyze(m).triangles);
  REQUIRE(attribute(xml, "object", "pindex") == "0");
  REQUIRE(t[0].material == 0);
  REQUIRE(t[1].material == 0);
  // Every other triangle keeps its face's colour: triangles go face by face, two per quad.
  auto hexOf = [](const Rgba& c) {
    char s[10];
    auto b = [](float x) { return int(std::floor(double(x) * 255.0 + 0.5)); };  // the float 0.7 is 0.69999999: 178
    std::snprintf(s, sizeof s, "#%02X%02X%02X%02X", b(c.r), b(c.g), b(c.b), b(c.a));
    return std::string(s);
  };
  for (size_t f = 0; f < m.faceCount(); ++f) {
    REQUIRE(m.faceSize(f) == 4);
    REQUIRE(bases[t[2 * f].material] == hexOf(m.faces[f].color));
    REQUIRE(t[2 * f + 1].material == t[2 * f].material);
  }
}

TEST_CASE("3MF refuses what it cannot write, with a message", "[io][3mf]") {
  PolyMesh empty;
  io::ExportInput in;
  in.mesh = &empty;
  auto r = io::writeThreeMf(in, io::ExportOptions{});
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.error() == "export: the model is empty");
  PolyMesh cube = shellOf(test::gridOf({{0, 0, 0}}));
  in.mesh = &cube;
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    r = io::writeThreeMf(in, options(bad));
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error() == "export: scale must be a finite number > 0");
  }
  r = io::writeThreeMf(in, options(1e300));  // finite, but no float holds the coordinates
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.error().find("too large for 3MF") != std::string::npos);
  in.mesh = nullptr;
  REQUIRE_FALSE(io::writeThreeMf(in, io::ExportOptions{}).ok());
}
