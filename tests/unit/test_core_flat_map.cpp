#include <catch2/catch.hpp>

#include <random>
#include <unordered_map>

#include "core/flat_map.h"

using namespace bl;

TEST_CASE("FlatMap64 behaves as std::unordered_map through random inserts, overwrites and erases", "[flatmap]") {
  // Few distinct keys, packed as cell keys are (low bits differ), so that probe runs collide,
  // wrap around the end of the table and erases shift entries back across the wrap.
  std::mt19937_64 rng(7);
  FlatMap64 map;
  std::unordered_map<uint64_t, uint32_t> reference;
  for (int step = 0; step < 200000; ++step) {
    const uint64_t key = (rng() % 3000) << (step % 2 ? 3 : 20);
    const uint32_t value = uint32_t(rng() % 1000);
    switch (rng() % 4) {
      case 0: {
        auto [stored, inserted] = map.tryEmplace(key, value);
        auto [it, refInserted] = reference.try_emplace(key, value);
        REQUIRE(inserted == refInserted);
        REQUIRE(stored == it->second);
        break;
      }
      case 1:
        map.set(key, value);
        reference[key] = value;
        break;
      case 2:
        REQUIRE(map.erase(key) == (reference.erase(key) == 1));
        break;
      default: {
        auto it = reference.find(key);
        REQUIRE(map.find(key) == (it == reference.end() ? FlatMap64::kNone : it->second));
        REQUIRE(map.contains(key) == (it != reference.end()));
      }
    }
    REQUIRE(map.size() == reference.size());
    if (step % 20000 == 0) {
      size_t seen = 0;
      map.forEach([&](uint64_t k, uint32_t v) {
        ++seen;
        REQUIRE(reference.at(k) == v);
      });
      REQUIRE(seen == reference.size());
    }
  }
  for (const auto& [k, v] : reference) REQUIRE(map.find(k) == v);
  map.clear();
  CHECK(map.empty());
  CHECK_FALSE(map.contains(reference.begin()->first));
}

TEST_CASE("FlatMap64: a value stored through tryEmplace's reference is found", "[flatmap]") {
  FlatMap64 map;
  CHECK(map.find(42) == FlatMap64::kNone);
  CHECK_FALSE(map.erase(42));
  auto [stored, inserted] = map.tryEmplace(42, 0);
  REQUIRE(inserted);
  stored = 7;
  CHECK(map.find(42) == 7);
  map.reserve(1000);
  CHECK(map.find(42) == 7);
}
