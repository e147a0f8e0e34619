#include <catch2/catch.hpp>

#include <random>

#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

static std::string readError(const std::string& text) {
  auto r = io::readBrl(bytesOf(text));
  INFO(text.substr(0, 200));
  REQUIRE_FALSE(r.ok());
  REQUIRE_FALSE(r.error().empty());
  return r.error();
}

static std::string cubeLine(int x, int y, int z, const std::string& face = "0.5 0.5 0.5 1 1 1 1 0") {
  std::string s = "cube " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z);
  for (int i = 0; i < 6; ++i) s += " " + face;
  return s + "\n";
}

TEST_CASE("the thesis's Figure 5.7 (one cube over three lines) loads", "[io][brl]") {
  auto r = io::readBrl(readFile(std::string(BL_TEST_DATA_DIR) + "/thesis_fig57.brl"));
  REQUIRE(r.ok());
  REQUIRE(r->cubes);
  REQUIRE(r->cubes->size() == 1);
  const Cube& c = r->cubes->cubes()[0];
  REQUIRE(c.cell == glm::ivec3(0, 0, 0));
  const Rgba grey{0.5f, 0.5f, 0.5f, 1.0f};
  const FaceFactors block{1, 1, 1}, soft{1.0f, 0.5f, 0.3f};
  // bottom, front, right, back, left, top
  const FaceAttr expected[6] = {
      {grey, block, false},
      {{0.5f, 1.0f, 0.5f, 1.0f}, soft, true},
      {grey, block, false},
      {grey, block, false},
      {{1.0f, 0.5f, 0.5f, 1.0f}, soft, true},
      {{0.5f, 0.5f, 1.0f, 1.0f}, block, false},
  };
  for (int d = 0; d < 6; ++d) {
    INFO(dirName(d));
    REQUIRE(c.faces[d] == expected[d]);
  }
}

TEST_CASE("BRL type 1 round trip is exact", "[io][brl]") {
  for (const char* name : {"spaceship", "sphere", "chair"}) {
    INFO(name);
    CubeGrid g = loadExample(name);
    REQUIRE(g.size() > 0);
    auto f1 = write(&io::writeBrl, nullptr, &g);
    REQUIRE(f1.size() == 1);
    REQUIRE(f1[0].name == "model.brl");
    auto r = io::readBrl(f1[0].bytes);
    REQUIRE(r.ok());
    REQUIRE(r->cubes);
    REQUIRE(r->cubes->sameModel(g));
    auto f2 = write(&io::writeBrl, nullptr, &*r->cubes);
    REQUIRE(f1[0].bytes == f2[0].bytes);
  }
  // Arbitrary float attributes survive exactly.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  CubeGrid g;
  for (int i = 0; i < 50; ++i) {
    Cube c;
    c.cell = {int(rng() % 200) - 100, int(rng() % 200) - 100, int(rng() % 200) - 100};
    for (auto& f : c.faces) {
      f.color = {u(rng), u(rng), u(rng), u(rng)};
      f.factors = {u(rng), u(rng), 1.0f / 3.0f};
      f.smooth = rng() % 2;
    }
    g.put(c);
  }
  g.put(Cube{{CubeGrid::kCoordLimit - 1, -CubeGrid::kCoordLimit, 0}, {}});
  auto f1 = write(&io::writeBrl, nullptr, &g);
  auto r = io::readBrl(f1[0].bytes);
  REQUIRE(r.ok());
  REQUIRE(r->cubes->sameModel(g));
  REQUIRE(write(&io::writeBrl, nullptr, &*r->cubes)[0].bytes == f1[0].bytes);
}

TEST_CASE("BRL type 1 accepts comments, any whitespace and records over several lines", "[io][brl]") {
  std::string text = "# a comment\n\ntype 1 # trailing comment\ncube 1 2 3";
  for (int i = 0; i < 6; ++i) text += (i % 2 ? "\n" : "\t\r\n ") + std::string("0 0.25 1 1 1 0.5 0.333333343 1");
  text += "\ncube 1.000000 3.0 3 " + std::string(48 * 2, ' ');
  for (int i = 0; i < 48; ++i) text += "1 ";
  auto r = io::readBrl(bytesOf(text));
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->cubes->size() == 2);
  const Cube* c = r->cubes->find({1, 2, 3});
  REQUIRE(c);
  REQUIRE(c->faces[Top].color == Rgba{0, 0.25f, 1, 1});
  REQUIRE(c->faces[Top].factors == presetFactors(Preset::Sphere));
  REQUIRE(c->faces[Top].smooth);
  REQUIRE(r->cubes->find({1, 3, 3}));
}

