// What the fuzz targets check beyond "no crash": messages name the line, and whatever a
// reader accepts can be subdivided, analysed and exported without crashing.
#pragma once
#include <initializer_list>
#include <string>

#include "core/shell/shell.h"
#include "core/subdiv/refine.h"
#include "io/format.h"

namespace bl::fuzz {

inline void requireLineMessage(const std::string& e) {
  if (e.empty()) __builtin_trap();
  if (e.find("line ") == std::string::npos && e.find("too large") == std::string::npos) __builtin_trap();
}

// A reader of binary formats names its format first (and the byte or line where it can).
inline void requireFormatMessage(const std::string& e, std::initializer_list<const char*> prefixes) {
  for (const char* p : prefixes)
    if (e.rfind(p, 0) == 0 && e.size() > std::string(p).size()) return;
  __builtin_trap();
}

inline void exerciseMesh(const PolyMesh& m) {
  if (!validateMesh(m).ok()) __builtin_trap();
  if (m.faceCount() > 300 || m.corners.size() > 4000) return;  // keep runs fast
  PolyMesh s = subdivide(m, 1);
  analyze(s);
  io::ExportInput in;
  in.mesh = &s;
  io::ExportOptions o;
  for (auto fn : {&io::writeGlb, &io::writeStlBinary, &io::writeObj, &io::writeFbx})
    if (!fn(in, o).ok()) __builtin_trap();
}

inline void exerciseCubes(const CubeGrid& g) {
  if (g.size() == 0 || g.size() > 64) return;
  PolyMesh m = shellMeshOf(g);
  MeshStats st = analyze(m);
  // The shell of any cube set must be closed, manifold and oriented (core/shell).
  if (!st.closed || !st.manifold || !st.oriented) __builtin_trap();
  exerciseMesh(m);
}

}  // namespace bl::fuzz
