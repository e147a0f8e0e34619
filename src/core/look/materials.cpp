#include "core/look/materials.h"

#include <algorithm>

namespace bl {

std::optional<MaterialPreset> materialPresetFromName(const std::string& name) {
  if (name == "plastic") return MaterialPreset::Plastic;
  if (name == "metal") return MaterialPreset::Metal;
  if (name == "glass") return MaterialPreset::Glass;
  if (name == "emit") return MaterialPreset::Emit;
  return std::nullopt;
}

const char* materialPresetName(MaterialPreset p) {
  switch (p) {
    case MaterialPreset::Plastic: return "plastic";
    case MaterialPreset::Metal: return "metal";
    case MaterialPreset::Glass: return "glass";
    case MaterialPreset::Emit: return "emit";
  }
  return "plastic";
}

Material presetMaterial(MaterialPreset p, const std::string& name) {
  Material m;
  m.name = name;
  switch (p) {
    case MaterialPreset::Plastic: break;  // metallic 0, roughness 0.5
    case MaterialPreset::Metal:
      m.metallic = 1.0f;
      m.roughness = 0.25f;
      break;
    case MaterialPreset::Glass:
      m.roughness = 0.05f;
      m.transmission = 1.0f;
      m.baseColor.a = 0.35f;  // viewers without transmission show it see-through
      break;
    case MaterialPreset::Emit:
      m.emissive = glm::vec3(1.0f);
      m.emissiveStrength = 4.0f;
      break;
  }
  return m;
}

std::string materialNameProblem(const std::string& name) {
  if (name.empty() || name.size() > 64) return "a material's name has 1 to 64 characters";
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return "a material's name has only letters, digits, '_', '-' and '.': '" + name + "'";
  return {};
}

const Material* MaterialLibrary::find(MaterialId id) const {
  for (const Entry& e : entries_)
    if (e.id == id) return &e.material;
  return nullptr;
}

MaterialId MaterialLibrary::idOf(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.material.name == name) return e.id;
  return kNoMaterial;
}

MaterialId MaterialLibrary::define(const Material& m) {
  for (Entry& e : entries_)
    if (e.material.name == m.name) {
      e.material = m;
      return e.id;
    }
  const MaterialId id = nextId_++;
  entries_.push_back({id, m});
  return id;
}

bool MaterialLibrary::remove(MaterialId id) {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.id == id; });
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

void MaterialLibrary::restore(std::vector<Entry> entries) {
  entries_ = std::move(entries);
  nextId_ = 1;
  for (const Entry& e : entries_) nextId_ = std::max<MaterialId>(nextId_, MaterialId(e.id + 1));
}

}  // namespace bl
