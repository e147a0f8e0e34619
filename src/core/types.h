// Basic value types shared by every layer of the core: colours, the three
// subdivision factors of a face, face attributes, shape presets, cube directions.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

namespace bl {

struct Rgba {
  float r = 0.8f, g = 0.8f, b = 0.8f, a = 1.0f;
  bool operator==(const Rgba& o) const { return r == o.r && g == o.g && b == o.b && a == o.a; }
  bool operator!=(const Rgba& o) const { return !(*this == o); }
};

// The thesis's factors (4.11-4.13), each in [0, 1]:
//   face   fF: face point between the cube centre (0) and the face centroid (1)
//   edge   fE: edge point between the mean of the two face points (0) and the edge midpoint (1)
//   vertex fV: new vertex between F (0), the Catmull-Clark vertex point (1/3) and V (1)
struct FaceFactors {
  float face = 1.0f, edge = 1.0f, vertex = 1.0f;
  bool operator==(const FaceFactors& o) const { return face == o.face && edge == o.edge && vertex == o.vertex; }
  bool operator!=(const FaceFactors& o) const { return !(*this == o); }
};

// A face's tile of the model's texture atlas: none, or the tile [column, row] counted from the
// atlas's top left, turned by `rotation` quarter turns counter-clockwise (seen from outside),
// then mirrored left to right when `mirror` is set. The face's colour tints it (multiplies).
struct FaceTile {
  int16_t column = -1, row = -1;  // -1, -1: no tile
  uint8_t rotation = 0;           // 0..3
  bool mirror = false;
  bool has() const { return column >= 0; }
  bool operator==(const FaceTile& o) const { return column == o.column && row == o.row && rotation == o.rotation && mirror == o.mirror; }
  bool operator!=(const FaceTile& o) const { return !(*this == o); }
};

// Material ids (MaterialLibrary, core/look/materials.h): 0 is none (plastic in the face's colour).
using MaterialId = uint16_t;
constexpr MaterialId kNoMaterial = 0;

struct FaceAttr {
  Rgba color;
  FaceFactors factors;
  bool smooth = true;
  FaceTile tile;
  MaterialId material = kNoMaterial;
  bool operator==(const FaceAttr& o) const {
    return color == o.color && factors == o.factors && smooth == o.smooth && tile == o.tile && material == o.material;
  }
  bool operator!=(const FaceAttr& o) const { return !(*this == o); }
};

enum class Preset { Block, Sphere, Octahedron };
FaceFactors presetFactors(Preset p);
std::optional<Preset> presetFromName(const std::string& name);
const char* presetName(Preset p);
// The preset a factor triple equals exactly, if any.
std::optional<Preset> presetOf(const FaceFactors& f);

// The six faces of a cube, in the order of BRL type 1 lines (thesis Figures 5.6/5.7):
// bottom, front, right, back, left, top.
enum Dir : int { Bottom = 0, Front = 1, Right = 2, Back = 3, Left = 4, Top = 5 };
constexpr int kDirCount = 6;
const glm::ivec3& dirNormal(int dir);  // (0,-1,0), (0,0,1), (1,0,0), (0,0,-1), (-1,0,0), (0,1,0)
int dirOpposite(int dir);
int dirFromNormal(const glm::ivec3& n);  // -1 if not an axis unit vector
const char* dirName(int dir);
std::optional<int> dirFromName(const std::string& name);  // "bottom".."top", "-y", "+z", ...

// Axis 0/1/2 = x/y/z.
std::optional<int> axisFromName(const std::string& name);

// "(x, y, z)": a cell or grid point in the editor's messages.
std::string cellText(const glm::ivec3& c);

}  // namespace bl
