// A hash map from 64-bit keys to 32-bit values in two flat arrays: open addressing, linear
// probing, backward-shift erase (no tombstones). The cube grid's and the shell's indices are
// looked up tens of millions of times when a 100k-cube model is opened; std::unordered_map
// allocates a node per entry and pays a cache miss for each, this pays about one per lookup.
// Keys are anything but kEmptyKey (cell, face, vertex and edge keys never reach it).
#pragma once
#include <cassert>
#include <cstdint>
#include <algorithm>
#include <utility>
#include <vector>

namespace bl {

class FlatMap64 {
 public:
  static constexpr uint64_t kEmptyKey = ~uint64_t(0);
  static constexpr uint32_t kNone = UINT32_MAX;

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // Removes every entry and keeps the capacity.
  void clear() {
    std::fill(keys_.begin(), keys_.end(), kEmptyKey);
    size_ = 0;
  }
  // Room for n entries without growing.
  void reserve(size_t n) {
    if (4 * n > 3 * keys_.size()) rehash(capacityFor(n));
  }

  // The value stored for key, or kNone.
  uint32_t find(uint64_t key) const {
    const size_t i = indexOf(key);
    return i == kAbsent ? kNone : values_[i];
  }
  bool contains(uint64_t key) const { return indexOf(key) != kAbsent; }

  // Stores key -> value unless key is there already; returns the stored value (which the
  // caller may change) and whether it was inserted. The reference lives until the next insert.
  std::pair<uint32_t&, bool> tryEmplace(uint64_t key, uint32_t value) {
    assert(key != kEmptyKey);
    if (4 * (size_ + 1) > 3 * keys_.size()) rehash(capacityFor(size_ + 1));
    size_t i = home(key);
    for (; keys_[i] != kEmptyKey; i = (i + 1) & mask_)
      if (keys_[i] == key) return {values_[i], false};
    keys_[i] = key;
    values_[i] = value;
    ++size_;
    return {values_[i], true};
  }
  // Inserts or overwrites.
  void set(uint64_t key, uint32_t value) { tryEmplace(key, value).first = value; }

  // Removes key; false when it was not there. Later entries of the probe run shift back into
  // the hole, so lookups never need tombstones.
  bool erase(uint64_t key) {
    size_t i = indexOf(key);
    if (i == kAbsent) return false;
    for (size_t j = i;;) {
      j = (j + 1) & mask_;
      if (keys_[j] == kEmptyKey) break;
      const size_t h = home(keys_[j]);
      // keys_[j] stays when its home lies cyclically in (i, j]: the hole is not on its way.
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (stays) continue;
      keys_[i] = keys_[j];
      values_[i] = values_[j];
      i = j;
    }
    keys_[i] = kEmptyKey;
    --size_;
    return true;
  }

  // Calls fn(key, value) for every entry, in no particular order.
  template <class Fn>
  void forEach(Fn&& fn) const {
    for (size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] != kEmptyKey) fn(keys_[i], values_[i]);
  }

 private:
  // A power of two, at most three quarters full: keys sit eight to a cache line, so the few
  // more probes cost little, and the shell of a 100k-cube model opens with tens of megabytes
  // less fresh memory to touch than at half full.
  static size_t capacityFor(size_t n) {
    size_t c = 16;
    while (3 * c < 4 * n) c *= 2;
    return c;
  }
  size_t home(uint64_t key) const {  // the murmur3 finaliser: cell keys differ in few low bits
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return size_t(key) & mask_;
  }
  static constexpr size_t kAbsent = ~size_t(0);
  size_t indexOf(uint64_t key) const {
    if (keys_.empty()) return kAbsent;
    for (size_t i = home(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return i;
      if (keys_[i] == kEmptyKey) return kAbsent;
    }
  }
  void rehash(size_t capacity) {
    std::vector<uint64_t> oldKeys(capacity, kEmptyKey);
    std::vector<uint32_t> oldValues(capacity);
    oldKeys.swap(keys_);
    oldValues.swap(values_);
    mask_ = capacity - 1;
    for (size_t i = 0; i < oldKeys.size(); ++i) {
      if (oldKeys[i] == kEmptyKey) continue;
      size_t j = home(oldKeys[i]);
      while (keys_[j] != kEmptyKey) j = (j + 1) & mask_;
      keys_[j] = oldKeys[i];
      values_[j] = oldValues[i];
    }
  }

  std::vector<uint64_t> keys_;
  std::vector<uint32_t> values_;
  size_t size_ = 0, mask_ = 0;
};

}  // namespace bl
