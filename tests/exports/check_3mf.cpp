// check_3mf FILE.3mf: reads a 3MF file with lib3mf (the 3MF Consortium's library, Debian's
// lib3mf 1.8, in strict mode: a warning is an error) and prints what it found as JSON, for
// check_export.py to compare with the model. The topology is judged here from lib3mf's own
// triangle indices, not from lib3mf's opinion:
//   objects, meshObjects, buildItems, objectType, unit,
//   vertices, triangles, degenerate (triangles with a repeated vertex),
//   closed (every directed edge a->b used by exactly one triangle and b->a by exactly one
//   other: each edge has two triangles of opposite orientation), volume (signed, by the
//   divergence theorem: positive when the triangles face outward), bbox {min, max},
//   colors (the distinct #RRGGBBAA of the triangles), uncolored (triangles without a colour).
// Exit 0 with the JSON, or 1 with {"error": ...} when lib3mf cannot read the file.
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <Model/COM/NMR_DLLInterfaces.h>

using namespace NMR;
using Json = nlohmann::json;

namespace {

struct Lib3mfError {
  std::string message;
};

// Throws with lib3mf's own message when a call fails.
void check(HRESULT r, PLib3MFBase* instance, const char* what) {
  if (r == LIB3MF_OK) return;
  DWORD code = 0;
  LPCSTR msg = nullptr;
  if (instance) lib3mf_getlasterror(instance, &code, &msg);
  char buf[64];
  std::snprintf(buf, sizeof buf, " (code 0x%x)", unsigned(r));
  throw Lib3mfError{std::string(what) + ": " + (msg ? msg : "failed") + buf};
}

const char* unitName(DWORD u) {
  switch (u) {
    case MODELUNIT_MICROMETER: return "micron";
    case MODELUNIT_MILLIMETER: return "millimeter";
    case MODELUNIT_CENTIMETER: return "centimeter";
    case MODELUNIT_INCH: return "inch";
    case MODELUNIT_FOOT: return "foot";
    case MODELUNIT_METER: return "meter";
  }
  return "unknown";
}

const char* objectTypeName(DWORD t) {
  switch (t) {
    case MODELOBJECTTYPE_MODEL: return "model";
    case MODELOBJECTTYPE_SUPPORT: return "support";
    case MODELOBJECTTYPE_SOLIDSUPPORT: return "solidsupport";
    case MODELOBJECTTYPE_OTHER: return "other";
  }
  return "invalid";
}

std::string hex(BYTE r, BYTE g, BYTE b, BYTE a) {
  char s[10];
  std::snprintf(s, sizeof s, "#%02X%02X%02X%02X", r, g, b, a);
  return s;
}

// Walks a resource iterator, calling fn on each resource.
template <class Fn>
void forEach(PLib3MFModelResourceIterator* it, Fn&& fn) {
  BOOL more = 0;
  while (lib3mf_resourceiterator_movenext(it, &more) == LIB3MF_OK && more) {
    PLib3MFModelResource* r = nullptr;
    check(lib3mf_resourceiterator_getcurrent(it, &r), it, "resource iterator");
    fn(r);
    lib3mf_release(r);
  }
  lib3mf_release(it);
}

Json describeMesh(PLib3MFModel* model, PLib3MFModelMeshObject* mesh) {
  Json j;
  DWORD type = 0;
  check(lib3mf_object_gettype(mesh, &type), mesh, "object type");
  j["objectType"] = objectTypeName(type);
  DWORD nv = 0, nt = 0;
  check(lib3mf_meshobject_getvertexcount(mesh, &nv), mesh, "vertex count");
  check(lib3mf_meshobject_gettrianglecount(mesh, &nt), mesh, "triangle count");
  std::vector<MODELMESHVERTEX> verts(nv);
  std::vector<MODELMESHTRIANGLE> tris(nt);
  if (nv) check(lib3mf_meshobject_getvertices(mesh, verts.data(), nv, nullptr), mesh, "vertices");
  if (nt) check(lib3mf_meshobject_gettriangleindices(mesh, tris.data(), nt, nullptr), mesh, "triangles");
  j["vertices"] = nv;
  j["triangles"] = nt;

  // Topology and volume from the indices.
  std::map<std::pair<DWORD, DWORD>, int> directed;
  size_t degenerate = 0;
  double volume = 0;
  for (const MODELMESHTRIANGLE& t : tris) {
    const DWORD* v = t.m_nIndices;
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) ++degenerate;
    for (int k = 0; k < 3; ++k) ++directed[{v[k], v[(k + 1) % 3]}];
    const float* a = verts[v[0]].m_fPosition;
    const float* b = verts[v[1]].m_fPosition;
    const float* c = verts[v[2]].m_fPosition;
    // a . (b x c) / 6: the signed volume of the tetrahedron with the origin.
    volume += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
               double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
               double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) / 6.0;
  }
  size_t badEdges = 0;
  for (const auto& [e, n] : directed) {
    auto twin = directed.find({e.second, e.first});
    if (n != 1 || twin == directed.end() || twin->second != 1) ++badEdges;
  }
  j["degenerate"] = degenerate;
  j["badEdges"] = badEdges;
  j["closed"] = nt > 0 && badEdges == 0;
  j["volume"] = volume;

  std::vector<double> lo(3, 0.0), hi(3, 0.0);
  for (size_t i = 0; i < verts.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      double p = verts[i].m_fPosition[k];
      if (i == 0 || p < lo[k]) lo[k] = p;
      if (i == 0 || p > hi[k]) hi[k] = p;
    }
  j["bbox"] = {{"min", lo}, {"max", hi}};

  // Colours as lib3mf resolves each triangle's property: a base material's display colour, or
  // a colour of the materials extension (then all three corners must agree).
  PLib3MFPropertyHandler* props = nullptr;
  check(lib3mf_meshobject_createpropertyhandler(mesh, &props), mesh, "property handler");
  std::set<std::string> colors;
  size_t uncolored = 0, mixed = 0;
  for (DWORD i = 0; i < nt; ++i) {
    eModelPropertyType pt = MODELPROPERTYTYPE_NONE;
    check(lib3mf_propertyhandler_getpropertytype(props, i, &pt), props, "property type");
    if (pt == MODELPROPERTYTYPE_BASEMATERIALS) {
      DWORD group = 0, index = 0;
      check(lib3mf_propertyhandler_getbasematerial(props, i, &group, &index), props, "base material");
      PLib3MFModelBaseMaterial* bm = nullptr;
      check(lib3mf_model_getbasematerialbyid(model, group, &bm), model, "base material group");
      BYTE r, g, b, a;
      check(lib3mf_basematerial_getdisplaycolor(bm, index, &r, &g, &b, &a), bm, "display colour");
      colors.insert(hex(r, g, b, a));
      lib3mf_release(bm);
    } else if (pt == MODELPROPERTYTYPE_COLOR) {
      MODELMESH_TRIANGLECOLOR_SRGB c;
      check(lib3mf_propertyhandler_getcolor(props, i, &c), props, "colour");
      std::string first;
      for (int k = 0; k < 3; ++k) {
        const MODELMESHCOLOR_SRGB& s = c.m_Colors[k];
        std::string h = hex(s.m_Red, s.m_Green, s.m_Blue, s.m_Alpha);
        if (k == 0) first = h;
        else if (h != first) ++mixed;
        colors.insert(h);
      }
    } else {
      ++uncolored;
    }
  }
  lib3mf_release(props);
  j["colors"] = colors;
  j["uncolored"] = uncolored;
  j["mixedColorTriangles"] = mixed;
  return j;
}