TEST_CASE("BRL type 2 round trip is exact", "[io][brl]") {
  PolyMesh m = subdivide(shellOf(loadExample("sphere")), 1);
  for (size_t f = 0; f < m.faceCount(); ++f) m.faces[f].smooth = f % 3 != 0;
  auto f1 = write(&io::writeBrl, &m);
  std::string text = textOf(f1[0].bytes);
  REQUIRE(text.rfind("# BRL File Saved from Bricklayer\ntype 2\nv ", 0) == 0);
  auto r = io::readBrl(f1[0].bytes);
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh);
  const PolyMesh& back = *r->mesh;
  REQUIRE(back.positions == m.positions);
  REQUIRE(back.faceStart == m.faceStart);
  REQUIRE(back.corners == m.corners);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    REQUIRE(back.faces[f].color == m.faces[f].color);
    REQUIRE(back.faces[f].smooth == m.faces[f].smooth);
    REQUIRE(back.faces[f].factors == presetFactors(m.faces[f].smooth ? Preset::Sphere : Preset::Block));
    REQUIRE_FALSE(back.faces[f].hasCube);
  }
  auto f2 = write(&io::writeBrl, &back);
  REQUIRE(f1[0].bytes == f2[0].bytes);
  // Edges: unique undirected pairs, Euler characteristic of a sphere.
  MeshStats s = analyze(back);
  size_t edgeLines = 0;
  for (size_t p = 0; (p = text.find("\ne ", p)) != std::string::npos; ++p) ++edgeLines;
  REQUIRE(edgeLines == s.edges);
  REQUIRE(s.eulerCharacteristic() == 2);
}

TEST_CASE("BRL type 2 with the scale option scales positions", "[io][brl]") {
  PolyMesh m = shellOf(loadExample("chair"));
  auto f = write(&io::writeBrl, &m, nullptr, 2.5);
  auto r = io::readBrl(f[0].bytes);
  REQUIRE(r.ok());
  for (size_t i = 0; i < m.vertexCount(); ++i) REQUIRE(r->mesh->positions[i] == m.positions[i] * 2.5);
}

TEST_CASE("BRL type 2 in the thesis's layout (Figure 5.8) loads", "[io][brl]") {
  std::string text =
      "# BRL File Saved from Bricklayer 1.0\ntype 2\n"
      "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\n"
      "e 0 1\ne 1 2\ne 2 3\ne 3 0\n"
      "f 0 3 2 1 3 2 1 0 0.5 0.5 0.5 1 0\n";
  auto r = io::readBrl(bytesOf(text));
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh->faceCount() == 1);
  REQUIRE(r->mesh->faceSize(0) == 4);
  REQUIRE_FALSE(r->mesh->faces[0].smooth);
}

