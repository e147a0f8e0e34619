#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core_test_util.h"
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
  auto attr = [](Rgba color, FaceFactors factors, bool smooth) {
    FaceAttr a;
    a.color = color;
    a.factors = factors;
    a.smooth = smooth;
    return a;
  };
  const FaceAttr expected[6] = {
      attr(grey, block, false),
      attr({0.5f, 1.0f, 0.5f, 1.0f}, soft, true),
      attr(grey, block, false),
      attr(grey, block, false),
      attr({1.0f, 0.5f, 0.5f, 1.0f}, soft, true),
      attr({0.5f, 0.5f, 1.0f, 1.0f}, block, false),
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

TEST_CASE("the BRL reader makes room for its cubes once: none grows past what the file holds", "[io][brl]") {
  // Counting the records left out the first one (already looked at after "type 1"): the last
  // cube then doubled the grid, 20 MB of fresh memory copied at 100k cubes.
  for (const char* name : {"spaceship", "chair"}) {
    INFO(name);
    const CubeGrid g = loadExample(name);
    const auto r = io::readBrl(write(&io::writeBrl, nullptr, &g)[0].bytes);
    REQUIRE(r.ok());
    REQUIRE(r->cubes->size() == g.size());
    REQUIRE(r->cubes->cubes().capacity() == g.size());
  }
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

TEST_CASE("BRL type 1: a face written as the one before it reads as that face, and one that differs by a character does not",
          "[io][brl]") {
  // The reader takes a repeated face's text whole; each line below differs from a repeat in one
  // way (spacing, a longer last number, a newline or a comment between, the end of the file).
  const std::string a = "0.5 0.25 0 1 1 1 1 1", b = "0.5 0.25 0 1 1 1 1 0";
  struct Case {
    std::string faces;  // after "cube 0 0 0 "
    std::array<const std::string*, 6> expect;
  };
  const std::vector<Case> cases = {
      {a + " " + a + " " + a + " " + a + " " + a + " " + a, {&a, &a, &a, &a, &a, &a}},
      {a + " " + b + " " + b + " " + a + " " + a + " " + b, {&a, &b, &b, &a, &a, &b}},
      {a + "  " + a + "\t" + a + "\n" + a + "\r\n" + a + " " + a, {&a, &a, &a, &a, &a, &a}},
      {a + " 0.5 0.25 0 1 1 1 1 1 " + a + " 0.5  0.25 0 1 1 1 1 1 " + a + " " + a, {&a, &a, &a, &a, &a, &a}},
      {a + " " + a + " # a comment\n" + a + " " + a + " " + a + "#x\n" + a, {&a, &a, &a, &a, &a, &a}},
      {b + " " + b + " " + b + " " + b + " " + b + " " + b, {&b, &b, &b, &b, &b, &b}},
  };
  auto faceOf = [](const std::string& text) {
    FaceAttr f;
    const bool isA = text.back() == '1';
    f.color = {0.5f, 0.25f, 0.0f, 1.0f};
    f.factors = {1, 1, 1};
    f.smooth = isA;
    return f;
  };
  for (const Case& c : cases) {
    const std::string text = "type 1\ncube 0 0 0 " + c.faces + "\ncube 1 0 0 " + c.faces;  // the last at the very end
    INFO(text);
    auto r = io::readBrl(bytesOf(text));
    INFO(r.error());
    REQUIRE(r.ok());
    REQUIRE(r->cubes->size() == 2);
    for (const glm::ivec3 cell : {glm::ivec3(0, 0, 0), glm::ivec3(1, 0, 0)})
      for (int d = 0; d < kDirCount; ++d) CHECK(r->cubes->find(cell)->faces[d] == faceOf(*c.expect[d]));
  }
  // Not a repeat: a longer number; too many and too few numbers after repeats.
  CHECK_ERR(readError, "type 1\ncube 0 0 0 " + a + " " + a + "0 " + a + " " + a + " " + a + " " + a + "\n",
            "line 2: smooth flag of the " + std::string(dirName(1)) + " face is 10");
  CHECK(readError("type 1\ncube 0 0 0 " + a + " " + a + " " + a + "\n" + a + " " + a + " " + a + " 1\n") ==
        "line 2: expected 51 numbers after 'cube', got 52");
  CHECK(readError("type 1\ncube 0 0 0 " + a + " " + a + " " + a + "\n" + a + " " + a + "\n") ==
        "line 2: expected 51 numbers after 'cube', got 43");
  // A repeated face's errors are the first face's, found there first; a later bad face names its line.
  CHECK(readError("type 1\ncube 0 0 0 " + a + " " + a + "\n" + a + " " + a + " " + a + "\n0.5 0.25 0 1 1 1 1 2\n") ==
        "line 4: smooth flag of the top face is 2, must be 0 or 1");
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
  CHECK(readError("type 1.3\n") == "line 1: expected 'type 1', 'type 1.1', 'type 1.2' or 'type 2'");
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

// Bits of a float / double, with -0 read as +0 (the writer writes "0").
static uint32_t bitsOf(float v) {
  uint32_t b;
  v += 0.0f;
  std::memcpy(&b, &v, 4);
  return b;
}
static uint64_t bitsOf(double v) {
  uint64_t b;
  v += 0.0;
  std::memcpy(&b, &v, 8);
  return b;
}
static std::vector<std::string> tokensOf(const std::string& text) {
  std::vector<std::string> t;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    size_t s = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > s) t.push_back(text.substr(s, i - s));
  }
  return t;
}

TEST_CASE("BRL numbers are the shortest text that reads back as exactly the same float or double", "[io][brl]") {
  std::mt19937 rng(12345);
  auto floatOfBits = [](uint32_t b) {
    float f;
    std::memcpy(&f, &b, 4);
    return f;
  };
  auto doubleOfBits = [](uint64_t b) {
    double d;
    std::memcpy(&d, &b, 8);
    return d;
  };
  // Type 1: colours and factors are floats in [0, 1], among them denormals, 1e-20 and -0.
  std::vector<float> fs = {0.0f, -0.0f, 1.0f, 0.5f, 0.1f, 1.0f / 3, 1e-20f, 1e-45f, std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::min(), floatOfBits(0x007fffffu), std::nextafter(1.0f, 0.0f),
                           // "7.038531e-26": read as a double, it lies exactly halfway between two floats
                           floatOfBits(0x15ae43fdu)};
  for (int i = 0; i < 3000; ++i) fs.push_back(floatOfBits(uint32_t(rng() % 0x3f800001u)));  // [0, 1]
  for (int i = 0; i < 500; ++i) fs.push_back(floatOfBits(uint32_t(rng() % 0x00800000u)));   // denormals
  for (int i = 0; i < 255; ++i) fs.push_back(float(i) / 255.0f);
  CubeGrid g;
  size_t k = 0;
  for (int x = 0; k < fs.size(); ++x) {
    Cube c;
    c.cell = {x, 0, 0};
    for (FaceAttr& a : c.faces) {
      float* slot[7] = {&a.color.r, &a.color.g, &a.color.b, &a.color.a, &a.factors.face, &a.factors.edge, &a.factors.vertex};
      for (float* s : slot) *s = k < fs.size() ? fs[k++] : 0.25f;
    }
    g.put(c);
  }
  auto f1 = write(&io::writeBrl, nullptr, &g);
  const std::string text = textOf(f1[0].bytes);
  auto r = io::readBrl(f1[0].bytes);
  INFO(r.error());
  REQUIRE(r.ok());
  REQUIRE(r->cubes);
  REQUIRE(r->cubes->size() == g.size());
  size_t checked = 0;
  for (const Cube& c : g.cubes()) {
    const Cube* b = r->cubes->find(c.cell);
    REQUIRE(b);
    for (int d = 0; d < 6; ++d) {
      const FaceAttr &x = c.faces[d], &y = b->faces[d];
      const float xs[7] = {x.color.r, x.color.g, x.color.b, x.color.a, x.factors.face, x.factors.edge, x.factors.vertex};
      const float ys[7] = {y.color.r, y.color.g, y.color.b, y.color.a, y.factors.face, y.factors.edge, y.factors.vertex};
      for (int i = 0; i < 7; ++i, ++checked) {
        INFO(xs[i]);
        REQUIRE(bitsOf(xs[i]) == bitsOf(ys[i]));
      }
    }
  }
  REQUIRE(checked >= fs.size());
  auto tok = tokensOf(text);
  CHECK(std::find(tok.begin(), tok.end(), "-0") == tok.end());
  CHECK(std::find(tok.begin(), tok.end(), "1e-20") != tok.end());
  CHECK(std::find(tok.begin(), tok.end(), "1e-45") != tok.end());  // the smallest denormal
  CHECK(std::find(tok.begin(), tok.end(), "0.8") != tok.end());    // 204/255
  for (const std::string& t : tok)  // shortest: no float needs more than 9 significant digits
    CHECK(t.size() <= 15);

  // Type 2: positions are doubles: floats of every magnitude (3e38, 1e-20, denormals), random
  // doubles, -0; face colours floats in [0, 1].
  std::vector<double> ds = {0.0, -0.0, 3e38, double(3e38f), 1e-20, double(1e-20f), 1e20, 1e16, 1e15, 1e-5,
                            std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(), double(std::numeric_limits<float>::max()),
                            double(std::numeric_limits<float>::denorm_min())};
  for (int i = 0; i < 2000; ++i) {
    float f = floatOfBits(uint32_t(rng()));
    if (std::isfinite(f)) ds.push_back(f);
  }
  std::mt19937_64 rng64(777);
  for (int i = 0; i < 2000; ++i) {
    double d = doubleOfBits(rng64());
    if (std::isfinite(d)) ds.push_back(d);
  }
  while (ds.size() % 9 != 0) ds.push_back(0.5);
  PolyMesh m;
  for (size_t i = 0; i < ds.size(); i += 3) m.addVertex({ds[i], ds[i + 1], ds[i + 2]});
  for (uint32_t v = 0; v + 2 < m.positions.size(); v += 3) {
    const uint32_t tri[3] = {v, v + 1, v + 2};
    FaceData fd;
    fd.color = {fs[v % fs.size()], fs[(v + 1) % fs.size()], fs[(v + 2) % fs.size()], -0.0f};
    m.addFace(tri, 3, fd);
  }
  auto f2 = write(&io::writeBrl, &m);
  auto r2 = io::readBrl(f2[0].bytes);
  INFO(r2.error());
  REQUIRE(r2.ok());
  REQUIRE(r2->mesh);
  REQUIRE(r2->mesh->positions.size() == m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      INFO(m.positions[i][a]);
      REQUIRE(bitsOf(m.positions[i][a]) == bitsOf(r2->mesh->positions[i][a]));
    }
  for (size_t f = 0; f < m.faceCount(); ++f)
    for (int i = 0; i < 4; ++i) REQUIRE(bitsOf((&m.faces[f].color.r)[i]) == bitsOf((&r2->mesh->faces[f].color.r)[i]));
  const std::string text2 = textOf(f2[0].bytes);
  auto tok2 = tokensOf(text2);
  CHECK(std::find(tok2.begin(), tok2.end(), "-0") == tok2.end());
  CHECK(std::find(tok2.begin(), tok2.end(), "3e+38") != tok2.end());
  CHECK(std::find(tok2.begin(), tok2.end(), "1e-20") != tok2.end());
  CHECK(std::find(tok2.begin(), tok2.end(), "5e-324") != tok2.end());
  for (const std::string& t : tok2) CHECK(t.size() <= 24);  // at most 17 significant digits
}

TEST_CASE("BRL numbers: what strtod reads of a decimal token, also with a leading '+'", "[io][brl]") {
  // One vertex with the token as x; accepted or not, and the value, as strtod gives them.
  std::mt19937 rng(99);
  const char alphabet[] = "0123456789+-.eE";
  for (int i = 0; i < 3000; ++i) {
    std::string t;
    size_t n = 1 + rng() % 8;
    for (size_t j = 0; j < n; ++j) t += alphabet[rng() % (sizeof alphabet - 1)];
    if (i < 40) t = std::vector<std::string>{"+1", "+.5", "+-1", "++1", "-+1", "+", "-", ".", "1e", "1e+", "1.e5", ".e5",
                                             "5.", "-.5", "1E-3", "00012", "1e999", "-1e999", "1e-999", "+1e+1"}[size_t(i) % 20];
    char* end = nullptr;
    double want = std::strtod(t.c_str(), &end);
    bool valid = end == t.c_str() + t.size() && t.find_first_of("0123456789") != std::string::npos;
    auto r = io::readBrl(bytesOf("type 2\nv " + t + " 0 0\nv 1 0 0\nv 0 1 0\ne 0 1\ne 1 2\ne 2 0\nf 0 1 2 0 1 2 1 1 1 1 0\n"));
    INFO(t);
    if (!valid) {
      CHECK_FALSE(r.ok());
    } else if (!std::isfinite(want)) {
      REQUIRE_FALSE(r.ok());
      CHECK(r.error().find("not a finite number") != std::string::npos);
    } else {
      REQUIRE(r.ok());
      CHECK(bitsOf(r->mesh->positions[0].x) == bitsOf(want));
    }
  }
}

TEST_CASE("the autosave's BRL writer: a slice at a time, unchanged lines reused, the model as it was at the start",
          "[io][brl]") {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> coord(0, 20);
  CubeGrid grid;
  for (int i = 0; i < 3000; ++i) {
    Cube c = bl::test::cubeWith({coord(rng), coord(rng), coord(rng)}, i % 3 ? Preset::Sphere : Preset::Block,
                                {float(i % 256) / 255.0f, 0.25f, 0.5f, 1.0f});
    grid.put(c);
  }
  io::BrlCubeWriter writer;
  for (int pass = 0; pass < 3; ++pass) {
    const CubeGrid atStart = grid;
    writer.begin(grid);
    int steps = 0;
    io::Bytes bytes, piece;
    const bool byBytes = pass == 1;  // slices cut by size instead of by time
    for (bool done = false; !done;) {
      done = byBytes ? writer.step(1e9, 2000) : writer.step(0.0);  // the smallest slices: 16 cubes each
      writer.takeWritten(piece);
      if (byBytes) CHECK(piece.size() < 2000 + 1000);  // the cap and at most one cube's line
      bytes.insert(bytes.end(), piece.begin(), piece.end());
      if (done) break;
      ++steps;
      // Edits while the file is being written do not reach it.
      grid.remove(grid.cubes().front().cell);
      Cube late = bl::test::cubeWith({30 + steps, 0, 0}, Preset::Octahedron);
      grid.put(late);
    }
    CHECK(steps >= (byBytes ? int(bytes.size() / 3000) : int(atStart.size() / 16) - 1));
    auto read = io::readBrl(bytes);
    REQUIRE(read.ok());
    REQUIRE(read->cubes);
    CHECK(read->cubes->sameModel(atStart));
    CHECK(writer.takeWritten().empty());  // every piece taken once
    // Change some cubes' colours: their lines are printed anew, the others copied.
    for (int i = 0; i < 50; ++i) {
      Cube c = grid.cubes()[size_t(i * 7) % grid.size()];
      c.faces[2].color = {0.9f, 0.1f, float(pass) / 3.0f, 0.5f};
      grid.put(c);
    }
  }
}

TEST_CASE("entity cubes round-trip as type 1.1; type 1 readers' files and refusals stay as they were", "[io][brl][entity]") {
  CubeGrid g = test::gridOf({{5, 0, 0}}, Preset::Sphere);
  for (int x = 0; x < 2; ++x)
    for (int z = 0; z < 3; ++z) {
      Cube c = test::cubeWith({x, 0, z}, Preset::Sphere);
      c.entity = 4;
      g.put(c);
    }
  auto f1 = write(&io::writeBrl, nullptr, &g);
  const std::string text(f1[0].bytes.begin(), f1[0].bytes.end());
  CHECK(text.find("type 1.1\n") != std::string::npos);
  CHECK(std::count(text.begin(), text.end(), '\n') == 2 + 7);
  CHECK(text.find(" entity 4\n") != std::string::npos);
  auto r = io::readBrl(f1[0].bytes);
  REQUIRE(r.ok());
  REQUIRE(r->cubes->sameModel(g));
  CHECK(r->cubes->entityIds() == std::vector<uint32_t>{4});
  REQUIRE(write(&io::writeBrl, nullptr, &*r->cubes)[0].bytes == f1[0].bytes);
  // Without entities the file is type 1, as before.
  CubeGrid plain = test::gridOf({{0, 0, 0}});
  const auto f2 = write(&io::writeBrl, nullptr, &plain);
  CHECK(std::string(f2[0].bytes.begin(), f2[0].bytes.end()).find("type 1\n") != std::string::npos);
  // The mistakes a hand-written file can make.
  const std::string line = cubeLine(0, 0, 0);
  auto inEntity2 = [](const std::string& cube) { return cube.substr(0, cube.size() - 1) + " entity 2\n"; };
  const std::string withEntity = inEntity2(line);
  CHECK(readError("type 1\n" + withEntity) == "line 2: 'entity' needs a file of type 1.1");
  CHECK_ERR(readError, "type 1.1\n" + line.substr(0, line.size() - 1) + " entity 0\n", "line 2: 'entity' takes one whole number");
  CHECK_ERR(readError, "type 1.1\n" + line.substr(0, line.size() - 1) + " entity 2.5\n", "line 2: 'entity' takes one whole number");
  CHECK_ERR(readError, "type 1.1\n" + line.substr(0, line.size() - 1) + " entity\n", "line 2: 'entity' takes one whole number");
  // Two cells far apart with one id would make a box of 10^15 cells.
  CHECK_ERR(readError, "type 1.1\n" + withEntity + inEntity2(cubeLine(200000, 200000, 200000)), "entity 2 spans");
}
