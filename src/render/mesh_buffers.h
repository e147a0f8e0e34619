// The GPU copy of the drawn mesh: vertices (position, shading normal), triangles and edges as
// index lists into those vertices.
//  - The live surface (modelling) keeps its slot layout on the GPU: slot s owns the vertices
//    [s V, (s+1) V), the V = (2^level + 1)^2 points of its grid (slot_grid.h: the corners at a
//    point share its vertex and normal), so an edit rewrites only the byte ranges of the shell
//    slots it changed (glBufferSubData). Colour and selection tint are the same on all of a
//    slot's corners: they are a texel per slot in two small textures, which the lit shader
//    reads by gl_VertexID (the tint changes alone).
//  - The post-processing mesh (any polygons) has a GPU vertex per face corner, with a colour and,
//    in a buffer of its own, the tint. A new mesh is uploaded whole; an edit that keeps the
//    topology (a move, a scale, a colour) rewrites the corners whose position, normal or colour
//    it can change, and a selection change the tint of the faces whose tint changed, by ranges.
// Opaque faces are drawn from the triangle list (the opaque pass drops translucent fragments);
// translucent triangles are drawn after, sorted back to front.
// The surface is drawn in chunks of whole slots whose vertex arrays start at the chunk's first
// vertex: every slot has the same pattern of triangles and edges, so all chunks share one short
// set of 16-bit index lists and a level change uploads vertices only.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/look/materials.h"
#include "core/mesh/normals.h"
#include "core/mesh/poly_mesh.h"
#include "core/subdiv/live_surface.h"
#include "render/slot_grid.h"

namespace bl::render {

// Per-face tint baked into the mesh buffers.
enum FaceTint : uint8_t { kTintNone = 0, kTintSelected = 1 };

class MeshBuffers {
 public:
  MeshBuffers() = default;
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;
  ~MeshBuffers();
  // The normal is packed as signed 10-bit x, y, z (GL_INT_2_10_10_10_REV; 1/511 steps, finer
  // than shading can show), where three floats made a level change upload 40% more.
  struct SurfaceVertex {  // 16 bytes
    glm::vec3 pos;
    uint32_t normal;
  };
  struct Vertex {  // PolyMesh: 20 bytes
    glm::vec3 pos;
    uint32_t normal;
    uint8_t color[4];
  };

  // A whole PolyMesh (clears the tint). Shading normals from cornerNormals() (core/mesh/normals.h).
  void upload(const PolyMesh& mesh);
  // The uploaded PolyMesh after an edit that kept its topology: `moved` vertices and faces whose
  // data `changed` (ascending, each once; Editor::postEditsSince). Rewrites the corners at moved
  // vertices (positions), at every vertex of a face around one or of a changed face (normals) and
  // of changed faces (colours). Returns false, writing nothing, where uploading it whole costs
  // less (most of the mesh touched) or is needed (a face turned translucent or opaque).
  // movedFaces receives the faces around moved vertices (what the picking tree refits).
  bool updateMesh(const PolyMesh& mesh, const std::vector<uint32_t>& moved, const std::vector<uint32_t>& changed,
                  std::vector<uint32_t>& movedFaces, size_t& bytesWritten);
  // One FaceTint per face of the uploaded PolyMesh (empty: none); rewrites the faces whose tint
  // changed. Returns the bytes written.
  size_t setTint(const std::vector<uint8_t>& faceTint);
  // Tests: how many GPU vertices (read back) differ from what a whole upload of `mesh` with this
  // tint would hold (more than the mesh has corners when it holds no such mesh).
  size_t mismatchedMeshVertices(const PolyMesh& mesh, const std::vector<uint8_t>& faceTint) const;

