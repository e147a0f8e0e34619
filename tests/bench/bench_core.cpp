// Core benchmarks (tools/bench): shell build and local update, subdivision at levels 1-3, an edit
// through the Editor with the live view, OpenSubdiv's Far on the same meshes as the reference,
// and BRL/OBJ text writing and reading (what the browser's autosave does every 2 s).
// Prints one line per measurement: best of N wall-clock runs (io: the median).
//   bl_bench [RUNS] [all|core|io]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "../unit/core_test_util.h"
#include "core/edit/editor.h"
#include "core/shell/shell.h"
#include "core/subdiv/refine.h"
#include "io/format.h"

#ifdef BL_HAVE_OPENSUBDIV
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#endif

using namespace bl;

static double bestMs(int runs, const std::function<void()>& fn) {
  double best = 1e30;
  for (int i = 0; i < runs; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    fn();
    auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

static double medianMs(int runs, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    fn();
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Half of the cells of a 27^3 block, chosen at random (fixed seed): 9842 cubes, every one with
// its own colour from 8-bit channels (as the colour picker gives them), presets mixed.
static CubeGrid sponge() {
  std::mt19937 rng(20240607u);
  std::vector<glm::ivec3> cells;
  for (int z = 0; z < 27; ++z)
    for (int y = 0; y < 27; ++y)
      for (int x = 0; x < 27; ++x) cells.push_back({x, y, z});
  for (size_t i = cells.size() - 1; i > 0; --i) std::swap(cells[i], cells[rng() % (i + 1)]);
  cells.resize((cells.size() + 1) / 2);
  CubeGrid g;
  auto channel = [&] { return float(rng() % 256) / 255.0f; };
  for (const glm::ivec3& c : cells) {
    Rgba col{channel(), channel(), channel(), 1.0f};
    Cube cube = test::cubeWith(c, rng() % 2 ? Preset::Sphere : Preset::Block, col);
    cube.faces[rng() % 6].smooth = false;
    g.put(cube);
  }
  return g;
}

static void benchIo(int runs) {
  runs = std::max(runs, 11);
  CubeGrid g = sponge();
  const std::string what = std::to_string(g.size()) + "-cube random sponge";
  io::ExportInput in;
  in.cubes = &g;
  io::ExportOptions o;
  io::Bytes brl;
  std::printf("%-52s %12.2f\n", ("BRL write, " + what).c_str(), medianMs(runs, [&] {
                auto r = io::writeBrl(in, o);
                if (!r.ok()) std::abort();
                brl = std::move(r->front().bytes);
              }));
  std::printf("%-52s %12.2f\n", ("BRL read, " + what).c_str(), medianMs(runs, [&] {
                auto r = io::readBrl(brl);
                if (!r.ok() || !r->cubes || r->cubes->size() != g.size()) std::abort();
              }));
  PolyMesh shell = shellMeshOf(g);
  io::ExportInput mi;
  mi.mesh = &shell;
  const std::string mwhat = "its shell (" + std::to_string(shell.faceCount()) + " quads)";
  std::printf("%-52s %12.2f\n", ("BRL type 2 write, " + mwhat).c_str(), medianMs(runs, [&] {
                if (!io::writeBrl(mi, o).ok()) std::abort();
              }));
  std::printf("%-52s %12.2f\n", ("OBJ write, " + mwhat).c_str(), medianMs(runs, [&] {
                if (!io::writeObj(mi, o).ok()) std::abort();
              }));
  std::printf("%-52s %12.2f\n", ("ASCII STL write, " + mwhat).c_str(), medianMs(runs, [&] {
                if (!io::writeStlAscii(mi, o).ok()) std::abort();
              }));
}

static CubeGrid box(int n) {  // n x n x n solid block: 6 n^2 exposed quads
  CubeGrid g;
  Cube c;
  for (FaceAttr& f : c.faces) f.factors = presetFactors(Preset::Sphere);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        c.cell = {x, y, z};
        g.put(c);
      }
  return g;
}

#ifdef BL_HAVE_OPENSUBDIV
struct OsdVertex {
  float p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdVertex& s, float w) {
    for (int i = 0; i < 3; ++i) p[i] += w * s.p[i];
  }
};
static void osdRefine(const PolyMesh& m, int levels) {
  using namespace OpenSubdiv;
  std::vector<int> counts(m.faceCount(), 4), indices(m.corners.begin(), m.corners.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = int(m.vertexCount());
  desc.numFaces = int(m.faceCount());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> r(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
  r->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  std::vector<OsdVertex> v(r->GetNumVerticesTotal());
  for (size_t i = 0; i < m.vertexCount(); ++i)
    for (int k = 0; k < 3; ++k) v[i].p[k] = float(m.positions[i][k]);
  Far::PrimvarRefiner pr(*r);
  OsdVertex* src = v.data();
  for (int l = 1; l <= levels; ++l) {
    OsdVertex* dst = src + r->GetLevel(l - 1).GetNumVertices();
    pr.Interpolate(l, src, dst);
    src = dst;
  }
}
#endif

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::stoi(argv[1]) : 5;
  const char* which = argc > 2 ? argv[2] : "all";
  std::printf("%-52s %12s\n", "benchmark (best of runs; io: median)", "ms");
  if (std::strcmp(which, "core") != 0) benchIo(runs);
  if (std::strcmp(which, "io") == 0) return 0;
  for (int n : {32, 64}) {
    CubeGrid g = box(n);
    Shell shell;
    std::printf("%-52s %12.2f\n", ("shell rebuild, " + std::to_string(g.size()) + " cubes").c_str(),
                bestMs(runs, [&] { shell.rebuild(g); }));
    PolyMesh base;
    std::vector<Shell::FaceSource> src;
    shell.buildMesh(g, base, src);
    std::printf("%-52s %12.3f\n", ("shell local update (1 cube added), " + std::to_string(g.size()) + " cubes").c_str(),
                bestMs(runs, [&] {
                  Cube c;
                  c.cell = {n, 0, 0};
                  g.put(c);
                  shell.update(g, {c.cell});
                  g.remove(c.cell);
                  shell.update(g, {c.cell});
                }) / 2);
    for (int level = 1; level <= 3; ++level) {
      std::string what = std::to_string(base.faceCount()) + " quads, level " + std::to_string(level);
      std::printf("%-52s %12.2f\n", ("subdivide (ours), " + what).c_str(), bestMs(runs, [&] { subdivide(base, level); }));
#ifdef BL_HAVE_OPENSUBDIV
      std::printf("%-52s %12.2f\n", ("subdivide (OpenSubdiv Far), " + what).c_str(), bestMs(runs, [&] { osdRefine(base, level); }));
#endif
    }
  }
  // One edit through the Editor, then the view at level 1 and 2 (what a user waits for).
  for (int level : {0, 1, 2}) {
    Editor e;
    e.replaceWithCubes(box(32), "bench");
    e.run({{"op", "setSubdivLevel"}, {"level", level}});
    e.displayMesh();
    int i = 0;
    std::printf("%-52s %12.2f\n", ("edit + live view, 32768 cubes, level " + std::to_string(level)).c_str(), bestMs(runs, [&] {
                  e.run({{"op", "addCube"}, {"x", 40 + i++}, {"y", 0}, {"z", 0}});
                  e.displayMesh();
                }));
  }
  return 0;
}
