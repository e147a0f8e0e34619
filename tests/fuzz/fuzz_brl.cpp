// libFuzzer target: the BRL reader must never crash, and what it accepts must survive
// write -> read unchanged (the texture and materials of type 1.2 too); errors name the line;
// accepted models subdivide and export.
// Built by tools/lib/fuzz.sh.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "io/format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bl::io::Bytes bytes(data, data + size);
  auto r = bl::io::readBrl(bytes);
  if (!r.ok()) {
    bl::fuzz::requireLineMessage(r.error());
    return 0;
  }
  bl::io::ExportInput in;
  if (r->cubes) in.cubes = &*r->cubes;
  if (r->mesh) in.mesh = &*r->mesh;
  if (r->atlas) in.atlas = &*r->atlas;
  in.materials = &r->materials;
  auto w = bl::io::writeBrl(in, bl::io::ExportOptions());
  if (!w.ok()) __builtin_trap();
  auto again = bl::io::readBrl((*w)[0].bytes);
  if (!again.ok()) __builtin_trap();
  if (r->cubes && (!again->cubes || !again->cubes->sameModel(*r->cubes))) __builtin_trap();
  if (r->atlas.has_value() != again->atlas.has_value() || (r->atlas && !again->atlas->samePixels(*r->atlas)) ||
      again->materials != r->materials)
    __builtin_trap();
  if (r->mesh && (!again->mesh || again->mesh->positions != r->mesh->positions ||
                  again->mesh->corners != r->mesh->corners))
    __builtin_trap();
  if (r->cubes) bl::fuzz::exerciseCubes(*r->cubes);
  if (r->mesh) bl::fuzz::exerciseMesh(*r->mesh);
  return 0;
}
