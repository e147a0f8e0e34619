// The format registry: lookup by id and by a file name's extension.
#include <algorithm>
#include <cctype>

#include "io/format.h"

namespace bl::io {

const std::vector<FileFormat>& formats() {
  static const std::vector<FileFormat> all = {
      {"brl", "Bricklayer (.brl)", ".brl", &readBrl, &writeBrl},
      {"obj", "Wavefront OBJ + MTL (.obj)", ".obj", &readObj, &writeObj, &countObjFaces},
      {"stl", "STL, binary (.stl)", ".stl", &readStl, &writeStlBinary, &countStlFaces},
      {"stl-ascii", "STL, ASCII (.stl)", ".stl", &readStl, &writeStlAscii, &countStlFaces},
      {"glb", "glTF 2.0, binary (.glb)", ".glb", &readGlb, &writeGlb},
      {"gltf", "glTF 2.0, embedded (.gltf)", ".gltf", &readGltf, &writeGltf},
      {"3mf", "3MF, for 3D printing (.3mf)", ".3mf", nullptr, &writeThreeMf},
      {"fbx", "FBX 7.4, binary (.fbx)", ".fbx", nullptr, &writeFbx},
  };
  return all;
}

const FileFormat* formatById(const std::string& id) {
  for (const FileFormat& f : formats())
    if (id == f.id) return &f;
  return nullptr;
}

std::string shortName(const FileFormat& f) {
  std::string name = f.extension + 1;
  for (char& ch : name) ch = char(std::toupper(static_cast<unsigned char>(ch)));
  return name;
}

const FileFormat* formatForFileName(const std::string& fileName) {
  size_t dot = fileName.find_last_of('.');
  size_t slash = fileName.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return nullptr;
  std::string ext = fileName.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const FileFormat& f : formats())
    if (ext == f.extension) return &f;  // the first one: ".stl" is binary STL
  return nullptr;
}

double metresPer(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre: return 0.001;
    case LengthUnit::Centimetre: return 0.01;
    case LengthUnit::Metre: return 1.0;
  }
  return 1.0;
}

const char* lengthUnitName(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre: return "mm";
    case LengthUnit::Centimetre: return "cm";
    case LengthUnit::Metre: return "m";
  }
  return "m";
}

std::optional<LengthUnit> lengthUnitFromName(const std::string& name) {
  for (LengthUnit u : {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Metre})
    if (name == lengthUnitName(u)) return u;
  return std::nullopt;
}

const char* upAxisName(UpAxis a) { return a == UpAxis::Z ? "z" : "y"; }

std::optional<UpAxis> upAxisFromName(const std::string& name) {
  if (name == "y" || name == "Y") return UpAxis::Y;
  if (name == "z" || name == "Z") return UpAxis::Z;
  return std::nullopt;
}

double fileUnitsPerCube(const ExportOptions& o, LengthUnit fileUnit) {
  if (!o.unit) return o.scale;
  return o.scale * metresPer(*o.unit) / metresPer(fileUnit);
}

glm::dvec3 toFileAxes(const glm::dvec3& p, UpAxis up) {
  return up == UpAxis::Y ? p : glm::dvec3(p.x, -p.z, p.y);
}

glm::dvec3 fromFileAxes(const glm::dvec3& p, UpAxis up) {
  return up == UpAxis::Y ? p : glm::dvec3(p.x, p.z, -p.y);
}

Result<LoadedModel> readModel(const Bytes& bytes, const std::string& fileName) {
  const FileFormat* f = formatForFileName(fileName);
  if (!f) return Result<LoadedModel>::fail("unknown file type: " + fileName + " (open .brl, .obj, .glb, .gltf or .stl)");
  if (!f->read) return Result<LoadedModel>::fail(std::string("cannot open ") + f->extension + " files (open .brl, .obj, .glb, .gltf or .stl)");
  return f->read(bytes);
}

size_t countFaces(const Bytes& bytes, const std::string& fileName) {
  const FileFormat* f = formatForFileName(fileName);
  return f && f->countFaces ? f->countFaces(bytes) : 0;
}

}  // namespace bl::io
