// Textures and materials (issue 29): the atlas (PNG in and out, refusals), tile coordinates and
// their mirror images, the editor's commands with undo, and BRL type 1.2.
#include <catch2/catch.hpp>

#include <random>

#include "core/base64.h"
#include "core/look/atlas.h"
#include "core/look/materials.h"
#include "editor_test_util.h"
#include "io/format.h"

#define TINYOBJLOADER_USE_DOUBLE  // as src/io/obj.cpp, which compiles tinyobjloader
#include <tiny_obj_loader.h>

using namespace bl;
using namespace bl::test;

namespace {
// A PNG of w x h pixels, each (x, y, x ^ y, 255), through the encoder the editor writes with.
std::vector<uint8_t> testPng(int w, int h) {
  TextureAtlas a;
  a.width = w;
  a.height = h;
  a.rgba.resize(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = a.pixel(x, y);
      p[0] = uint8_t(x);
      p[1] = uint8_t(y);
      p[2] = uint8_t(x ^ y);
      p[3] = 255;
    }
  return a.pngBytes();
}

std::string pngArg(int w, int h) { return base64Encode(testPng(w, h)); }

Json face(int x, int y, int z, const char* dir) { return Json::array({x, y, z, dir}); }
}  // namespace

TEST_CASE("base64 both ways, and what is not base64", "[look]") {
  std::mt19937 rng(5);
  for (size_t n = 0; n < 40; ++n) {
    std::vector<uint8_t> b(n);
    for (auto& x : b) x = uint8_t(rng());
    const Result<std::vector<uint8_t>> back = base64Decode(base64Encode(b));
    REQUIRE(back.ok());
    CHECK(back.value() == b);
  }
  CHECK(base64Encode(std::vector<uint8_t>{'M', 'a', 'n'}) == "TWFu");
  CHECK(base64Encode(std::vector<uint8_t>{'M'}) == "TQ==");
  CHECK_FALSE(base64Decode("TQ=").ok());
  CHECK_FALSE(base64Decode("T*Fu").ok());
  CHECK_FALSE(base64Decode("TQ==TWFu").ok());
}

