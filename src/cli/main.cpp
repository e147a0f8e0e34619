// bricklayer-cli: convert a model between formats, or print its statistics as JSON.
//   bricklayer-cli convert IN OUT [--subdiv N] [--scale S] [--units mm|cm|m] [--up y|z] [--ascii] [--linear-colours]
//   bricklayer-cli info IN [--subdiv N]
// One cube = S units (default: the file's own unit, so one cube is 1 in the file); --up: the
// format's default unless given (STL +Z, the others +Y; glTF is +Y only).
// Exit 0 on success; otherwise non-zero and one line on stderr.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mesh/poly_mesh.h"
#include "core/shell/shell.h"
#include "core/subdiv/live_surface.h"
#include "core/subdiv/refine.h"
#include "io/format.h"

namespace {

const char* kUsage =
    "usage: bricklayer-cli convert IN OUT [--subdiv N] [--scale S] [--units mm|cm|m] [--up y|z] [--ascii] [--linear-colours]"
    " | bricklayer-cli info IN [--subdiv N]";

struct Failure {
  std::string message;
  int code;
};

[[noreturn]] void fail(const std::string& msg, int code = 1) { throw Failure{msg, code}; }

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

bl::io::Bytes readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open " + path);
  f.seekg(0, std::ios::end);
  std::streamoff size = f.tellg();
  if (size < 0) fail("cannot read " + path);
  if (size_t(size) > bl::io::kMaxFileBytes) fail(path + ": file is too large (more than 512 MiB)");
  f.seekg(0);
  bl::io::Bytes b(static_cast<size_t>(size));
  if (size > 0 && !f.read(reinterpret_cast<char*>(b.data()), size)) fail("cannot read " + path);
  return b;
}

void writeFile(const std::string& path, const bl::io::Bytes& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) fail("cannot write " + path);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  if (!f) fail("cannot write " + path);
}

std::string dirOf(const std::string& path) {
  size_t s = path.find_last_of('/');
  return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}
std::string stemOf(const std::string& path) {
  size_t s = path.find_last_of('/');
  std::string name = s == std::string::npos ? path : path.substr(s + 1);
  size_t d = name.find_last_of('.');
  return d == std::string::npos || d == 0 ? name : name.substr(0, d);
}

struct Model {
  bl::io::LoadedModel loaded;
  bl::PolyMesh mesh;  // what the exporters write (subdivided when asked)
  size_t cubes = 0;
};

Model load(const std::string& path, int subdiv) {
  const bl::io::FileFormat* fmt = bl::io::formatForFileName(path);
  if (!fmt || !fmt->read) fail("unknown input file type: " + path + " (expected .brl, .obj, .glb, .gltf or .stl)");
  bl::io::Bytes bytes = readFile(path);
  bl::Result<bl::io::LoadedModel> r = fmt->read(bytes);
  if (!r.ok()) fail(path + ": " + r.error());
  Model m;
  m.loaded = std::move(r.value());
  if (m.loaded.cubes) {  // cubes: the editor's own surface
    m.cubes = m.loaded.cubes->size();
    m.mesh = bl::subdividedSurface(*m.loaded.cubes, std::max(subdiv, 0));
  } else {  // a free mesh (OBJ, type 2)
    m.mesh = subdiv > 0 ? bl::subdivide(*m.loaded.mesh, subdiv) : *m.loaded.mesh;
  }
  return m;
}

int parseSubdiv(const std::string& v) {
  char* end = nullptr;
  long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < 0 || n > bl::kMaxSubdivLevel)
    fail("--subdiv must be an integer from 0 to " + std::to_string(bl::kMaxSubdivLevel) + ", got '" + v + "'");
  return int(n);
}

double parseScale(const std::string& v) {
  char* end = nullptr;
  double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(s) || s <= 0) fail("--scale must be a number > 0, got '" + v + "'");
  return s;
}

