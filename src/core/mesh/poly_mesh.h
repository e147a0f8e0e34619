// The polygon mesh every later stage works on: the shell of the cube model, each
// subdivision level, the free mesh of post-processing, and what exporters write.
// Flat arrays: positions, faces as ranges of a corner array, per-face data.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/result.h"
#include "core/types.h"

namespace bl {

// What a face carries through subdivision and export.
struct FaceData {
  Rgba color;
  FaceFactors factors;         // modelling phase only; post-processing uses the smooth flag alone
  bool smooth = true;
  bool hasCube = false;        // face of a cube: the face factor pulls toward cubeCentre (4.13)
  glm::vec3 cubeCentre{0.0f};  // half-integer cell coordinates: exact in floats
  int32_t source = -1;         // the level-0 face this face descends from
  FaceTile tile;               // its tile of the model's atlas (none for most faces)
  MaterialId material = kNoMaterial;
};
static_assert(sizeof(FaceData) == 56, "a FaceData per shell slot and per mesh face: keep it small");

struct PolyMesh {
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> faceStart{0};  // face f has corners [faceStart[f], faceStart[f+1])
  std::vector<uint32_t> corners;       // vertex index per face corner
  // Per corner: the edge from this corner to the next lies on an edge of the level-0 mesh
  // (drawn black, the cube edges; the others are subdivision edges, drawn orange).
  std::vector<uint8_t> cornerOnBaseEdge;
  // Per corner, where it lies in its level-0 face's own tile coordinates (s, t in cells, as
  // TileFrame; subdivision interpolates them linearly within each face). Empty when no face has
  // a tile: the exporters then write no texture coordinates.
  std::vector<glm::vec2> cornerTile;
  std::vector<FaceData> faces;

  size_t vertexCount() const { return positions.size(); }
  size_t faceCount() const { return faces.size(); }
  uint32_t faceSize(size_t f) const { return faceStart[f + 1] - faceStart[f]; }
  const uint32_t* faceCorners(size_t f) const { return corners.data() + faceStart[f]; }
  uint32_t addVertex(const glm::dvec3& p) {
    positions.push_back(p);
    return uint32_t(positions.size() - 1);
  }
  void addFace(const uint32_t* verts, uint32_t n, const FaceData& data, bool onBaseEdges = true);
  void clear() { *this = PolyMesh(); }
  void reserve(size_t verts, size_t faces, size_t corners);
  glm::dvec3 centroid(size_t f) const;
  glm::dvec3 normal(size_t f) const;  // Newell normal, unit length (zero for a degenerate face)
};

// The largest mesh the editor makes by subdivision (a clear refusal instead of running out of memory).
constexpr size_t kMaxEditorFaces = 20'000'000;

struct MeshStats {
  size_t vertices = 0, edges = 0, faces = 0, triangles = 0, shells = 0;
  bool closed = false;    // every edge in exactly two faces
  bool manifold = false;  // no edge in more than two faces, every vertex one fan of faces
  bool oriented = false;  // every edge used once in each direction by its two faces
  double volume = 0.0;    // signed, by the divergence theorem (positive for outward faces)
  glm::dvec3 bboxMin{0.0}, bboxMax{0.0};
  long eulerCharacteristic() const { return long(vertices) - long(edges) + long(faces); }
};

MeshStats analyze(const PolyMesh& mesh);

// Checks indices and sizes; the readers call it before a mesh reaches the editor.
Status validateMesh(const PolyMesh& mesh);

}  // namespace bl
