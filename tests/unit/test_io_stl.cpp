// The STL reader: binary and ASCII told apart by size, +Z up, welding, bad files.
#include <catch2/catch.hpp>

#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

namespace {

std::string stlError(const io::Bytes& b) {
  auto r = io::readStl(b);
  REQUIRE_FALSE(r.ok());
  return r.error();
}
std::string stlError(const std::string& text) { return stlError(bytesOf(text)); }

void putF32(io::Bytes& b, float f) {
  uint8_t x[4];
  std::memcpy(x, &f, 4);
  b.insert(b.end(), x, x + 4);
}

// A binary STL of the given triangles, with the header text given (it may start with "solid").
io::Bytes binaryStl(const std::vector<std::array<glm::vec3, 3>>& tris, const std::string& header = "binary") {
  io::Bytes b(header.begin(), header.end());
  b.resize(80, ' ');
  uint32_t n = uint32_t(tris.size());
  for (int i = 0; i < 4; ++i) b.push_back(uint8_t(n >> (8 * i)));
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) putF32(b, 0.0f);
    for (const glm::vec3& v : t)
      for (int k = 0; k < 3; ++k) putF32(b, v[k]);
    b.push_back(0);
    b.push_back(0);
  }
  return b;
}

const std::vector<std::array<glm::vec3, 3>> kTetra = {{
    {glm::vec3(0, 0, 0), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)},
    {glm::vec3(0, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)},
    {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1)},
    {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)},
}};

}  // namespace

TEST_CASE("STL: a binary file whose header starts with 'solid' is read as binary (size rule)", "[io][stl]") {
  auto r = io::readStl(binaryStl(kTetra, "solid looks like ASCII"));
  INFO((r.ok() ? std::string() : r.error()));
  REQUIRE(r.ok());
  MeshStats s = analyze(*r->mesh);
  CHECK(s.faces == 4);
  CHECK(s.vertices == 4);  // welded
  CHECK(s.closed);
  CHECK(s.oriented);
  CHECK(s.volume == Approx(1.0 / 6));
  for (const FaceData& f : r->mesh->faces) {
    CHECK(f.color == Rgba{});
    CHECK_FALSE(f.smooth);
  }
}

TEST_CASE("STL: +Z up in the file is +Y up in the model", "[io][stl]") {
  auto r = io::readStl(binaryStl({{glm::vec3(0, 0, 5), glm::vec3(1, 0, 5), glm::vec3(0, 2, 5)}}));
  REQUIRE(r.ok());
  for (const glm::dvec3& p : r->mesh->positions) CHECK(p.y == 5.0);
  MeshStats s = analyze(*r->mesh);
  CHECK(s.bboxMin.z == -2.0);  // file +Y is the model's -Z
  auto a = io::readStl(bytesOf("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 5\nvertex 1 0 5\nvertex 0 2 5\nendloop\nendfacet\nendsolid t\n"));
  REQUIRE(a.ok());
  CHECK(a->mesh->positions == r->mesh->positions);
}

TEST_CASE("STL ASCII: several solids, any whitespace, degenerate triangles left out", "[io][stl]") {
  std::string t = "solid a b c\r\n";
  for (const auto& tri : kTetra) {
    t += "  facet normal 0 0 0\n    outer loop\n";
    for (const glm::vec3& v : tri) t += "\tvertex " + std::to_string(v.x) + " " + std::to_string(v.y) + "   " + std::to_string(v.z) + "\n";
    t += "    endloop\n  endfacet\n";
  }
  t += "endsolid a\nsolid second\nfacet normal 0 0 0 outer loop vertex 0 0 0 vertex 0 0 0 vertex 1 1 1 endloop endfacet\nendsolid\n";
  auto r = io::readStl(bytesOf(t));
  INFO((r.ok() ? std::string() : r.error()));
  REQUIRE(r.ok());
  CHECK(r->mesh->faceCount() == 4);
  CHECK(analyze(*r->mesh).closed);
}

TEST_CASE("bad STL files are rejected with the byte or line of the problem", "[io][stl]") {
  io::Bytes ok = binaryStl(kTetra);
  // Truncated binary: names the size it was cut at.
  io::Bytes cut(ok.begin(), ok.end() - 7);
  CHECK_HAS(stlError, cut, "truncated at byte " + std::to_string(cut.size()));
  CHECK_HAS(stlError, io::Bytes(ok.begin(), ok.begin() + 50), "truncated at byte 50");
  // An absurd count in a small file is refused from its size, before anything is allocated.
  io::Bytes absurd = ok;
  for (int i = 0; i < 4; ++i) absurd[80 + size_t(i)] = 0xff;
  CHECK_HAS(stlError, absurd, "4294967295 triangles");
  io::Bytes tail = ok;
  tail.push_back(1);
  CHECK_HAS(stlError, tail, "byte " + std::to_string(ok.size()));
  io::Bytes nan = ok;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + 84 + 50 + 12 + 4, &q, 4);
  CHECK_HAS(stlError, nan, "byte " + std::to_string(84 + 50 + 12));
  // ASCII: the line and what was expected.
  CHECK_HAS(stlError, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\nendloop\n", "line 6: expected a number, found 'endloop'");
  CHECK_HAS(stlError, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 1\n", "line 7: expected 'endloop'");
  CHECK_HAS(stlError, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "expected 'vertex', found the end of the file");
  CHECK_HAS(stlError, "solid x\nendsolid x\n", "no triangles");
  CHECK_HAS(stlError, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", "line 4: expected a number, found 'nan'");
  CHECK_HAS(stlError, std::string("solid x\0facet", 13), "NUL byte");
  CHECK_HAS(stlError, "", "truncated at byte 0");
}
