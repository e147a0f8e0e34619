#include <catch2/catch.hpp>

#include <regex>
#include <sstream>

#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

static std::string objError(const std::string& text) {
  auto r = io::readObj(bytesOf(text));
  INFO(text.substr(0, 200));
  REQUIRE_FALSE(r.ok());
  return r.error();
}

TEST_CASE("OBJ export: mtllib, one material per colour, quads, v//vn faces", "[io][obj]") {
  CubeGrid g = loadExample("spaceship");
  PolyMesh m = shellOf(g);
  auto files = write(&io::writeObj, &m, nullptr, 1.0, "ship");
  REQUIRE(files.size() == 2);
  REQUIRE(files[0].name == "ship.obj");
  REQUIRE(files[1].name == "ship.mtl");
  std::string obj = textOf(files[0].bytes), mtl = textOf(files[1].bytes);
  REQUIRE(obj.find("mtllib ship.mtl\n") != std::string::npos);
  std::set<std::tuple<float, float, float, float>> colours;
  for (const FaceData& f : m.faces) colours.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  size_t newmtl = 0;
  for (size_t p = 0; (p = mtl.find("newmtl ", p)) != std::string::npos; ++p) ++newmtl;
  REQUIRE(newmtl == colours.size());
  REQUIRE(mtl.find("illum 2") != std::string::npos);
  REQUIRE(mtl.find("\nTr ") == std::string::npos);  // d alone: Tr conflicts with it in some readers

  std::istringstream in(obj);
  std::string line;
  size_t v = 0, vn = 0, f = 0;
  bool sawUsemtl = false;
  const std::regex faceTok("^[0-9]+//[0-9]+$");
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("vn ", 0) == 0) ++vn;
    if (line.rfind("usemtl ", 0) == 0) sawUsemtl = true;
    if (line.rfind("f ", 0) == 0) {
      REQUIRE(sawUsemtl);
      ++f;
      std::istringstream ts(line.substr(2));
      std::string tok;
      int n = 0;
      while (ts >> tok) {
        INFO(line);
        REQUIRE(std::regex_match(tok, faceTok));
        ++n;
      }
      REQUIRE(n == 4);  // quads stay quads
    }
  }
  REQUIRE(v == m.vertexCount());
  REQUIRE(f == m.faceCount());
  REQUIRE(vn > 0);
}

TEST_CASE("OBJ write -> read keeps faces, positions, colours and smooth flags", "[io][obj]") {
  PolyMesh m = subdivide(shellOf(loadExample("spaceship")), 1);
  for (size_t f = 0; f < m.faceCount(); ++f) m.faces[f].smooth = (f / 7) % 2 == 0;
  auto files = write(&io::writeObj, &m);
  auto r = io::readObjWithMtl(files[0].bytes, files[1].bytes);
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh);
  const PolyMesh& b = *r->mesh;
  REQUIRE(b.positions == m.positions);
  REQUIRE(b.faceStart == m.faceStart);
  REQUIRE(b.corners == m.corners);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    INFO("face " << f);
    REQUIRE(b.faces[f].color == m.faces[f].color);
    REQUIRE(b.faces[f].smooth == m.faces[f].smooth);
    REQUIRE_FALSE(b.faces[f].hasCube);
  }
  // Without the .mtl: same geometry, grey.
  auto grey = io::readObj(files[0].bytes);
  REQUIRE(grey.ok());
  REQUIRE(grey->mesh->corners == m.corners);
  REQUIRE(grey->mesh->faces[0].color == Rgba{});
  // Through the registry.
  auto viaName = io::readModel(files[0].bytes, "x.OBJ");
  REQUIRE(viaName.ok());
}

