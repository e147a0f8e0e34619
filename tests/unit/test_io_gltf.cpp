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

// ---- import ----

namespace {

io::Bytes glbOf(const Json& doc, const io::Bytes& bin) {
  std::string json = doc.dump();
  while (json.size() % 4) json += ' ';
  io::Bytes b;
  auto put = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
  };
  io::Bytes padded = bin;
  while (padded.size() % 4) padded.push_back(0);
  put(0x46546C67);
  put(2);
  put(uint32_t(12 + 8 + json.size() + (padded.empty() ? 0 : 8 + padded.size())));
  put(uint32_t(json.size()));
  put(0x4E4F534A);
  b.insert(b.end(), json.begin(), json.end());
  if (!padded.empty()) {
    put(uint32_t(padded.size()));
    put(0x004E4942);
    b.insert(b.end(), padded.begin(), padded.end());
  }
  return b;
}

// Our own GLB of a model, taken apart: its JSON and its BIN chunk.
std::pair<Json, io::Bytes> glbParts(const PolyMesh& m) {
  io::Bytes b = write(&io::writeGlb, &m)[0].bytes;
  const uint32_t jsonLen = u32(b, 12);
  Json d = Json::parse(std::string(b.begin() + 20, b.begin() + 20 + jsonLen));
  return {d, io::Bytes(b.begin() + 28 + jsonLen, b.end())};
}

// A tetrahedron by hand: float positions, u8 indices, COLOR_0 as normalized u8 RGBA.
std::pair<Json, io::Bytes> tetraParts() {
  io::Bytes bin;
  const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint8_t* p = reinterpret_cast<const uint8_t*>(pos);
  bin.insert(bin.end(), p, p + sizeof pos);
  const uint8_t idx[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  bin.insert(bin.end(), idx, idx + 12);
  const uint8_t col[] = {255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255, 0, 0, 255, 255};
  bin.insert(bin.end(), col, col + 16);
  Json d = {{"asset", {{"version", "2.0"}}},
            {"scene", 0},
            {"scenes", {{{"nodes", {0}}}}},
            {"nodes", {{{"mesh", 0}}}},
            {"buffers", {{{"byteLength", bin.size()}}}},
            {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                             {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 12}},
                             {{"buffer", 0}, {"byteOffset", 60}, {"byteLength", 16}}}},
            {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                           {{"bufferView", 1}, {"componentType", 5121}, {"count", 12}, {"type", "SCALAR"}},
                           {{"bufferView", 2}, {"componentType", 5121}, {"normalized", true}, {"count", 4}, {"type", "VEC4"}}}},
            {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"COLOR_0", 2}}}, {"indices", 1}}}}}}}};
  return {d, bin};
}

std::string gltfError(const io::Bytes& b) {
  auto r = io::readGltf(b);
  REQUIRE_FALSE(r.ok());
  return r.error();
}
std::string glbError(const io::Bytes& b) {
  auto r = io::readGlb(b);
  REQUIRE_FALSE(r.ok());
  return r.error();
}

}  // namespace