TEST_CASE("bad BRL files are rejected with the line of the problem", "[io][brl]") {
  const std::string head = "# BRL\ntype 1\n";
  const std::string good = cubeLine(0, 0, 0);
  CHECK(readError("") == "line 1: empty file (expected 'type 1' or 'type 2')");
  CHECK_ERR(readError, "type 3\n", "line 1:");
  CHECK_ERR(readError, "cube 0 0 0\n", "line 1:");
  CHECK_ERR(readError, "\n\ntype\n", "line 3:");
  CHECK(readError(head + "cube 0 0 0 1 2 3 4 5 6 7 8 9\n") == "line 3: expected 51 numbers after 'cube', got 12");
  // Truncated in the middle of a record.
  CHECK_ERR(readError, head + good + good.substr(0, 60), "line 4: expected 51 numbers after 'cube', got");
  // One number too many.
  CHECK(readError(head + good.substr(0, good.size() - 1) + " 1\n") == "line 3: expected 51 numbers after 'cube', got 52");
  CHECK_ERR(readError, head + good + "box 1 2 3\n", "line 4: unknown keyword 'box'");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0) + "\n" + cubeLine(0, 0, 0), "line 5: duplicate cube at 0 0 0 (first on line 3)");
  CHECK_ERR(readError, head + cubeLine(2000000, 0, 0), "line 3:");
  CHECK_ERR(readError, head + cubeLine(CubeGrid::kCoordLimit, 0, 0), "line 3: cube outside the grid");
  CHECK_ERR(readError, head + "cube 0.5 0 0" + good.substr(10), "line 3: cube coordinate 0.5 is not an integer");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0, "0.5 nan 0.5 1 1 1 1 0"), "line 3:");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0, "0.5 1e999 0.5 1 1 1 1 0"), "line 3: colour of the bottom face is inf");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0, "0.5 0.5 0.5 1 1 -1 1 0"), "line 3: subdivision factor");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0, "0.5 0.5 0.5 1 1 1 1 2"), "line 3: smooth flag of the bottom face is 2");
  CHECK_ERR(readError, head + cubeLine(0, 0, 0, "0.5 0.5 0.5 1 1 1 1 0x1"), "line 3:");

  const std::string h2 = "type 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\ne 0 1\ne 1 2\ne 2 0\n";
  CHECK_ERR(readError, h2, "line 8: no faces");
  CHECK_ERR(readError, h2 + "f 0 1 2 0 1 1 1 1 1 0\n", "line 8: expected 2n+5 numbers");
  CHECK_ERR(readError, h2 + "f 0 1 5 0 1 2 1 1 1 1 0\n", "line 8: face uses vertex 5, but there are 3 vertices");
  CHECK_ERR(readError, h2 + "f 0 1 2 0 1 9 1 1 1 1 0\n", "line 8: face uses edge 9, but there are 3 edges");
  CHECK_ERR(readError, h2 + "f 0 1 2 0 2 1 1 1 1 1 0\n", "line 8: edge 2 joins vertices 2 and 0");
  CHECK_ERR(readError, h2 + "f 0 1 1 0 1 2 1 1 1 1 0\n", "line 8: face uses vertex 1 twice");
  CHECK_ERR(readError, h2 + "f 0 1 -2 0 1 2 1 1 1 1 0\n", "line 8: vertex id -2 is not a valid id");
  CHECK_ERR(readError, h2 + "f 0 1 2 0 1 2 1 1 1 1.5 0\n", "line 8: face colour 1.5");
  CHECK_ERR(readError, "type 2\nv 0 0\nv 1 1 1\n", "line 2: expected 3 numbers after 'v', got 2");
  CHECK_ERR(readError, "type 2\nv 0 nan 0\n", "line 2: expected 3 numbers after 'v', got 1");
  CHECK_ERR(readError, "type 2\nv 0 1e400 0\n", "line 2: vertex coordinate is not a finite number");
  CHECK_ERR(readError, "type 2\nv 0 0 0\ne 0 7\nf 0 0 0 0 0 0 1 1 1 1 0\n", "line 4: face uses vertex 0 twice");
  CHECK_ERR(readError, "type 2\nv 0 0 0\ne 0 7\n", "line 3: edge 0 uses vertex 7");
  CHECK_ERR(readError, "type 2\nv 0 0 0\ne 0 0\n", "line 3: edge joins vertex 0 with itself");
  CHECK_ERR(readError, "type 2\ncube 0 0 0\n", "line 2: unknown keyword 'cube'");
  // Absurd ids do not allocate anything.
  CHECK_ERR(readError, h2 + "f 0 1 4000000000 0 1 2 1 1 1 1 0\n", "line 8: face uses vertex 4000000000");
  CHECK_ERR(readError, h2 + "f 0 1 99999999999 0 1 2 1 1 1 1 0\n", "line 8: vertex id");
}

TEST_CASE("a valid type 2 triangle with edges in either direction", "[io][brl]") {
  auto r = io::readBrl(bytesOf("type 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\ne 1 0\ne 1 2\ne 0 2\nf 0 1 2 0 1 2 1 1 1 1 1\n"));
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->mesh->faces[0].smooth);
  REQUIRE(r->mesh->faces[0].factors == presetFactors(Preset::Sphere));
}

TEST_CASE("garbage and binary data are rejected with a line, never a crash", "[io][brl]") {
  std::mt19937 rng(42);
  for (int i = 0; i < 200; ++i) {
    io::Bytes b(rng() % 2000);
    for (auto& c : b) c = uint8_t(rng());
    if (i % 2) {  // plausible start, garbage after
      std::string h = i % 4 == 1 ? "type 1\ncube " : "type 2\nv 1 2 3\nf ";
      b.insert(b.begin(), h.begin(), h.end());
    }
    auto r = io::readBrl(b);
    REQUIRE_FALSE(r.ok());
    REQUIRE(r.error().find("line ") == 0);
  }
}
