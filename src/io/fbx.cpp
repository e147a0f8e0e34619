// FBX 7.4 binary export (version 7400: 32-bit node offsets; arrays uncompressed, so no zlib).
// One Geometry (polygons as they are, quads stay quads; normals per polygon corner as the
// renderer shades them; a smoothing flag per polygon; a material index per polygon), one Model
// (Mesh), one Material per distinct RGBA (DiffuseColor = the editor's sRGB values, which is how
// three.js's FBXLoader reads it, or linear values when linearColours asks, which is how Blender's
// importer reads it; TransparencyFactor and Opacity). GlobalSettings: +Y up, +Z
// front, +X right (or +Z up, -Y front when asked), UnitScaleFactor 100: one file unit is a metre.
// Layout as Blender's io_scene_fbx writes it (encode_bin.py): header, nodes, the null record,
// the footer.
#include "io/format.h"
#include "io/io_util.h"

namespace bl::io {
namespace {

// One node record being written: its end offset and property-list length are patched in
// when it is closed.
class FbxWriter {
 public:
  explicit FbxWriter(Bytes& out) : b_(out) {}

  void begin(const char* name) {
    childStarts();
    Open o;
    o.at = b_.size();
    put32(0);  // end offset
    put32(0);  // property count
    put32(0);  // property list length
    const size_t n = std::strlen(name);
    b_.push_back(uint8_t(n));
    b_.insert(b_.end(), name, name + n);
    o.propsAt = b_.size();
    open_.push_back(o);
  }
  // Properties: only directly after begin(), before any child.
  void i16(int16_t v) { prop('Y', &v, 2); }
  void boolean(bool v) {
    uint8_t c = v ? 1 : 0;
    prop('C', &c, 1);
  }
  void i32(int32_t v) { prop('I', &v, 4); }
  void i64(int64_t v) { prop('L', &v, 8); }
  void f64(double v) { prop('D', &v, 8); }
  void str(const std::string& s) { blob('S', s.data(), s.size()); }
  void raw(const uint8_t* p, size_t n) { blob('R', p, n); }
  // An array property of `count` values of `bytesEach` bytes: the caller writes them into the
  // returned writer, straight into the file (the big arrays are not built first and copied).
  detail::ByteWriter array(char type, size_t count, size_t bytesEach) {
    b_.push_back(uint8_t(type));
    put32(uint32_t(count));
    put32(0);  // encoding: uncompressed
    put32(uint32_t(count * bytesEach));
    ++open_.back().props;
    return detail::ByteWriter(b_, count * bytesEach);
  }