Json describe(const char* path) {
  PLib3MFModel* model = nullptr;
  check(lib3mf_createmodel(&model), nullptr, "create model");
  PLib3MFModelReader* reader = nullptr;
  check(lib3mf_model_queryreader(model, "3mf", &reader), model, "3MF reader");
  check(lib3mf_reader_setstrictmodeactive(reader, 1), reader, "strict mode");
  check(lib3mf_reader_readfromfileutf8(reader, path), reader, "read");
  Json j;
  DWORD warnings = 0;
  check(lib3mf_reader_getwarningcount(reader, &warnings), reader, "warnings");
  j["warnings"] = warnings;
  DWORD unit = 0;
  check(lib3mf_model_getunit(model, &unit), model, "unit");
  j["unit"] = unitName(unit);

  size_t objects = 0;
  PLib3MFModelResourceIterator* it = nullptr;
  check(lib3mf_model_getobjects(model, &it), model, "objects");
  forEach(it, [&](PLib3MFModelResource*) { ++objects; });
  j["objects"] = objects;

  Json meshes = Json::array();
  check(lib3mf_model_getmeshobjects(model, &it), model, "mesh objects");
  forEach(it, [&](PLib3MFModelResource* r) { meshes.push_back(describeMesh(model, r)); });
  j["meshObjects"] = meshes.size();
  if (!meshes.empty()) j.update(meshes[0]);  // the first mesh's description at the top level

  size_t items = 0, transformed = 0;
  PLib3MFModelBuildItemIterator* bi = nullptr;
  check(lib3mf_model_getbuilditems(model, &bi), model, "build items");
  BOOL more = 0;
  while (lib3mf_builditemiterator_movenext(bi, &more) == LIB3MF_OK && more) {
    PLib3MFModelBuildItem* item = nullptr;
    check(lib3mf_builditemiterator_getcurrent(bi, &item), bi, "build item");
    BOOL has = 0;
    check(lib3mf_builditem_hasobjecttransform(item, &has), item, "build item transform");
    ++items;
    if (has) ++transformed;
    lib3mf_release(item);
  }
  lib3mf_release(bi);
  j["buildItems"] = items;
  j["transformedItems"] = transformed;
  lib3mf_release(reader);
  lib3mf_release(model);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: check_3mf FILE.3mf\n");
    return 2;
  }
  try {
    std::printf("%s\n", describe(argv[1]).dump().c_str());
    return 0;
  } catch (const Lib3mfError& e) {
    std::printf("%s\n", Json{{"error", e.message}}.dump().c_str());
    return 1;
  }
}
