// libFuzzer target: the glTF reader (tinygltf + our checks of the GLB container, accessors,
// indices and nodes) must never crash, read no file and name the format in its messages. What
// it accepts must survive write -> read. Built by tools/lib/fuzz.sh; seeds are .glb and .gltf.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "io/format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto r = bl::io::readGltf(bl::io::Bytes(data, data + size));
  if (!r.ok()) {
    bl::fuzz::requireFormatMessage(r.error(), {"gltf: ", "glb: "});
    return 0;
  }
  if (!r->mesh || r->mesh->faceCount() == 0) __builtin_trap();
  bl::io::ExportInput in;
  in.mesh = &*r->mesh;
  auto w = bl::io::writeGlb(in, bl::io::ExportOptions());
  if (!w.ok()) __builtin_trap();
  auto again = bl::io::readGlb((*w)[0].bytes);
  if (!again.ok() || again->mesh->faceCount() > r->mesh->faceCount()) __builtin_trap();
  bl::fuzz::exerciseMesh(*r->mesh);
  return 0;
}
