#include "render/mesh_buffers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>

#include "core/mesh/normals.h"
#include "core/stopwatch.h"
#include "render/gl.h"

namespace bl::render {

namespace {

using MeshVertex = MeshBuffers::Vertex;
using SurfaceVertex = MeshBuffers::SurfaceVertex;

uint8_t channelByte(float v) { return uint8_t(std::nearbyint(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

void setColor(uint8_t* rgba, const Rgba& c) {
  rgba[0] = channelByte(c.r);
  rgba[1] = channelByte(c.g);
  rgba[2] = channelByte(c.b);
  rgba[3] = channelByte(c.a);
}

// A PolyMesh corner as the GPU holds it (face f's colour; the shading normal given).
MeshVertex meshVertexAt(const PolyMesh& mesh, uint32_t corner, uint32_t face, const glm::vec3& normal) {
  MeshVertex v;
  v.pos = glm::vec3(mesh.positions[mesh.corners[corner]]);
  v.normal = packNormal(normal);
  setColor(v.color, mesh.faces[face].color);
  return v;
}

// Calls fn(first, count) for runs of ascending `slots`, merging runs closer than `gap` (one
// bigger write costs less than many small ones).
template <class Fn>
void forEachRun(const std::vector<uint32_t>& slots, uint32_t gap, Fn fn) {
  size_t i = 0;
  while (i < slots.size()) {
    const uint32_t first = slots[i];
    uint32_t last = first;
    while (i + 1 < slots.size() && slots[i + 1] <= last + gap) last = slots[++i];
    fn(first, last - first + 1);
    ++i;
  }
}

// `bytes` zeros in the buffer bound to `target`. WebGL zero-fills a new buffer; desktop GL leaves
// it undefined, and the live surface's dead slots, never written, must draw nothing.
void allocateZeroed(unsigned target, size_t bytes) {
#ifdef __EMSCRIPTEN__
  glBufferData(target, GLsizeiptr(bytes), nullptr, GL_DYNAMIC_DRAW);
#else
  const std::vector<uint8_t> zeros(bytes, 0);
  glBufferData(target, GLsizeiptr(bytes), zeros.data(), GL_DYNAMIC_DRAW);
#endif
}

// A width x rows texture of texels of `bytesPerTexel` (RGBA8 or R8), all zero (allocateZeroed's
// reasons), read by texelFetch only.
// bytesPerTexel 1 (R8), 4 (RGBA8) or 16 (RGBA32UI, read with texelFetch from a usampler2D).
void allocateSlotTexture(unsigned texture, int width, int rows, int bytesPerTexel) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // no mipmaps: else incomplete
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
#ifdef __EMSCRIPTEN__
  const void* zeros = nullptr;
#else
  const std::vector<uint8_t> zeroBytes(size_t(width) * rows * bytesPerTexel, 0);
  const void* zeros = zeroBytes.data();
#endif
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (bytesPerTexel == 16)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32UI, width, rows, 0, GL_RGBA_INTEGER, GL_UNSIGNED_INT, zeros);
  else if (bytesPerTexel == 4)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, zeros);
  else
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, width, rows, 0, GL_RED, GL_UNSIGNED_BYTE, zeros);
  glBindTexture(GL_TEXTURE_2D, 0);
}

// A slot's tile, material and tile frame as its look texel (MeshBuffers::slotLooks_).
// Without a tile the frame is left out (zeros): untextured models never change these texels.
void packSlotLook(const FaceData& d, const TileFrame& tileFrame, uint32_t* texel) {
  const TileFrame frame = d.tile.has() ? tileFrame : TileFrame{0, 0, 0, 0, false};
  const uint32_t column = d.tile.has() ? uint32_t(d.tile.column) + 1 : 0, row = d.tile.has() ? uint32_t(d.tile.row) : 0;
  texel[0] = column | row << 16;
  texel[1] = uint32_t(d.tile.rotation & 3) | uint32_t(d.tile.mirror) << 2 | uint32_t(frame.sAlongFirstEdge) << 3 |
             uint32_t(d.material) << 16;
  texel[2] = uint32_t(uint16_t(frame.s0)) | uint32_t(uint16_t(frame.t0)) << 16;
  texel[3] = uint32_t(uint16_t(frame.s2)) | uint32_t(uint16_t(frame.t2)) << 16;
}

// Faces of a surface chunk: 16-bit indices reach 65,536 vertices.
constexpr uint32_t kChunkFaces = 16384;

// Index buffers are written through GL_COPY_WRITE_BUFFER: the element array binding belongs to
// whatever VAO is bound (ours, or the UI's), and writing through it would rebind that VAO's.
unsigned bindForWrite(unsigned target, unsigned buffer) {
  if (target == GL_ELEMENT_ARRAY_BUFFER) target = GL_COPY_WRITE_BUFFER;
  glBindBuffer(target, buffer);
  return target;
}

// Allocated empty, then written in pieces: Chromium's WebGL takes about 6 ms per MB for
// bufferData with data (a million-quad surface stalled a level change by a second) and a
// thirtieth of that for bufferSubData.
template <class T>
void bufferData(unsigned target, unsigned buffer, const std::vector<T>& data, unsigned usage) {
  target = bindForWrite(target, buffer);
  const size_t bytes = data.size() * sizeof(T);
  glBufferData(target, GLsizeiptr(bytes), nullptr, usage);
  constexpr size_t kPiece = size_t(4) << 20;
  const auto* src = reinterpret_cast<const uint8_t*>(data.data());
  for (size_t at = 0; at < bytes; at += kPiece)
    glBufferSubData(target, GLintptr(at), GLsizeiptr(std::min(kPiece, bytes - at)), src + at);
}

template <class T>
void bufferSubData(unsigned target, unsigned buffer, size_t firstElement, const T* data, size_t count) {
  target = bindForWrite(target, buffer);
  glBufferSubData(target, GLintptr(firstElement * sizeof(T)), GLsizeiptr(count * sizeof(T)), data);
}

template <class T>
void bufferSubData(unsigned target, unsigned buffer, size_t firstElement, const std::vector<T>& data) {
  bufferSubData(target, buffer, firstElement, data.data(), data.size());
}

}  // namespace

