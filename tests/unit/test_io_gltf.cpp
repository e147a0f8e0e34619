#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;
using Json = nlohmann::json;

static uint32_t u32(const io::Bytes& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

static void checkDoc(const Json& d, const PolyMesh& m, size_t binLength, double scale) {
  REQUIRE(d["asset"]["version"] == "2.0");
  REQUIRE(d["asset"]["generator"] == "Bricklayer");
  REQUIRE(d["scene"] == 0);
  REQUIRE(d["scenes"][0]["nodes"] == Json::array({0}));
  REQUIRE(d["nodes"][0]["mesh"] == 0);
  REQUIRE(d["meshes"].size() == 1);
  std::set<std::tuple<float, float, float, float>> colours;
  for (const FaceData& f : m.faces) colours.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  const Json& prims = d["meshes"][0]["primitives"];
  REQUIRE(prims.size() == colours.size());
  REQUIRE(d["materials"].size() == colours.size());
  REQUIRE(d["buffers"][0]["byteLength"].get<size_t>() == binLength);
  REQUIRE(binLength % 4 == 0);
  const Json& pos = d["accessors"][prims[0]["attributes"]["POSITION"].get<int>()];
  REQUIRE(pos["type"] == "VEC3");
  REQUIRE(pos["componentType"] == 5126);
  MeshStats s = analyze(m);
  for (int k = 0; k < 3; ++k) {
    REQUIRE(pos["min"][k].get<double>() == Approx(s.bboxMin[k] * scale));
    REQUIRE(pos["max"][k].get<double>() == Approx(s.bboxMax[k] * scale));
  }
  size_t indexCount = 0;
  for (const Json& p : prims) {
    REQUIRE(p["attributes"].contains("NORMAL"));
    indexCount += d["accessors"][p["indices"].get<int>()]["count"].get<size_t>();
  }
  REQUIRE(indexCount == 3 * s.triangles);
  for (const Json& bv : d["bufferViews"]) {
    REQUIRE(bv["byteOffset"].get<size_t>() % 4 == 0);
    if (bv.contains("byteStride")) REQUIRE(bv["target"] == 34962);
  }
}

TEST_CASE("GLB structure: header, chunks, one mesh, a primitive per colour", "[io][gltf]") {
  PolyMesh m = subdivide(shellOf(loadExample("spaceship")), 1);
  auto f = write(&io::writeGlb, &m, nullptr, 2.0, "ship")[0];
  REQUIRE(f.name == "ship.glb");
  const io::Bytes& b = f.bytes;
  REQUIRE(b.size() % 4 == 0);
  REQUIRE(u32(b, 0) == 0x46546C67);
  REQUIRE(u32(b, 4) == 2);
  REQUIRE(u32(b, 8) == b.size());
  const uint32_t jsonLen = u32(b, 12);
  REQUIRE(u32(b, 16) == 0x4E4F534A);
  REQUIRE(jsonLen % 4 == 0);
  Json d = Json::parse(std::string(b.begin() + 20, b.begin() + 20 + jsonLen));
  const size_t binAt = 20 + jsonLen;
  const uint32_t binLen = u32(b, binAt);
  REQUIRE(u32(b, binAt + 4) == 0x004E4942);
  REQUIRE(binAt + 8 + binLen == b.size());
  checkDoc(d, m, binLen, 2.0);
  REQUIRE_FALSE(d["buffers"][0].contains("uri"));
}

TEST_CASE(".gltf embeds the buffer as a base64 data URI", "[io][gltf]") {
  PolyMesh m = shellOf(loadExample("chair"));
  auto f = write(&io::writeGltf, &m, nullptr, 1.0, "chair")[0];
  REQUIRE(f.name == "chair.gltf");
  Json d = Json::parse(textOf(f.bytes));
  const std::string uri = d["buffers"][0]["uri"];
  const std::string prefix = "data:application/octet-stream;base64,";
  REQUIRE(uri.rfind(prefix, 0) == 0);
  const size_t b64 = uri.size() - prefix.size();
  REQUIRE(b64 % 4 == 0);
  checkDoc(d, m, d["buffers"][0]["byteLength"].get<size_t>(), 1.0);
  REQUIRE(b64 / 4 * 3 == d["buffers"][0]["byteLength"].get<size_t>() + (3 - d["buffers"][0]["byteLength"].get<size_t>() % 3) % 3);
}

TEST_CASE("glTF: transparent colours blend, small meshes use 16-bit indices", "[io][gltf]") {
  CubeGrid g;
  Cube c;
  c.faces[Top].color.a = 0.5f;
  g.put(c);
  PolyMesh m = shellOf(g);
  auto f = write(&io::writeGltf, &m)[0];
  Json d = Json::parse(textOf(f.bytes));
  int blend = 0;
  for (const Json& mat : d["materials"]) blend += mat.value("alphaMode", "") == "BLEND";
  REQUIRE(blend == 1);
  REQUIRE(d["accessors"][2]["componentType"] == 5123);
}
