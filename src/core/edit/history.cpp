#include "core/edit/history.h"

#include <unordered_map>

namespace bl {

void MeshChange::apply(PolyMesh& mesh, bool forward) const {
  const std::vector<glm::dvec3>& positions = forward ? positionsAfter : positionsBefore;
  for (size_t i = 0; i < vertices.size(); ++i) mesh.positions[vertices[i]] = positions[i];
  const std::vector<FaceData>& data = forward ? facesAfter : facesBefore;
  for (size_t i = 0; i < faces.size(); ++i) mesh.faces[faces[i]] = data[i];
}

void PixelChange::apply(TextureAtlas& atlas, bool forward) const {
  const std::vector<uint32_t>& rgba = forward ? after : before;
  for (size_t i = 0; i < pixels.size(); ++i) {
    uint8_t* p = atlas.rgba.data() + size_t(pixels[i]) * 4;
    for (int k = 0; k < 4; ++k) p[k] = uint8_t(rgba[i] >> (8 * k));
  }
  atlas.png.clear();  // no longer the image it was read from
}

size_t History::estimateBytes(const HistoryEntry& e) {
  size_t b = sizeof(HistoryEntry) + e.label.size() + e.cubeChanges.size() * sizeof(CubeChange) +
             e.meshChange.vertices.size() * (sizeof(uint32_t) + 2 * sizeof(glm::dvec3)) +
             e.meshChange.faces.size() * (sizeof(uint32_t) + 2 * sizeof(FaceData));
  auto snap = [](const std::optional<ModelSnapshot>& s) -> size_t {
    if (!s) return 0;
    size_t n = 0;
    if (s->grid) n += s->gridCubes * (sizeof(Cube) + 16);
    if (s->mesh)
      n += s->mesh->positions.size() * sizeof(glm::dvec3) + s->mesh->corners.size() * 5 +
           s->mesh->faces.size() * (sizeof(FaceData) + 4);
    return n;
  };
  auto look = [](const std::optional<ModelLook>& l) -> size_t {
    if (!l) return 0;
    return (l->atlas ? l->atlas->memoryBytes() : 0) + l->materials.entries().size() * sizeof(MaterialLibrary::Entry);
  };
  b += e.pixelChange.pixels.size() * 3 * sizeof(uint32_t);
  // Snapshots and looks are shared with the neighbouring entry, so count each side half.
  return b + (snap(e.before) + snap(e.after) + look(e.lookBefore) + look(e.lookAfter)) / 2;
}

void History::push(HistoryEntry entry) {
  while (entries_.size() > cursor_) {
    bytes_ -= entries_.back().bytes;
    entries_.pop_back();
  }
  entry.bytes = estimateBytes(entry);
  bytes_ += entry.bytes;
  entries_.push_back(std::move(entry));
  cursor_ = entries_.size();
  trim();
}

void History::amendLast(const std::vector<CubeChange>& changes, const std::string& label) {
  HistoryEntry& entry = entries_[cursor_ - 1];
  std::unordered_map<CellKey, size_t> at;
  for (size_t i = 0; i < entry.cubeChanges.size(); ++i) at.emplace(CubeGrid::key(entry.cubeChanges[i].cell), i);
  for (const CubeChange& c : changes) {
    auto [it, inserted] = at.emplace(CubeGrid::key(c.cell), entry.cubeChanges.size());
    if (inserted) entry.cubeChanges.push_back(c);
    else entry.cubeChanges[it->second].after = c.after;
  }
  entry.label = label;
  bytes_ -= entry.bytes;
  entry.bytes = estimateBytes(entry);
  bytes_ += entry.bytes;
}

void History::amendLastPixels(const PixelChange& change, const std::string& label) {
  HistoryEntry& entry = entries_[cursor_ - 1];
  PixelChange& p = entry.pixelChange;
  std::unordered_map<uint32_t, size_t> at;
  for (size_t i = 0; i < p.pixels.size(); ++i) at.emplace(p.pixels[i], i);
  for (size_t i = 0; i < change.pixels.size(); ++i) {
    auto [it, inserted] = at.emplace(change.pixels[i], p.pixels.size());
    if (inserted) {
      p.pixels.push_back(change.pixels[i]);
      p.before.push_back(change.before[i]);
      p.after.push_back(change.after[i]);
    } else {
      p.after[it->second] = change.after[i];
    }
  }
  entry.label = label;
  bytes_ -= entry.bytes;
  entry.bytes = estimateBytes(entry);
  bytes_ += entry.bytes;
}

size_t History::makeRoom(size_t bytes) {
  size_t dropped = 0;
  while (bytes_ > bytes && cursor_ > 0) {
    bytes_ -= entries_.front().bytes;
    entries_.pop_front();
    --cursor_;
    ++dropped;
  }
  return dropped;
}

void History::trim() {
  // Keep at least the newest entry so that the last edit can always be undone.
  while (bytes_ > limit_ && entries_.size() > 1 && cursor_ > 1) {
    bytes_ -= entries_.front().bytes;
    entries_.pop_front();
    --cursor_;
  }
}

}  // namespace bl
