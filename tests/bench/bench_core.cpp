// Core benchmarks (tools/bench): shell build and local update, subdivision at levels 1-3, an edit
// through the Editor with the live view, OpenSubdiv's Far on the same meshes as the reference,
// and BRL/OBJ text writing and reading (what the browser's autosave does every 2 s).
// Prints one line per measurement: best of N wall-clock runs (io: the median).
//   bl_bench [RUNS] [all|core|io|pipeline|post]
//   bl_bench models DIR     writes sponge.brl (and sponge-textured.brl), terrain.brl, their 100k-cube kin and box128.obj there (for tests/bench/browser.mjs)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "../unit/core_test_util.h"
#include "core/edit/editor.h"
#include "core/stopwatch.h"
#include "core/shell/shell.h"
#include "core/subdiv/live_surface.h"
#include "core/mesh/mesh_ops.h"
#include "core/mesh/normals.h"
#include "core/subdiv/refine.h"
#include "core/subdiv/topology.h"
#include "io/format.h"

#ifdef BL_HAVE_OPENSUBDIV
#include "osd_uniform.h"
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

// Half of the cells of a side^3 block, chosen at random (fixed seed): 9842 cubes for side 27,
// every one with its own colour from 8-bit channels (as the colour picker gives them), presets
// mixed; full of edge- and corner-only contacts.
static CubeGrid sponge(int side = 27) {
  std::mt19937 rng(20240607u);
  std::vector<glm::ivec3> cells;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) cells.push_back({x, y, z});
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

// A side x side heightfield of smooth hills (1 to 6 cubes high): about 30k cubes for side 100,
// a big shell.
static CubeGrid terrain(int side = 100) {
  CubeGrid g;
  for (int z = 0; z < side; ++z)
    for (int x = 0; x < side; ++x) {
      const int h = 1 + int(2.5 * (1.0 + std::sin(x * 0.13) * std::cos(z * 0.11)));
      for (int y = 0; y < h; ++y) g.put(test::cubeWith({x, y, z}, y + 1 == h ? Preset::Sphere : Preset::Block));
    }
  return g;
}

// The editor's pipeline without the GPU: cubes -> shell -> live surface, built whole and
// updated by single edits (median of 21 edits of each kind, each undone untimed), on models of
// about 1k, 10k and 100k cubes (the 100k ones at levels 1 and 2: level 3 would not fit a browser).
static void benchPipeline(int runs) {
  struct Model {
    const char* name;
    CubeGrid grid;
    int maxLevel;
  };
  for (Model m : {Model{"sponge", sponge(13), 3}, Model{"sponge", sponge(27), 3}, Model{"sponge", sponge(58), 2},
                  Model{"terrain", terrain(18), 3}, Model{"terrain", terrain(100), 3},
                  Model{"terrain", terrain(183), 2}}) {
    for (int level = 1; level <= m.maxLevel; ++level) {
      Shell shell;
      shell.rebuild(m.grid);
      LiveSurface surface;
      const std::string what = std::string(m.name) + " " + std::to_string(m.grid.size()) + " cubes, level " +
                               std::to_string(level);
      double shellMs = 1e30;
      std::printf("%-52s %12.2f\n", ("full build (shell + surface), " + what).c_str(), bestMs(std::min(runs, 3), [&] {
                    shellMs = std::min(shellMs, bestMs(1, [&] { shell.rebuild(m.grid); }));
                    surface.build(shell, m.grid, level);
                  }));
      std::printf("%-52s %12.2f\n", ("  of which the shell, " + what).c_str(), shellMs);
      std::printf("%-52s %12.1f\n", ("  live surface bytes per output quad, " + what).c_str(),
                  double(surface.memoryBytes()) / double(surface.aliveFaceCount()));
      std::mt19937 rng(5);
      const auto& cubes = m.grid.cubes();
      auto edit = [&](const char* kind, const std::function<Cube(const Cube&, glm::ivec3&)>& change) {
        std::vector<double> times;
        for (int i = 0; i < 21; ++i) {
          const Cube picked = cubes[rng() % cubes.size()];
          glm::ivec3 cell = picked.cell;
          std::optional<Cube> before;
          const Cube after = change(picked, cell);
          if (const Cube* c = m.grid.find(cell)) before = *c;
          auto t0 = std::chrono::steady_clock::now();
          if (after.faces[0].color.a < 0)
            m.grid.remove(cell);
          else
            m.grid.put(after);
          shell.update(m.grid, {cell});
          surface.update(shell, m.grid);
          auto t1 = std::chrono::steady_clock::now();
          times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          if (before)
            m.grid.put(*before);
          else
            m.grid.remove(cell);
          shell.update(m.grid, {cell});
          surface.update(shell, m.grid);
        }
        std::sort(times.begin(), times.end());
        std::printf("%-52s %12.3f\n", ("  edit: " + std::string(kind) + ", " + what).c_str(), times[times.size() / 2]);
      };
      edit("add a cube", [&](const Cube& c, glm::ivec3& cell) {
        for (int d = 0; d < kDirCount; ++d)
          if (!m.grid.occupied(c.cell + dirNormal(d))) {
            cell = c.cell + dirNormal(d);
            break;
          }
        Cube n = c;
        n.cell = cell;
        return n;
      });
      edit("delete a cube", [&](const Cube& c, glm::ivec3&) {
        Cube gone = c;
        gone.faces[0].color.a = -1;  // marks a removal
        return gone;
      });
      edit("one face's factors", [&](const Cube& c, glm::ivec3&) {
        Cube n = c;
        n.faces[rng() % 6].factors = {0.25f, 0.25f, 0.25f};
        return n;
      });
      edit("one face's colour", [&](const Cube& c, glm::ivec3&) {
        Cube n = c;
        n.faces[rng() % 6].color = {0.9f, 0.1f, 0.1f, 1.0f};
        return n;
      });
    }
  }
}

