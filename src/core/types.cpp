#include "core/types.h"

namespace bl {

FaceFactors presetFactors(Preset p) {
  switch (p) {
    case Preset::Block: return {1.0f, 1.0f, 1.0f};
    case Preset::Sphere: return {1.0f, 0.5f, 1.0f / 3.0f};
    case Preset::Octahedron: return {1.0f, 0.0f, 0.0f};
  }
  return {};
}

std::optional<Preset> presetFromName(const std::string& name) {
  if (name == "block") return Preset::Block;
  if (name == "sphere") return Preset::Sphere;
  if (name == "octahedron") return Preset::Octahedron;
  return std::nullopt;
}

const char* presetName(Preset p) {
  switch (p) {
    case Preset::Block: return "block";
    case Preset::Sphere: return "sphere";
    case Preset::Octahedron: return "octahedron";
  }
  return "?";
}

std::optional<Preset> presetOf(const FaceFactors& f) {
  for (Preset p : {Preset::Block, Preset::Sphere, Preset::Octahedron})
    if (presetFactors(p) == f) return p;
  return std::nullopt;
}

static const glm::ivec3 kNormals[kDirCount] = {{0, -1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {-1, 0, 0}, {0, 1, 0}};
static const char* kDirNames[kDirCount] = {"bottom", "front", "right", "back", "left", "top"};
static const char* kDirAxisNames[kDirCount] = {"-y", "+z", "+x", "-z", "-x", "+y"};

const glm::ivec3& dirNormal(int dir) { return kNormals[dir]; }
int dirOpposite(int dir) {
  static const int opp[kDirCount] = {Top, Back, Left, Front, Right, Bottom};
  return opp[dir];
}
int dirFromNormal(const glm::ivec3& n) {
  for (int d = 0; d < kDirCount; ++d)
    if (kNormals[d] == n) return d;
  return -1;
}
const char* dirName(int dir) { return kDirNames[dir]; }

std::string cellText(const glm::ivec3& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " + std::to_string(c.z) + ")";
}
std::optional<int> dirFromName(const std::string& name) {
  for (int d = 0; d < kDirCount; ++d)
    if (name == kDirNames[d] || name == kDirAxisNames[d]) return d;
  return std::nullopt;
}
std::optional<int> axisFromName(const std::string& name) {
  if (name == "x" || name == "X") return 0;
  if (name == "y" || name == "Y") return 1;
  if (name == "z" || name == "Z") return 2;
  return std::nullopt;
}

}  // namespace bl
