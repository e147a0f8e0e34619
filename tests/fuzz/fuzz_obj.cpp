// libFuzzer target: the OBJ reader (tinyobjloader + our checks) must never crash. The input
// is split at the first "\n@@mtl\n" into OBJ and MTL text, so the material parser is fuzzed
// too. What it accepts must survive write -> read. Built by tools/lib/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_common.h"
#include "io/format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char kSep[] = "\n@@mtl\n";
  const size_t sepLen = sizeof kSep - 1;
  size_t split = size;
  for (size_t i = 0; i + sepLen <= size; ++i)
    if (std::memcmp(data + i, kSep, sepLen) == 0) {
      split = i;
      break;
    }
  bl::io::Bytes obj(data, data + split);
  bl::io::Bytes mtl;
  if (split < size) mtl.assign(data + split + sepLen, data + size);
  auto r = bl::io::readObjWithMtl(obj, mtl);
  if (!r.ok()) {
    bl::fuzz::requireLineMessage(r.error());
    return 0;
  }
  if (!r->mesh || r->mesh->faceCount() == 0) __builtin_trap();
  bl::io::ExportInput in;
  in.mesh = &*r->mesh;
  auto w = bl::io::writeObj(in, bl::io::ExportOptions());
  if (!w.ok()) __builtin_trap();
  auto again = bl::io::readObjWithMtl((*w)[0].bytes, (*w)[1].bytes);
  if (!again.ok() || again->mesh->corners != r->mesh->corners || again->mesh->positions != r->mesh->positions)
    __builtin_trap();
  bl::fuzz::exerciseMesh(*r->mesh);
  return 0;
}
