// What the user has selected. In the modelling phase faces are (cell, dir) and cubes are cells;
// in post-processing vertices, edges and faces are indices into the free mesh.
#pragma once
#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace bl {

enum class SelectMode { None, Vertex, Edge, Face, Body, All };
const char* selectModeName(SelectMode m);
std::optional<SelectMode> selectModeFromName(const std::string& name);

struct Selection {
  std::set<uint64_t> vertices;  // modelling: lattice point keys; post-processing: vertex indices
  std::set<uint64_t> edges;     // post-processing: (min << 32 | max) vertex pairs
  std::set<uint64_t> faces;     // modelling: (cell key << 3 | dir); post-processing: face indices
  std::set<uint64_t> cubes;     // modelling: cell keys
  bool empty() const { return vertices.empty() && edges.empty() && faces.empty() && cubes.empty(); }
  void clear() { *this = Selection(); }
  bool operator==(const Selection& o) const {
    return vertices == o.vertices && edges == o.edges && faces == o.faces && cubes == o.cubes;
  }
};

inline uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

}  // namespace bl