MeshBuffers::~MeshBuffers() {
  clearRanges();
  for (unsigned b : {vbo_, tintVbo_, triangleIbo_, orderIbo_, cubeEdgeIbo_, subdivEdgeIbo_})
    if (b) glDeleteBuffers(1, &b);
  for (unsigned t : {slotColorTex_, slotTintTex_, slotLookTex_, slotPlacesTex_, atlasTex_, materialsTex_})
    if (t) glDeleteTextures(1, &t);
  if (transparentVao_) glDeleteVertexArrays(1, &transparentVao_);
}

void MeshBuffers::bindVertexLayout(uint32_t first, bool positionOnly) const {
  const size_t stride = surfaceMode_ ? sizeof(SurfaceVertex) : sizeof(MeshVertex);
  const uintptr_t base = uintptr_t(first) * stride;
  static_assert(offsetof(SurfaceVertex, pos) == offsetof(MeshVertex, pos) && offsetof(SurfaceVertex, normal) == offsetof(MeshVertex, normal));
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, GLsizei(stride), (void*)(base + offsetof(MeshVertex, pos)));
  if (positionOnly) return;
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_INT_2_10_10_10_REV, GL_TRUE, GLsizei(stride), (void*)(base + offsetof(MeshVertex, normal)));
  if (surfaceMode_) {  // colour and tint come from the slot textures
    glDisableVertexAttribArray(2);
    glDisableVertexAttribArray(3);
    return;
  }
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, GLsizei(stride), (void*)(base + offsetof(MeshVertex, color)));
  glBindBuffer(GL_ARRAY_BUFFER, tintVbo_);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_UNSIGNED_BYTE, GL_TRUE, 1, (void*)uintptr_t(first));
}

void MeshBuffers::bindTransparentVao() const {
  glBindVertexArray(transparentVao_);
  bindVertexLayout(0, false);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, orderIbo_);
  glBindVertexArray(0);
}

void MeshBuffers::bindSlotTextures() const {
  glActiveTexture(GL_TEXTURE0 + kSlotColorUnit);
  glBindTexture(GL_TEXTURE_2D, slotColorTex_);
  glActiveTexture(GL_TEXTURE0 + kSlotTintUnit);
  glBindTexture(GL_TEXTURE_2D, slotTintTex_);
  glActiveTexture(GL_TEXTURE0 + kSlotLookUnit);
  glBindTexture(GL_TEXTURE_2D, slotLookTex_);
  glActiveTexture(GL_TEXTURE0 + kSlotPlacesUnit);
  glBindTexture(GL_TEXTURE_2D, slotPlacesTex_);
  glActiveTexture(GL_TEXTURE0 + kAtlasUnit);
  glBindTexture(GL_TEXTURE_2D, atlasTex_);
  glActiveTexture(GL_TEXTURE0 + kMaterialsUnit);
  glBindTexture(GL_TEXTURE_2D, materialsTex_);
  glActiveTexture(GL_TEXTURE0);
}

void MeshBuffers::setMaterials(const MaterialLibrary& materials) {
  ensureObjects();
  MaterialId top = 0;
  for (const MaterialLibrary::Entry& e : materials.entries()) top = std::max(top, e.id);
  const int width = 3 * 256, rows = int(top >> 8) + 1;
  std::vector<float> texels(size_t(width) * rows * 4, 0.0f);
  for (const MaterialLibrary::Entry& e : materials.entries()) {
    const Material& m = e.material;
    float* t = &texels[(size_t(e.id >> 8) * width + 3 * size_t(e.id & 255)) * 4];
    const float values[12] = {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a, m.metallic, m.roughness,
                              m.transmission, m.emissiveStrength, m.emissive.x, m.emissive.y, m.emissive.z, 0.0f};
    std::copy(values, values + 12, t);
  }
  glBindTexture(GL_TEXTURE_2D, materialsTex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, rows, 0, GL_RGBA, GL_FLOAT, texels.data());
  glBindTexture(GL_TEXTURE_2D, 0);
}