TEST_CASE("an atlas from a PNG keeps its pixels and bytes; bad images are refused with a message", "[look]") {
  const std::vector<uint8_t> png = testPng(64, 32);
  Result<TextureAtlas> a = atlasFromPng(png.data(), png.size(), 16);
  REQUIRE(a.ok());
  CHECK(a->columns() == 4);
  CHECK(a->rows() == 2);
  CHECK(a->pixel(37, 21)[0] == 37);
  CHECK(a->pixel(37, 21)[1] == 21);
  CHECK(a->pixel(37, 21)[2] == (37 ^ 21));
  CHECK(a->pngBytes() == png);  // unchanged: the bytes it came from
  CHECK(a->holds(FaceTile{3, 1}));
  CHECK_FALSE(a->holds(FaceTile{4, 0}));
  CHECK_FALSE(a->holds(FaceTile{}));

  auto refused = [](const std::vector<uint8_t>& bytes, int tileSize) {
    Result<TextureAtlas> r = atlasFromPng(bytes.data(), bytes.size(), tileSize);
    REQUIRE_FALSE(r.ok());
    return r.error();
  };
  CHECK(refused({'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0}, 16).find("not a PNG") != std::string::npos);
  CHECK(refused(std::vector<uint8_t>(png.begin(), png.begin() + png.size() / 2), 16).find("broken PNG") != std::string::npos);
  CHECK(refused(std::vector<uint8_t>(png.begin(), png.begin() + 20), 16).find("broken PNG") != std::string::npos);
  CHECK(refused(png, 24).find("do not divide") != std::string::npos);
  CHECK(refused(png, 3).find("4 to 64") != std::string::npos);
  CHECK(refused(testPng(4112, 16), 16).find("at most 4096 x 4096") != std::string::npos);
  std::mt19937 rng(8);
  for (int i = 0; i < 200; ++i) {  // random damage: a message or an atlas, never a crash
    std::vector<uint8_t> b = png;
    for (int k = 0; k < 4; ++k) b[8 + rng() % (b.size() - 8)] = uint8_t(rng());
    Result<TextureAtlas> r = atlasFromPng(b.data(), b.size(), 16);
    if (r.ok()) CHECK(r->rgba.size() == size_t(r->width) * size_t(r->height) * 4);
    else CHECK_FALSE(r.error().empty());
  }
  CHECK_FALSE(blankAtlas(300, 1, 16).ok());
  Result<TextureAtlas> blank = blankAtlas(2, 3, 8);
  REQUIRE(blank.ok());
  CHECK(blank->width == 16);
  CHECK(blank->height == 24);
  // Encoded, it reads back the same.
  const std::vector<uint8_t> encoded = blank->pngBytes();
  Result<TextureAtlas> again = atlasFromPng(encoded.data(), encoded.size(), 8);
  REQUIRE(again.ok());
  CHECK(again->samePixels(*blank));
}

TEST_CASE("tile coordinates turn counter-clockwise and mirror; a reflection twice gives the tile back", "[look]") {
  float u, v;
  FaceTile t{0, 0, 0, false};
  tileCoords(t, 0, 0, u, v);  // the face's bottom left shows the tile's bottom left
  CHECK(u == 0.0f);
  CHECK(v == 1.0f);
  t.rotation = 1;  // a quarter turn counter-clockwise: the tile's bottom left is now at the face's bottom right
  tileCoords(t, 1, 0, u, v);
  CHECK(u == Approx(0.0f));
  CHECK(v == Approx(1.0f));
  t = {0, 0, 0, true};  // mirrored: the tile's bottom left at the face's bottom right
  tileCoords(t, 1, 0, u, v);
  CHECK(u == Approx(0.0f));
  CHECK(v == Approx(1.0f));
  for (int dir = 0; dir < kDirCount; ++dir)
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < 8; ++k) {
        const FaceTile tile{2, 1, uint8_t(k & 3), k >= 4};
        glm::ivec3 n = dirNormal(dir);
        n[axis] = -n[axis];
        const FaceTile once = reflectedTile(tile, dir, axis);
        CHECK(once.mirror != tile.mirror);  // a reflection always mirrors the image
        CHECK(reflectedTile(once, dirFromNormal(n), axis) == tile);
      }
  // Upright side faces reflected left-right show the tile mirrored, unturned.
  CHECK(reflectedTile(FaceTile{1, 1, 0, false}, Front, 0) == FaceTile{1, 1, 0, true});
}

TEST_CASE("loadTexture, newTexture: one undo step each; a bad image changes nothing", "[look][editor]") {
  Editor e;
  CHECK(e.atlas() == nullptr);
  const uint64_t look0 = e.lookRevision();
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(64, 32)}, {"tileSize", 16}});
  REQUIRE(e.atlas());
  CHECK(e.atlas()->columns() == 4);
  CHECK(e.lookRevision() != look0);
  CHECK_FALSE(e.atlasRowsSince(look0).has_value());  // replaced: upload it whole
  CHECK(failure(e, {{"op", "loadTexture"}, {"png", "bm90IGEgcG5n"}}).find("not a PNG") != std::string::npos);
  CHECK(failure(e, {{"op", "loadTexture"}, {"png", pngArg(64, 32)}, {"tileSize", 12}}).find("do not divide") != std::string::npos);
  CHECK(failure(e, {{"op", "loadTexture"}, {"png", "%%%"}}).find("base64") != std::string::npos);
  CHECK(failure(e, {{"op", "loadTexture"}, {"path", "a.png"}}).find("command-line") != std::string::npos);
  CHECK(e.atlas()->columns() == 4);
  ok(e, {{"op", "newTexture"}, {"columns", 2}, {"rows", 2}, {"tileSize", 8}});
  CHECK(e.atlas()->width == 16);
  REQUIRE(e.undo());
  CHECK(e.atlas()->width == 64);
  REQUIRE(e.undo());
  CHECK(e.atlas() == nullptr);
  REQUIRE(e.redo());
  CHECK(e.atlas()->width == 64);
  ok(e, {{"op", "new"}});
  CHECK(e.atlas() == nullptr);  // a new model has no texture
  REQUIRE(e.undo());
  CHECK(e.atlas()->width == 64);
}

