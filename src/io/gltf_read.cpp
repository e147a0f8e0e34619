// glTF 2.0 import (.glb, and .gltf with data: URIs) through tinygltf (Debian's libtinygltf-dev,
// header-only here): every TRIANGLES primitive of every node of the default scene, with the
// node transforms (matrix or TRS) applied. Positions must be floats; indices u8/u16/u32 or none.
// Colour per face: the material's baseColorFactor times COLOR_0 (averaged over the face's three
// corners) if present, both linear in glTF, turned into the editor's sRGB values. Corners at
// equal positions are welded (our own export splits vertices of flat faces by normal); a face is
// smooth when its corner normals differ. tinygltf never touches the disk here: external URIs are
// refused by our file callbacks, and images are skipped (no textures are used).
#include <fstream>  // tinygltf 2.7's writer uses std::ofstream even with TINYGLTF_NO_FS
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_FS
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

using R = Result<LoadedModel>;
namespace tg = tinygltf;

uint32_t u32At(const Bytes& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// The GLB container (header, JSON chunk, optional BIN chunk), checked before tinygltf so that
// a broken one is named by its byte offset. Gives the file's own length.
Result<size_t> checkGlbContainer(const Bytes& b) {
  using G = Result<size_t>;
  const size_t size = b.size();
  if (size < 12) return G::fail("glb: truncated at byte " + std::to_string(size) + ": the header is 12 bytes");
  if (u32At(b, 4) != 2) return G::fail("glb: byte 4: version " + std::to_string(u32At(b, 4)) + " (only glTF 2 is read)");
  const size_t length = u32At(b, 8);
  if (length > size) return G::fail("glb: truncated at byte " + std::to_string(size) + ": the header announces " + std::to_string(length) + " bytes");
  if (length < 20) return G::fail("glb: chunk header at byte 12 is cut off by the length " + std::to_string(length));
  const size_t jsonLength = u32At(b, 12);
  if (u32At(b, 16) != 0x4E4F534A) return G::fail("glb: chunk header at byte 12: the first chunk is not JSON");
  if (jsonLength == 0 || 20 + jsonLength > length)
    return G::fail("glb: chunk header at byte 12: a JSON chunk of " + std::to_string(jsonLength) + " bytes does not fit in " +
                   std::to_string(length) + " bytes");
  const size_t binAt = 20 + jsonLength;
  if (binAt == length) return length;
  if (binAt + 8 > length) return G::fail("glb: chunk header at byte " + std::to_string(binAt) + " is cut off at byte " + std::to_string(length));
  const size_t binLength = u32At(b, binAt);
  if (u32At(b, binAt + 4) != 0x004E4942) return G::fail("glb: chunk header at byte " + std::to_string(binAt) + ": the second chunk is not BIN");
  if (binAt + 8 + binLength > length)
    return G::fail("glb: chunk header at byte " + std::to_string(binAt) + ": a BIN chunk of " + std::to_string(binLength) +
                   " bytes does not fit in " + std::to_string(length) + " bytes");
  return length;
}

// tinygltf's file callbacks: nothing is read from disk (a .gltf's .bin beside it is refused).
bool fileExists(const std::string&, void*) { return true; }
std::string expandPath(const std::string& p, void*) { return p; }
bool refuseFile(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  if (err) *err = "external files are not read (open a .glb, or a .gltf with its buffers embedded as data: URIs)";
  return false;
}
bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
bool skipImage(tg::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; }

// One accessor's elements, checked to lie inside its buffer view and buffer.
struct Elements {
  const uint8_t* data = nullptr;
  size_t stride = 0, count = 0;
  int components = 0, componentType = 0;
  bool normalized = false;

  // Component k of element i as a number (normalized integers mapped to [0, 1]).
  double get(size_t i, int k) const {
    const uint8_t* p = data + i * stride;
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p + 4 * k, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[k] / 255.0 : p[k];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p + 2 * k, 2);
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p + 4 * k, 4);
        return v;
      }
    }
    return 0.0;
  }
  uint32_t index(size_t i) const { return uint32_t(get(i, 0)); }
};

size_t componentBytes(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
  }
  return 0;
}