  // The live surface: everything, or only the slots in `changes`. Returns the bytes written.
  size_t uploadSurface(const LiveSurface& surface, const LiveSurface::Changes& changes);
  // The whole surface over several calls (a big model's share per frame): beginSurface() lays
  // out the buffers (empty: their triangles draw nothing yet), continueSurface() writes the next
  // slots for about budgetMs and returns true once all are written. A partial upload under way
  // must be finished (continueSurface with no limit) before uploadSurface() writes changes.
  size_t beginSurface(const LiveSurface& surface);
  bool continueSurface(const LiveSurface& surface, double budgetMs);
  bool surfaceUploading() const { return surfaceNext_ < gpuSlots_; }
  double surfaceUploadProgress() const { return gpuSlots_ ? double(surfaceNext_) / double(gpuSlots_) : 1.0; }
  // One FaceTint per shell slot; rewrites the given slots (ascending).
  void setSurfaceTint(const std::vector<uint8_t>& slotTint, const std::vector<uint32_t>& slots);
  bool holdsSurface() const { return surfaceMode_; }
  // The live surface's slot textures, on texture units kSlotColorUnit and kSlotTintUnit: slot s
  // is texel (s & (2^slotRowShift() - 1), s >> slotRowShift()).
  static constexpr int kSlotColorUnit = 1, kSlotTintUnit = 2;
  // And the faces' tiles: per slot its tile, turn, mirror and material and the tile coordinates
  // of its corners (kSlotLookUnit, RGBA32UI), per point of a slot its place in the slot
  // (kSlotPlacesUnit), the model's atlas (kAtlasUnit; atlasTileSize() 0 when there is none).
  // The materials by id (kMaterialsUnit): three RGBA32F texels each, at x = 3 (id & 255) + k,
  // y = id >> 8: base colour; metallic, roughness, transmission, emissive strength; emissive.
  static constexpr int kSlotLookUnit = 3, kSlotPlacesUnit = 4, kAtlasUnit = 5, kMaterialsUnit = 6;
  void bindSlotTextures() const;
  // The model's texture atlas: whole (a new one, or none), or only its rows [firstRow, lastRow)
  // after a pixel stroke.
  void setAtlas(const TextureAtlas* atlas);
  void updateAtlasRows(const TextureAtlas& atlas, int firstRow, int lastRow);
  void setMaterials(const MaterialLibrary& materials);
  int atlasTileSize() const { return atlasTileSize_; }
  int slotRowShift() const { return slotRowShift_; }
  int slotVertices() const { return int(grid_.vertices()); }  // per slot: (2^level + 1)^2

  // Draw calls with the current program (vertex layout: 0 position, 1 normal; a PolyMesh also
  // 2 colour, 3 tint). The live surface's lit program reads colour and tint from the slot
  // textures (bindSlotTextures) at slot uFirstSlot + gl_VertexID / slotVertices(), whose
  // location drawTriangles() is given to set per chunk.
  void drawTriangles(int firstSlotUniform) const;
  void drawCubeEdges() const;    // position only
  void drawSubdivEdges() const;  // position only
  bool hasTriangles() const { return !ranges_.empty() && ranges_[0].triangleIndices > 0; }
  bool hasCubeEdges() const { return !ranges_.empty() && ranges_[0].cubeEdgeIndices > 0; }
  bool hasSubdivEdges() const { return !ranges_.empty() && ranges_[0].subdivEdgeIndices > 0; }

  bool empty() const { return faces_ == 0; }
  glm::vec3 bboxMin() const { return bboxMin_; }
  glm::vec3 bboxMax() const { return bboxMax_; }
  void setBounds(const glm::vec3& lo, const glm::vec3& hi) {
    bboxMin_ = lo;
    bboxMax_ = hi;
  }

 private:
  friend class Renderer;
  struct SlotEdges {
    float cubeLength = 0, subdivLength = 0;
    uint32_t cubeCount = 0, subdivCount = 0;
  };
  void ensureObjects();
  // One draw call's vertex arrays, starting at vertex `first`, and its index counts.
  struct DrawRange {
    unsigned faceVao = 0, cubeEdgeVao = 0, subdivEdgeVao = 0;
    uint32_t triangleIndices = 0, cubeEdgeIndices = 0, subdivEdgeIndices = 0;
    uint32_t firstSlot = 0;  // the live surface's slot at vertex `first`
  };
  void addRange(uint32_t first, uint32_t triangleIndices, uint32_t cubeEdgeIndices, uint32_t subdivEdgeIndices,
                uint32_t firstSlot = 0);
  // Attribute pointers of the vertex buffer from vertex `first` on, for this mode's vertex
  // (positions only for the edges; a PolyMesh's faces add colour and tint).
  void bindVertexLayout(uint32_t first, bool positionOnly) const;
  void bindTransparentVao() const;  // the translucent pass: the whole vertex buffer
  size_t flushSlotTextures();        // uploads the rows of slot texels written since; returns the bytes
  void clearRanges();
  void addSurfaceRanges();  // the live surface's chunks, over its first gpuSlots_ slots
  void growGpuSlots(uint32_t needed);
  void sortTransparent(const glm::vec3& eye);
  void writeSurfaceSlots(const LiveSurface& s, uint32_t first, uint32_t count);
  void collectSurfaceTransparent(const LiveSurface& s);
  float meanCubeEdge() const { return cubeEdgeCount_ ? float(cubeEdgeLength_ / double(cubeEdgeCount_)) : 1.0f; }
  float meanSubdivEdge() const { return subdivEdgeCount_ ? float(subdivEdgeLength_ / double(subdivEdgeCount_)) : 1.0f; }

