// FBX 7.4 binary structure: header, records that nest within their parents' end offsets,
// the top-level records three.js and Blender read, the footer. (Its content is checked by
// three.js's FBXLoader in tests/exports/check-fbx.mjs.)
#include <catch2/catch.hpp>

#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

namespace {

uint32_t u32At(const io::Bytes& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// Walks the records from `at` to `end` (a null record ends a list); gives the names at this level.
std::vector<std::string> walk(const io::Bytes& b, size_t at, size_t end, int depth = 0) {
  std::vector<std::string> names;
  while (at + 13 <= end) {
    const uint32_t recordEnd = u32At(b, at), propLen = u32At(b, at + 8);
    const size_t nameLen = b[at + 12];
    if (recordEnd == 0) {
      REQUIRE(at + 13 == end);  // the null record closes the list
      return names;
    }
    REQUIRE(recordEnd > at);
    REQUIRE(recordEnd <= end);
    names.emplace_back(b.begin() + long(at) + 13, b.begin() + long(at + 13 + nameLen));
    const size_t children = at + 13 + nameLen + propLen;
    REQUIRE(children <= recordEnd);
    if (children < recordEnd) walk(b, children, recordEnd, depth + 1);
    at = recordEnd;
  }
  REQUIRE(depth == 0);
  return names;
}

}  // namespace

TEST_CASE("FBX: 7.4 header, nested records, top-level records, footer", "[io][fbx]") {
  PolyMesh m = subdivide(shellOf(loadExample("spaceship")), 1);
  auto f = write(&io::writeFbx, &m, nullptr, 1.0, "ship")[0];
  REQUIRE(f.name == "ship.fbx");
  const io::Bytes& b = f.bytes;
  const std::string head("Kaydara FBX Binary  \0\x1a\0", 23);
  REQUIRE(std::string(b.begin(), b.begin() + 23) == head);
  REQUIRE(u32At(b, 23) == 7400);
  // Footer: ... version, 120 zero bytes, 16 magic bytes.
  const uint8_t magic[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e, 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
  REQUIRE(std::memcmp(b.data() + b.size() - 16, magic, 16) == 0);
  REQUIRE(u32At(b, b.size() - 16 - 120 - 4) == 7400);
  REQUIRE((b.size() - 140) % 16 == 0);  // the padding aligns what follows it to 16 bytes
  // The top-level records end at the null record before the footer (160 bytes + 1..16 of padding).
  size_t at = 27, last = 0;
  while (u32At(b, at) != 0) {
    last = at;
    at = u32At(b, at);
  }
  const size_t footer = b.size() - (at + 13);
  REQUIRE(footer > 160);
  REQUIRE(footer <= 176);
  std::vector<std::string> names = walk(b, 27, at + 13);
  CHECK(names == std::vector<std::string>{"FBXHeaderExtension", "FileId", "CreationTime", "Creator", "GlobalSettings",
                                          "Definitions", "Objects", "Connections"});
  CHECK(last > 27);
}

TEST_CASE("FBX: the up option turns the positions and says so", "[io][fbx]") {
  PolyMesh m = shellOf(loadExample("chair"));
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  auto y = io::writeFbx(in, o);
  o.up = io::UpAxis::Z;
  auto z = io::writeFbx(in, o);
  REQUIRE(y.ok());
  REQUIRE(z.ok());
  // "UpAxis" is followed by its type strings and then 'I' and the value.
  auto upAxis = [](const io::Bytes& b) {
    const std::string s(b.begin(), b.end());
    size_t p = s.find("UpAxis");
    REQUIRE(p != std::string::npos);
    p = s.find("Integer", p);
    REQUIRE(p != std::string::npos);
    size_t i = s.find('I', p + 7 + 4 + 1);  // after "Integer", the empty flags string ('S' + 4-byte length)
    int32_t v;
    std::memcpy(&v, s.data() + i + 1, 4);
    return v;
  };
  CHECK(upAxis((*y)[0].bytes) == 1);
  CHECK(upAxis((*z)[0].bytes) == 2);
}

TEST_CASE("FBX: material colours are sRGB by default, linear when asked (Blender)", "[io][fbx]") {
  PolyMesh m = shellOf(loadExample("chair"));
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  auto srgb = io::writeFbx(in, o);
  o.linearColours = true;
  auto linear = io::writeFbx(in, o);
  REQUIRE(srgb.ok());
  REQUIRE(linear.ok());
  // Each Material's P70 "DiffuseColor", "Color", "", "A" is followed by three 'D' doubles.
  auto diffuseColours = [](const io::Bytes& b) {
    const std::string s(b.begin(), b.end());
    const std::string flagsA("S\x01\x00\x00\x00" "A", 6);
    std::vector<double> values;
    for (size_t p = s.find("DiffuseColor"); p != std::string::npos; p = s.find("DiffuseColor", p + 1)) {
      size_t at = s.find(flagsA, p);
      REQUIRE(at != std::string::npos);
      at += flagsA.size();
      for (int k = 0; k < 3; ++k, at += 9) {
        REQUIRE(s[at] == 'D');
        double v;
        std::memcpy(&v, s.data() + at + 1, 8);
        values.push_back(v);
      }
    }
    return values;
  };
  const std::vector<double> a = diffuseColours((*srgb)[0].bytes), b = diffuseColours((*linear)[0].bytes);
  REQUIRE(a.size() >= 3);
  REQUIRE(a.size() == b.size());
  bool someDiffer = false;
  for (size_t i = 0; i < a.size(); ++i) {
    const double expected = a[i] <= 0.04045 ? a[i] / 12.92 : std::pow((a[i] + 0.055) / 1.055, 2.4);
    CHECK(b[i] == Approx(expected).margin(1e-9));
    someDiffer = someDiffer || std::abs(a[i] - b[i]) > 1e-3;
  }
  CHECK(someDiffer);  // the chair has colours between black and white
}
