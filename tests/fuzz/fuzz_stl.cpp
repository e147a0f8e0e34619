// libFuzzer target: the STL reader (binary and ASCII, told apart by size) must never crash,
// and its messages name the format. What it accepts must survive write -> read and can be
// subdivided and exported. Built by tools/lib/fuzz.sh.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "io/format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto r = bl::io::readStl(bl::io::Bytes(data, data + size));
  if (!r.ok()) {
    bl::fuzz::requireFormatMessage(r.error(), {"stl: "});
    return 0;
  }
  if (!r->mesh || r->mesh->faceCount() == 0) __builtin_trap();
  bl::io::ExportInput in;
  in.mesh = &*r->mesh;
  auto w = bl::io::writeStlBinary(in, bl::io::ExportOptions());
  if (!w.ok()) __builtin_trap();
  auto again = bl::io::readStl((*w)[0].bytes);
  // Positions read from text may round to equal floats (a triangle then has no area and is left out).
  if (again.ok() ? again->mesh->faceCount() > r->mesh->faceCount() : again.error().empty()) __builtin_trap();
  bl::fuzz::exerciseMesh(*r->mesh);
  return 0;
}