// `allowed`: the component types this attribute may have; `types`: the element types (VEC3...).
Result<Elements> elements(const tg::Model& m, int accessor, const char* what, std::initializer_list<int> allowed,
                          std::initializer_list<int> types) {
  using E = Result<Elements>;
  const std::string name = std::string(what) + " accessor " + std::to_string(accessor);
  if (accessor < 0 || size_t(accessor) >= m.accessors.size()) return E::fail("gltf: " + name + " does not exist");
  const tg::Accessor& a = m.accessors[size_t(accessor)];
  if (a.sparse.isSparse) return E::fail("gltf: " + name + " is sparse (not supported)");
  if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end())
    return E::fail("gltf: " + name + " has component type " + std::to_string(a.componentType) + " (not supported here)");
  if (std::find(types.begin(), types.end(), a.type) == types.end()) return E::fail("gltf: " + name + " has the wrong element type");
  if (a.bufferView < 0 || size_t(a.bufferView) >= m.bufferViews.size()) return E::fail("gltf: " + name + " has no buffer view");
  const tg::BufferView& v = m.bufferViews[size_t(a.bufferView)];
  if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) return E::fail("gltf: " + name + ": its buffer view has no buffer");
  const size_t bufferSize = m.buffers[size_t(v.buffer)].data.size();
  if (v.byteOffset > bufferSize || v.byteLength > bufferSize - v.byteOffset)
    return E::fail("gltf: " + name + ": its buffer view runs past the end of its buffer");
  Elements e;
  e.components = a.type == TINYGLTF_TYPE_SCALAR ? 1 : a.type;  // VEC2..VEC4 are 2..4
  e.componentType = a.componentType;
  e.normalized = a.normalized;
  e.count = a.count;
  const size_t elementBytes = componentBytes(a.componentType) * size_t(e.components);
  e.stride = v.byteStride ? v.byteStride : elementBytes;
  if (e.stride < elementBytes) return E::fail("gltf: " + name + ": its byte stride is smaller than an element");
  if (e.count > 0) {
    const size_t room = v.byteLength;
    if (a.byteOffset > room || elementBytes > room - a.byteOffset || (e.count - 1) > (room - a.byteOffset - elementBytes) / e.stride)
      return E::fail("gltf: " + name + ": " + std::to_string(e.count) + " elements run past the end of its buffer view");
  }
  e.data = m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
  return e;
}

glm::dmat4 localTransform(const tg::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[size_t(c * 4 + r)];  // column-major, as glTF
    return m;
  }
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) {
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x, y, z, w
    double len = glm::length(q);
    if (len > 0 && std::isfinite(len)) m *= glm::mat4_cast(q / len);
  }
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

struct Instance {
  int mesh;
  glm::dmat4 transform;
};

// The meshes of the default scene's nodes with their world transforms; a node reached twice
// (a cycle, or two parents) is refused, so the walk is bounded by the node count.
Result<std::vector<Instance>> sceneInstances(const tg::Model& m) {
  using I = Result<std::vector<Instance>>;
  if (m.scenes.empty()) return I::fail("gltf: the file has no scene");
  const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
  if (size_t(scene) >= m.scenes.size()) return I::fail("gltf: the default scene " + std::to_string(scene) + " does not exist");
  std::vector<Instance> out;
  std::vector<uint8_t> seen(m.nodes.size(), 0);
  std::vector<std::pair<int, glm::dmat4>> todo;
  for (int n : m.scenes[size_t(scene)].nodes) todo.push_back({n, glm::dmat4(1.0)});
  while (!todo.empty()) {
    auto [n, parent] = todo.back();
    todo.pop_back();
    if (n < 0 || size_t(n) >= m.nodes.size()) return I::fail("gltf: node " + std::to_string(n) + " does not exist");
    if (seen[size_t(n)]) return I::fail("gltf: node " + std::to_string(n) + " is reached twice (the nodes must form trees)");
    seen[size_t(n)] = 1;
    const tg::Node& node = m.nodes[size_t(n)];
    const glm::dmat4 world = parent * localTransform(node);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= m.meshes.size()) return I::fail("gltf: node " + std::to_string(n) + " names a mesh that does not exist");
      out.push_back({node.mesh, world});
    }
    for (int c : node.children) todo.push_back({c, world});
  }
  return out;
}