TEST_CASE("faces take tiles and materials through setFaces, the next cube, paint, fill and the eyedropper", "[look][editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 3}});
  CHECK(failure(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"tile", {0, 0}}}).find("no texture") != std::string::npos);
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(64, 32)}});
  CHECK(failure(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"tile", {4, 0}}}).find("outside the atlas") != std::string::npos);
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"tile", {3, 1}}, {"tileRotation", 2}, {"tileMirror", true}});
  const FaceAttr& top = e.grid().find({0, 0, 0})->faces[Top];
  CHECK(top.tile == FaceTile{3, 1, 2, true});
  CHECK(failure(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"material", "gold"}}).find("no material") != std::string::npos);
  ok(e, {{"op", "defineMaterial"}, {"name", "gold"}, {"preset", "metal"}, {"baseColor", {1.0, 0.8, 0.2, 1.0}}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"material", "gold"}});
  const MaterialId gold = e.materials().idOf("gold");
  CHECK(e.grid().find({0, 0, 0})->faces[Top].material == gold);
  CHECK(e.materials().find(gold)->metallic == 1.0f);
  // The shell's faces carry them to the surface and every mesh.
  bool seen = false;
  for (const FaceData& d : e.displayMesh().faces) seen |= d.tile == FaceTile{3, 1, 2, true} && d.material == gold;
  CHECK(seen);
  // The eyedropper takes tile and material; the next cube and the brush use them.
  Json picked = ok(e, {{"op", "pickColor"}, {"face", face(0, 0, 0, "top")}});
  CHECK(picked["tile"] == Json::array({3, 1}));
  CHECK(picked["material"] == "gold");
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 1}, {"z", 0}});
  CHECK(e.grid().find({0, 1, 0})->faces[Front].tile == FaceTile{3, 1, 2, true});
  CHECK(e.grid().find({0, 1, 0})->faces[Front].material == gold);
  ok(e, {{"op", "paint"}, {"faces", {face(2, 0, 0, "front")}}, {"tile", {1, 0}}, {"material", nullptr}});
  CHECK(e.grid().find({2, 0, 0})->faces[Front].tile == FaceTile{1, 0, 0, false});
  CHECK(e.grid().find({2, 0, 0})->faces[Front].material == kNoMaterial);
  // Extrude: the new cube takes the next cube's attributes, as it takes its colour.
  ok(e, {{"op", "extrude"}, {"faces", {face(2, 0, 0, "right")}}});
  CHECK(e.grid().find({3, 0, 0})->faces[Top].tile == FaceTile{3, 1, 2, true});
  // Mirror: the copy shows the mirror image.
  ok(e, {{"op", "mirror"}, {"axis", "x"}, {"cubes", {{0, 1, 0}}}, {"plane", 0}});
  const FaceAttr& mirroredFront = e.grid().find({-1, 1, 0})->faces[Front];
  CHECK(mirroredFront.tile == reflectedTile(FaceTile{3, 1, 2, true}, Front, 0));
  CHECK(mirroredFront.tile.mirror == false);
}