TEST_CASE("glTF import: node transforms (TRS under a parent, a mirroring matrix) are applied", "[io][gltf][import]") {
  PolyMesh m = shellOf(loadExample("chair"));
  MeshStats want = analyze(m);
  auto [d, bin] = glbParts(m);
  d["scenes"][0]["nodes"] = {1};
  d["nodes"] = {{{"mesh", 0}, {"scale", {2, 2, 2}}}, {{"children", {0}}, {"translation", {10, 0, 0}}}};
  auto r = io::readGlb(glbOf(d, bin));
  INFO((r.ok() ? std::string() : r.error()));
  REQUIRE(r.ok());
  MeshStats got = analyze(*r->mesh);
  CHECK(got.bboxMin.x == Approx(2 * want.bboxMin.x + 10));
  CHECK(got.bboxMax.y == Approx(2 * want.bboxMax.y));
  CHECK(got.volume == Approx(8 * want.volume));

  // Mirrored in x by a matrix: the faces are turned round, so the volume stays positive.
  d["scenes"][0]["nodes"] = {0};
  d["nodes"] = {{{"mesh", 0}, {"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}};
  r = io::readGlb(glbOf(d, bin));
  REQUIRE(r.ok());
  got = analyze(*r->mesh);
  CHECK(got.bboxMax.x == Approx(-want.bboxMin.x));
  CHECK(got.volume == Approx(want.volume));
  CHECK(got.oriented);
}

TEST_CASE("glTF import: linear baseColorFactor and COLOR_0 become the editor's sRGB colours", "[io][gltf][import]") {
  auto [d, bin] = tetraParts();
  auto r = io::readGlb(glbOf(d, bin));
  INFO((r.ok() ? std::string() : r.error()));
  REQUIRE(r.ok());
  REQUIRE(r->mesh->faceCount() == 4);
  CHECK(analyze(*r->mesh).closed);
  CHECK(analyze(*r->mesh).volume == Approx(1.0 / 6));
  // Faces with corners 0, 1, 2 only are red; the others average two red corners and a blue one.
  size_t red = 0;
  for (const FaceData& f : r->mesh->faces) {
    if (f.color.r == 1.0f && f.color.b == 0.0f) {
      ++red;
    } else {
      CHECK(f.color.r == Approx(1.055 * std::pow(2.0 / 3, 1 / 2.4) - 0.055).margin(1e-6));
      CHECK(f.color.b == Approx(1.055 * std::pow(1.0 / 3, 1 / 2.4) - 0.055).margin(1e-6));
    }
  }
  CHECK(red == 1);
  // A material's factor multiplies; 0.214041 linear is the editor's grey 0.5.
  d["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.214041, 0.214041, 0.214041, 0.5}}}}}};
  d["meshes"][0]["primitives"][0]["material"] = 0;
  d["meshes"][0]["primitives"][0]["attributes"].erase("COLOR_0");
  r = io::readGlb(glbOf(d, bin));
  REQUIRE(r.ok());
  for (const FaceData& f : r->mesh->faces) {
    CHECK(f.color.r == Approx(0.5).margin(1e-5));
    CHECK(f.color.a == 0.5f);
  }
  // No indices: every three vertices are a triangle.
  d["meshes"][0]["primitives"][0].erase("indices");
  d["accessors"][0]["count"] = 3;
  r = io::readGlb(glbOf(d, bin));
  REQUIRE(r.ok());
  CHECK(r->mesh->faceCount() == 1);
}

TEST_CASE("bad glTF files are rejected with a message (byte offsets for the GLB container)", "[io][gltf][import]") {
  auto [d, bin] = tetraParts();
  io::Bytes glb = glbOf(d, bin);
  REQUIRE(io::readGlb(glb).ok());
  // Truncated: the header's length no longer fits.
  CHECK_HAS(glbError, io::Bytes(glb.begin(), glb.end() - 5), "truncated at byte " + std::to_string(glb.size() - 5));
  CHECK_HAS(glbError, io::Bytes(glb.begin(), glb.begin() + 7), "truncated at byte 7");
  io::Bytes magic = glb;
  magic[3] = 'X';
  CHECK_HAS(glbError, magic, "magic is 'glTX'");
  io::Bytes version = glb;
  version[4] = 1;
  CHECK_HAS(glbError, version, "byte 4: version 1");
  io::Bytes jsonLen = glb;
  jsonLen[14] = 0x7f;  // an absurd JSON chunk length
  CHECK_HAS(glbError, jsonLen, "chunk header at byte 12");
  io::Bytes binType = glb;
  const size_t binAt = 20 + u32(glb, 12);
  binType[binAt + 4] = 'X';
  CHECK_HAS(glbError, binType, "chunk header at byte " + std::to_string(binAt));
  // JSON: tinygltf's own text.
  CHECK_HAS(gltfError, bytesOf("{\"asset\": {\"version\": \"2.0\"}, "), "gltf: ");
  CHECK_HAS(gltfError, bytesOf("not json"), "gltf: ");
  // External files are never read.
  Json ext = d;
  ext["buffers"][0]["uri"] = "model.bin";
  std::string text = ext.dump();
  CHECK_HAS(gltfError, bytesOf(text), "external files are not read");
  Json img = d;
  img["images"] = {{{"uri", "/etc/passwd"}}};
  img["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAAA";
  img["buffers"][0]["byteLength"] = 3;
  CHECK_HAS(gltfError, bytesOf(img.dump()), "gltf: ");  // the accessors no longer fit; the image is never opened
  // Absurd counts and indices, checked against the buffer views.
  Json count = d;
  count["accessors"][1]["count"] = 4000000000u;
  CHECK_HAS(glbError, glbOf(count, bin), "gltf: ");
  count["accessors"][1]["count"] = 15;
  CHECK_HAS(glbError, glbOf(count, bin), "run past the end of its buffer view");
  io::Bytes badIndex = bin;
  badIndex[48] = 9;
  CHECK_HAS(glbError, glbOf(d, badIndex), "index 9 is out of range (4 vertices)");
  Json cycle = d;
  cycle["nodes"] = {{{"mesh", 0}, {"children", {0}}}};
  CHECK_HAS(glbError, glbOf(cycle, bin), "node 0 is reached twice");
  Json noScene = d;
  noScene.erase("scenes");
  noScene.erase("scene");
  CHECK_HAS(glbError, glbOf(noScene, bin), "no scene");
  Json points = d;
  points["meshes"][0]["primitives"][0]["mode"] = 0;
  CHECK_HAS(glbError, glbOf(points, bin), "no triangles");
}