  unsigned transparentVao_ = 0;
  unsigned vbo_ = 0, tintVbo_ = 0, triangleIbo_ = 0, orderIbo_ = 0, cubeEdgeIbo_ = 0, subdivEdgeIbo_ = 0;
  unsigned slotColorTex_ = 0, slotTintTex_ = 0, slotLookTex_ = 0, slotPlacesTex_ = 0, atlasTex_ = 0, materialsTex_ = 0;
  int atlasTileSize_ = 0, atlasWidth_ = 0, atlasHeight_ = 0;
  std::vector<DrawRange> ranges_;
  unsigned indexType_ = 0;  // GL_UNSIGNED_SHORT (surface chunks) or GL_UNSIGNED_INT (PolyMesh)
  size_t faces_ = 0;  // live faces
  size_t vertexCount_ = 0;
  double cubeEdgeLength_ = 0, subdivEdgeLength_ = 0;  // summed world lengths, for fading dense edges
  size_t cubeEdgeCount_ = 0, subdivEdgeCount_ = 0;
  std::vector<uint32_t> transparentTris_;         // 3 vertex indices per translucent triangle
  std::vector<glm::vec3> transparentCentroids_;   // one per translucent triangle
  std::vector<uint32_t> order_;
  glm::vec3 sortedFor_{NAN};
  glm::vec3 bboxMin_{0.0f}, bboxMax_{0.0f};

  // PolyMesh: the face of each GPU vertex (= face corner), each vertex's corners, and per face
  // whether it is translucent and its tint as uploaded; per corner the tint as uploaded.
  std::vector<uint32_t> vertexFace_;
  VertexCorners meshCorners_;
  std::vector<uint8_t> faceTranslucent_, faceTint_, cornerTint_;
  std::vector<Vertex> stagingMesh_;  // corners on their way to the GPU
  // Live surface: its layout and what each slot holds.
  bool surfaceMode_ = false;
  size_t surfaceSlots_ = 0;  // the layout's slots
  uint32_t gpuSlots_ = 0;    // those the GPU buffers hold and the chunks draw (the rest are dead)
  size_t surfaceNext_ = 0;  // slots before it are written (a whole upload in steps)
  uint32_t surfacePer_ = 0;
  std::vector<uint8_t> slotTranslucent_, slotAlive_;
  std::vector<SlotEdges> slotEdges_;
  // The slot textures' texels (whole rows, so that a row uploads from here), and which rows
  // changed since the last upload (bit 1 colour, bit 2 tint).
  std::vector<uint8_t> slotColors_;  // RGBA per slot
  std::vector<uint8_t> slotTints_;   // 255: selected
  // Per slot: column + 1 (0: no tile) | row << 16; turn | mirror << 2 | s along edge 0-1 << 3 |
  // material << 16; the tile coordinates of corner 0 and of corner 2 (int16 s | t << 16).
  std::vector<uint32_t> slotLooks_;
  std::vector<uint8_t> slotRowsDirty_;
  enum : uint8_t { kColorRow = 1, kTintRow = 2, kLookRow = 4 };
  int slotRowShift_ = 11;
  int maxTextureSize_ = 0;
  std::vector<SurfaceVertex> stagingVertices_;  // a piece of the surface on its way to the GPU
  std::vector<glm::vec3> stagingNormals_;  // per corner
  std::vector<uint32_t> stagingPacked_;    // a slot's vertex normals
  SlotGrid grid_;  // which vertex of its slot each corner uses, which edges it draws
  size_t translucentSlots_ = 0;
  uint32_t cubeLinesPerSlot_ = 0, subdivLinesPerSlot_ = 0;
};

}  // namespace bl::render