TEST_CASE("deleteMaterial: its faces use none, and undo gives both back exactly", "[look][editor]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  ok(e, {{"op", "defineMaterial"}, {"name", "lamp"}, {"preset", "emit"}});
  ok(e, {{"op", "defineMaterial"}, {"name", "glass"}, {"preset", "glass"}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top"), face(1, 0, 0, "top")}}, {"material", "lamp"}});
  const CubeGrid before = e.grid();
  const MaterialLibrary library = e.materials();
  Json r = ok(e, {{"op", "deleteMaterial"}, {"name", "lamp"}});
  CHECK(r["faces"] == 2);
  CHECK(e.materials().idOf("lamp") == kNoMaterial);
  CHECK(e.grid().find({1, 0, 0})->faces[Top].material == kNoMaterial);
  CHECK(failure(e, {{"op", "deleteMaterial"}, {"name", "lamp"}}).find("no material") != std::string::npos);
  REQUIRE(e.undo());
  CHECK(e.grid().sameModel(before));
  CHECK(e.materials() == library);
  // Changing a material keeps its id; the same values again change nothing.
  const MaterialId glass = e.materials().idOf("glass");
  ok(e, {{"op", "defineMaterial"}, {"name", "glass"}, {"roughness", 0.2}});
  CHECK(e.materials().idOf("glass") == glass);
  CHECK(e.materials().find(glass)->roughness == Approx(0.2f));
  CHECK(e.materials().find(glass)->transmission == 1.0f);
  const size_t steps = e.history().size();
  ok(e, {{"op", "defineMaterial"}, {"name", "glass"}, {"roughness", 0.2}});
  CHECK(e.history().size() == steps);
  CHECK(failure(e, {{"op", "defineMaterial"}, {"name", "bad name"}}).find("letters") != std::string::npos);
  CHECK(failure(e, {{"op", "defineMaterial"}, {"name", "x"}, {"metallic", 2}}).find("metallic") != std::string::npos);
  CHECK(failure(e, {{"op", "defineMaterial"}, {"name", "x"}, {"preset", "wood"}}).find("unknown") != std::string::npos);
}

TEST_CASE("paintPixels: a stroke over several calls is one undo step, undone exactly", "[look][editor]") {
  Editor e;
  CHECK(failure(e, {{"op", "paintPixels"}, {"tile", {0, 0}}, {"pixels", Json::array()}}).find("no texture") != std::string::npos);
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(64, 32)}});
  const std::vector<uint8_t> original = e.atlas()->rgba;
  const uint64_t look = e.lookRevision();
  ok(e, {{"op", "paintPixels"}, {"tile", {1, 1}}, {"pixels", {{0, 0, {1, 0, 0, 1}}, {3, 2, {0, 1, 0, 1}}}}});
  ok(e, {{"op", "paintPixels"}, {"tile", {1, 1}}, {"pixels", {{0, 0, {0, 0, 1, 1}}, {15, 15, {1, 1, 1, 0.5}}}}, {"continue", true}});
  const uint8_t* p = e.atlas()->pixel(16, 16);
  CHECK((p[0] == 0 && p[1] == 0 && p[2] == 255 && p[3] == 255));
  CHECK(e.atlas()->pixel(31, 31)[3] == 128);
  CHECK(e.atlas()->png.empty());  // no longer the file's bytes
  const auto rows = e.atlasRowsSince(look);
  REQUIRE(rows.has_value());
  CHECK(rows->first == 16);
  CHECK(rows->second == 32);
  CHECK(e.undoLabel() == "Paint pixels in tile [1, 1]");
  REQUIRE(e.undo());
  CHECK(e.atlas()->rgba == original);
  REQUIRE(e.redo());
  CHECK(e.atlas()->pixel(16, 16)[2] == 255);
  CHECK(failure(e, {{"op", "paintPixels"}, {"tile", {1, 1}}, {"pixels", {{16, 0, {1, 0, 0, 1}}}}}).find("outside the 16-pixel tile") != std::string::npos);
  CHECK(failure(e, {{"op", "paintPixels"}, {"tile", {9, 1}}, {"pixels", Json::array()}}).find("outside the atlas") != std::string::npos);
}