float linearToSrgb(double c) {
  if (!std::isfinite(c)) return 1.0f;
  c = std::min(1.0, std::max(0.0, c));
  return float(c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055);
}

std::array<double, 4> baseColour(const tg::Model& m, int material) {
  std::array<double, 4> c{1, 1, 1, 1};  // the glTF default material
  if (material < 0 || size_t(material) >= m.materials.size()) return c;
  const auto& f = m.materials[size_t(material)].pbrMetallicRoughness.baseColorFactor;
  for (size_t k = 0; k < 4 && k < f.size(); ++k) c[k] = f[k];
  return c;
}

bool isTriangles(const tg::Primitive& p) { return p.mode == TINYGLTF_MODE_TRIANGLES || p.mode == -1; }

// The triangles (index count / 3) and vertices of one primitive, for the limits before any allocation.
Status countPrimitive(const tg::Model& m, const tg::Primitive& p, size_t& triangles, size_t& vertices) {
  auto pos = p.attributes.find("POSITION");
  if (pos == p.attributes.end()) return Status::fail("gltf: a triangle primitive has no POSITION");
  if (pos->second < 0 || size_t(pos->second) >= m.accessors.size()) return Status::fail("gltf: a POSITION accessor does not exist");
  const size_t nv = m.accessors[size_t(pos->second)].count;
  size_t ni = nv;
  if (p.indices >= 0) {
    if (size_t(p.indices) >= m.accessors.size()) return Status::fail("gltf: an index accessor does not exist");
    ni = m.accessors[size_t(p.indices)].count;
  }
  triangles += ni / 3;
  vertices += nv;
  if (triangles > kMaxMeshFaces) return Status::fail("gltf: too many triangles (at most " + std::to_string(kMaxMeshFaces) + ")");
  if (vertices > kMaxMeshVertices) return Status::fail("gltf: too many vertices (at most " + std::to_string(kMaxMeshVertices) + ")");
  return Status::success();
}

Status addPrimitive(const tg::Model& m, const tg::Primitive& p, const glm::dmat4& world, detail::TriangleWelder& weld) {
  Result<Elements> pos = elements(m, p.attributes.at("POSITION"), "POSITION", {TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_VEC3});
  if (!pos.ok()) return Status::fail(pos.error());
  std::optional<Elements> idx, nrm, col;
  if (p.indices >= 0) {
    auto r = elements(m, p.indices, "index",
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                      {TINYGLTF_TYPE_SCALAR});
    if (!r.ok()) return Status::fail(r.error());
    idx = *r;
    idx->normalized = false;
  }
  auto optional = [&](const char* attr, std::initializer_list<int> allowed, std::initializer_list<int> types,
                      std::optional<Elements>& out) -> Status {
    auto it = p.attributes.find(attr);
    if (it == p.attributes.end()) return Status::success();
    auto r = elements(m, it->second, attr, allowed, types);
    if (!r.ok()) return Status::fail(r.error());
    if (r->count != pos->count) return Status::fail(std::string("gltf: ") + attr + " and POSITION have different counts");
    out = *r;
    return Status::success();
  };
  Status s = optional("NORMAL", {TINYGLTF_COMPONENT_TYPE_FLOAT}, {TINYGLTF_TYPE_VEC3}, nrm);
  if (s.ok())
    s = optional("COLOR_0", {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                 {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, col);
  if (!s.ok()) return s;
  if (col && col->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) col->normalized = true;  // the only meaning glTF allows

  // Vertices of this primitive, welded with all the others; a mirroring transform reverses the winding.
  std::vector<uint32_t> vertex(pos->count);
  for (size_t i = 0; i < pos->count; ++i) {
    glm::dvec4 q = world * glm::dvec4(pos->get(i, 0), pos->get(i, 1), pos->get(i, 2), 1.0);
    glm::dvec3 p3(q);
    if (!detail::finiteAsFloat(p3)) return Status::fail("gltf: POSITION " + std::to_string(i) + " is beyond the float range after the node transforms");
    vertex[i] = weld.vertex(p3);
  }
  if (weld.tooManyVertices()) return Status::fail("gltf: too many vertices (at most " + std::to_string(kMaxMeshVertices) + ")");
  const bool mirrored = glm::determinant(glm::dmat3(world)) < 0;
  const std::array<double, 4> base = baseColour(m, p.material);
  const size_t corners = idx ? idx->count : pos->count;
  for (size_t t = 0; t + 2 < corners; t += 3) {
    size_t c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = idx ? idx->index(t + size_t(k)) : t + size_t(k);
      if (c[k] >= pos->count)
        return Status::fail("gltf: index " + std::to_string(c[k]) + " is out of range (" + std::to_string(pos->count) + " vertices)");
    }
    if (mirrored) std::swap(c[1], c[2]);
    std::array<double, 4> rgba = base;
    if (col)
      for (int k = 0; k < 4; ++k) {
        double sum = 0;
        for (size_t v : c) sum += k < col->components ? col->get(v, k) : 1.0;
        rgba[size_t(k)] *= sum / 3;
      }
    bool smooth = false;
    if (nrm)
      for (int k = 0; k < 3 && !smooth; ++k) smooth = nrm->get(c[0], k) != nrm->get(c[1], k) || nrm->get(c[0], k) != nrm->get(c[2], k);
    Rgba colour{linearToSrgb(rgba[0]), linearToSrgb(rgba[1]), linearToSrgb(rgba[2]),
                float(std::isfinite(rgba[3]) ? std::min(1.0, std::max(0.0, rgba[3])) : 1.0)};
    weld.triangle(vertex[c[0]], vertex[c[1]], vertex[c[2]], detail::triangleFace(colour, smooth));
  }
  return Status::success();
}

bool isGlb(const Bytes& b) { return b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0; }

Status parse(const Bytes& bytes, tg::Model& model) {
  const bool binary = isGlb(bytes);
  size_t length = bytes.size();
  if (binary) {
    Result<size_t> c = checkGlbContainer(bytes);
    if (!c.ok()) return Status::fail(c.error());
    length = *c;
  }
  tg::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expandPath, &refuseFile, &refuseWrite, nullptr});
  loader.SetImageLoader(&skipImage, nullptr);
  std::string err, warn;
  bool ok = false;
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  try {
#endif
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(length), "")
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()), unsigned(length), "");
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  } catch (const std::exception& e) {
    return Status::fail(std::string(binary ? "glb: " : "gltf: ") + detail::oneLine(e.what(), "could not be parsed"));
  }