TEST_CASE("OBJ normals: the shading normals, each distinct one written once", "[io][obj]") {
  // One cube: smooth top face, everything else flat.
  CubeGrid g;
  Cube c;
  for (auto& f : c.faces) f.smooth = false;
  c.faces[Top].smooth = true;
  g.put(c);
  PolyMesh m = shellOf(g);
  std::string obj = textOf(write(&io::writeObj, &m)[0].bytes);
  size_t vn = 0;
  for (size_t p = 0; (p = obj.find("\nvn ", p)) != std::string::npos; ++p) ++vn;
  REQUIRE(vn == 6);  // the smooth top face alone is flat too: six axis normals
  REQUIRE(obj.find("vn 0 1 0\n") != std::string::npos);
  // A smooth sphere: corners at one vertex share one normal, pointing outwards.
  PolyMesh ball = subdivide(shellOf(loadExample("sphere")), 2);
  auto files = write(&io::writeObj, &ball);
  std::string text = textOf(files[0].bytes);
  size_t balls = 0;
  for (size_t p = 0; (p = text.find("\nvn ", p)) != std::string::npos; ++p) ++balls;
  REQUIRE(balls <= ball.vertexCount());
  REQUIRE(balls > ball.vertexCount() / 2);
  REQUIRE(obj.find("s 1\n") != std::string::npos);
  REQUIRE(obj.find("s off\n") != std::string::npos);
}

TEST_CASE("OBJ scale multiplies positions", "[io][obj]") {
  PolyMesh m = shellOf(loadExample("chair"));
  auto r = io::readObj(write(&io::writeObj, &m, nullptr, 0.01)[0].bytes);
  REQUIRE(r.ok());
  for (size_t i = 0; i < m.vertexCount(); ++i) REQUIRE(r->mesh->positions[i] == m.positions[i] * 0.01);
}

TEST_CASE("the thesis's Figure 5.6 OBJ cube loads", "[io][obj]") {
  std::string text =
      "# OBJ File Exported from Bricklayer 1.0\nmtllib a.mtl\no Cube\n"
      "v 0.000000 0.000000 0.000000\nv 1.000000 0.000000 0.000000\nv 1.000000 0.000000 -1.000000\n"
      "v 0.000000 0.000000 -1.000000\nv 0.000000 1.000000 0.000000\nv 1.000000 1.000000 0.000000\n"
      "v 1.000000 1.000000 -1.000000\nv 0.000000 1.000000 -1.000000\nusemtl Material\ns off\n"
      "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 5 6 7 8\n";
  auto r = io::readObj(bytesOf(text));
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh->vertexCount() == 8);
  REQUIRE(r->mesh->faceCount() == 6);
  MeshStats s = analyze(*r->mesh);
  REQUIRE(s.closed);
  REQUIRE(s.oriented);
  REQUIRE(std::abs(s.volume) == Approx(1.0));
  REQUIRE_FALSE(r->mesh->faces[0].smooth);
}

TEST_CASE("OBJ relative indices and v/vt/vn tokens", "[io][obj]") {
  auto r = io::readObj(bytesOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -3/1/1 -2/1/1 -1/1/1\n"));
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh->corners == std::vector<uint32_t>{0, 1, 2});
}

TEST_CASE("bad OBJ files are rejected with the line of the problem", "[io][obj]") {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  CHECK_HAS(objError, "", "no faces");
  CHECK_ERR(objError, tri, "line 3: no faces");
  CHECK(objError(tri + "f 1 2 4\n") == "line 4: face vertex 4 out of range (3 vertices so far)");
  CHECK_ERR(objError, tri + "f 1 2 0\n", "line 4: face vertex 0 out of range");
  CHECK_ERR(objError, tri + "f 1 2 -4\n", "line 4: face vertex -4 out of range");
  CHECK(objError(tri + "f 1 2\n") == "line 4: face has 2 vertices (needs at least 3)");
  CHECK(objError(tri + "f 1 2 2\n") == "line 4: face uses a vertex twice");
  CHECK_ERR(objError, tri + "f 1 2 x\n", "line 4: bad face vertex 'x'");
  CHECK_ERR(objError, "v 0 nan 0\n" + tri + "f 1 2 3\n", "line 1: bad vertex coordinate 'nan'");
  CHECK_ERR(objError, "v 0 1e999 0\n", "line 1: bad vertex coordinate");
  CHECK_ERR(objError, "v 0 0\n", "line 1: expected 3 numbers after 'v'");
  CHECK_ERR(objError, "f 1 2 3\n" + tri, "line 1: face vertex 1 out of range (0 vertices so far)");
  CHECK_ERR(objError, tri + "f 1 2 99999999999999999999\n", "line 4: bad face vertex");
  std::string bin = tri + "f 1 2 3\n";
  bin[9] = '\0';
  CHECK_ERR(objError, bin, "line 2: NUL byte");
}

