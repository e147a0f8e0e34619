// Export -> import round trips through the glTF and STL readers: every example model at
// levels 0 and 1, in every format both can read.
#include <catch2/catch.hpp>

#include <map>

#include "io/io_util.h"
#include "io_test_util.h"

using namespace bl;
using namespace bl::iotest;

namespace {

io::Bytes exportAs(const std::string& id, const PolyMesh& m) {
  io::ExportInput in;
  in.mesh = &m;
  const io::ExportOptions o;  // the formats' own axes: STL +Z up, glTF +Y
  auto r = io::formatById(id)->write(in, o);
  REQUIRE(r.ok());
  return (*r)[0].bytes;
}

// The mesh as the writers triangulate it (a non-planar quad's volume depends on its diagonal).
PolyMesh triangulated(const PolyMesh& m) {
  PolyMesh t;
  t.positions = m.positions;
  std::vector<uint32_t> tris;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    io::detail::triangulateFace(m, f, tris);
    for (size_t i = 0; i + 2 < tris.size(); i += 3) {
      const uint32_t v[3] = {m.faceCorners(f)[tris[i]], m.faceCorners(f)[tris[i + 1]], m.faceCorners(f)[tris[i + 2]]};
      t.addFace(v, 3, m.faces[f]);
    }
  }
  return t;
}

// Triangles per colour, colours matched within 1/255 to the original's.
std::map<size_t, size_t> trianglesPerColour(const PolyMesh& back, const std::vector<Rgba>& palette) {
  std::map<size_t, size_t> out;
  for (const FaceData& f : back.faces) {
    size_t found = palette.size();
    for (size_t i = 0; i < palette.size(); ++i) {
      const Rgba& c = palette[i];
      if (std::abs(c.r - f.color.r) <= 1 / 255.0 && std::abs(c.g - f.color.g) <= 1 / 255.0 &&
          std::abs(c.b - f.color.b) <= 1 / 255.0 && std::abs(c.a - f.color.a) <= 1 / 255.0)
        found = i;
    }
    ++out[found];
  }
  return out;
}

}  // namespace

TEST_CASE("export -> import: glb, gltf, stl, stl-ascii keep triangles, closedness, volume, bounds, colours", "[io][import]") {
  for (const char* example : {"chair", "spaceship", "sphere"})
    for (int level : {0, 1}) {
      PolyMesh m = subdivide(shellOf(loadExample(example)), level);
      MeshStats want = analyze(triangulated(m));
      std::vector<Rgba> palette;
      std::map<size_t, size_t> wantPerColour;
      for (size_t f = 0; f < m.faceCount(); ++f) {
        size_t i = std::find(palette.begin(), palette.end(), m.faces[f].color) - palette.begin();
        if (i == palette.size()) palette.push_back(m.faces[f].color);
        wantPerColour[i] += m.faceSize(f) - 2;
      }
      for (const char* id : {"glb", "gltf", "stl", "stl-ascii"}) {
        INFO(example << " level " << level << " as " << id);
        const io::FileFormat* fmt = io::formatById(id);
        REQUIRE(fmt->read);
        auto r = fmt->read(exportAs(id, m));
        INFO((r.ok() ? std::string() : r.error()));
        REQUIRE(r.ok());
        REQUIRE(r->mesh);
        REQUIRE_FALSE(r->cubes);
        const PolyMesh& back = *r->mesh;
        MeshStats got = analyze(back);
        CHECK(got.faces == want.faces);
        CHECK(got.triangles == want.triangles);
        CHECK(got.closed);
        CHECK(got.oriented);
        CHECK(got.volume == Approx(want.volume).epsilon(1e-5));
        const bool stl = std::string(id).rfind("stl", 0) == 0;
        // STL is written +Z up and read back turned to +Y: the model's own bounds again.
        for (int k = 0; k < 3; ++k) {
          CHECK(got.bboxMin[k] == Approx(want.bboxMin[k]).margin(1e-5));
          CHECK(got.bboxMax[k] == Approx(want.bboxMax[k]).margin(1e-5));
        }
        if (stl) {
          for (const FaceData& f : back.faces) REQUIRE(f.color == Rgba{});
        } else {
          CHECK(trianglesPerColour(back, palette) == wantPerColour);
        }
      }
    }
}

TEST_CASE("formatForFileName finds the readers for .gltf, .glb and .stl", "[io][import]") {
  for (const char* name : {"a.gltf", "b.GLB", "c.stl", "dir.x/d.Stl"}) {
    const io::FileFormat* f = io::formatForFileName(name);
    REQUIRE(f);
    CHECK(f->read);
  }
  PolyMesh m = shellOf(loadExample("chair"));
  auto r = io::readModel(exportAs("glb", m), "chair.glb");
  REQUIRE(r.ok());
  CHECK(r->mesh->faceCount() == analyze(m).triangles);
}

TEST_CASE("fromFileAxes undoes toFileAxes", "[io]") {
  const glm::dvec3 p(1.5, -2.25, 7);
  for (io::UpAxis up : {io::UpAxis::Y, io::UpAxis::Z}) CHECK(io::fromFileAxes(io::toFileAxes(p, up), up) == p);
  CHECK(io::fromFileAxes(glm::dvec3(0, 0, 5), io::UpAxis::Z) == glm::dvec3(0, 5, 0));  // file +Z is the model's +Y
}