void MeshBuffers::setAtlas(const TextureAtlas* atlas) {
  ensureObjects();
  glBindTexture(GL_TEXTURE_2D, atlasTex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // read by texelFetch: sharp pixels
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (!atlas || atlas->empty()) {
    const uint8_t white[4] = {255, 255, 255, 255};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
    atlasTileSize_ = atlasWidth_ = atlasHeight_ = 0;
  } else {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, atlas->width, atlas->height, 0, GL_RGBA, GL_UNSIGNED_BYTE, atlas->rgba.data());
    atlasTileSize_ = atlas->tileSize;
    atlasWidth_ = atlas->width;
    atlasHeight_ = atlas->height;
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

void MeshBuffers::updateAtlasRows(const TextureAtlas& atlas, int firstRow, int lastRow) {
  if (atlas.width != atlasWidth_ || atlas.height != atlasHeight_ || atlas.tileSize != atlasTileSize_) {
    setAtlas(&atlas);
    return;
  }
  if (lastRow <= firstRow) return;
  glBindTexture(GL_TEXTURE_2D, atlasTex_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, firstRow, atlas.width, lastRow - firstRow, GL_RGBA, GL_UNSIGNED_BYTE,
                  atlas.rgba.data() + size_t(firstRow) * size_t(atlas.width) * 4);
  glBindTexture(GL_TEXTURE_2D, 0);
}

void MeshBuffers::addRange(uint32_t first, uint32_t triangleIndices, uint32_t cubeEdgeIndices, uint32_t subdivEdgeIndices,
                           uint32_t firstSlot) {
  DrawRange r;
  r.triangleIndices = triangleIndices;
  r.cubeEdgeIndices = cubeEdgeIndices;
  r.subdivEdgeIndices = subdivEdgeIndices;
  r.firstSlot = firstSlot;
  unsigned arrays[3];
  glGenVertexArrays(3, arrays);
  r.faceVao = arrays[0];
  r.cubeEdgeVao = arrays[1];
  r.subdivEdgeVao = arrays[2];
  // Faces: position, normal (and a PolyMesh's colour and tint); the element buffer is part of each VAO.
  glBindVertexArray(r.faceVao);
  bindVertexLayout(first, false);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangleIbo_);
  // Edges: positions only (the flat shader's colour comes as a constant attribute).
  for (auto [vao, ibo] : {std::pair{r.cubeEdgeVao, cubeEdgeIbo_}, std::pair{r.subdivEdgeVao, subdivEdgeIbo_}}) {
    glBindVertexArray(vao);
    bindVertexLayout(first, true);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  }
  glBindVertexArray(0);
  ranges_.push_back(r);
}

void MeshBuffers::clearRanges() {
  for (const DrawRange& r : ranges_) {
    const unsigned arrays[3] = {r.faceVao, r.cubeEdgeVao, r.subdivEdgeVao};
    glDeleteVertexArrays(3, arrays);
  }
  ranges_.clear();
}

void MeshBuffers::drawTriangles(int firstSlotUniform) const {
  for (const DrawRange& r : ranges_) {
    if (!r.triangleIndices) continue;
    if (surfaceMode_) glUniform1i(firstSlotUniform, GLint(r.firstSlot));
    glBindVertexArray(r.faceVao);
    glDrawElements(GL_TRIANGLES, GLsizei(r.triangleIndices), indexType_, nullptr);
  }
}

void MeshBuffers::drawCubeEdges() const {
  for (const DrawRange& r : ranges_) {
    if (!r.cubeEdgeIndices) continue;
    glBindVertexArray(r.cubeEdgeVao);
    glDrawElements(GL_LINES, GLsizei(r.cubeEdgeIndices), indexType_, nullptr);
  }
}

void MeshBuffers::drawSubdivEdges() const {
  for (const DrawRange& r : ranges_) {
    if (!r.subdivEdgeIndices) continue;
    glBindVertexArray(r.subdivEdgeVao);
    glDrawElements(GL_LINES, GLsizei(r.subdivEdgeIndices), indexType_, nullptr);
  }
}

void MeshBuffers::ensureObjects() {
  if (vbo_) return;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTextureSize_);  // WebGL answers it from its own cache
  unsigned textures[6];
  glGenTextures(6, textures);
  slotColorTex_ = textures[0];
  slotTintTex_ = textures[1];
  slotLookTex_ = textures[2];
  slotPlacesTex_ = textures[3];
  atlasTex_ = textures[4];
  materialsTex_ = textures[5];
  unsigned buffers[6];
  glGenBuffers(6, buffers);
  vbo_ = buffers[0];
  tintVbo_ = buffers[1];
  triangleIbo_ = buffers[2];
  orderIbo_ = buffers[3];
  cubeEdgeIbo_ = buffers[4];
  subdivEdgeIbo_ = buffers[5];
  // Translucent triangles: the whole vertex buffer, sorted 32-bit indices (bindTransparentVao).
  glGenVertexArrays(1, &transparentVao_);
  glBindVertexArray(transparentVao_);
  // WebGL fixes a buffer's kind at its first binding: make the index buffers element arrays
  // before bufferData() writes them through GL_COPY_WRITE_BUFFER.
  for (unsigned ibo : {triangleIbo_, cubeEdgeIbo_, subdivEdgeIbo_, orderIbo_}) glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBindVertexArray(0);
}

// ---------------------------------------------------------------- whole PolyMesh