#endif
  if (!ok) return Status::fail(std::string(binary ? "glb: " : "gltf: ") + detail::oneLine(err, "could not be parsed"));
  return Status::success();
}

}  // namespace

Result<LoadedModel> readGltf(const Bytes& bytes) {
  if (bytes.size() > kMaxFileBytes) return R::fail("gltf: file is too large (more than 512 MiB)");
  tg::Model model;
  Status parsed = parse(bytes, model);
  if (!parsed.ok()) return R::fail(parsed.error);
  Result<std::vector<Instance>> instances = sceneInstances(model);
  if (!instances.ok()) return R::fail(instances.error());
  size_t triangles = 0, vertices = 0;
  for (const Instance& in : *instances)
    for (const tg::Primitive& p : model.meshes[size_t(in.mesh)].primitives)
      if (isTriangles(p)) {
        Status s = countPrimitive(model, p, triangles, vertices);
        if (!s.ok()) return R::fail(s.error);
      }
  if (triangles == 0) return R::fail("gltf: the default scene has no triangles");
  PolyMesh mesh;
  mesh.reserve(vertices, triangles, 3 * triangles);
  detail::TriangleWelder weld(mesh);
  for (const Instance& in : *instances)
    for (const tg::Primitive& p : model.meshes[size_t(in.mesh)].primitives)
      if (isTriangles(p)) {
        Status s = addPrimitive(model, p, in.transform, weld);
        if (!s.ok()) return R::fail(s.error);
      }
  return detail::loadedMesh(std::move(mesh), "gltf", "the default scene has no triangles with an area");
}

Result<LoadedModel> readGlb(const Bytes& bytes) {
  if (!isGlb(bytes))
    return R::fail("glb: byte 0: the magic is " + detail::quoteToken(reinterpret_cast<const char*>(bytes.data()), std::min<size_t>(4, bytes.size())) +
                   ", not 'glTF'");
  return readGltf(bytes);
}

}  // namespace bl::io