#ifdef BL_HAVE_OPENSUBDIV
static void osdRefine(const PolyMesh& m, int levels) {
  std::vector<int> counts(m.faceCount(), 4), indices(m.corners.begin(), m.corners.end());
  std::vector<float> positions;
  positions.reserve(3 * m.vertexCount());
  for (const glm::dvec3& p : m.positions)
    for (int k = 0; k < 3; ++k) positions.push_back(float(p[k]));
  bench::osdRefineUniform(counts, indices, positions, levels);
}
#endif

// The box surface of an n^3 block as a free mesh in an OBJ file, every face smooth: what
// `bricklayer-cli convert` and bl_osd_convert both read.
static bool writeBoxObj(int n, const std::string& path) {
  PolyMesh m = shellMeshOf(box(n));
  for (FaceData& d : m.faces) d.smooth = true;
  io::ExportInput in;
  in.mesh = &m;
  auto r = io::writeObj(in, io::ExportOptions());
  if (!r.ok()) return false;
  const io::Bytes& bytes = r->front().bytes;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) return false;
  return std::fclose(f) == 0;
}

// Writes the benchmark models as .brl files (the browser benchmark opens them as a user would).
static int writeModels(const std::string& dir) {
  struct Model {
    const char* file;
    CubeGrid grid;
  };
  for (const Model& m : {Model{"sponge.brl", sponge()}, Model{"terrain.brl", terrain()},
                         Model{"sponge100k.brl", sponge(58)}, Model{"terrain100k.brl", terrain(183)}}) {
    io::ExportInput in;
    in.cubes = &m.grid;
    auto r = io::writeBrl(in, io::ExportOptions());
    if (!r.ok()) return 1;
    const io::Bytes& bytes = r->front().bytes;
    FILE* f = std::fopen((dir + "/" + m.file).c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) return 1;
    std::fclose(f);
  }
  // The sponge with every face textured (tiles of a 4-tile atlas, turned by place) and a metal
  // material on every third face: textures must not cost edits.
  {
    CubeGrid grid = sponge();
    Result<TextureAtlas> atlas = blankAtlas(4, 1, 16);
    if (!atlas.ok()) return 1;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 64; ++x) atlas->pixel(x, y)[x / 16] = uint8_t(64 * ((x + y) % 4));
    MaterialLibrary materials;
    const MaterialId metal = materials.define(presetMaterial(MaterialPreset::Metal, "metal"));
    std::vector<Cube> cubes(grid.cubes().begin(), grid.cubes().end());
    for (Cube& c : cubes) {
      for (int d = 0; d < kDirCount; ++d) {
        const int k = c.cell.x + c.cell.y + c.cell.z + d;
        c.faces[d].tile = FaceTile{int16_t(k % 4), 0, uint8_t(k % 3), false};
        if (k % 3 == 0) c.faces[d].material = metal;
      }
      grid.put(c);
    }
    io::ExportInput in;
    in.cubes = &grid;
    in.atlas = &*atlas;
    in.materials = &materials;
    auto r = io::writeBrl(in, io::ExportOptions());
    if (!r.ok()) return 1;
    const io::Bytes& bytes = r->front().bytes;
    FILE* f = std::fopen((dir + "/sponge-textured.brl").c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) return 1;
    std::fclose(f);
  }
  // A closed quad mesh of 98,304 faces as a user brings it from Blender (post-processing's benchmark).
  return writeBoxObj(128, dir + "/box128.obj") ? 0 : 1;
}