void MeshBuffers::upload(const PolyMesh& mesh) {
  ensureObjects();
  surfaceMode_ = false;
  const size_t nf = mesh.faceCount(), nc = mesh.corners.size();
  meshCorners_ = vertexCorners(mesh);
  faceTranslucent_.assign(nf, 0);
  vertexFace_.resize(nc);
  for (uint32_t f = 0; f < nf; ++f)
    for (uint32_t c = mesh.faceStart[f]; c < mesh.faceStart[f + 1]; ++c) vertexFace_[c] = f;
  // The vertices and their normals go to the GPU a piece at a time through small staging arrays
  // (whole copies of a 400k-face mesh's corners were 50 MB of fresh memory, which on the web costs
  // more than the writing).
  const std::vector<FaceNormal> faceNormal = faceNormals(mesh);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(nc * sizeof(MeshVertex)), nullptr, GL_STATIC_DRAW);
  constexpr size_t kPiece = 65536;
  stagingMesh_.resize(std::min(nc, kPiece));
  stagingNormals_.resize(std::min(nc, kPiece));
  for (size_t at = 0; at < nc; at += kPiece) {
    const size_t n = std::min(kPiece, nc - at);
    cornerNormalsRange(mesh, meshCorners_, vertexFace_, faceNormal, uint32_t(at), uint32_t(n), stagingNormals_.data(),
                       LiveSurface::kCreaseDegrees);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t c = uint32_t(at + i);
      stagingMesh_[i] = meshVertexAt(mesh, c, vertexFace_[c], stagingNormals_[i]);
    }
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(at * sizeof(MeshVertex)), GLsizeiptr(n * sizeof(MeshVertex)), stagingMesh_.data());
  }
  std::vector<uint32_t> triangles, cubeEdges, subdivEdges;
  triangles.reserve(3 * (nc - 2 * nf));
  transparentTris_.clear();
  transparentCentroids_.clear();
  cubeEdgeLength_ = subdivEdgeLength_ = 0;
  cubeEdgeCount_ = subdivEdgeCount_ = 0;
  bboxMin_ = glm::vec3(INFINITY);
  bboxMax_ = glm::vec3(-INFINITY);
  for (const glm::dvec3& p : mesh.positions) {
    bboxMin_ = glm::min(bboxMin_, glm::vec3(p));
    bboxMax_ = glm::max(bboxMax_, glm::vec3(p));
  }
  if (mesh.positions.empty()) bboxMin_ = bboxMax_ = glm::vec3(0.0f);
  const VertexCorners& vc = meshCorners_;
  auto nextCorner = [&](uint32_t c) { return c + 1 < mesh.faceStart[vertexFace_[c] + 1] ? c + 1 : mesh.faceStart[vertexFace_[c]]; };
  // Whether some face has the edge b -> a (the other side of a -> b).
  auto otherSide = [&](uint32_t a, uint32_t b) {
    for (uint32_t i = vc.start[b]; i < vc.start[b + 1]; ++i)
      if (mesh.corners[nextCorner(vc.around[i])] == a) return true;
    return false;
  };
  auto at = [&](uint32_t c) { return glm::vec3(mesh.positions[mesh.corners[c]]); };
  for (uint32_t f = 0; f < nf; ++f) {
    const uint32_t start = mesh.faceStart[f], n = mesh.faceSize(f);
    const bool translucent = channelByte(mesh.faces[f].color.a) < 255;
    faceTranslucent_[f] = translucent;
    std::vector<uint32_t>& tris = translucent ? transparentTris_ : triangles;
    for (uint32_t i = 1; i + 1 < n; ++i) {
      tris.insert(tris.end(), {start, start + i, start + i + 1});
      if (translucent) transparentCentroids_.push_back((at(start) + at(start + i) + at(start + i + 1)) / 3.0f);
    }
    // Edges once each: a closed mesh has every edge twice, a -> b and b -> a; the side with
    // a < b draws it, the other one only where that side is missing (an open or inconsistently
    // oriented import).
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t c = start + i, d = start + (i + 1) % n;
      const uint32_t a = mesh.corners[c], b = mesh.corners[d];
      if (a > b && otherSide(a, b)) continue;
      const bool onBase = c >= mesh.cornerOnBaseEdge.size() || mesh.cornerOnBaseEdge[c];
      (onBase ? cubeEdges : subdivEdges).insert((onBase ? cubeEdges : subdivEdges).end(), {c, d});
      (onBase ? cubeEdgeLength_ : subdivEdgeLength_) += glm::length(at(c) - at(d));
      ++(onBase ? cubeEdgeCount_ : subdivEdgeCount_);
    }
  }
  // Translucent triangles go in the order buffer only; the opaque list skips them.
  faces_ = nf;
  vertexCount_ = nc;
  clearRanges();
  indexType_ = GL_UNSIGNED_INT;
  addRange(0, uint32_t(triangles.size()), uint32_t(cubeEdges.size()), uint32_t(subdivEdges.size()));
  bindTransparentVao();
  bufferData(GL_ELEMENT_ARRAY_BUFFER, triangleIbo_, triangles, GL_STATIC_DRAW);
  bufferData(GL_ELEMENT_ARRAY_BUFFER, cubeEdgeIbo_, cubeEdges, GL_STATIC_DRAW);
  bufferData(GL_ELEMENT_ARRAY_BUFFER, subdivEdgeIbo_, subdivEdges, GL_STATIC_DRAW);
  sortedFor_ = glm::vec3(NAN);
  order_.clear();
  faceTint_.clear();  // setTint() clears the tint buffer
  setTint({});
}

bool MeshBuffers::updateMesh(const PolyMesh& mesh, const std::vector<uint32_t>& moved, const std::vector<uint32_t>& changed,
                             std::vector<uint32_t>& movedFaces, size_t& bytesWritten) {
  bytesWritten = 0;
  movedFaces.clear();
  if (surfaceMode_ || vertexFace_.size() != mesh.corners.size() || faceTranslucent_.size() != mesh.faceCount() ||
      meshCorners_.start.size() != mesh.vertexCount() + 1)
    return false;
  uint8_t rgba[4];
  for (uint32_t f : changed) {
    setColor(rgba, mesh.faces[f].color);
    if ((rgba[3] < 255) != (faceTranslucent_[f] != 0)) return false;  // the triangle lists change
  }
  const VertexCorners& vc = meshCorners_;
  for (uint32_t v : moved)
    for (uint32_t i = vc.start[v]; i < vc.start[v + 1]; ++i) movedFaces.push_back(vertexFace_[vc.around[i]]);
  std::sort(movedFaces.begin(), movedFaces.end());
  movedFaces.erase(std::unique(movedFaces.begin(), movedFaces.end()), movedFaces.end());
  // Normals change at every corner of a vertex of a face that moved or changed (its smooth flag).
  std::vector<uint32_t> corners;
  bool translucentTouched = false;
  auto addFace = [&](uint32_t f) {
    translucentTouched |= faceTranslucent_[f] != 0;
    for (uint32_t k = mesh.faceStart[f]; k < mesh.faceStart[f + 1]; ++k) {
      const uint32_t v = mesh.corners[k];
      corners.insert(corners.end(), vc.around.begin() + vc.start[v], vc.around.begin() + vc.start[v + 1]);
    }
  };
  for (uint32_t f : movedFaces) addFace(f);
  for (uint32_t f : changed) addFace(f);
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  // Past a quarter of the mesh the whole upload (one pass, shared face normals) costs less.
  if (corners.size() * 4 > mesh.corners.size()) {
    movedFaces.clear();
    return false;
  }
  const std::vector<glm::vec3> normals = cornerNormalsAt(mesh, vc, vertexFace_, corners, LiveSurface::kCreaseDegrees);
  stagingMesh_.resize(corners.size());
  for (size_t i = 0; i < corners.size(); ++i) stagingMesh_[i] = meshVertexAt(mesh, corners[i], vertexFace_[corners[i]], normals[i]);
  // One call per run of consecutive corners (a face's corners are consecutive). The summed edge
  // lengths that fade dense edges are left as uploaded: a few moved vertices barely change them.
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  size_t i = 0;
  while (i < corners.size()) {
    size_t j = i;
    while (j + 1 < corners.size() && corners[j + 1] == corners[j] + 1) ++j;
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(size_t(corners[i]) * sizeof(Vertex)), GLsizeiptr((j - i + 1) * sizeof(Vertex)),
                    stagingMesh_.data() + i);
    bytesWritten += (j - i + 1) * sizeof(Vertex);
    i = j + 1;
  }
  if (translucentTouched) {  // their centroids moved: sorted anew before the next draw
    for (size_t t = 0; t < transparentCentroids_.size(); ++t) {
      glm::vec3 sum(0.0f);
      for (int k = 0; k < 3; ++k) sum += glm::vec3(mesh.positions[mesh.corners[transparentTris_[3 * t + k]]]);
      transparentCentroids_[t] = sum / 3.0f;
    }
    sortedFor_ = glm::vec3(NAN);
  }
  return true;
}

