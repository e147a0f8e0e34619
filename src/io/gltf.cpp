// glTF 2.0, binary (.glb) and text (.gltf with the buffer embedded as a base64 data: URI).
// One mesh with one primitive per distinct colour (material; alpha < 1 -> BLEND). Normals are
// the renderer's shading normals (core/mesh/normals.h): smooth faces share vertices with the
// averaged normal, flat faces get their own vertices with the face normal. Always +Y up and in
// metres, as the specification says (an explicit up=z is refused). Buffer: [POSITION | NORMAL | indices], each part 4-byte aligned.
#include <map>
#include <unordered_map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

using Json = nlohmann::json;

struct Built {
  Json doc;
  Bytes bin;
};

void pad4(Bytes& b, uint8_t fill) {
  while (b.size() % 4) b.push_back(fill);
}

template <class T>
void putRaw(Bytes& b, const T& v) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(&v);
  b.insert(b.end(), p, p + sizeof(T));
}

Result<Built> build(const ExportInput& in, const ExportOptions& o) {
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return Result<Built>::fail(s.error);
  if (o.up == UpAxis::Z) return Result<Built>::fail("export: glTF is +Y up by its specification; up=z cannot be written");
  const PolyMesh& m = *in.mesh;
  const double scale = fileUnitsPerCube(o, LengthUnit::Metre);  // glTF's unit is the metre

  // Vertices: one per (mesh vertex, shading normal) pair, so smooth faces share vertices
  // and flat faces (or corners across a crease) get their own.
  std::vector<glm::vec3> cn = detail::shadingNormals(m);
  std::vector<glm::vec3> pos, nrm;
  // Found among the corners of each mesh vertex (a handful), not in a hash map of all corners:
  // at level 3 that map's millions of nodes made the export wait on memory for seconds.
  const size_t nv = m.vertexCount(), nc = m.corners.size();
  const VertexCorners vc = vertexCorners(m);
  const std::vector<uint32_t>& start = vc.start;
  const std::vector<uint32_t>& around = vc.around;
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> cornerVertex(nc, kNone);
  pos.reserve(nv);
  nrm.reserve(nv);
  for (size_t v = 0; v < nv; ++v)
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const uint32_t c = around[i];
      if (cornerVertex[c] != kNone) continue;
      const uint32_t id = uint32_t(pos.size());
      pos.emplace_back(m.positions[v] * scale);
      nrm.push_back(cn[c]);
      const detail::Vec3Key key = detail::keyOf(cn[c]);
      for (uint32_t j = i; j < start[v + 1]; ++j)
        if (cornerVertex[around[j]] == kNone && detail::keyOf(cn[around[j]]) == key) cornerVertex[around[j]] = id;
    }

  // Primitives: one per distinct colour, in order of first use.
  std::map<std::tuple<float, float, float, float>, size_t> primOf;
  std::vector<Rgba> colours;
  std::vector<std::vector<uint32_t>> indices;
  std::vector<uint32_t> tris;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    const Rgba& c = m.faces[f].color;
    auto [it, fresh] = primOf.emplace(std::make_tuple(c.r, c.g, c.b, c.a), colours.size());
    if (fresh) {
      colours.push_back(c);
      indices.emplace_back();
    }
    detail::triangulateFace(m, f, tris);
    for (uint32_t t : tris) indices[it->second].push_back(cornerVertex[m.faceStart[f] + t]);
  }

  Built out;
  Bytes& bin = out.bin;
  const size_t vcount = pos.size();
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : pos) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    for (int k = 0; k < 3; ++k) putRaw(bin, p[k]);
  }
  const size_t posBytes = bin.size();
  for (const glm::vec3& n : nrm)
    for (int k = 0; k < 3; ++k) putRaw(bin, n[k]);
  const size_t nrmBytes = bin.size() - posBytes;
  const bool small = vcount <= 65535;  // 65535 itself is the primitive restart value
  const size_t idxStart = bin.size();
  std::vector<size_t> idxOffset;
  for (const auto& list : indices) {
    idxOffset.push_back(bin.size() - idxStart);
    for (uint32_t i : list) {
      if (small) putRaw(bin, uint16_t(i));
      else putRaw(bin, i);
    }
  }
  const size_t idxBytes = bin.size() - idxStart;
  pad4(bin, 0);

  Json& d = out.doc;
  d["asset"] = {{"version", "2.0"}, {"generator", "Bricklayer"}};
  d["scene"] = 0;
  d["scenes"] = Json::array({{{"nodes", {0}}}});
  d["nodes"] = Json::array({{{"mesh", 0}, {"name", o.baseName}}});
  d["buffers"] = Json::array({{{"byteLength", bin.size()}}});
  d["bufferViews"] = Json::array({
      {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", posBytes}, {"byteStride", 12}, {"target", 34962}},
      {{"buffer", 0}, {"byteOffset", posBytes}, {"byteLength", nrmBytes}, {"byteStride", 12}, {"target", 34962}},
      {{"buffer", 0}, {"byteOffset", idxStart}, {"byteLength", idxBytes}, {"target", 34963}},
  });
  Json accessors = Json::array();
  accessors.push_back({{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", vcount},
                       {"type", "VEC3"},
                       {"min", {double(lo.x), double(lo.y), double(lo.z)}},
                       {"max", {double(hi.x), double(hi.y), double(hi.z)}}});
  accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", vcount}, {"type", "VEC3"}});
  Json prims = Json::array(), materials = Json::array();
  for (size_t i = 0; i < indices.size(); ++i) {
    accessors.push_back({{"bufferView", 2},
                         {"byteOffset", idxOffset[i]},
                         {"componentType", small ? 5123 : 5125},
                         {"count", indices[i].size()},
                         {"type", "SCALAR"}});
    prims.push_back({{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                     {"indices", accessors.size() - 1},
                     {"material", i},
                     {"mode", 4}});
    const Rgba& c = colours[i];
    char name[64];
    std::snprintf(name, sizeof name, "colour_%02x%02x%02x%02x", int(c.r * 255 + 0.5f), int(c.g * 255 + 0.5f),
                  int(c.b * 255 + 0.5f), int(c.a * 255 + 0.5f));
    Json mat = {{"name", name},
                {"pbrMetallicRoughness",
                 {{"baseColorFactor", {detail::srgbToLinear(c.r), detail::srgbToLinear(c.g), detail::srgbToLinear(c.b), double(c.a)}},
                  {"metallicFactor", 0.0},
                  {"roughnessFactor", 0.8}}}};
    if (c.a < 1.0f) mat["alphaMode"] = "BLEND";
    materials.push_back(mat);
  }
  d["accessors"] = accessors;
  d["materials"] = materials;
  d["meshes"] = Json::array({{{"name", o.baseName}, {"primitives", prims}}});
  return out;
}

std::string base64(const Bytes& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((b.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < b.size(); i += 3) {
    uint32_t v = (uint32_t(b[i]) << 16) | (uint32_t(b[i + 1]) << 8) | b[i + 2];
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += k[(v >> 6) & 63];
    s += k[v & 63];
  }
  if (i < b.size()) {
    uint32_t v = uint32_t(b[i]) << 16;
    if (i + 1 < b.size()) v |= uint32_t(b[i + 1]) << 8;
    s += k[v >> 18];
    s += k[(v >> 12) & 63];
    s += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
    s += '=';
  }
  return s;
}

void putU32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}

}  // namespace

Result<std::vector<OutputFile>> writeGlb(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Result<Built> b = build(in, o);
  if (!b.ok()) return R::fail(b.error());
  std::string json = b->doc.dump();
  Bytes jb(json.begin(), json.end());
  pad4(jb, ' ');
  const size_t total = 12 + 8 + jb.size() + 8 + b->bin.size();
  if (total > 0xffffffffu) return R::fail("export: model too large for a .glb");
  OutputFile file{o.baseName + ".glb", {}};
  Bytes& out = file.bytes;
  out.reserve(total);
  putU32(out, 0x46546C67);  // "glTF"
  putU32(out, 2);
  putU32(out, uint32_t(total));
  putU32(out, uint32_t(jb.size()));
  putU32(out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), jb.begin(), jb.end());
  putU32(out, uint32_t(b->bin.size()));
  putU32(out, 0x004E4942);  // "BIN\0"
  out.insert(out.end(), b->bin.begin(), b->bin.end());
  return detail::outputFiles(std::move(file));
}

Result<std::vector<OutputFile>> writeGltf(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Result<Built> b = build(in, o);
  if (!b.ok()) return R::fail(b.error());
  b->doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(b->bin);
  std::string json = b->doc.dump(1) + "\n";
  OutputFile file{o.baseName + ".gltf", Bytes(json.begin(), json.end())};
  return detail::outputFiles(std::move(file));
}

}  // namespace bl::io