static size_t objVertexLines(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return 0;
  size_t n = 0;
  char line[256];
  while (std::fgets(line, sizeof line, f))
    if (line[0] == 'v' && line[1] == ' ') ++n;
  std::fclose(f);
  return n;
}

// Whole processes, each run from the shell: `bricklayer-cli convert box.obj out.obj --subdiv L`
// against bl_osd_convert (tinyobjloader, OpenSubdiv Far, {fmt}) on the same file. Medians.
static int benchCli(int runs, const std::string& cli, const std::string& osd, const std::string& dir) {
  std::printf("%-64s %10s %10s %6s\n", "whole process, OBJ in, OBJ out (median; ms)", "ours", "OSD", "ratio");
  auto wallMs = [&](const std::string& command) {
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      if (std::system(command.c_str()) != 0) return -1.0;
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  for (int n : {32, 64}) {
    const std::string in = dir + "/box" + std::to_string(n) + ".obj";
    if (!writeBoxObj(n, in)) return 1;
    for (int level : {2, 3}) {
      const std::string ours = dir + "/ours.obj", theirs = dir + "/osd.obj";
      const double a = wallMs(cli + " convert " + in + " " + ours + " --subdiv " + std::to_string(level));
      const double b = wallMs(osd + " " + in + " " + theirs + " " + std::to_string(level));
      if (a < 0 || b < 0) return 1;
      const size_t va = objVertexLines(ours), vb = objVertexLines(theirs);
      std::printf("%-64s %10.1f %10.1f %6.2f%s\n",
                  (std::to_string(6 * n * n) + " quads, level " + std::to_string(level) + " (" + std::to_string(va) + " vertices)").c_str(),
                  a, b, a / b, va == vb ? "" : "  VERTEX COUNTS DIFFER");
    }
  }
  return 0;
}

// Post-processing at the size of real meshes: the 98,304-quad free mesh of box128.obj (every
// face smooth), subdivided once, then single edits through the Editor on the 393,216-face result.
static void benchPost(int runs) {
  PolyMesh m = shellMeshOf(box(128));
  for (FaceData& d : m.faces) d.smooth = true;
  m = toPostProcessing(m);
  const std::string what = std::to_string(m.faceCount()) + " free quads";
  std::printf("%-52s %12.2f\n", ("  topology, " + what).c_str(), bestMs(runs, [&] { Topology::build(m); }));
  std::printf("%-52s %12.2f\n", ("subdivide once (ours), " + what).c_str(), bestMs(runs, [&] { subdivide(m, 1); }));
#ifdef BL_HAVE_OPENSUBDIV
  std::printf("%-52s %12.2f\n", ("subdivide once (OpenSubdiv Far), " + what).c_str(), bestMs(runs, [&] { osdRefine(m, 1); }));
#endif
  Editor e;
  double command = 1e30;
  for (int r = 0; r < runs; ++r) {
    e.replaceWithMesh(m, "bench");
    const Stopwatch clock;
    e.run({{"op", "ppSubdivide"}});
    command = std::min(command, clock.elapsedMs());
  }
  std::printf("%-52s %12.2f\n", ("ppSubdivide through the Editor, " + what).c_str(), command);
  const PolyMesh& big = e.postMesh();
  std::printf("%-52s %12.2f\n", ("  shading normals (a whole upload's), " + std::to_string(big.faceCount()) + " faces").c_str(),
              bestMs(runs, [&] { cornerNormals(big); }));
  e.run({{"op", "setSelectMode"}, {"mode", "vertex"}});
  e.run({{"op", "select"}, {"vertices", {12345}}});
  std::printf("%-52s %12.3f\n", ("  move one vertex (command), " + std::to_string(big.faceCount()) + " faces").c_str(),
              bestMs(runs, [&] { e.run({{"op", "ppMove"}, {"y", 0.01}}); }));
  std::printf("%-52s %12.3f\n", "  its undo", bestMs(runs, [&] { e.undo(); }));
  std::printf("%-52s %12.3f\n", "  select one vertex", bestMs(runs, [&] { e.run({{"op", "select"}, {"vertices", {777}}}); }));
}

int main(int argc, char** argv) {
  if (argc > 2 && std::strcmp(argv[1], "models") == 0) return writeModels(argv[2]);
  if (argc > 5 && std::strcmp(argv[1], "cli") == 0) return benchCli(std::stoi(argv[2]), argv[3], argv[4], argv[5]);
  int runs = argc > 1 ? std::stoi(argv[1]) : 5;
  const char* which = argc > 2 ? argv[2] : "all";
  std::printf("%-52s %12s\n", "benchmark (best of runs; io: median)", "ms");
  if (std::strcmp(which, "core") != 0) benchIo(runs);
  if (std::strcmp(which, "io") == 0) return 0;
  if (std::strcmp(which, "post") == 0) {
    benchPost(runs);
    return 0;
  }
  benchPipeline(runs);
  if (std::strcmp(which, "pipeline") == 0) return 0;
  benchPost(runs);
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
      LiveSurface surface;
      std::printf("%-52s %12.2f\n", ("live surface build (ours), " + what).c_str(),
                  bestMs(runs, [&] { surface.build(shell, g, level); }));
#ifdef BL_HAVE_OPENSUBDIV
      std::printf("%-52s %12.2f\n", ("subdivide (OpenSubdiv Far), " + what).c_str(), bestMs(runs, [&] { osdRefine(base, level); }));
#endif
    }
  }
  // A 47^3 batch (103,823 cubes) added to an empty model shown at level 1, and its undo, up to
  // the surface the view draws.
  {
    Editor e;
    e.run({{"op", "setSubdivLevel"}, {"level", 1}});
    e.surface();
    std::printf("%-52s %12.2f\n", "batch add of 47^3 cubes, level 1", bestMs(1, [&] {
                  e.run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", 47}, {"ny", 47}, {"nz", 47}});
                  e.surface();
                }));
    std::printf("%-52s %12.2f\n", "  its undo", bestMs(1, [&] {
                  e.undo();
                  e.surface();
                }));
  }
  // Entity cubes at level 2: a merge of an n^3 block, a cube placed on it (its top is cut into
  // rectangles), a paint of one of its faces (the side's attributes go to every cell of it).
  for (int n : {10, 20, 40}) {
    const std::string what = std::to_string(n) + "^3 entity cube, level 2";
    Editor e;
    e.run({{"op", "addCube"}, {"x", 0}, {"y", 0}, {"z", 0}, {"nx", n}, {"ny", n}, {"nz", n}, {"preset", "sphere"}});
    e.run({{"op", "setSubdivLevel"}, {"level", 2}});
    e.surface();
    e.run({{"op", "setSelectMode"}, {"mode", "body"}});
    e.run({{"op", "selectAll"}});
    double merge = 1e30;
    for (int r = 0; r < runs; ++r) {  // merged, timed, and split again by its undo
      const Stopwatch clock;
      e.run({{"op", "mergeCubes"}});
      e.surface();
      merge = std::min(merge, clock.elapsedMs());
      if (r + 1 < runs) e.undo();
    }
    std::printf("%-52s %12.2f\n", ("merge, " + what).c_str(), merge);
    int i = 0;
    std::printf("%-52s %12.3f\n", ("  a cube on it, " + what).c_str(), bestMs(runs, [&] {
                  e.run({{"op", "addCube"}, {"x", i++ % n}, {"y", n}, {"z", 1}});
                  e.surface();
                }));
    std::printf("%-52s %12.2f\n", ("  paint one of its faces, " + what).c_str(), bestMs(runs, [&] {
                  e.run({{"op", "paint"}, {"faces", {{0, 0, 0, "bottom"}}}, {"color", {double(i++ % 7) / 7.0, 0.5, 0.5}}});
                  e.surface();
                }));
  }
  // One edit through the Editor, up to the surface the view draws (the GPU upload is the
  // browser benchmark's), and the compact display mesh that exports and stats() used to need.
  for (int level : {0, 1, 2}) {
    Editor e;
    e.replaceWithCubes(box(32), "bench");
    e.run({{"op", "setSubdivLevel"}, {"level", level}});
    e.surface();
    int i = 0;
    std::printf("%-52s %12.2f\n", ("edit + live surface, 32768 cubes, level " + std::to_string(level)).c_str(), bestMs(runs, [&] {
                  e.run({{"op", "addCube"}, {"x", 40 + i++}, {"y", 0}, {"z", 0}});
                  e.surface();
                }));
    std::printf("%-52s %12.2f\n", ("  then stats(), level " + std::to_string(level)).c_str(), bestMs(runs, [&] { e.stats(); }));
    std::printf("%-52s %12.2f\n", ("  compact display mesh (exports), level " + std::to_string(level)).c_str(), bestMs(runs, [&] {
                  e.run({{"op", "addCube"}, {"x", 40 + i++}, {"y", 0}, {"z", 0}});
                  e.displayMesh();
                }));
  }
  return 0;
}