size_t MeshBuffers::mismatchedMeshVertices(const PolyMesh& mesh, const std::vector<uint8_t>& faceTint) const {
  const size_t nc = mesh.corners.size();
  if (surfaceMode_ || vertexFace_.size() != nc) return nc + 1;
  std::vector<MeshVertex> gpu(nc);
  std::vector<uint8_t> gpuTint(nc);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(nc * sizeof(MeshVertex)), gpu.data());
  glBindBuffer(GL_ARRAY_BUFFER, tintVbo_);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(nc), gpuTint.data());
  const std::vector<glm::vec3> normals = cornerNormals(mesh, LiveSurface::kCreaseDegrees);
  size_t wrong = 0;
  for (size_t f = 0; f < mesh.faceCount(); ++f)
    for (uint32_t c = mesh.faceStart[f]; c < mesh.faceStart[f + 1]; ++c) {
      const MeshVertex want = meshVertexAt(mesh, c, uint32_t(f), normals[c]);
      const uint8_t tint = f < faceTint.size() && faceTint[f] == kTintSelected ? 255 : 0;
      wrong += std::memcmp(&want, &gpu[c], sizeof want) != 0 || gpuTint[c] != tint;
    }
  return wrong;
}

size_t MeshBuffers::setTint(const std::vector<uint8_t>& faceTint) {
  const size_t nf = faceTranslucent_.size();
  if (faceTint_.size() != nf || cornerTint_.size() != vertexFace_.size()) {  // after upload(): all clear
    faceTint_.assign(nf, kTintNone);
    cornerTint_.assign(vertexFace_.size(), 0);
    bufferData(GL_ARRAY_BUFFER, tintVbo_, cornerTint_, GL_DYNAMIC_DRAW);
  }
  // The faces whose tint changed, as runs of their corners (faces are stored in order).
  size_t bytes = 0, runStart = 0, runEnd = 0;
  auto flush = [&]() {
    if (runEnd > runStart) bufferSubData(GL_ARRAY_BUFFER, tintVbo_, runStart, cornerTint_.data() + runStart, runEnd - runStart);
    bytes += runEnd - runStart;
    runStart = runEnd = 0;
  };
  for (size_t f = 0; f < nf; ++f) {
    const uint8_t t = f < faceTint.size() ? faceTint[f] : kTintNone;
    if (t == faceTint_[f]) continue;
    faceTint_[f] = t;
    // The corners of face f are the GPU vertices [first, last): vertexFace_ is ascending.
    const size_t first = size_t(std::lower_bound(vertexFace_.begin(), vertexFace_.end(), uint32_t(f)) - vertexFace_.begin());
    size_t last = first;
    while (last < vertexFace_.size() && vertexFace_[last] == f) cornerTint_[last++] = t == kTintSelected ? 255 : 0;
    if (runEnd > runStart && first > runEnd + 64) flush();
    if (runEnd == runStart) runStart = first;
    runEnd = last;
  }
  flush();
  return bytes;
}

// ---------------------------------------------------------------- live surface

size_t MeshBuffers::uploadSurface(const LiveSurface& s, const LiveSurface::Changes& changes) {
  const bool whole = changes.everything || !surfaceMode_ || surfaceSlots_ != s.baseSlots() ||
                     surfacePer_ != s.facesPerBaseSlot();
  if (whole) {
    const size_t bytes = beginSurface(s);
    continueSurface(s, std::numeric_limits<double>::infinity());
    return bytes;
  }
  continueSurface(s, std::numeric_limits<double>::infinity());  // a whole upload under way ends first
  size_t bytes = 0;
  const size_t translucentBefore = translucentSlots_;
  bool translucentTouched = false;
  for (uint32_t slot : changes.slots) translucentTouched |= slotTranslucent_[slot] != 0;
  if (!changes.slots.empty()) growGpuSlots(changes.slots.back() + 1);
  forEachRun(changes.slots, 8, [&](uint32_t first, uint32_t count) {
    writeSurfaceSlots(s, first, count);
    bytes += size_t(count) * grid_.vertices() * sizeof(SurfaceVertex);
  });
  bytes += flushSlotTextures();
  for (uint32_t slot : changes.slots) translucentTouched |= slotTranslucent_[slot] != 0;
  if (translucentTouched || translucentSlots_ != translucentBefore) collectSurfaceTransparent(s);
  return bytes;
}

