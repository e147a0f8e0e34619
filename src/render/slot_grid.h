// The live surface's vertices on the GPU. A shell slot's level-L faces tile its shell face as a
// grid of (2^L + 1)^2 points; the slot's 4 * 4^L corners sit on those points, and the GPU holds
// a vertex per point, not per corner (9 instead of 16 at level 1, 25 instead of 64 at level 2:
// fewer bytes to fill and send). The pattern is the same in every slot. GL-free, so that the
// unit tests reach it; MeshBuffers (mesh_buffers.*) writes the vertices.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/subdiv/live_surface.h"

namespace bl::render {

// A unit normal as signed 10-bit x, y, z (GL_INT_2_10_10_10_REV; 1/511 steps, finer than
// shading can show).
uint32_t packNormal(const glm::vec3& n);

struct SlotGrid {
  // Corner normals at a point of a smooth slot further apart than this are a crease inside the
  // face (an octahedron's edge); closer ones are averaged.
  static constexpr double kMeanNormalsDegrees = 40.0;
  // What a corner's edge is, by the corner's place in the slot: a cube edge (its other corner is
  // in the neighbouring slot), or inside the slot, counted at this corner or at its twin's.
  enum EdgeKind : uint8_t { kCubeEdge, kInnerEdge, kInnerEdgeOfTwin };

  SlotGrid() = default;
  explicit SlotGrid(const LiveSurface& s);  // the pattern of s's level
  uint32_t corners() const { return uint32_t(cornerVertex.size()); }
  uint32_t vertices() const { return uint32_t(vertexCorner.size()); }

  // The packed normals of a slot's points (vertices() of them) from its corners' normals
  // (corners() of them, unit). Mostly a point's corners agree. Where they do not:
  //  - in a flat-shaded face (bent by its smooth neighbours) or across a crease inside a smooth
  //    face, the slot is drawn faceted: every normal is zero (the fragment shader then takes
  //    each triangle's own), and the crease stays sharp. Returns true.
  //  - otherwise a face around the point lies within the crease angle of one corner's face and
  //    not of the other's (the normals a few degrees apart): the point takes their mean.
  bool vertexNormals(const glm::vec3* cornerNormals, bool smooth, uint32_t* packed) const;

  std::vector<uint8_t> cornerEdge;     // EdgeKind, by a corner's place in the slot
  std::vector<uint16_t> cornerVertex;  // by a corner's place: its point
  std::vector<uint16_t> vertexCorner;  // by point: its lowest corner (points numbered in that order)
  // By point: where it lies in its shell face, (a, b) in [0, 1]^2 with a along the face's edge
  // from corner 0 to corner 1 and b from corner 0 to corner 3 (the tiles' coordinates follow).
  std::vector<glm::vec2> vertexPlace;

 private:
  mutable std::vector<glm::vec3> mean_;  // vertexNormals' sums, kept between calls
};

}  // namespace bl::render
