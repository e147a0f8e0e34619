// Uniform Catmull-Clark on OpenSubdiv Far (topology refiner + primvar refiner), positions only:
// the benchmarks' yardstick (bench_core.cpp in-process, osd_convert.cpp as a whole program).
#pragma once
#include <memory>
#include <vector>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

namespace bl::bench {

struct OsdVertex {
  float p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdVertex& s, float w) {
    for (int i = 0; i < 3; ++i) p[i] += w * s.p[i];
  }
};

struct OsdRefined {
  std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> refiner;
  std::vector<OsdVertex> vertices;  // every level's, the finest last
  const OsdVertex* finest = nullptr;
};

// `counts` corners per face, `indices` their vertices, `positions` xyz per vertex.
inline OsdRefined osdRefineUniform(const std::vector<int>& counts, const std::vector<int>& indices,
                                   const std::vector<float>& positions, int levels) {
  using namespace OpenSubdiv;
  Far::TopologyDescriptor desc;
  desc.numVertices = int(positions.size() / 3);
  desc.numFaces = int(counts.size());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  OsdRefined out;
  out.refiner.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
  out.refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  out.vertices.resize(size_t(out.refiner->GetNumVerticesTotal()));
  for (int i = 0; i < desc.numVertices; ++i)
    for (int k = 0; k < 3; ++k) out.vertices[size_t(i)].p[k] = positions[size_t(3 * i + k)];
  Far::PrimvarRefiner primvars(*out.refiner);
  OsdVertex* src = out.vertices.data();
  for (int l = 1; l <= levels; ++l) {
    OsdVertex* dst = src + out.refiner->GetLevel(l - 1).GetNumVertices();
    primvars.Interpolate(l, src, dst);
    src = dst;
  }
  out.finest = src;
  return out;
}

}  // namespace bl::bench