size_t MeshBuffers::beginSurface(const LiveSurface& s) {
  ensureObjects();
  const uint32_t per = s.facesPerBaseSlot();
  const size_t slots = s.baseSlots();
  // Per slot: 4 vertices and 6 triangle indices per face; its cube edges (the 4 * 2^level
  // segments of the shell face's sides; the neighbouring slot draws the same segments) and its
  // inner subdivision edges (each once). The index lists depend on the layout only, so they
  // are written once per layout; an edit rewrites vertices (a dead slot's are all zero: its
  // triangles and lines are empty).
  const uint32_t side = 1u << s.level();
  cubeLinesPerSlot_ = 4 * side;
  subdivLinesPerSlot_ = 2 * per - 2 * side;
  surfaceMode_ = true;
  surfaceSlots_ = slots;
  surfaceNext_ = 0;
  surfacePer_ = per;
  // The GPU holds the slots up to the last live one; the layout's spare slots (an eighth, room
  // for faces an edit adds) get GPU memory only when one is first used (growGpuSlots).
  uint32_t used = uint32_t(slots);
  while (used > 0 && !s.baseAlive(used - 1)) --used;
  gpuSlots_ = used;
  grid_ = SlotGrid(s);
  vertexCount_ = size_t(used) * grid_.vertices();
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  allocateZeroed(GL_ARRAY_BUFFER, vertexCount_ * sizeof(SurfaceVertex));  // dead slots draw nothing
  // The slot textures cover the whole layout (a few bytes a slot): rows of 2048 texels, wider
  // only if the rows would not fit (WebGL2 promises 2048 at least).
  slotRowShift_ = 11;
  auto rowsFor = [&](int shift) { return int(std::max<size_t>(1, (slots + (size_t(1) << shift) - 1) >> shift)); };
  while (rowsFor(slotRowShift_) > maxTextureSize_ && (1 << slotRowShift_) < maxTextureSize_) ++slotRowShift_;
  const int rowWidth = 1 << slotRowShift_, rows = rowsFor(slotRowShift_);
  allocateSlotTexture(slotColorTex_, rowWidth, rows, 4);
  allocateSlotTexture(slotTintTex_, rowWidth, rows, 1);  // no tint
  allocateSlotTexture(slotLookTex_, rowWidth, rows, 16);
  slotColors_.assign(size_t(rowWidth) * rows * 4, 0);
  slotTints_.assign(size_t(rowWidth) * rows, 0);
  slotLooks_.assign(size_t(rowWidth) * rows * 4, 0);
  // Where each point of a slot lies in it (the same in every slot): a row of RG32F texels.
  glBindTexture(GL_TEXTURE_2D, slotPlacesTex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, GLsizei(grid_.vertexPlace.size()), 1, 0, GL_RG, GL_FLOAT, grid_.vertexPlace.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  slotRowsDirty_.assign(size_t(rows), 0);
  // One chunk's index lists, slot after slot (so that the first n slots' lines are a prefix);
  // the layout is the same in every slot, so they serve every chunk.
  const uint32_t chunkSlots = std::max<uint32_t>(1, kChunkFaces / per), chunkFaces = chunkSlots * per;
  std::vector<uint16_t> triangles(6 * size_t(chunkFaces)), cube, subdiv;
  auto vertexOf = [&](uint32_t chunkCorner) {  // the vertex of a chunk's corner, from the chunk's first
    return uint16_t(chunkCorner / (4 * per) * grid_.vertices() + grid_.cornerVertex[chunkCorner % (4 * per)]);
  };
  for (uint32_t f = 0; f < chunkFaces; ++f) {
    const uint32_t c0 = 4 * f;
    const uint32_t quad[6] = {c0, c0 + 1, c0 + 2, c0, c0 + 2, c0 + 3};
    for (int i = 0; i < 6; ++i) triangles[6 * size_t(f) + i] = vertexOf(quad[i]);
    for (uint32_t i = 0; i < 4; ++i) {
      const uint32_t c = c0 + i, other = c0 + ((i + 1) & 3);
      const uint8_t kind = grid_.cornerEdge[c % (4 * per)];
      if (kind == SlotGrid::kCubeEdge)
        cube.insert(cube.end(), {vertexOf(c), vertexOf(other)});
      else if (kind == SlotGrid::kInnerEdge)
        subdiv.insert(subdiv.end(), {vertexOf(c), vertexOf(other)});
    }
  }
  bufferData(GL_ELEMENT_ARRAY_BUFFER, triangleIbo_, triangles, GL_STATIC_DRAW);
  bufferData(GL_ELEMENT_ARRAY_BUFFER, cubeEdgeIbo_, cube, GL_STATIC_DRAW);
  bufferData(GL_ELEMENT_ARRAY_BUFFER, subdivEdgeIbo_, subdiv, GL_STATIC_DRAW);
  indexType_ = GL_UNSIGNED_SHORT;
  addSurfaceRanges();
  bindTransparentVao();
  slotTranslucent_.assign(slots, 0);
  slotAlive_.assign(slots, 0);
  slotEdges_.assign(slots, SlotEdges());
  translucentSlots_ = 0;
  faces_ = 0;
  cubeEdgeLength_ = subdivEdgeLength_ = 0;
  cubeEdgeCount_ = subdivEdgeCount_ = 0;
  vertexFace_.clear();
  collectSurfaceTransparent(s);  // none yet: the old ones are dropped
  return vertexCount_ * sizeof(SurfaceVertex) + slotColors_.size() + slotTints_.size() + slotLooks_.size() * 4 +
         (triangles.size() + cube.size() + subdiv.size()) * 2;
}

void MeshBuffers::addSurfaceRanges() {
  clearRanges();
  const uint32_t per = surfacePer_, chunkSlots = std::max<uint32_t>(1, kChunkFaces / per);
  for (uint32_t first = 0; first < gpuSlots_; first += chunkSlots) {
    const uint32_t n = std::min<uint32_t>(chunkSlots, gpuSlots_ - first);
    addRange(first * grid_.vertices(), 6 * n * per, 2 * cubeLinesPerSlot_ * n, 2 * subdivLinesPerSlot_ * n, first);
  }
}

void MeshBuffers::growGpuSlots(uint32_t needed) {
  if (needed <= gpuSlots_) return;
  // Straight to the whole layout: at most one copy per layout. The copy stays on the GPU.
  const size_t oldVertices = size_t(gpuSlots_) * grid_.vertices();
  const bool whole = surfaceNext_ >= gpuSlots_;  // no upload under way: the new slots are dead, zero
  gpuSlots_ = uint32_t(surfaceSlots_);
  if (whole) surfaceNext_ = gpuSlots_;
  vertexCount_ = size_t(gpuSlots_) * grid_.vertices();
  unsigned grown = 0;
  glGenBuffers(1, &grown);
  glBindBuffer(GL_ARRAY_BUFFER, grown);
  allocateZeroed(GL_ARRAY_BUFFER, vertexCount_ * sizeof(SurfaceVertex));
  glBindBuffer(GL_COPY_READ_BUFFER, vbo_);
  glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_ARRAY_BUFFER, 0, 0, GLsizeiptr(oldVertices * sizeof(SurfaceVertex)));
  glBindBuffer(GL_COPY_READ_BUFFER, 0);
  glDeleteBuffers(1, &vbo_);
  vbo_ = grown;
  // The vertex arrays name the buffer: point them at the new one. (The slot textures cover the
  // whole layout already.)
  bindTransparentVao();
  addSurfaceRanges();
}