int cmdConvert(const std::vector<std::string>& args) {
  std::vector<std::string> pos;
  int subdiv = -1;
  bool ascii = false;
  bl::io::ExportOptions opt;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--subdiv" || a == "--scale" || a == "--units" || a == "--up") {
      if (i + 1 >= args.size()) fail(a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--subdiv") {
        subdiv = parseSubdiv(v);
      } else if (a == "--scale") {
        opt.scale = parseScale(v);
      } else if (a == "--units") {
        opt.unit = bl::io::lengthUnitFromName(v);
        if (!opt.unit) fail("--units must be mm, cm or m, got '" + v + "'");
      } else {
        opt.up = bl::io::upAxisFromName(v);
        if (!opt.up) fail("--up must be y or z, got '" + v + "'");
      }
    } else if (a == "--ascii") {
      ascii = true;
    } else if (a == "--linear-colours" || a == "--mtl-linear") {
      opt.linearColours = true;
    } else if (a.size() > 1 && a[0] == '-') {
      fail("unknown option " + a + "; " + kUsage, 2);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) fail(std::string("convert needs IN and OUT; ") + kUsage, 2);
  const std::string& out = pos[1];
  const bl::io::FileFormat* fmt = bl::io::formatForFileName(out);
  if (!fmt || !fmt->write) fail("unknown output file type: " + out + " (expected .brl .obj .stl .glb .gltf .3mf .fbx)");
  if (ascii) {
    if (std::string(fmt->id) != "stl") fail("--ascii applies to .stl output only");
    fmt = bl::io::formatById("stl-ascii");
  }
  if (opt.linearColours && std::string(fmt->id) != "obj" && std::string(fmt->id) != "fbx")
    fail("--linear-colours (--mtl-linear) applies to .obj and .fbx output only");
  Model m = load(pos[0], subdiv);
  bl::io::ExportInput in;
  in.mesh = &m.mesh;
  if (m.loaded.cubes && subdiv <= 0) in.cubes = &*m.loaded.cubes;
  opt.baseName = stemOf(out);
  auto files = fmt->write(in, opt);
  if (!files.ok()) fail(out + ": " + files.error());
  for (size_t i = 0; i < files->size(); ++i) {
    const bl::io::OutputFile& f = (*files)[i];
    writeFile(i == 0 ? out : dirOf(out) + f.name, f.bytes);
  }
  return 0;
}

int cmdInfo(const std::vector<std::string>& args) {
  std::vector<std::string> pos;
  int subdiv = 0;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--subdiv") {
      if (i + 1 >= args.size()) fail(a + " needs a value");
      subdiv = parseSubdiv(args[++i]);
    } else if (a.size() > 1 && a[0] == '-') {
      fail("unknown option " + a + "; " + kUsage, 2);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 1) fail(std::string("info needs IN; ") + kUsage, 2);
  Model m = load(pos[0], subdiv);
  bl::MeshStats s = bl::analyze(m.mesh);
  std::set<std::array<float, 4>> colors;  // the distinct face colours (sRGB, alpha), for export checks
  for (const bl::FaceData& f : m.mesh.faces) colors.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  nlohmann::json j = {{"cubes", m.cubes},
                      {"vertices", s.vertices},
                      {"edges", s.edges},
                      {"faces", s.faces},
                      {"triangles", s.triangles},
                      {"shells", s.shells},
                      {"closed", s.closed},
                      {"manifold", s.manifold},
                      {"oriented", s.oriented},
                      {"volume", s.volume},
                      {"colors", colors},
                      {"bbox",
                       {{"min", {s.bboxMin.x, s.bboxMin.y, s.bboxMin.z}},
                        {"max", {s.bboxMax.x, s.bboxMax.y, s.bboxMax.z}}}}};
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) fail(kUsage, 2);
    std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "convert") return cmdConvert(args);
    if (cmd == "info") return cmdInfo(args);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage << "\n";
      return 0;
    }
    fail("unknown command '" + cmd + "'; " + kUsage, 2);
  } catch (const Failure& f) {
    std::cerr << "bricklayer-cli: " << oneLine(f.message) << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "bricklayer-cli: " << oneLine(e.what()) << "\n";
    return 1;
  }
}