TEST_CASE("STL: triangle count, sizes, outward normals", "[io][stl]") {
  PolyMesh m = shellOf(loadExample("chair"));
  size_t tris = 0;
  for (size_t f = 0; f < m.faceCount(); ++f) tris += m.faceSize(f) - 2;
  REQUIRE(tris == 2 * m.faceCount());
  auto bin = write(&io::writeStlBinary, &m, nullptr, 1.0, "chair")[0];
  REQUIRE(bin.name == "chair.stl");
  REQUIRE(bin.bytes.size() == 84 + 50 * tris);
  uint32_t count;
  std::memcpy(&count, bin.bytes.data() + 80, 4);
  REQUIRE(count == tris);
  // Normals point away from the model: the first face of a lone cube.
  CubeGrid one;
  one.put(Cube{});
  PolyMesh cube = shellOf(one);
  auto b1 = write(&io::writeStlBinary, &cube)[0].bytes;
  for (size_t t = 0; t < 12; ++t) {
    float n[3], v[9];
    std::memcpy(n, b1.data() + 84 + 50 * t, 12);
    std::memcpy(v, b1.data() + 84 + 50 * t + 12, 36);
    glm::dvec3 c = (glm::dvec3(v[0], v[1], v[2]) + glm::dvec3(v[3], v[4], v[5]) + glm::dvec3(v[6], v[7], v[8])) / 3.0;
    REQUIRE(glm::dot(glm::dvec3(n[0], n[1], n[2]), c - io::toFileAxes(glm::dvec3(0.5), io::UpAxis::Z)) > 0);
  }
  std::string ascii = textOf(write(&io::writeStlAscii, &m, nullptr, 1.0, "chair")[0].bytes);
  size_t facets = 0;
  for (size_t p = 0; (p = ascii.find("facet normal", p)) != std::string::npos; ++p) ++facets;
  REQUIRE(facets == tris);
  REQUIRE(ascii.rfind("solid chair\n", 0) == 0);
  REQUIRE(ascii.find("endsolid chair\n") != std::string::npos);
  // Pentagons are fanned.
  PolyMesh pent;
  for (int i = 0; i < 5; ++i) pent.addVertex({std::cos(i * 1.2566), std::sin(i * 1.2566), 0});
  uint32_t ids[5] = {0, 1, 2, 3, 4};
  pent.addFace(ids, 5, FaceData{});
  REQUIRE(write(&io::writeStlBinary, &pent)[0].bytes.size() == 84 + 50 * 3);
}

// The bounding box of binary STL bytes, and whether every facet normal points the way its
// triangle winds (right-hand rule).
static std::pair<glm::dvec3, glm::dvec3> stlBox(const io::Bytes& b, bool& windingMatchesNormals) {
  glm::dvec3 lo(1e300), hi(-1e300);
  windingMatchesNormals = true;
  for (size_t t = 0; 84 + 50 * t < b.size(); ++t) {
    float n[3], v[9];
    std::memcpy(n, b.data() + 84 + 50 * t, 12);
    std::memcpy(v, b.data() + 84 + 50 * t + 12, 36);
    glm::dvec3 p[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = glm::dvec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
      lo = glm::min(lo, p[k]);
      hi = glm::max(hi, p[k]);
    }
    if (glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), glm::dvec3(n[0], n[1], n[2])) <= 0) windingMatchesNormals = false;
  }
  return {lo, hi};
}

TEST_CASE("STL is +Z up and in millimetres; up=y and units on request", "[io][stl]") {
  PolyMesh m = shellOf(loadExample("chair"));  // 4 x 9 x 4 cubes, +Y up
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  bool wound = false;
  auto [lo, hi] = stlBox(io::writeStlBinary(in, o)->front().bytes, wound);
  REQUIRE(wound);
  glm::dvec3 size = hi - lo;
  CHECK(size.x == Approx(4));
  CHECK(size.y == Approx(4));
  CHECK(size.z == Approx(9));  // the chair's height is up in a slicer
  o.up = io::UpAxis::Y;
  std::tie(lo, hi) = stlBox(io::writeStlBinary(in, o)->front().bytes, wound);
  CHECK((hi - lo).y == Approx(9));
  o.up.reset();
  o.scale = 1;
  o.unit = io::LengthUnit::Centimetre;  // one cube = 1 cm = 10 mm
  std::tie(lo, hi) = stlBox(io::writeStlBinary(in, o)->front().bytes, wound);
  CHECK((hi - lo).z == Approx(90));
  // ASCII STL writes the same numbers.
  std::string ascii = textOf(io::writeStlAscii(in, o)->front().bytes);
  CHECK(ascii.find(" 90\n") != std::string::npos);
}

