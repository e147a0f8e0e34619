// glTF 2.0, binary (.glb) and text (.gltf with the buffer embedded as a base64 data: URI).
// One mesh with one primitive per distinct colour (material; alpha < 1 -> BLEND). Normals are
// the renderer's shading normals (core/mesh/normals.h): smooth faces share vertices with the
// averaged normal, flat faces get their own vertices with the face normal. Always +Y up and in
// metres, as the specification says (an explicit up=z is refused). Buffer: [POSITION | NORMAL | indices], each part 4-byte aligned.
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base64.h"
#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

using Json = nlohmann::json;

// The document, and what the buffer is made of: the buffer is written afterwards, straight
// into the file (the GLB's BIN chunk) or into the bytes to encode (.gltf).
struct Built {
  Json doc;
  std::vector<glm::vec3> pos, nrm;
  std::vector<glm::vec2> uv;        // TEXCOORD_0, when a face shows a tile
  std::vector<uint32_t> cornerVertex;
  detail::FaceLooks looks;          // a primitive per colour, material and tile use
  std::vector<size_t> idxOffset;    // per primitive, from the start of the indices
  bool small = false;               // 16-bit indices
  size_t idxStart = 0, binSize = 0;
  std::vector<uint8_t> png;         // the atlas, after the indices
  size_t pngStart = 0;
};

size_t round4(size_t n) { return (n + 3) & ~size_t(3); }

