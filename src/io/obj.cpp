// Wavefront OBJ + MTL. Export: quads stay quads, one material per distinct RGBA, normals per
// corner as the renderer shades them (core/mesh/normals.h), "s 1" / "s off" for smooth / flat runs.
// OBJ has no unit and no up axis: +Y up by default (what Blender's and three.js's importers
// expect) or +Z; one cube is `scale`, or `scale` units in metres when a unit is given. MTL has no
// colour space either: Kd is the editor's sRGB value (what three.js's MTLLoader reads) unless
// linearColours asks for linear values (what Blender's importer reads). Transparency is `d` with
// `illum 4`, never `Tr` (readers disagree on what Tr means). Our reader takes Kd as sRGB.
// Import: tinyobjloader parses faces, materials and smoothing groups; a line-based pre-scan
// checks what tinyobjloader accepts silently (indices out of range, bad numbers) and gives
// the line of the problem. Positions come from the pre-scan (exact strtod).
#define TINYOBJLOADER_IMPLEMENTATION
#define TINYOBJLOADER_USE_DOUBLE
#include <tiny_obj_loader.h>

#include <algorithm>

#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

std::string at(size_t line) { return "line " + std::to_string(line) + ": "; }

struct Prescan {
  std::vector<glm::dvec3> positions;
  size_t faces = 0;
  size_t corners = 0;
};

struct Span {
  const char* p;
  size_t n;
  bool is(const char* s) const { return n == std::strlen(s) && std::memcmp(p, s, n) == 0; }
};

// Tokens as tinyobjloader sees them: separated by spaces and tabs; '#' starts a comment.
void splitTokens(const char* b, const char* e, std::vector<Span>& out) {
  out.clear();
  const char* p = b;
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\t')) ++p;
    if (p >= e || *p == '#') break;
    const char* s = p;
    while (p < e && !(*p == ' ' || *p == '\t' || *p == '#')) ++p;
    out.push_back({s, size_t(p - s)});
  }
}

// Parses the vertex part of a face token ("7", "7/1", "7//3", "-2/1/1").
bool faceVertexIndex(const Span& t, long long& idx) {
  size_t i = 0, n = t.n;
  bool neg = false;
  if (i < n && (t.p[i] == '-' || t.p[i] == '+')) neg = t.p[i++] == '-';
  if (i >= n || t.p[i] < '0' || t.p[i] > '9') return false;
  long long v = 0;
  for (; i < n && t.p[i] >= '0' && t.p[i] <= '9'; ++i) {
    v = v * 10 + (t.p[i] - '0');
    if (v > (1LL << 40)) return false;
  }
  if (i < n && t.p[i] != '/') return false;
  idx = neg ? -v : v;
  return true;
}

// Also gives the text tinyobjloader parses: the same lines ending in "\n", comments cut off
// (tinyobjloader would read "f 1 2 3 # x" as a fourth, invalid vertex).
Status prescan(const std::string& text, Prescan& out, std::string& clean) {
  std::vector<Span> tok;
  std::vector<uint32_t> faceVerts;
  size_t line = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    ++line;
    // Lines end at "\n", "\r\n" or a lone "\r", as in tinyobjloader.
    const char* e = p;
    while (e < end && *e != '\n' && *e != '\r') ++e;
    splitTokens(p, e, tok);
    const char* hash = static_cast<const char*>(std::memchr(p, '#', size_t(e - p)));
    clean.append(p, hash ? hash : e);
    clean += '\n';
    p = e;
    if (p < end) {
      if (*p == '\r') {
        ++p;
        if (p < end && *p == '\n') ++p;
      } else {
        ++p;
      }
    }
    if (tok.empty()) continue;
    if (tok[0].is("v")) {
      if (tok.size() < 4) return Status::fail(at(line) + "expected 3 numbers after 'v', got " + std::to_string(tok.size() - 1));
      glm::dvec3 v;
      for (size_t i = 1; i < tok.size(); ++i) {
        double d;
        if (!detail::parseNumber(tok[i].p, tok[i].n, d) || !std::isfinite(d))
          return Status::fail(at(line) + "bad vertex coordinate " + detail::quoteToken(tok[i].p, tok[i].n));
        if (i <= 3) v[int(i - 1)] = d;
      }
      if (out.positions.size() >= kMaxMeshVertices)
        return Status::fail(at(line) + "too many vertices (at most " + std::to_string(kMaxMeshVertices) + ")");
      out.positions.push_back(v);
    } else if (tok[0].is("f")) {
      const size_t n = tok.size() - 1;
      if (n < 3) return Status::fail(at(line) + "face has " + std::to_string(n) + " vertices (needs at least 3)");
      if (n > kMaxFaceVertices) return Status::fail(at(line) + "face has too many vertices");
      const long long nv = (long long)out.positions.size();
      faceVerts.clear();
      for (size_t i = 1; i < tok.size(); ++i) {
        long long idx;
        if (!faceVertexIndex(tok[i], idx)) return Status::fail(at(line) + "bad face vertex " + detail::quoteToken(tok[i].p, tok[i].n));
        if (idx == 0 || idx > nv || idx < -nv)
          return Status::fail(at(line) + "face vertex " + std::to_string(idx) + " out of range (" + std::to_string(nv) +
                              " vertices so far)");
        faceVerts.push_back(uint32_t(idx > 0 ? idx - 1 : nv + idx));
      }
      std::sort(faceVerts.begin(), faceVerts.end());
      if (std::adjacent_find(faceVerts.begin(), faceVerts.end()) != faceVerts.end())
        return Status::fail(at(line) + "face uses a vertex twice");
      if (++out.faces > kMaxMeshFaces)
        return Status::fail(at(line) + "too many faces (at most " + std::to_string(kMaxMeshFaces) + ")");
      out.corners += n;
    }
  }
  if (out.faces == 0) return Status::fail(at(line == 0 ? 1 : line) + "no faces in the file");
  return Status::success();
}

