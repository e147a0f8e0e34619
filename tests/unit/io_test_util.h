// Helpers for the io tests: files, example models, meshes.
#pragma once
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>
#include <tuple>

#include <glm/geometric.hpp>
#include <iterator>
#include <string>

#include "core/shell/shell.h"
#include "core/subdiv/refine.h"
#include "io/format.h"

// An error message from fn(text) that starts with / contains the expected text.
#define CHECK_ERR(fn, text, prefix)             \
  do {                                          \
    std::string e_ = fn(text);                  \
    INFO("error: " << e_);                      \
    CHECK(e_.rfind(prefix, 0) == 0);            \
  } while (0)
#define CHECK_HAS(fn, text, part)               \
  do {                                          \
    std::string e_ = fn(text);                  \
    INFO("error: " << e_);                      \
    CHECK(e_.find(part) != std::string::npos);  \
  } while (0)

namespace bl::iotest {

inline io::Bytes bytesOf(const std::string& s) { return io::Bytes(s.begin(), s.end()); }
inline std::string textOf(const io::Bytes& b) { return std::string(b.begin(), b.end()); }

inline io::Bytes readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return io::Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

inline CubeGrid loadExample(const std::string& name) {
  io::Bytes b = readFile(std::string(BL_EXAMPLES_DIR) + "/" + name + ".brl");
  auto r = io::readBrl(b);
  if (!r.ok() || !r->cubes) throw std::runtime_error("example " + name + ": " + r.error());
  return *r->cubes;
}

inline PolyMesh shellOf(const CubeGrid& g) { return shellMeshOf(g); }

inline std::vector<io::OutputFile> write(decltype(&io::writeBrl) fn, const PolyMesh* mesh, const CubeGrid* cubes = nullptr,
                                         double scale = 1.0, const std::string& base = "model") {
  io::ExportInput in;
  in.mesh = mesh;
  in.cubes = cubes;
  io::ExportOptions o;
  o.scale = scale;
  o.baseName = base;
  auto r = fn(in, o);
  if (!r.ok()) throw std::runtime_error("write failed: " + r.error());
  return *r;
}

}  // namespace bl::iotest