Result<Built> build(const ExportInput& in, const ExportOptions& o) {
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return Result<Built>::fail(s.error);
  if (o.up == UpAxis::Z) return Result<Built>::fail("export: glTF is +Y up by its specification; up=z cannot be written");
  const PolyMesh& m = *in.mesh;
  const double scale = fileUnitsPerCube(o, LengthUnit::Metre);  // glTF's unit is the metre

  // Vertices: one per (mesh vertex, shading normal) pair, so smooth faces share vertices
  // and flat faces (or corners across a crease) get their own.
  Built out;
  const size_t nv = m.vertexCount(), nc = m.corners.size();
  const VertexCorners vc = vertexCorners(m);
  std::vector<glm::vec3> cn = detail::shadingNormals(m, vc);
  // Primitives: one per distinct colour, material and tile use, in order of first use.
  out.looks = detail::faceLooks(m, in.atlas, in.materials);
  bool textured = false;
  for (const detail::FaceLook& l : out.looks.looks) textured |= l.textured;
  // Texture coordinates per corner (faces without a tile: 0, 0), so that vertices split by them too.
  std::vector<glm::vec2> cornerUv;
  if (textured) {
    cornerUv.assign(nc, glm::vec2(0.0f));
    for (size_t f = 0; f < m.faceCount(); ++f)
      if (out.looks.looks[out.looks.ofFace[f]].textured) detail::cornerAtlasUv(m, *in.atlas, f, &cornerUv[m.faceStart[f]].x);
  }
  std::vector<glm::vec3>& pos = out.pos;
  std::vector<glm::vec3>& nrm = out.nrm;
  // Found among the corners of each mesh vertex (a handful), not in a hash map of all corners:
  // at level 3 that map's millions of nodes made the export wait on memory for seconds.
  const std::vector<uint32_t>& start = vc.start;
  const std::vector<uint32_t>& around = vc.around;
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t>& cornerVertex = out.cornerVertex;
  cornerVertex.assign(nc, kNone);
  pos.reserve(nv);
  nrm.reserve(nv);
  for (size_t v = 0; v < nv; ++v)
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const uint32_t c = around[i];
      if (cornerVertex[c] != kNone) continue;
      const uint32_t id = uint32_t(pos.size());
      pos.emplace_back(m.positions[v] * scale);
      nrm.push_back(cn[c]);
      if (textured) out.uv.push_back(cornerUv[c]);
      const detail::Vec3Key key = detail::keyOf(cn[c]);
      for (uint32_t j = i; j < start[v + 1]; ++j)
        if (cornerVertex[around[j]] == kNone && detail::keyOf(cn[around[j]]) == key && (!textured || cornerUv[around[j]] == cornerUv[c]))
          cornerVertex[around[j]] = id;
    }

  const std::vector<detail::FaceLook>& looks = out.looks.looks;
  std::vector<size_t> idxCount(looks.size(), 0);
  for (size_t f = 0; f < m.faceCount(); ++f) idxCount[out.looks.ofFace[f]] += 3 * size_t(m.faceSize(f) - 2);

  // Buffer layout: [POSITION | NORMAL | indices per primitive], padded to 4 bytes.
  const size_t vcount = pos.size();
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : pos) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const size_t posBytes = vcount * 12, nrmBytes = vcount * 12, uvBytes = out.uv.size() * 8;
  out.small = vcount <= 65535;  // 65535 itself is the primitive restart value
  const bool small = out.small;
  const size_t idxStart = posBytes + nrmBytes + uvBytes;
  std::vector<size_t>& idxOffset = out.idxOffset;
  size_t idxBytes = 0;
  for (size_t count : idxCount) {
    idxOffset.push_back(idxBytes);
    idxBytes += count * (small ? 2 : 4);
  }
  out.idxStart = idxStart;
  if (textured) out.png = in.atlas->pngBytes();
  out.pngStart = round4(idxStart + idxBytes);
  out.binSize = round4(out.pngStart + out.png.size());
  const size_t binSize = out.binSize;

  Json& d = out.doc;
  d["asset"] = {{"version", "2.0"}, {"generator", "Bricklayer"}};
  d["scene"] = 0;
  d["scenes"] = Json::array({{{"nodes", {0}}}});
  d["nodes"] = Json::array({{{"mesh", 0}, {"name", o.baseName}}});
  d["buffers"] = Json::array({{{"byteLength", binSize}}});
  d["bufferViews"] = Json::array({
      {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", posBytes}, {"byteStride", 12}, {"target", 34962}},
      {{"buffer", 0}, {"byteOffset", posBytes}, {"byteLength", nrmBytes}, {"byteStride", 12}, {"target", 34962}},
      {{"buffer", 0}, {"byteOffset", idxStart}, {"byteLength", idxBytes}, {"target", 34963}},
  });
  if (textured) {
    d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", posBytes + nrmBytes}, {"byteLength", uvBytes}, {"byteStride", 8}, {"target", 34962}});
    d["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", out.pngStart}, {"byteLength", out.png.size()}});
    d["images"] = Json::array({{{"bufferView", 4}, {"mimeType", "image/png"}, {"name", "atlas"}}});
    // Sharp pixels and no bleeding at tile borders (NEAREST, clamped), as the editor draws them.
    d["samplers"] = Json::array({{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33071}}});
    d["textures"] = Json::array({{{"sampler", 0}, {"source", 0}}});
  }
  Json accessors = Json::array();
  accessors.push_back({{"bufferView", 0},
                       {"componentType", 5126},
                       {"count", vcount},
                       {"type", "VEC3"},
                       {"min", {double(lo.x), double(lo.y), double(lo.z)}},
                       {"max", {double(hi.x), double(hi.y), double(hi.z)}}});
  accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", vcount}, {"type", "VEC3"}});
  const Json attributes = {{"POSITION", 0}, {"NORMAL", 1}};
  Json tiledAttributes = attributes;  // only primitives that show the texture name its coordinates
  if (textured) {
    accessors.push_back({{"bufferView", 3}, {"componentType", 5126}, {"count", vcount}, {"type", "VEC2"}});
    tiledAttributes["TEXCOORD_0"] = 2;
  }
  Json prims = Json::array(), materials = Json::array();
  std::set<std::string> extensions;
  for (size_t i = 0; i < looks.size(); ++i) {
    accessors.push_back({{"bufferView", 2},
                         {"byteOffset", idxOffset[i]},
                         {"componentType", small ? 5123 : 5125},
                         {"count", idxCount[i]},
                         {"type", "SCALAR"}});
    const detail::FaceLook& look = looks[i];
    prims.push_back({{"attributes", look.textured ? tiledAttributes : attributes}, {"indices", accessors.size() - 1}, {"material", i}, {"mode", 4}});
    const Material* material = in.materials ? in.materials->find(look.material) : nullptr;
    // The face's colour times its material's base colour (both sRGB-encoded, as colours are).
    Rgba c = look.color;
    if (material) {
      c.r *= material->baseColor.r;
      c.g *= material->baseColor.g;
      c.b *= material->baseColor.b;
      c.a *= material->baseColor.a;
    }
    char name[96];
    std::snprintf(name, sizeof name, "%s%scolour_%02x%02x%02x%02x", material ? material->name.c_str() : "", material ? "_" : "",
                  int(look.color.r * 255 + 0.5f), int(look.color.g * 255 + 0.5f), int(look.color.b * 255 + 0.5f),
                  int(look.color.a * 255 + 0.5f));
    Json pbr = {{"baseColorFactor", {detail::srgbToLinear(c.r), detail::srgbToLinear(c.g), detail::srgbToLinear(c.b), double(c.a)}},
                {"metallicFactor", material ? double(material->metallic) : 0.0},
                {"roughnessFactor", material ? double(material->roughness) : 0.8}};
    if (look.textured) pbr["baseColorTexture"] = {{"index", 0}};
    Json mat = {{"name", std::string(look.textured ? "tiled_" : "") + name}, {"pbrMetallicRoughness", pbr}};
    if (c.a < 1.0f) mat["alphaMode"] = "BLEND";
    else if (look.textured) {  // the atlas's transparent pixels are holes, as drawn
      mat["alphaMode"] = "MASK";
      mat["alphaCutoff"] = 0.5;
    }
    if (material && (material->emissive.x > 0 || material->emissive.y > 0 || material->emissive.z > 0)) {
      mat["emissiveFactor"] = {double(material->emissive.x), double(material->emissive.y), double(material->emissive.z)};
      if (material->emissiveStrength != 1.0f) {
        mat["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", double(material->emissiveStrength)}};
        extensions.insert("KHR_materials_emissive_strength");
      }
    }
    if (material && material->transmission > 0) {
      mat["extensions"]["KHR_materials_transmission"] = {{"transmissionFactor", double(material->transmission)}};
      extensions.insert("KHR_materials_transmission");
    }
    materials.push_back(mat);
  }
  if (!extensions.empty()) d["extensionsUsed"] = Json(std::vector<std::string>(extensions.begin(), extensions.end()));
  d["accessors"] = accessors;
  d["materials"] = materials;
  d["meshes"] = Json::array({{{"name", o.baseName}, {"primitives", prims}}});
  return out;
}

