// The benchmark's yardstick for `bricklayer-cli convert IN.obj OUT.obj --subdiv N`: the same
// whole process (read an OBJ, uniform Catmull-Clark, write an OBJ) on OpenSubdiv's Far, with
// tinyobjloader to read and {fmt}'s shortest float text to write, as a plain converter would.
//   bl_osd_convert IN.obj OUT.obj LEVELS
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
#define FMT_HEADER_ONLY
#include <fmt/format.h>

#include "osd_uniform.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bl_osd_convert IN.obj OUT.obj LEVELS\n");
    return 2;
  }
  using namespace OpenSubdiv;
  const int levels = std::stoi(argv[3]);
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  if (!reader.ParseFromFile(argv[1], config)) {
    std::fprintf(stderr, "%s: %s\n", argv[1], reader.Error().c_str());
    return 1;
  }
  const auto& positions = reader.GetAttrib().vertices;
  std::vector<int> counts, indices;
  for (const auto& shape : reader.GetShapes()) {
    for (unsigned char n : shape.mesh.num_face_vertices) counts.push_back(n);
    for (const auto& i : shape.mesh.indices) indices.push_back(i.vertex_index);
  }
  const bl::bench::OsdRefined refined = bl::bench::osdRefineUniform(counts, indices, positions, levels);
  const Far::TopologyLevel& last = refined.refiner->GetLevel(levels);
  const bl::bench::OsdVertex* src = refined.finest;
  fmt::memory_buffer out;
  for (int i = 0; i < last.GetNumVertices(); ++i)
    fmt::format_to(std::back_inserter(out), "v {} {} {}\n", src[i].p[0], src[i].p[1], src[i].p[2]);
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    out.push_back('f');
    for (int corner : last.GetFaceVertices(f)) fmt::format_to(std::back_inserter(out), " {}", corner + 1);
    out.push_back('\n');
  }
  FILE* file = std::fopen(argv[2], "wb");
  if (!file || std::fwrite(out.data(), 1, out.size(), file) != out.size()) return 1;
  return std::fclose(file) == 0 ? 0 : 1;
}