float unitClamp(double v, float fallback) {
  if (!std::isfinite(v)) return fallback;
  return float(std::min(1.0, std::max(0.0, v)));
}

}  // namespace

Result<LoadedModel> readObjWithMtl(const Bytes& objBytes, const Bytes& mtlBytes) {
  using R = Result<LoadedModel>;
  if (objBytes.size() > kMaxFileBytes || mtlBytes.size() > kMaxFileBytes) return R::fail("file is too large (more than 512 MiB)");
  const void* nul = objBytes.empty() ? nullptr : std::memchr(objBytes.data(), 0, objBytes.size());
  if (nul) {
    size_t off = size_t(static_cast<const uint8_t*>(nul) - objBytes.data());
    size_t line = 1 + size_t(std::count(objBytes.begin(), objBytes.begin() + off, uint8_t('\n')));
    return R::fail(at(line) + "NUL byte: not a text file (byte offset " + std::to_string(off) + ")");
  }
  std::string text(objBytes.begin(), objBytes.end());
  std::string mtl(mtlBytes.begin(), mtlBytes.end());
  if (size_t off = mtl.find('\0'); off != std::string::npos) {
    size_t line = 1 + size_t(std::count(mtl.begin(), mtl.begin() + long(off), '\n'));
    return R::fail("mtl " + at(line) + "NUL byte: not a text file");
  }
  Prescan pre;
  std::string clean;
  clean.reserve(text.size() + 1);
  Status s = prescan(text, pre, clean);
  if (!s.ok()) return R::fail(s.error);
  text.clear();
  text.shrink_to_fit();

  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = false;
  cfg.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(clean, mtl, cfg)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    for (char& c : err)
      if (c == '\n' || c == '\r') c = ' ';
    return R::fail("obj: " + (err.empty() ? std::string("could not be parsed") : err));
  }
  const auto& attrib = reader.GetAttrib();
  const auto& shapes = reader.GetShapes();
  const auto& materials = reader.GetMaterials();
  if (attrib.vertices.size() != pre.positions.size() * 3) return R::fail("obj: vertex count mismatch while parsing");

  PolyMesh mesh;
  mesh.reserve(pre.positions.size(), pre.faces, pre.corners);
  mesh.positions = pre.positions;
  const size_t nv = mesh.positions.size();
  std::vector<uint32_t> verts;
  for (const auto& shape : shapes) {
    const auto& m = shape.mesh;
    size_t idx = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const size_t n = m.num_face_vertices[f];
      if (idx + n > m.indices.size()) return R::fail("obj: face table is inconsistent");
      if (n < 3) return R::fail("obj: face " + std::to_string(mesh.faceCount()) + " has fewer than 3 vertices");
      verts.clear();
      for (size_t i = 0; i < n; ++i) {
        int vi = m.indices[idx + i].vertex_index;
        if (vi < 0 || size_t(vi) >= nv) return R::fail("obj: vertex index out of range");
        verts.push_back(uint32_t(vi));
      }
      idx += n;
      FaceData fd;
      int mat = f < m.material_ids.size() ? m.material_ids[f] : -1;
      if (mat >= 0 && size_t(mat) < materials.size()) {
        const auto& mm = materials[size_t(mat)];
        Rgba grey;
        fd.color = {unitClamp(mm.diffuse[0], grey.r), unitClamp(mm.diffuse[1], grey.g), unitClamp(mm.diffuse[2], grey.b),
                    unitClamp(mm.dissolve, 1.0f)};
      }
      fd.smooth = f < m.smoothing_group_ids.size() && m.smoothing_group_ids[f] != 0;
      fd.factors = presetFactors(fd.smooth ? Preset::Sphere : Preset::Block);
      fd.hasCube = false;
      fd.source = int32_t(mesh.faceCount());
      if (mesh.faceCount() >= kMaxMeshFaces) return R::fail("obj: too many faces");
      mesh.addFace(verts.data(), uint32_t(n), fd);
    }
  }
  if (mesh.faceCount() != pre.faces) return R::fail("obj: face count mismatch while parsing");
  s = validateMesh(mesh);
  if (!s.ok()) return R::fail("obj: " + s.error);
  LoadedModel out;
  out.mesh = std::move(mesh);
  return out;
}