TEST_CASE("BRL type 1.2 keeps the texture, materials, tiles and materials of faces, and round-trips byte for byte", "[look][io][brl]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"ny", 2}});
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(32, 32)}, {"tileSize", 8}});
  ok(e, {{"op", "defineMaterial"}, {"name", "steel"}, {"preset", "metal"}});
  ok(e, {{"op", "defineMaterial"}, {"name", "neon"}, {"preset", "emit"}, {"emissive", {0.2, 1.0, 0.4}}});
  ok(e, {{"op", "deleteMaterial"}, {"name", "steel"}});  // ids with a gap
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "front"), face(1, 1, 0, "top")}}, {"tile", {3, 2}}, {"tileRotation", 3}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(1, 1, 0, "top"), face(0, 1, 0, "left")}}, {"material", "neon"}});
  const io::FileFormat* brl = io::formatById("brl");
  auto write = [&](const CubeGrid& cubes, const PolyMesh& mesh, const TextureAtlas* atlas, const MaterialLibrary& materials) {
    io::ExportInput in;
    in.cubes = &cubes;
    in.mesh = &mesh;
    in.atlas = atlas;
    in.materials = &materials;
    auto files = brl->write(in, io::ExportOptions());
    REQUIRE(files.ok());
    return files->front().bytes;
  };
  const io::Bytes text = write(e.grid(), e.baseMesh(), e.atlas(), e.materials());
  CHECK(std::string(text.begin(), text.begin() + 60).find("type 1.2") != std::string::npos);
  Result<io::LoadedModel> back = brl->read(text);
  REQUIRE(back.ok());
  REQUIRE(back->cubes);
  CHECK(back->cubes->sameModel(e.grid()));
  REQUIRE(back->atlas);
  CHECK(back->atlas->samePixels(*e.atlas()));
  CHECK(back->materials == e.materials());
  CHECK(write(*back->cubes, e.baseMesh(), &*back->atlas, back->materials) == text);
  // A model without any of it stays type 1.
  Editor plain;
  ok(plain, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}});
  const io::Bytes plainText = write(plain.grid(), plain.baseMesh(), plain.atlas(), plain.materials());
  CHECK(std::string(plainText.begin(), plainText.end()).find("type 1\n") != std::string::npos);
}

TEST_CASE("bad type 1.2 records are refused with their line", "[look][io][brl]") {
  const io::FileFormat* brl = io::formatById("brl");
  auto error = [&](const std::string& text) {
    Result<io::LoadedModel> r = brl->read(io::Bytes(text.begin(), text.end()));
    REQUIRE_FALSE(r.ok());
    return r.error();
  };
  const std::string faces = " 0.8 0.8 0.8 1 1 1 1 1 0.8 0.8 0.8 1 1 1 1 1 0.8 0.8 0.8 1 1 1 1 1 0.8 0.8 0.8 1 1 1 1 1 0.8 0.8 0.8 1 1 1 1 1 0.8 0.8 0.8 1 1 1 1 1";
  CHECK(error("type 1.1\ncube 0 0 0" + faces + " look 0 1 1 0 0 0\n").find("needs a file of type 1.2") != std::string::npos);
  CHECK(error("type 1.2\ncube 0 0 0" + faces + " look 0 1 1 0 0 7\n").find("does not define") != std::string::npos);
  CHECK(error("type 1.2\ncube 0 0 0" + faces + " look 6 1 1 0 0 0\n").find("0 to 5") != std::string::npos);
  CHECK(error("type 1.2\ncube 0 0 0" + faces + " look 0 1 -1 0 0 0\n").find("both -1") != std::string::npos);
  CHECK(error("type 1.2\ntexture 16 bm90IGEgcG5n\n").find("line 2: texture: not a PNG") != std::string::npos);
  CHECK(error("type 1.2\nmaterial 1 a 1 1 1 1 0 0.5 0 0 0 1\n").find("11 numbers") != std::string::npos);
  CHECK(error("type 1.2\nmaterial 1 a 1 1 1 1 2 0.5 0 0 0 1 0\n").find("outside [0, 1]") != std::string::npos);
  CHECK(error("type 1.2\nmaterial 1 a 1 1 1 1 0 0.5 0 0 0 1 0\nmaterial 1 b 1 1 1 1 0 0.5 0 0 0 1 0\n").find("twice") != std::string::npos);
}