TEST_CASE("glTF is +Y up in metres; up=z is refused", "[io][gltf]") {
  PolyMesh m = shellOf(loadExample("chair"));
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  o.up = io::UpAxis::Z;
  for (auto fn : {&io::writeGlb, &io::writeGltf}) {
    auto r = fn(in, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("+Y up") != std::string::npos);
  }
  o.up = io::UpAxis::Y;
  REQUIRE(io::writeGltf(in, o).ok());
}

TEST_CASE("OBJ: +Y up or +Z, metres when a unit is given; MTL in sRGB or linear, d with illum 4", "[io][obj]") {
  CubeGrid g;
  Cube c;
  for (auto& f : c.faces) f.color = Rgba{0.5f, 0.02f, 1.0f, 1.0f};
  c.faces[Top].color = Rgba{0.5f, 0.02f, 1.0f, 0.25f};
  g.put(c);
  c.cell = {0, 1, 0};
  g.put(c);
  PolyMesh m = shellOf(g);
  io::ExportInput in;
  in.mesh = &m;
  io::ExportOptions o;
  auto files = io::writeObj(in, o).value();
  std::string mtl = textOf(files[1].bytes);
  CHECK(mtl.find("Kd 0.5 0.02 1\nKs 0 0 0\nd 1\nillum 2\n") != std::string::npos);
  CHECK(mtl.find("Kd 0.5 0.02 1\nKs 0 0 0\nd 0.25\nillum 4\n") != std::string::npos);
  CHECK(mtl.find("Tr") == std::string::npos);
  // Our reader takes Kd as sRGB: the colours come back as they were.
  auto back = io::readObjWithMtl(files[0].bytes, files[1].bytes);
  REQUIRE(back.ok());
  std::set<std::tuple<float, float, float, float>> got;
  for (const FaceData& f : back->mesh->faces) got.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  CHECK(got == std::set<std::tuple<float, float, float, float>>{{0.5f, 0.02f, 1.0f, 1.0f}, {0.5f, 0.02f, 1.0f, 0.25f}});
  o.linearColours = true;
  mtl = textOf(io::writeObj(in, o)->at(1).bytes);
  // 0.5 -> ((0.5 + 0.055) / 1.055)^2.4, 0.02 -> 0.02 / 12.92 (below the 0.04045 knee), 1 -> 1.
  size_t kd = mtl.find("Kd ");
  REQUIRE(kd != std::string::npos);
  std::istringstream kdLine(mtl.substr(kd + 3));
  float r0, g0, b0;
  kdLine >> r0 >> g0 >> b0;
  CHECK(r0 == float(std::pow((0.5 + 0.055) / 1.055, 2.4)));
  CHECK(g0 == float(double(0.02f) / 12.92));
  CHECK(b0 == 1.0f);
  // +Z up: the two cubes stacked in y stand in z; metres when a unit is given.
  o.up = io::UpAxis::Z;
  o.unit = io::LengthUnit::Centimetre;
  o.scale = 10;
  auto r = io::readObj(io::writeObj(in, o)->front().bytes);
  REQUIRE(r.ok());
  MeshStats s = analyze(*r->mesh);
  CHECK((s.bboxMax - s.bboxMin).z == Approx(0.2));
  CHECK((s.bboxMax - s.bboxMin).y == Approx(0.1));
  CHECK(s.closed);
  CHECK(s.volume == Approx(2 * 0.001));  // a rotation: still outward
}