bool MeshBuffers::continueSurface(const LiveSurface& s, double budgetMs) {
  if (!surfaceUploading()) return true;
  // In pieces, so that the staging copy stays small for a big model.
  const uint32_t chunk = std::max<uint32_t>(1, 65536 / surfacePer_);
  const Stopwatch clock;
  while (surfaceNext_ < gpuSlots_) {
    const uint32_t first = uint32_t(surfaceNext_);
    const uint32_t count = std::min<uint32_t>(chunk, uint32_t(gpuSlots_ - first));
    // Only the slots that hold faces: the others are zero since beginSurface() (the layout's
    // spare slots, an eighth of it, and those of removed faces) and stay so.
    for (uint32_t slot = first; slot < first + count;) {
      if (!s.baseAlive(slot)) {
        ++slot;
        continue;
      }
      uint32_t end = slot + 1;
      while (end < first + count && s.baseAlive(end)) ++end;
      writeSurfaceSlots(s, slot, end - slot);
      slot = end;
    }
    surfaceNext_ += count;
    if (surfaceNext_ < gpuSlots_ && clock.elapsedMs() >= budgetMs) {
      flushSlotTextures();
      return false;
    }
  }
  flushSlotTextures();
  collectSurfaceTransparent(s);
  return true;
}

void MeshBuffers::writeSurfaceSlots(const LiveSurface& s, uint32_t first, uint32_t count) {
  const uint32_t per = surfacePer_;
  // The staging arrays are kept between calls: allocating and zeroing them per piece cost a
  // tenth of a big upload. Every element of the range is written below.
  const size_t corners = 4 * size_t(count) * per, slotVertices = grid_.vertices();
  if (stagingVertices_.size() < count * slotVertices) stagingVertices_.resize(count * slotVertices);
  if (stagingNormals_.size() < corners) stagingNormals_.resize(corners);
  stagingPacked_.resize(slotVertices);
  SurfaceVertex* vertices = stagingVertices_.data();
  glm::vec3* normals = stagingNormals_.data();
  s.cornerNormals(4 * first * per, uint32_t(corners), normals);
  for (uint32_t slot = first; slot < first + count; ++slot) {
    const bool alive = s.baseAlive(slot);
    SlotEdges edges;
    SurfaceVertex v{};
    uint8_t* color = &slotColors_[4 * size_t(slot)];
    uint32_t* look = &slotLooks_[4 * size_t(slot)];
    uint32_t newLook[4] = {0, 0, 0, 0};
    if (alive) {
      setColor(color, s.faceData(slot * per).color);
      packSlotLook(s.faceData(slot * per), s.tileFrame(slot), newLook);
    } else {
      std::fill_n(color, 4, uint8_t(0));
    }
    slotRowsDirty_[slot >> slotRowShift_] |= kColorRow;
    if (!std::equal(newLook, newLook + 4, look)) {  // (untextured models never send their looks' rows)
      std::copy(newLook, newLook + 4, look);
      slotRowsDirty_[slot >> slotRowShift_] |= kLookRow;
    }
    const bool translucent = alive && color[3] < 255;
    SurfaceVertex* out = vertices + size_t(slot - first) * slotVertices;
    if (!alive) {
      std::fill(out, out + slotVertices, v);
    } else {
      const uint32_t c0 = 4 * slot * per;
      const glm::vec3* normal = normals + (c0 - 4 * size_t(first) * per);
      for (uint32_t k = 0; k < slotVertices; ++k) out[k].pos = s.cornerPosition(c0 + grid_.vertexCorner[k]);
      grid_.vertexNormals(normal, s.faceData(c0 / 4).smooth, stagingPacked_.data());
      for (uint32_t k = 0; k < slotVertices; ++k) out[k].normal = stagingPacked_[k];
      // Edge lengths (for fading dense edges, in floats: they only set how much edges fade), each
      // edge once: from its lower corner. An inner edge's two corners are both in the slot; a cube
      // edge's other one is in the next slot.
      for (uint32_t i = 0; i < 4 * per; ++i) {
        const uint8_t kind = grid_.cornerEdge[i];
        if (kind == SlotGrid::kInnerEdgeOfTwin || (kind == SlotGrid::kCubeEdge && c0 + i > s.twin(c0 + i))) continue;
        const float length =
            glm::length(out[grid_.cornerVertex[(i & ~3u) | ((i + 1) & 3u)]].pos - out[grid_.cornerVertex[i]].pos);
        if (kind == SlotGrid::kCubeEdge) {
          edges.cubeLength += length;
          ++edges.cubeCount;
        } else {
          edges.subdivLength += length;
          ++edges.subdivCount;
        }
      }
    }
    // Running totals: take out what the slot held, add what it holds now.
    const SlotEdges& old = slotEdges_[slot];
    cubeEdgeLength_ += double(edges.cubeLength) - double(old.cubeLength);
    subdivEdgeLength_ += double(edges.subdivLength) - double(old.subdivLength);
    cubeEdgeCount_ = cubeEdgeCount_ + edges.cubeCount - old.cubeCount;
    subdivEdgeCount_ = subdivEdgeCount_ + edges.subdivCount - old.subdivCount;
    slotEdges_[slot] = edges;
    faces_ = faces_ + (alive ? per : 0) - (slotAlive_[slot] ? per : 0);
    slotAlive_[slot] = alive;
    translucentSlots_ = translucentSlots_ + translucent - slotTranslucent_[slot];
    slotTranslucent_[slot] = translucent;
  }
  bufferSubData(GL_ARRAY_BUFFER, vbo_, size_t(first) * slotVertices, vertices, size_t(count) * slotVertices);
}