TEST_CASE("glTF: tiles as TEXCOORD_0 inside their tile, the atlas embedded with NEAREST, materials as PBR", "[look][io][gltf]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}, {"nz", 2}, {"preset", "sphere"}});
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(32, 16)}, {"tileSize", 8}});  // 4 x 2 tiles
  ok(e, {{"op", "defineMaterial"}, {"name", "neon"}, {"preset", "emit"}, {"emissive", {0.2, 1.0, 0.4}}});
  ok(e, {{"op", "defineMaterial"}, {"name", "steel"}, {"preset", "metal"}});
  ok(e, {{"op", "defineMaterial"}, {"name", "pane"}, {"preset", "glass"}});
  std::vector<Json> tops;
  for (int x = 0; x < 2; ++x)
    for (int z = 0; z < 2; ++z) tops.push_back(face(x, 0, z, "top"));
  ok(e, {{"op", "setFaces"}, {"faces", tops}, {"tile", {1, 1}}, {"tileRotation", 1}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top")}}, {"material", "neon"}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(1, 0, 1, "front")}}, {"material", "steel"}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 1, "front")}}, {"material", "pane"}});
  for (int level : {0, 2}) {
    INFO("level " << level);
    ok(e, {{"op", "setSubdivLevel"}, {"level", level}});
    const PolyMesh& mesh = e.displayMesh();
    REQUIRE(mesh.cornerTile.size() == mesh.corners.size());
    io::ExportInput in;
    in.mesh = &mesh;
    in.atlas = e.atlas();
    in.materials = &e.materials();
    auto files = io::formatById("glb")->write(in, io::ExportOptions());
    REQUIRE(files.ok());
    const io::Bytes& b = files->front().bytes;
    uint32_t jsonLength;
    std::memcpy(&jsonLength, b.data() + 12, 4);
    const Json d = Json::parse(b.begin() + 20, b.begin() + 20 + jsonLength);
    const uint8_t* bin = b.data() + 20 + jsonLength + 8;
    REQUIRE(d["samplers"][0]["magFilter"] == 9728);
    REQUIRE(d["samplers"][0]["minFilter"] == 9728);
    REQUIRE(d["samplers"][0]["wrapS"] == 33071);
    REQUIRE(d["images"][0]["mimeType"] == "image/png");
    const Json& view = d["bufferViews"][d["images"][0]["bufferView"].get<int>()];
    const io::Bytes png(bin + view["byteOffset"].get<size_t>(), bin + view["byteOffset"].get<size_t>() + view["byteLength"].get<size_t>());
    CHECK(png == e.atlas()->pngBytes());
    const std::set<std::string> used = d["extensionsUsed"].get<std::set<std::string>>();
    CHECK(used.count("KHR_materials_emissive_strength"));
    CHECK(used.count("KHR_materials_transmission"));
    // Each primitive's material; the tiled ones' texture coordinates lie in tile [1, 1].
    const Json& prims = d["meshes"][0]["primitives"];
    int uvIndex = -1;
    for (const Json& p : prims)
      if (p["attributes"].contains("TEXCOORD_0")) uvIndex = p["attributes"]["TEXCOORD_0"].get<int>();
    REQUIRE(uvIndex >= 0);
    const Json& uvAccessor = d["accessors"][uvIndex];
    const Json& uvView = d["bufferViews"][uvAccessor["bufferView"].get<int>()];
    const float* uv = reinterpret_cast<const float*>(bin + uvView["byteOffset"].get<size_t>());
    size_t tiled = 0, glowing = 0, metal = 0, glass = 0;
    for (const Json& p : prims) {
      const Json& m = d["materials"][p["material"].get<int>()];
      const Json& pbr = m["pbrMetallicRoughness"];
      REQUIRE(pbr.contains("metallicFactor"));
      REQUIRE(pbr.contains("roughnessFactor"));
      if (m.contains("emissiveFactor")) {
        ++glowing;
        CHECK(m["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] == 4.0);
      }
      if (pbr["metallicFactor"] == 1.0) ++metal;
      if (m.contains("extensions") && m["extensions"].contains("KHR_materials_transmission")) ++glass;
      CHECK(p["attributes"].contains("TEXCOORD_0") == pbr.contains("baseColorTexture"));
      if (!pbr.contains("baseColorTexture")) continue;
      ++tiled;
      CHECK(m["alphaMode"] == "MASK");
      const Json& idx = d["accessors"][p["indices"].get<int>()];
      const Json& idxView = d["bufferViews"][idx["bufferView"].get<int>()];
      const size_t count = idx["count"].get<size_t>(), at = idxView["byteOffset"].get<size_t>() + idx.value("byteOffset", size_t(0));
      float lo[2] = {1, 1}, hi[2] = {0, 0};
      for (size_t i = 0; i < count; ++i) {
        uint32_t v;
        if (idx["componentType"] == 5123) {
          uint16_t s;
          std::memcpy(&s, bin + at + 2 * i, 2);
          v = s;
        } else {
          std::memcpy(&v, bin + at + 4 * i, 4);
        }
        for (int k = 0; k < 2; ++k) {
          lo[k] = std::min(lo[k], uv[2 * v + k]);
          hi[k] = std::max(hi[k], uv[2 * v + k]);
        }
      }
      CHECK(lo[0] == Approx(0.25f));  // column 1 of 4
      CHECK(hi[0] == Approx(0.5f));
      CHECK(lo[1] == Approx(0.5f));   // row 1 of 2
      CHECK(hi[1] == Approx(1.0f));
    }
    CHECK(tiled == 2);  // white tiled, and tiled with the emissive material
    CHECK(glowing == 1);
    CHECK(metal == 1);
    CHECK(glass == 1);
  }
}

TEST_CASE("OBJ: tiled faces get vt inside their tile and map_Kd naming the PNG written beside; materials as Pr, Pm, Ke (read by tinyobjloader)", "[look][io][obj]") {
  Editor e;
  ok(e, {{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 2}});
  ok(e, {{"op", "loadTexture"}, {"png", pngArg(32, 16)}, {"tileSize", 8}});
  ok(e, {{"op", "defineMaterial"}, {"name", "lamp"}, {"preset", "emit"}, {"emissive", {1.0, 0.5, 0.25}}, {"emissiveStrength", 2}});
  ok(e, {{"op", "defineMaterial"}, {"name", "steel"}, {"preset", "metal"}, {"roughness", 0.3}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "top"), face(1, 0, 0, "top")}}, {"tile", {2, 1}}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(1, 0, 0, "top")}}, {"material", "lamp"}});
  ok(e, {{"op", "setFaces"}, {"faces", {face(0, 0, 0, "front")}}, {"material", "steel"}});
  ok(e, {{"op", "setSubdivLevel"}, {"level", 1}});
  io::ExportInput in;
  in.mesh = &e.displayMesh();
  in.atlas = e.atlas();
  in.materials = &e.materials();
  io::ExportOptions options;
  options.baseName = "lit";
  auto files = io::formatById("obj")->write(in, options);
  REQUIRE(files.ok());
  REQUIRE(files->size() == 3);
  CHECK((*files)[2].name == "lit.png");
  CHECK((*files)[2].bytes == e.atlas()->pngBytes());
  const std::string obj((*files)[0].bytes.begin(), (*files)[0].bytes.end()), mtl((*files)[1].bytes.begin(), (*files)[1].bytes.end());
  tinyobj::ObjReader reader;
  REQUIRE(reader.ParseFromString(obj, mtl));
  size_t tiled = 0, lamp = 0, steel = 0;
  for (const tinyobj::material_t& m : reader.GetMaterials()) {
    tiled += m.diffuse_texname == "lit.png";
    if (m.emission[0] > 1.9f) {
      ++lamp;
      CHECK(m.emission[1] == Approx(1.0f));
      CHECK(m.diffuse_texname == "lit.png");
    }
    if (m.metallic == 1.0f) {
      ++steel;
      CHECK(m.roughness == Approx(0.3f));
    }
  }
  CHECK(tiled == 2);
  CHECK(lamp == 1);
  CHECK(steel == 1);
  // Every texture coordinate lies in tile [2, 1] (u 0.5..0.75, v upwards 0..0.5).
  const auto& uv = reader.GetAttrib().texcoords;
  REQUIRE(!uv.empty());
  for (size_t i = 0; i < uv.size(); i += 2) {
    CHECK(uv[i] >= 0.5f - 1e-6f);
    CHECK(uv[i] <= 0.75f + 1e-6f);
    CHECK(uv[i + 1] >= -1e-6f);
    CHECK(uv[i + 1] <= 0.5f + 1e-6f);
  }
}
