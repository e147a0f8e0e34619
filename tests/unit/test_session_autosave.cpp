// The browser's autosave through the Session: the pieces of each slice, capped in size, make the
// file of the model as it was when the save began, in both phases.
#include <catch2/catch.hpp>

#include "io/format.h"
#include "session/session.h"

using namespace bl;

namespace {

io::Bytes autosaveWhole(Session& s, size_t maxBytes, int& slices) {
  s.beginAutosave();
  io::Bytes file;
  slices = 0;
  for (bool done = false; !done;) {
    const io::Bytes& piece = s.stepAutosave(1e9, maxBytes, done);
    CHECK(piece.size() <= maxBytes + 1000);  // the cap and at most one cube's line
    file.insert(file.end(), piece.begin(), piece.end());
    ++slices;
  }
  return file;
}

}  // namespace

TEST_CASE("autosave: slices capped in bytes make the whole file, of cubes and of a post-processing mesh",
          "[session][autosave]") {
  Session s;
  s.newModel();
  REQUIRE(s.run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 12}, {"ny", 3}, {"nz", 12}})["ok"] == true);
  int slices = 0;
  const io::Bytes cubes = autosaveWhole(s, 4096, slices);
  CHECK(slices > int(cubes.size() / 5000));
  auto read = io::readBrl(cubes);
  REQUIRE(read.ok());
  REQUIRE(read->cubes);
  CHECK(read->cubes->sameModel(s.editor.grid()));

  REQUIRE(s.run({{"op", "enterPostProcessing"}})["ok"] == true);
  const io::Bytes mesh = autosaveWhole(s, 4096, slices);
  io::ExportInput in;
  in.mesh = &s.editor.postMesh();
  auto whole = io::writeBrl(in, io::ExportOptions());
  REQUIRE(whole.ok());
  CHECK(mesh == whole->front().bytes);
  CHECK(slices == int((mesh.size() + 4095) / 4096));
}