void MeshBuffers::collectSurfaceTransparent(const LiveSurface& s) {
  transparentTris_.clear();
  transparentCentroids_.clear();
  sortedFor_ = glm::vec3(NAN);
  order_.clear();
  if (!translucentSlots_) return;
  const uint32_t per = surfacePer_;
  for (uint32_t slot = 0; slot < surfaceSlots_; ++slot) {
    if (!slotTranslucent_[slot]) continue;
    for (uint32_t f = slot * per; f < (slot + 1) * per; ++f) {
      const uint32_t c = 4 * f;
      const uint32_t tris[2][3] = {{c, c + 1, c + 2}, {c, c + 2, c + 3}};
      for (const auto& t : tris) {
        for (uint32_t corner : t)
          transparentTris_.push_back(slot * grid_.vertices() + grid_.cornerVertex[corner - 4 * slot * per]);
        transparentCentroids_.push_back(
            (s.cornerPosition(t[0]) + s.cornerPosition(t[1]) + s.cornerPosition(t[2])) / 3.0f);
      }
    }
  }
}

void MeshBuffers::setSurfaceTint(const std::vector<uint8_t>& slotTint, const std::vector<uint32_t>& slots) {
  if (!surfaceMode_) return;
  for (uint32_t slot : slots) {
    if (slot >= surfaceSlots_) continue;
    slotTints_[slot] = slot < slotTint.size() && slotTint[slot] == kTintSelected ? 255 : 0;
    slotRowsDirty_[slot >> slotRowShift_] |= kTintRow;
  }
  flushSlotTextures();
}

size_t MeshBuffers::flushSlotTextures() {
  size_t bytes = 0;
  const int rowWidth = 1 << slotRowShift_, rows = int(slotRowsDirty_.size());
  // Runs of rows, one upload each, per texture.
  for (const uint8_t which : {kColorRow, kTintRow, kLookRow}) {
    const bool color = which == kColorRow, look = which == kLookRow;
    glBindTexture(GL_TEXTURE_2D, color ? slotColorTex_ : look ? slotLookTex_ : slotTintTex_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, look ? 4 : 1);
    for (int row = 0; row < rows;) {
      if (!(slotRowsDirty_[row] & which)) {
        ++row;
        continue;
      }
      int end = row + 1;
      while (end < rows && (slotRowsDirty_[end] & which)) ++end;
      const size_t texelBytes = color ? 4 : look ? 16 : 1, at = size_t(row) * rowWidth * texelBytes;
      if (look)
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, row, rowWidth, end - row, GL_RGBA_INTEGER, GL_UNSIGNED_INT,
                        reinterpret_cast<const uint8_t*>(slotLooks_.data()) + at);
      else
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, row, rowWidth, end - row, color ? GL_RGBA : GL_RED, GL_UNSIGNED_BYTE,
                        (color ? slotColors_.data() : slotTints_.data()) + at);
      bytes += size_t(end - row) * rowWidth * texelBytes;
      for (int r = row; r < end; ++r) slotRowsDirty_[r] &= uint8_t(~which);
      row = end;
    }
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  return bytes;
}

void MeshBuffers::sortTransparent(const glm::vec3& eye) {
  if (transparentTris_.empty() || eye == sortedFor_) return;
  sortedFor_ = eye;
  const size_t tris = transparentCentroids_.size();
  std::vector<std::pair<float, uint32_t>> byDistance(tris);
  for (size_t i = 0; i < tris; ++i) {
    const glm::vec3 d = transparentCentroids_[i] - eye;
    byDistance[i] = {-glm::dot(d, d), uint32_t(i)};  // farthest first
  }
  std::sort(byDistance.begin(), byDistance.end());
  order_.resize(tris * 3);
  for (size_t i = 0; i < tris; ++i)
    for (uint32_t k = 0; k < 3; ++k) order_[i * 3 + k] = transparentTris_[byDistance[i].second * 3 + k];
  bufferData(GL_ELEMENT_ARRAY_BUFFER, orderIbo_, order_, GL_DYNAMIC_DRAW);
}

}  // namespace bl::render