// Appends the buffer (binSize bytes) to `out`, written in place.
void writeBin(const PolyMesh& m, const Built& b, Bytes& out) {
  static_assert(sizeof(glm::vec3) == 12, "a vec3 is the accessor's three floats");
  detail::ByteWriter w(out, b.binSize);  // zero-filled: the padding at the end is 0
  uint8_t* const base = w.at();
  uint8_t* const indices = base + b.idxStart;
  w.bytes(b.pos.data(), b.pos.size() * 12);
  w.bytes(b.nrm.data(), b.nrm.size() * 12);
  w.bytes(b.uv.data(), b.uv.size() * 8);
  if (!b.png.empty()) std::memcpy(base + b.pngStart, b.png.data(), b.png.size());
  // Each primitive's indices go to its own part, faces in order, as if appended to a list each.
  std::vector<uint8_t*> at;
  for (size_t off : b.idxOffset) at.push_back(indices + off);
  for (size_t f = 0; f < m.faceCount(); ++f) {
    uint8_t*& p = at[b.looks.ofFace[f]];
    const uint32_t* vertexOf = b.cornerVertex.data() + m.faceStart[f];
    detail::forEachFaceTriangle(m, f, [&](uint32_t x, uint32_t y, uint32_t z) {
      for (uint32_t c : {x, y, z}) {
        const uint32_t i = vertexOf[c];
        if (b.small) {
          const uint16_t s = uint16_t(i);
          std::memcpy(p, &s, 2);
          p += 2;
        } else {
          std::memcpy(p, &i, 4);
          p += 4;
        }
      }
    });
  }
}


}  // namespace

Result<std::vector<OutputFile>> writeGlb(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Result<Built> b = build(in, o);
  if (!b.ok()) return R::fail(b.error());
  std::string json = b->doc.dump();
  const size_t jsonBytes = round4(json.size());
  const size_t total = 12 + 8 + jsonBytes + 8 + b->binSize;
  if (total > 0xffffffffu) return R::fail("export: model too large for a .glb");
  OutputFile file{o.baseName + ".glb", {}};
  file.bytes.reserve(total);
  {
    detail::ByteWriter w(file.bytes, 20 + jsonBytes + 8);  // the buffer follows, written in place
    w.put(uint32_t(0x46546C67));  // "glTF"
    w.put(uint32_t(2));
    w.put(uint32_t(total));
    w.put(uint32_t(jsonBytes));
    w.put(uint32_t(0x4E4F534A));  // "JSON"
    w.bytes(json.data(), json.size());
    w.fill(' ', jsonBytes - json.size());
    w.put(uint32_t(b->binSize));
    w.put(uint32_t(0x004E4942));  // "BIN\0"
  }
  writeBin(*in.mesh, *b, file.bytes);
  return detail::outputFiles(std::move(file));
}

Result<std::vector<OutputFile>> writeGltf(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Result<Built> b = build(in, o);
  if (!b.ok()) return R::fail(b.error());
  Bytes bin;
  writeBin(*in.mesh, *b, bin);
  b->doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64Encode(bin);
  std::string json = b->doc.dump(1) + "\n";
  OutputFile file{o.baseName + ".gltf", Bytes(json.begin(), json.end())};
  return detail::outputFiles(std::move(file));
}

}  // namespace bl::io
