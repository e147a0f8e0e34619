// One file per format behind this small interface (after Goxel's file_format.h).
// Readers take bytes and give a model or a message naming the line or byte offset;
// they never touch the model that is open. Writers take the model and give files.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>

#include "core/grid/cube_grid.h"
#include "core/look/atlas.h"
#include "core/look/materials.h"
#include "core/mesh/poly_mesh.h"
#include "core/result.h"

namespace bl::io {

using Bytes = std::vector<uint8_t>;

// What a reader gives: a cube model (BRL type 1) or a free mesh (BRL type 2, OBJ, STL, glTF).
struct LoadedModel {
  std::optional<CubeGrid> cubes;
  std::optional<PolyMesh> mesh;
  // The model's look (BRL type 1.2): its texture atlas and materials.
  std::optional<TextureAtlas> atlas;
  MaterialLibrary materials;
};

struct OutputFile {
  std::string name;  // file name (the main one first; OBJ adds its .mtl)
  Bytes bytes;
};

// Lengths a file's numbers can stand for, and which way is up in it.
enum class LengthUnit { Millimetre, Centimetre, Metre };
enum class UpAxis { Y, Z };  // Bricklayer's own (and glTF's) +Y, or +Z (STL, 3MF: printing)

struct ExportOptions {
  // The size of one cube, `scale` lengths of `unit`; scale must be finite and > 0. An unset unit
  // is the format's own: metres for glTF (its specification), millimetres for STL and 3MF (what
  // slicers read), a plain unit for OBJ. So the defaults write one cube as 1 in every file.
  double scale = 1.0;
  std::optional<LengthUnit> unit;
  std::optional<UpAxis> up;  // unset: the format's default (+Z for STL and 3MF, +Y for the others)
  bool linearColours = false;  // OBJ (MTL Kd) and FBX (DiffuseColor): linear values, what Blender reads, not sRGB
  std::string baseName = "model";  // names companion files (model.mtl) and references to them
};

// The number a file writes for one cube's length, when the file's numbers are `fileUnit`s
// (an unset options.unit means the file's own unit: `scale` as it is).
double fileUnitsPerCube(const ExportOptions& o, LengthUnit fileUnit);
// A point (or a direction) of the model in the file's axes: +Y up as it is, or turned so that
// +Y goes to +Z (x stays, y -> z, z -> -y: a rotation, so faces keep their winding).
glm::dvec3 toFileAxes(const glm::dvec3& p, UpAxis up);
glm::dvec3 fromFileAxes(const glm::dvec3& p, UpAxis up);  // the inverse: a file's point in the model's axes
double metresPer(LengthUnit u);  // 0.001, 0.01, 1
// "mm", "cm", "m" and "y", "z": the names the CLI, the JS API and the dialog use.
const char* lengthUnitName(LengthUnit u);
std::optional<LengthUnit> lengthUnitFromName(const std::string& name);
const char* upAxisName(UpAxis a);
std::optional<UpAxis> upAxisFromName(const std::string& name);

// What a writer is given: the cubes (only BRL type 1 writes them) and the mesh to write.
struct ExportInput {
  const CubeGrid* cubes = nullptr;  // modelling phase and no subdivision: BRL writes type 1
  const PolyMesh* mesh = nullptr;   // always set (BRL type 1 needs only cubes)
  const TextureAtlas* atlas = nullptr;       // the model's texture (none: null)
  const MaterialLibrary* materials = nullptr;  // its materials (none: null or empty)
};

struct FileFormat {
  const char* id;          // "brl", "obj", "stl", "stl-ascii", "glb", "gltf", "3mf", "fbx"
  const char* label;       // for menus
  const char* extension;   // ".brl"
  Result<LoadedModel> (*read)(const Bytes& bytes);                                   // null: cannot read
  Result<std::vector<OutputFile>> (*write)(const ExportInput& in, const ExportOptions& o);  // null: cannot write
  // The faces a file holds, counted without reading it (an open is refused before it starts
  // when they would not fit); null where only reading tells.
  size_t (*countFaces)(const Bytes& bytes) = nullptr;
};

// All formats; lookup by id or by a file name's extension (case-insensitive).
const std::vector<FileFormat>& formats();
const FileFormat* formatById(const std::string& id);
const FileFormat* formatForFileName(const std::string& fileName);
std::string shortName(const FileFormat& f);  // its extension in capitals: "GLB", "OBJ", "STL"

// Convenience: read by file name's extension.
Result<LoadedModel> readModel(const Bytes& bytes, const std::string& fileName);
// The faces the file holds by its format's countFaces (0 where that is not known before reading).
size_t countFaces(const Bytes& bytes, const std::string& fileName);
size_t countObjFaces(const Bytes& bytes);  // its f lines
size_t countStlFaces(const Bytes& bytes);  // a binary STL's header, an ASCII STL's facets

// The readers and writers themselves (also reachable through formats()).
Result<LoadedModel> readBrl(const Bytes& bytes);
Result<LoadedModel> readObj(const Bytes& bytes);
// OBJ with the text of its .mtl (colours from Kd and d/Tr); mtl may be empty.
Result<LoadedModel> readObjWithMtl(const Bytes& obj, const Bytes& mtl);
// STL, binary or ASCII (told apart by the size rule 84 + 50 n, not by "solid"), +Z up; equal
// positions welded, one colour.
Result<LoadedModel> readStl(const Bytes& bytes);
// glTF 2.0: a .glb, or a .gltf whose buffers are data: URIs (external files are refused);
// the triangles of the default scene with node transforms, colours from the materials.
Result<LoadedModel> readGltf(const Bytes& bytes);
Result<LoadedModel> readGlb(const Bytes& bytes);  // the same, for a file that must be a GLB (its magic checked first)
Result<std::vector<OutputFile>> writeBrl(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeObj(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeStlBinary(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeStlAscii(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeGlb(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeGltf(const ExportInput& in, const ExportOptions& o);
Result<std::vector<OutputFile>> writeThreeMf(const ExportInput& in, const ExportOptions& o);
// FBX 7.4 binary: +Y up (or +Z when asked), one file unit = one metre (UnitScaleFactor 100).
Result<std::vector<OutputFile>> writeFbx(const ExportInput& in, const ExportOptions& o);

// A BRL type 1 file written a piece at a time (the browser's autosave: a slice per frame, so a
// big model never holds the page). begin() takes a copy of the cubes, so edits made while it
// writes do not mix into the file; the line of a cube unchanged since the previous file is
// copied, not printed again. Cubes come in storage order, not sorted as writeBrl() sorts them.
// The file comes in pieces too: takeWritten() gives what was written since it was last called.
class BrlCubeWriter {
 public:
  void begin(const CubeGrid& grid, const TextureAtlas* atlas = nullptr, const MaterialLibrary* materials = nullptr);
  // Writes cubes for about `budgetMs`, or until about `maxBytes` are written (the caller copies
  // each piece out; a big piece costs its copy); true when the file is complete.
  bool step(double budgetMs, size_t maxBytes = SIZE_MAX);
  bool writing() const { return writing_; }
  Bytes takeWritten();
  // The same into `piece`, whose memory is then reused for the next slice: no allocation per slice.
  void takeWritten(Bytes& piece);

 private:
  struct Line {
    Cube cube;
    std::string text;
    uint32_t pass = 0;
  };
  std::vector<Cube> cubes_;
  size_t next_ = 0;
  bool writing_ = false;
  Bytes out_;
  std::unordered_map<CellKey, Line> lines_;
  uint32_t pass_ = 0;
};

// Limits against absurd files (a clear message, not an out-of-memory crash).
constexpr size_t kMaxFileBytes = size_t(512) << 20;
constexpr size_t kMaxMeshVertices = 20'000'000;
constexpr size_t kMaxMeshFaces = 20'000'000;
constexpr size_t kMaxFaceVertices = 1'000'000;  // corners of one polygon

}  // namespace bl::io
