// Running editor commands in tests: the result, or a REQUIRE that it succeeded or failed (with
// the command and its result in the failure's message).
#pragma once
#include <string>

#include <catch2/catch.hpp>

#include "core/edit/editor.h"

namespace bl::test {

inline Json run(Editor& e, const Json& cmd) {
  Json r = e.run(cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  return r;
}
inline Json ok(Editor& e, const Json& cmd) {
  Json r = e.run(cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == true);
  return r;
}
inline std::string failure(Editor& e, const Json& cmd) {
  Json r = e.run(cmd);
  INFO(cmd.dump() << " -> " << r.dump());
  REQUIRE(r["ok"] == false);
  REQUIRE(!r["error"].get<std::string>().empty());
  return r["error"];
}

}  // namespace bl::test