  // A node with children ends with a null record (13 zero bytes in 7.4), as FBX readers expect.
  void end() {
    Open o = open_.back();
    open_.pop_back();
    if (o.children) nullRecord();
    patch(o.at, uint32_t(b_.size()));
    patch(o.at + 4, o.props);
    patch(o.at + 8, uint32_t(o.propsEnd ? o.propsEnd - o.propsAt : b_.size() - o.propsAt));
  }
  void nullRecord() { b_.insert(b_.end(), 13, 0); }
  void put32(uint32_t v) { putRaw(&v, 4); }
  void putRaw(const void* p, size_t n) {
    const uint8_t* c = static_cast<const uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  size_t size() const { return b_.size(); }

  // Shorthands: a node holding one value, and a Properties70 entry.
  template <class Fn>
  void node(const char* name, Fn&& props) {
    begin(name);
    props();
    end();
  }
  void p70(const char* name, const char* type, const char* label, const char* flags) {
    begin("P");
    str(name);
    str(type);
    str(label);
    str(flags);
  }

 private:
  // Marks the open node's properties as complete: a child record follows.
  void childStarts() {
    if (open_.empty()) return;
    Open& o = open_.back();
    if (!o.children) o.propsEnd = b_.size();
    o.children = true;
  }
  struct Open {
    size_t at = 0, propsAt = 0, propsEnd = 0;
    uint32_t props = 0;
    bool children = false;
  };
  void prop(char type, const void* p, size_t n) {
    b_.push_back(uint8_t(type));
    putRaw(p, n);
    ++open_.back().props;
  }
  void blob(char type, const void* p, size_t n) {
    b_.push_back(uint8_t(type));
    put32(uint32_t(n));
    putRaw(p, n);
    ++open_.back().props;
  }
  void patch(size_t at, uint32_t v) { std::memcpy(b_.data() + at, &v, 4); }

  Bytes& b_;
  std::vector<Open> open_;
};

const uint8_t kFileId[16] = {0x28, 0xb3, 0x2a, 0xeb, 0xb6, 0x24, 0xcc, 0xc2, 0xbf, 0xc8, 0xb0, 0x2a, 0xa9, 0x2b, 0xfc, 0xf1};
const uint8_t kFootId[16] = {0xfa, 0xbc, 0xab, 0x09, 0xd0, 0xc8, 0xd4, 0x66, 0xb1, 0x76, 0xfb, 0x83, 0x1c, 0xf7, 0x26, 0x7e};
const uint8_t kFootMagic[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e, 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
constexpr uint32_t kVersion = 7400;

// "name\0\1Class": how binary FBX writes an object's name and class in one string.
std::string objectName(const std::string& name, const char* cls) { return name + std::string("\0\1", 2) + cls; }

}  // namespace

Result<std::vector<OutputFile>> writeFbx(const ExportInput& in, const ExportOptions& o) {
  using R = Result<std::vector<OutputFile>>;
  Status s = detail::checkExportMesh(in, o);
  if (!s.ok()) return R::fail(s.error);
  const PolyMesh& m = *in.mesh;
  if (m.corners.size() > 0x7fffffffu / 3) return R::fail("export: too many polygon corners for FBX");
  const UpAxis up = o.up.value_or(UpAxis::Y);
  const double perCube = fileUnitsPerCube(o, LengthUnit::Metre);

  // Materials: one per distinct RGBA, numbered in order of first use (as the OBJ export).
  const detail::FaceColours fc = detail::faceColours(m);
  const std::vector<Rgba>& mats = fc.colours;
  const std::vector<glm::vec3> cn = detail::shadingNormals(m);

  OutputFile file{o.baseName + ".fbx", {}};
  Bytes& b = file.bytes;
  // The arrays and a few kilobytes of small records, reserved so the file is never moved as it grows.
  const size_t nf = m.faceCount(), nc = m.corners.size();
  b.reserve(m.positions.size() * 24 + nc * (4 + 24) + nf * 8 + mats.size() * 1024 + 16384);
  const char head[] = "Kaydara FBX Binary  \0\x1a";  // 21 characters with the NUL, then 0x1a 0x00
  b.insert(b.end(), head, head + sizeof head);
  FbxWriter w(b);
  w.put32(kVersion);

  auto i32Node = [&](const char* name, int32_t v) { w.node(name, [&] { w.i32(v); }); };
  auto strNode = [&](const char* name, const std::string& v) { w.node(name, [&] { w.str(v); }); };

  w.begin("FBXHeaderExtension");
  i32Node("FBXHeaderVersion", 1003);
  i32Node("FBXVersion", int32_t(kVersion));
  i32Node("EncryptionType", 0);
  strNode("Creator", "Bricklayer");
  w.end();
  w.node("FileId", [&] { w.raw(kFileId, sizeof kFileId); });
  strNode("CreationTime", "1970-01-01 10:00:00:000");  // with kFileId: the pair the FBX SDK accepts
  strNode("Creator", "Bricklayer");

  w.begin("GlobalSettings");
  i32Node("Version", 1000);
  w.begin("Properties70");
  auto intProp = [&](const char* name, int32_t v) {
    w.p70(name, "int", "Integer", "");
    w.i32(v);
    w.end();
  };
  auto doubleProp = [&](const char* name, double v) {
    w.p70(name, "double", "Number", "");
    w.f64(v);
    w.end();
  };
  intProp("UpAxis", up == UpAxis::Y ? 1 : 2);
  intProp("UpAxisSign", 1);
  intProp("FrontAxis", up == UpAxis::Y ? 2 : 1);
  intProp("FrontAxisSign", up == UpAxis::Y ? 1 : -1);
  intProp("CoordAxis", 0);
  intProp("CoordAxisSign", 1);
  intProp("OriginalUpAxis", up == UpAxis::Y ? 1 : 2);
  intProp("OriginalUpAxisSign", 1);
  doubleProp("UnitScaleFactor", 100.0);  // centimetres per file unit: the numbers are metres
  doubleProp("OriginalUnitScaleFactor", 100.0);
  w.end();
  w.end();

  w.begin("Definitions");
  i32Node("Version", 100);
  i32Node("Count", int32_t(2 + mats.size()));
  for (auto [type, count] : {std::pair<const char*, size_t>{"Model", 1}, {"Geometry", 1}, {"Material", mats.size()}}) {
    w.begin("ObjectType");
    w.str(type);
    i32Node("Count", int32_t(count));
    w.end();
  }
  w.end();

  const int64_t modelId = 1000, geometryId = 2000, materialId0 = 3000;
  // An object record: its id, "name\0\1Class" and its subtype.
  auto beginObject = [&](const char* cls, int64_t id, const std::string& name, const char* subtype) {
    w.begin(cls);
    w.i64(id);
    w.str(objectName(name, cls));
    w.str(subtype);
  };
  w.begin("Objects");
  beginObject("Geometry", geometryId, o.baseName, "Mesh");
  i32Node("GeometryVersion", 124);
  w.node("Vertices", [&] {
    detail::ByteWriter a = w.array('d', m.positions.size() * 3, 8);
    for (const glm::dvec3& p : m.positions) {
      const glm::dvec3 q = toFileAxes(p * perCube, up);
      a.put(q.x);
      a.put(q.y);
      a.put(q.z);
    }
  });
  w.node("PolygonVertexIndex", [&] {
    detail::ByteWriter a = w.array('i', nc, 4);
    for (size_t f = 0; f < nf; ++f)
      for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) {
        const int32_t v = int32_t(m.corners[c]);
        a.put(c + 1 == m.faceStart[f + 1] ? -v - 1 : v);  // the last corner of a polygon is written as -(i + 1)
      }
  });
  auto layerElement = [&](const char* name, int32_t version, const char* mapping, const char* reference, const char* arrayName,
                          auto&& values) {
    w.begin(name);
    w.i32(0);  // layer 0
    i32Node("Version", version);
    strNode("Name", "");
    strNode("MappingInformationType", mapping);
    strNode("ReferenceInformationType", reference);
    w.node(arrayName, values);
    w.end();
  };
  layerElement("LayerElementNormal", 101, "ByPolygonVertex", "Direct", "Normals", [&] {
    detail::ByteWriter a = w.array('d', nc * 3, 8);
    for (const glm::vec3& n : cn) {
      const glm::dvec3 q = toFileAxes(glm::dvec3(n), up);
      a.put(q.x);
      a.put(q.y);
      a.put(q.z);
    }
  });
  layerElement("LayerElementSmoothing", 102, "ByPolygon", "Direct", "Smoothing", [&] {
    detail::ByteWriter a = w.array('i', nf, 4);
    for (const FaceData& d : m.faces) a.put(int32_t(d.smooth ? 1 : 0));
  });
  layerElement("LayerElementMaterial", 101, "ByPolygon", "IndexToDirect", "Materials", [&] {
    detail::ByteWriter a = w.array('i', nf, 4);
    for (uint32_t i : fc.ofFace) a.put(int32_t(i));
  });
  w.begin("Layer");
  w.i32(0);
  i32Node("Version", 100);
  for (const char* type : {"LayerElementNormal", "LayerElementSmoothing", "LayerElementMaterial"}) {
    w.begin("LayerElement");
    strNode("Type", type);
    i32Node("TypedIndex", 0);
    w.end();
  }
  w.end();
  w.end();  // Geometry