Result<LoadedModel> readObj(const Bytes& bytes) { return readObjWithMtl(bytes, {}); }

size_t countObjFaces(const Bytes& bytes) {
  // Lines that start (after blanks) with "f" and a blank: one polygon each.
  size_t faces = 0;
  bool lineStart = true;
  for (size_t i = 0; i < bytes.size(); ++i) {
    const uint8_t ch = bytes[i];
    if (ch == '\n') {
      lineStart = true;
    } else if (lineStart && (ch == ' ' || ch == '\t')) {
      continue;
    } else {
      if (lineStart && ch == 'f' && i + 1 < bytes.size() && (bytes[i + 1] == ' ' || bytes[i + 1] == '\t')) ++faces;
      lineStart = false;
    }
  }
  return faces;
}

Result<std::vector<OutputFile>> writeObj(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  const std::string mtlName = o.baseName + ".mtl", pngName = o.baseName + ".png";
  OutputFile obj{o.baseName + ".obj", {}}, mtl{mtlName, {}};
  // Materials: one per distinct colour, material and tile use, numbered in order of first use.
  // A material's base colour multiplies the face's; PBR values as the MTL extension of
  // Blender and tinyobjloader (Pr roughness, Pm metallic, Ke emission); tiles through map_Kd,
  // the atlas written beside as NAME.png.
  const detail::FaceLooks fc = detail::faceLooks(m, in.atlas, in.materials);
  bool textured = false;
  detail::TextOut mo(mtl.bytes);
  mo << "# MTL File Exported from Bricklayer\n";
  for (size_t i = 0; i < fc.looks.size(); ++i) {
    const detail::FaceLook& look = fc.looks[i];
    const Material* material = in.materials ? in.materials->find(look.material) : nullptr;
    Rgba c = look.color;
    if (material) {
      c.r *= material->baseColor.r;
      c.g *= material->baseColor.g;
      c.b *= material->baseColor.b;
      c.a *= material->baseColor.a;
    }
    auto kd = [&](float v) { return o.linearColours ? float(detail::srgbToLinear(v)) : v; };
    mo << "\nnewmtl material_" << i << "\nKa 0 0 0\nKd " << kd(c.r) << ' ' << kd(c.g) << ' ' << kd(c.b)
       << "\nKs 0 0 0\nd " << c.a << (c.a < 1.0f ? "\nillum 4\n" : "\nillum 2\n");
    if (material) {
      const float strength = material->emissiveStrength;
      mo << "Pr " << material->roughness << "\nPm " << material->metallic << "\nKe " << material->emissive.x * strength << ' '
         << material->emissive.y * strength << ' ' << material->emissive.z * strength << '\n';
    }
    if (look.textured) {
      mo << "map_Kd " << std::string_view(pngName) << '\n';
      textured = true;
    }
  }

  {  // the text writer gives the file its size when it ends
    // Generous (unused room is never touched; outgrowing it would move the whole text): a "v"
    // line is about 40 characters, a corner's "v//vn" about 14, a "vn" line about 40.
    obj.bytes.reserve(o.baseName.size() * 2 + 128 + m.positions.size() * 80 + m.corners.size() * 40 + m.faceCount() * 8);
    detail::TextWriter out(obj.bytes);
    out.room(128 + mtlName.size() + o.baseName.size());
    out << "# OBJ File Exported from Bricklayer\nmtllib " << mtlName << "\no " << o.baseName << '\n';
    constexpr size_t kLineChars = 3 * detail::kNumberChars + 8;  // "v x y z", "vn x y z"
    const double scale = fileUnitsPerCube(o, LengthUnit::Metre);
    const UpAxis up = o.up.value_or(UpAxis::Y);
    for (const glm::dvec3& p0 : m.positions) {
      const glm::dvec3 p = toFileAxes(p0 * scale, up);
      out.room(kLineChars);
      out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    }
    // Normals: the shading normal of every corner (as drawn), each distinct one written once,
    // numbered in order of first use. The map of all normals is big (a cache miss a lookup), so
    // it is asked only for a normal new at its vertex: a flat face's corners share the face's
    // normal, and a smooth vertex's corners one normal, numbered at the first of them.
    const VertexCorners vc = vertexCorners(m);
    const std::vector<glm::vec3> cn = detail::shadingNormals(m, vc);
    std::unordered_map<detail::Vec3Key, uint32_t, detail::Vec3KeyHash> normalId;
    std::vector<uint32_t> cornerNormal(m.corners.size(), 0);  // numbers start at 1
    for (uint32_t c = 0; c < m.corners.size(); ++c) {
      const detail::Vec3Key key = detail::keyOf(cn[c]);
      if (c > 0 && key == detail::keyOf(cn[c - 1])) {
        cornerNormal[c] = cornerNormal[c - 1];
        continue;
      }
      const uint32_t v = m.corners[c];
      for (uint32_t i = vc.start[v]; i < vc.start[v + 1] && vc.around[i] < c; ++i)  // corner order
        if (detail::keyOf(cn[vc.around[i]]) == key) {
          cornerNormal[c] = cornerNormal[vc.around[i]];
          break;
        }
      if (cornerNormal[c]) continue;
      auto [it, fresh] = normalId.emplace(key, uint32_t(normalId.size() + 1));
      if (fresh) {
        const glm::vec3 n(toFileAxes(glm::dvec3(cn[c]), up));
        out.room(kLineChars);
        out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
      }
      cornerNormal[c] = it->second;
    }

    // Texture coordinates of the tiled faces' corners (v upwards, as OBJ has it), each distinct
    // one written once; 0: none (the corner's face shows no tile).
    std::vector<uint32_t> cornerUv;
    if (textured) {
      cornerUv.assign(m.corners.size(), 0);
      std::map<std::pair<float, float>, uint32_t> uvId;
      std::vector<float> uv;
      for (size_t f = 0; f < m.faceCount(); ++f) {
        if (!fc.looks[fc.ofFace[f]].textured) continue;
        uv.resize(2 * size_t(m.faceSize(f)));
        detail::cornerAtlasUv(m, *in.atlas, f, uv.data());
        for (uint32_t i = 0; i < m.faceSize(f); ++i) {
          const std::pair<float, float> key{uv[2 * i], 1.0f - uv[2 * i + 1]};
          auto [it, fresh] = uvId.emplace(key, uint32_t(uvId.size() + 1));
          if (fresh) {
            out.room(kLineChars);
            out << "vt " << key.first << ' ' << key.second << '\n';
          }
          cornerUv[m.faceStart[f] + i] = it->second;
        }
      }
    }

    size_t curMat = SIZE_MAX;
    int curSmooth = -1;
    constexpr size_t kCornerChars = 2 * detail::TextWriter::kIntChars + 3;  // " v//vn"
    for (size_t f = 0; f < m.faceCount(); ++f) {
      out.room(64 + m.faceSize(f) * kCornerChars);
      if (fc.ofFace[f] != curMat) {
        curMat = fc.ofFace[f];
        out << "usemtl material_" << curMat << '\n';
      }
      int sm = m.faces[f].smooth ? 1 : 0;
      if (sm != curSmooth) {
        curSmooth = sm;
        out << (sm ? "s 1\n" : "s off\n");
      }
      out << 'f';
      const uint32_t* v = m.faceCorners(f);
      if (textured && cornerUv[m.faceStart[f]])
        for (uint32_t i = 0; i < m.faceSize(f); ++i)
          out << ' ' << v[i] + 1 << '/' << cornerUv[m.faceStart[f] + i] << '/' << cornerNormal[m.faceStart[f] + i];
      else
        for (uint32_t i = 0; i < m.faceSize(f); ++i) out << ' ' << v[i] + 1 << "//" << cornerNormal[m.faceStart[f] + i];
      out << '\n';
    }
  }
  if (!textured) return detail::outputFiles(std::move(obj), std::move(mtl));
  OutputFile png{pngName, in.atlas->pngBytes()};
  return detail::outputFiles(std::move(obj), std::move(mtl), std::move(png));
}

}  // namespace bl::io