TEST_CASE("exporters refuse empty models and bad scales", "[io]") {
  PolyMesh empty;
  io::ExportInput in;
  in.mesh = &empty;
  io::ExportOptions o;
  for (auto fn : {&io::writeObj, &io::writeStlBinary, &io::writeStlAscii, &io::writeGlb, &io::writeGltf, &io::writeThreeMf}) {
    auto r = fn(in, o);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().find("empty") != std::string::npos);
  }
  PolyMesh m = shellOf(loadExample("sphere"));
  in.mesh = &m;
  o.scale = 0;
  REQUIRE_FALSE(io::writeGlb(in, o).ok());
  o.scale = std::nan("");
  REQUIRE_FALSE(io::writeObj(in, o).ok());
}

TEST_CASE("format registry", "[io]") {
  REQUIRE(std::string(io::formatForFileName("a.BRL")->id) == "brl");
  REQUIRE(std::string(io::formatForFileName("dir.v2/x.stl")->id) == "stl");
  REQUIRE(std::string(io::formatForFileName("x.glb")->id) == "glb");
  REQUIRE(std::string(io::formatForFileName("x.gltf")->id) == "gltf");
  REQUIRE(std::string(io::formatForFileName("x.FBX")->id) == "fbx");
  REQUIRE(io::formatForFileName("x.3ds") == nullptr);
  REQUIRE(io::formatForFileName("dir.v2/x") == nullptr);
  REQUIRE(io::formatById("stl-ascii") != nullptr);
  REQUIRE(std::string(io::formatForFileName("x.3MF")->id) == "3mf");
  REQUIRE(io::formats().size() == 8);
  auto r = io::readModel(bytesOf("solid x\n"), "x.stl");
  REQUIRE_FALSE(r.ok());
  r = io::readModel({}, "x.fbx");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("cannot open .fbx") != std::string::npos);
}

TEST_CASE("the OBJ + MTL fixture (chair exported by the CLI) reads with its colours", "[io][obj]") {
  const std::string dir = BL_TEST_DATA_DIR;
  auto r = io::readObjWithMtl(readFile(dir + "/chair.obj"), readFile(dir + "/chair.mtl"));
  INFO(r.error());
  REQUIRE(r.ok());
  PolyMesh ref = shellOf(loadExample("chair"));
  REQUIRE(r->mesh->faceCount() == ref.faceCount());
  std::set<std::tuple<float, float, float, float>> a, b;
  for (const FaceData& f : r->mesh->faces) a.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  for (const FaceData& f : ref.faces) b.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  REQUIRE(a == b);
  MeshStats s = analyze(*r->mesh);
  REQUIRE(s.closed);
  REQUIRE(s.volume == Approx(48.0));
}

TEST_CASE("OBJ line endings and whitespace as tinyobjloader sees them", "[io][obj]") {
  for (const char* text : {"v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
                           "\tv 0 0 0\nv\t1 0 0\nv 0 1 0 # c\nv\f9 9 9\nf 1 2 3 # comment\n"}) {
    auto r = io::readObj(bytesOf(text));
    INFO(text << " -> " << r.error());
    REQUIRE(r.ok());
    REQUIRE(r->mesh->vertexCount() == 3);
    REQUIRE(r->mesh->faceCount() == 1);
  }
}

TEST_CASE("exports keep the split vertices of cubes touching along an edge: nothing is re-welded", "[io][obj]") {
  CubeGrid g;
  for (glm::ivec3 cell : {glm::ivec3(0, 0, 0), glm::ivec3(1, 1, 0)}) {
    Cube c;
    c.cell = cell;
    g.put(c);
  }
  PolyMesh m = shellOf(g);
  REQUIRE(m.vertexCount() == 16);  // the two coincident pairs on the shared edge stay apart
  const io::Bytes objBytes = write(&io::writeObj, &m)[0].bytes;
  std::string obj(objBytes.begin(), objBytes.end());
  size_t vLines = 0;
  for (size_t p = obj.find("\nv "); p != std::string::npos; p = obj.find("\nv ", p + 1)) ++vLines;
  CHECK(vLines == 16);
  // Read back, the mesh is still two closed, manifold shells.
  auto back = io::readObj(objBytes);
  REQUIRE(back.ok());
  MeshStats s = analyze(*back->mesh);
  CHECK(s.vertices == 16);
  CHECK(s.shells == 2);
  CHECK(s.closed);
  CHECK(s.manifold);
}
