// The model's material library: named PBR materials (glTF's metallic-roughness model), which
// faces use by id (FaceAttr::material; 0 is none: plastic in the face's colour). Presets as
// MagicaVoxel's material types: plastic, metal, glass, emit.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/types.h"

namespace bl {

struct Material {
  std::string name;
  Rgba baseColor{1.0f, 1.0f, 1.0f, 1.0f};  // multiplies the face's colour (and its tile)
  float metallic = 0.0f, roughness = 0.5f;
  glm::vec3 emissive{0.0f};  // linear-light colour it gives off whatever the light
  float emissiveStrength = 1.0f;
  float transmission = 0.0f;  // 1: glass (light passes through)
  bool operator==(const Material& o) const {
    return name == o.name && baseColor == o.baseColor && metallic == o.metallic && roughness == o.roughness &&
           emissive == o.emissive && emissiveStrength == o.emissiveStrength && transmission == o.transmission;
  }
  bool operator!=(const Material& o) const { return !(*this == o); }
};

enum class MaterialPreset { Plastic, Metal, Glass, Emit };
std::optional<MaterialPreset> materialPresetFromName(const std::string& name);
const char* materialPresetName(MaterialPreset p);
Material presetMaterial(MaterialPreset p, const std::string& name);
// A name may be used in files and commands as it is: 1 to 64 letters, digits, '_', '-' or '.'.
std::string materialNameProblem(const std::string& name);

class MaterialLibrary {
 public:
  struct Entry {
    MaterialId id;
    Material material;
    bool operator==(const Entry& o) const { return id == o.id && material == o.material; }
  };
  static constexpr size_t kMaxMaterials = 1024;
  const std::vector<Entry>& entries() const { return entries_; }  // in the order they were defined
  bool empty() const { return entries_.empty(); }
  const Material* find(MaterialId id) const;
  MaterialId idOf(const std::string& name) const;  // kNoMaterial when there is none
  // Adds the material (a new id) or, when one of that name exists, replaces it (its id kept).
  MaterialId define(const Material& m);
  // Removes it (its id is never given again, so undo can bring it back unchanged).
  bool remove(MaterialId id);
  // As it was: the entries and the next id (undo).
  bool operator==(const MaterialLibrary& o) const { return entries_ == o.entries_ && nextId_ == o.nextId_; }
  bool operator!=(const MaterialLibrary& o) const { return !(*this == o); }
  // Files: an entry read with its id.
  void restore(std::vector<Entry> entries);

 private:
  std::vector<Entry> entries_;
  MaterialId nextId_ = 1;
};

}  // namespace bl