  beginObject("Model", modelId, o.baseName, "Mesh");
  i32Node("Version", 232);
  w.node("Shading", [&] { w.boolean(true); });
  strNode("Culling", "CullingOff");
  w.end();

  for (size_t i = 0; i < mats.size(); ++i) {
    const Rgba& c = mats[i];
    char name[32];
    std::snprintf(name, sizeof name, "colour_%02x%02x%02x%02x", int(c.r * 255 + 0.5f), int(c.g * 255 + 0.5f), int(c.b * 255 + 0.5f),
                  int(c.a * 255 + 0.5f));
    beginObject("Material", materialId0 + int64_t(i), name, "");
    i32Node("Version", 102);
    strNode("ShadingModel", "lambert");
    i32Node("MultiLayer", 0);
    w.begin("Properties70");
    w.p70("DiffuseColor", "Color", "", "A");
    for (float v : {c.r, c.g, c.b}) w.f64(o.linearColours ? detail::srgbToLinear(v) : double(v));
    w.end();
    doubleProp("DiffuseFactor", 1.0);
    doubleProp("TransparencyFactor", 1.0 - c.a);
    doubleProp("Opacity", c.a);
    w.end();
    w.end();
  }
  w.end();  // Objects

  w.begin("Connections");
  auto connect = [&](int64_t child, int64_t parent) {
    w.begin("C");
    w.str("OO");
    w.i64(child);
    w.i64(parent);
    w.end();
  };
  connect(modelId, 0);
  connect(geometryId, modelId);
  for (size_t i = 0; i < mats.size(); ++i) connect(materialId0 + int64_t(i), modelId);
  w.end();

  // The end of the top-level records, then the footer (as Blender's encode_bin.py writes it).
  w.nullRecord();
  w.putRaw(kFootId, sizeof kFootId);
  w.put32(0);
  size_t pad = ((w.size() + 15) & ~size_t(15)) - w.size();
  b.insert(b.end(), pad == 0 ? 16 : pad, 0);
  w.put32(kVersion);
  b.insert(b.end(), 120, 0);
  w.putRaw(kFootMagic, sizeof kFootMagic);
  if (b.size() > 0xffffffffu) return R::fail("export: model too large for FBX 7.4 (4 GiB)");
  return detail::outputFiles(std::move(file));
}

}  // namespace bl::io
