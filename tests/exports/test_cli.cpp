// bricklayer-cli apply and help commands, run as a process (the built binary) and checked against
// the registry and the files it writes, read back with io::readBrl. Its own binary (bl_cli_tests).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "core/edit/commands.h"
#include "io/format.h"

using namespace bl;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
void put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
bool exists(const std::string& path) { return std::ifstream(path).good(); }
// CTest runs the test cases as parallel processes: each process has a folder of its own, removed
// when it exits.
struct ScratchFolder {
  std::filesystem::path path = std::filesystem::path(BL_CLI_TEST_OUT) / std::to_string(getpid());
  ScratchFolder() { std::filesystem::create_directories(path); }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
std::string scratch(const std::string& name) {
  static ScratchFolder folder;
  return (folder.path / name).string();
}
std::string quoted(const std::string& s) { return "'" + s + "'"; }

struct Run {
  int code = -1;
  std::string out, err;
};

// Runs bricklayer-cli with the arguments (and stdin from a file, if given).
Run cli(const std::vector<std::string>& args, const std::string& stdinPath = "") {
  static int serial = 0;
  const std::string outPath = scratch("run" + std::to_string(++serial) + ".stdout");
  const std::string errPath = scratch("run" + std::to_string(serial) + ".stderr");
  std::string cmd = quoted(BL_CLI);
  for (const std::string& a : args) cmd += " " + quoted(a);
  cmd += " >" + quoted(outPath) + " 2>" + quoted(errPath);
  if (!stdinPath.empty()) cmd += " <" + quoted(stdinPath);
  int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  UNSCOPED_INFO(cmd << "\nexit " << r.code << "\nstdout: " << r.out << "\nstderr: " << r.err);
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

const std::string kChair = std::string(BL_EXAMPLES_DIR) + "/chair.brl";

// Selects the bottom face of the chair's leg at (0, 0, 0), extrudes a cube below it and paints
// that new cube red.
const char* kEditChair = R"([
  {"op": "select", "faces": [[0, 0, 0, "bottom"]]},
  {"op": "extrude"},
  {"op": "select", "cubes": [[0, -1, 0]]},
  {"op": "setFaces", "color": [1, 0, 0, 1]}
])";

void requireRedCubeBelowTheLeg(const std::string& brlPath) {
  std::string text = slurp(brlPath);
  auto model = io::readBrl(io::Bytes(text.begin(), text.end()));
  INFO(model.error());
  REQUIRE(model.ok());
  REQUIRE(model->cubes);
  const CubeGrid& grid = *model->cubes;
  CHECK(grid.size() == 48 + 1);
  const Cube* added = grid.find({0, -1, 0});
  REQUIRE(added);
  for (const FaceAttr& f : added->faces) {
    CHECK(f.color.r == 1.0f);
    CHECK(f.color.g == 0.0f);
    CHECK(f.color.b == 0.0f);
    CHECK(f.color.a == 1.0f);
  }
  const Cube* leg = grid.find({0, 0, 0});  // the face it grew from keeps the chair's wood colour
  REQUIRE(leg);
  CHECK(leg->faces[0].color.r == Approx(0.4f));
  CHECK(leg->faces[0].color.g == Approx(0.24f));
}

}  // namespace

TEST_CASE("apply runs the commands in order and writes the edited model", "[cli]") {
  const std::string commands = scratch("edit_chair.json"), out = scratch("chair_edited.brl");
  put(commands, kEditChair);
  std::remove(out.c_str());
  Run r = cli({"apply", kChair, out, commands});
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  requireRedCubeBelowTheLeg(out);
  // stdout: one line per command, the editor's result object.
  std::vector<std::string> results = lines(r.out);
  REQUIRE(results.size() == 4);
  for (const std::string& l : results) CHECK(Json::parse(l)["ok"] == true);
  CHECK(Json::parse(results[1])["message"] == "Extruded 1 face: 1 cube added");
  CHECK(Json::parse(results[3])["message"] == "Changed the colour of 6 faces");

  // The same list from standard input.
  const std::string fromStdin = scratch("chair_stdin.brl");
  std::remove(fromStdin.c_str());
  REQUIRE(cli({"apply", kChair, fromStdin, "-"}, commands).code == 0);
  requireRedCubeBelowTheLeg(fromStdin);
}

TEST_CASE("apply writes OUT with convert's options", "[cli]") {
  const std::string commands = scratch("edit_chair.json"), stl = scratch("chair_edited.stl");
  put(commands, kEditChair);
  Run r = cli({"apply", kChair, stl, commands, "--ascii", "--units", "mm", "--scale", "2"});
  REQUIRE(r.code == 0);
  CHECK(slurp(stl).rfind("solid", 0) == 0);
  // Without --subdiv the level the commands left shown is written: a type 2 BRL at level 1.
  put(commands, R"([{"op": "setSubdivLevel", "level": 1}])");
  const std::string brl = scratch("chair_level1.brl");
  REQUIRE(cli({"apply", kChair, brl, commands}).code == 0);
  CHECK(slurp(brl).find("type 2\n") != std::string::npos);
  REQUIRE(cli({"apply", kChair, brl, commands, "--subdiv", "0"}).code == 0);
  CHECK(slurp(brl).find("type 1\n") != std::string::npos);
}

TEST_CASE("apply merges cubes into an entity cube, saved as type 1.1; info counts it", "[cli][entity]") {
  const std::string commands = scratch("merge.json"), out = scratch("merged.brl");
  put(commands, R"([
    {"op": "new"},
    {"op": "addCube", "x": 0, "y": 0, "z": 0, "nx": 2, "ny": 2, "nz": 2, "preset": "sphere"},
    {"op": "setSelectMode", "mode": "body"},
    {"op": "selectAll"},
    {"op": "mergeCubes"},
    {"op": "scaleCube", "axis": "y", "by": 1}
  ])");
  Run r = cli({"apply", kChair, out, commands});
  REQUIRE(r.code == 0);
  const std::vector<std::string> results = lines(r.out);
  REQUIRE(results.size() == 6);
  CHECK(Json::parse(results[4])["message"] == "Merged 8 cubes into one 2 x 2 x 2 entity cube");
  CHECK(slurp(out).find("type 1.1\n") != std::string::npos);
  Run info = cli({"info", out});
  REQUIRE(info.code == 0);
  const Json j = Json::parse(info.out);
  CHECK(j["cubes"] == 12);
  CHECK(j["entityCubes"] == 1);
  CHECK(j["faces"] == 6);
  CHECK(j["closed"] == true);
  CHECK(j["volume"].get<double>() == Approx(12.0));
}

TEST_CASE("apply reads loadTexture's path; the model is saved as type 1.2 and converts to the same bytes", "[cli][look]") {
  // tests/data/textured.brl was made so (from the commands below); it must come out the same.
  const std::string commands = scratch("texture.json"), out = scratch("textured.brl"), again = scratch("again.brl");
  put(commands, std::string(R"([
    {"op": "new"},
    {"op": "addCube", "x": 0, "y": 0, "z": 0, "nx": 2, "ny": 1, "nz": 1},
    {"op": "loadTexture", "path": ")") + BL_TEST_DATA_DIR + R"(/tiles.png", "tileSize": 4},
    {"op": "defineMaterial", "name": "steel", "preset": "metal"},
    {"op": "defineMaterial", "name": "lamp", "preset": "emit", "emissive": [1, 0.8, 0.3]},
    {"op": "setFaces", "faces": [[0, 0, 0, "top"], [1, 0, 0, "front"]], "tile": [1, 0], "tileRotation": 1},
    {"op": "setFaces", "faces": [[1, 0, 0, "top"]], "tile": [0, 1], "tileMirror": true, "material": "lamp"},
    {"op": "setFaces", "faces": [[0, 0, 0, "left"]], "material": "steel"},
    {"op": "paintPixels", "tile": [1, 1], "pixels": [[0, 0, [1, 1, 1, 1]], [3, 3, [0, 0, 0, 1]]]}
  ])");
  Run r = cli({"apply", kChair, out, commands});
  REQUIRE(r.code == 0);
  CHECK(lines(r.out).size() == 9);
  CHECK(slurp(out) == slurp(std::string(BL_TEST_DATA_DIR) + "/textured.brl"));
  REQUIRE(cli({"convert", out, again}).code == 0);
  CHECK(slurp(again) == slurp(out));
  // A path that is no PNG: the command fails with the reason, nothing is written.
  const std::string bad = scratch("bad.json"), none = scratch("none.brl");
  put(bad, std::string(R"([{"op": "loadTexture", "path": ")") + commands + R"("}])");
  Run refused = cli({"apply", kChair, none, bad});
  CHECK(refused.code != 0);
  CHECK(refused.err.find("not a PNG") != std::string::npos);
  CHECK_FALSE(exists(none));
}

TEST_CASE("apply stops at the first failing command and writes nothing", "[cli]") {
  const std::string commands = scratch("fails_at_1.json");
  put(commands, R"([
    {"op": "select", "faces": [[0, 0, 0, "bottom"]]},
    {"op": "extrude", "faces": [[0, 0, 0, "top"]]},
    {"op": "setFaces", "color": [1, 0, 0, 1]}
  ])");
  const std::string fresh = scratch("never_written.brl");
  std::remove(fresh.c_str());
  Run r = cli({"apply", kChair, fresh, commands});
  CHECK(r.code != 0);
  CHECK(r.err.find("command 1 (counting from 0)") != std::string::npos);
  CHECK(r.err.find("extrude") != std::string::npos);
  CHECK(r.err.find("cannot extrude the top face of (0, 0, 0): cell (0, 1, 0) is occupied") != std::string::npos);
  CHECK(lines(r.err).size() == 1);
  CHECK(lines(r.out).size() == 1);  // the result of command 0, which ran
  CHECK_FALSE(exists(fresh));

  const std::string existing = scratch("left_alone.obj");
  put(existing, "the old file\n");
  std::remove(scratch("left_alone.mtl").c_str());
  CHECK(cli({"apply", kChair, existing, commands}).code != 0);
  CHECK(slurp(existing) == "the old file\n");
  CHECK_FALSE(exists(scratch("left_alone.mtl")));
}

TEST_CASE("apply names the command a broken list goes wrong at", "[cli]") {
  const std::string commands = scratch("broken.json"), out = scratch("broken_out.brl");
  std::remove(out.c_str());
  auto failure = [&](const std::string& text) {
    put(commands, text);
    Run r = cli({"apply", kChair, out, commands});
    CHECK(r.code != 0);
    CHECK(lines(r.err).size() == 1);
    CHECK_FALSE(exists(out));
    return r.err;
  };
  CHECK(failure("[{\"op\": \"selectAll\"},\n {\"op\": ").find("not valid JSON: parse error at line 2") != std::string::npos);
  CHECK(failure(R"({"op": "selectAll"})").find("expected a JSON array of commands") != std::string::npos);
  CHECK(failure(R"([{"op": "selectAll"}, 7])").find("command 1 (counting from 0) is number, not an object") != std::string::npos);
  CHECK(failure(R"([{"op": "selectAll"}, {"op": "extrude"}, {"faces": []}])").find("command 2 (counting from 0) has no \"op\"") !=
        std::string::npos);
  CHECK(failure(R"([{"op": 3}])").find("command 0 (counting from 0): \"op\" must be a string") != std::string::npos);
  CHECK(failure(R"([{"op": "selectAll"}, {"op": "extrudeAll"}])").find("command 1 (counting from 0): unknown op 'extrudeAll'") !=
        std::string::npos);
  // Nested far deeper than any command: a message, not a crash.
  CHECK(failure(std::string(200000, '[')).find("not valid JSON") != std::string::npos);
}

TEST_CASE("help commands lists every command of the registry with its arguments", "[cli]") {
  Run r = cli({"help", "commands"});
  REQUIRE(r.code == 0);
  // A command's line starts with its name at the margin; its arguments follow, indented.
  std::vector<std::string> text = lines(r.out);
  std::vector<std::string> named;
  for (size_t i = 0; i < text.size(); ++i) {
    const std::string& l = text[i];
    size_t dash = l.find(" - ");
    if (dash == std::string::npos || l[0] == ' ') continue;
    named.push_back(l.substr(0, dash));
    REQUIRE(i + 1 < text.size());
    const CommandInfo* info = findCommand(named.back());
    REQUIRE(info);
    CHECK(l.find(info->help) != std::string::npos);
    CHECK(text[i + 1] == std::string("    arguments: ") + info->args);
  }
  REQUIRE(named.size() == commands().size());
  for (size_t i = 0; i < named.size(); ++i) CHECK(named[i] == commands()[i].name);

  Run json = cli({"help", "commands", "--json"});
  REQUIRE(json.code == 0);
  Json list = Json::parse(json.out);
  REQUIRE(list.size() == commands().size());
  for (size_t i = 0; i < list.size(); ++i) {
    const CommandInfo& c = commands()[i];
    CHECK(list[i]["name"] == c.name);
    CHECK(list[i]["args"] == c.args);
    CHECK(list[i]["help"] == c.help);
    CHECK(list[i]["label"] == c.label);
    CHECK(list[i]["shortcut"] == c.shortcut);
    CHECK(list[i]["undoable"] == c.undoable);
  }
}

TEST_CASE("help lists the subcommands", "[cli]") {
  for (const char* flag : {"help", "--help"}) {
    Run r = cli({flag});
    REQUIRE(r.code == 0);
    for (const char* sub : {"convert IN OUT", "apply IN OUT COMMANDS.json", "info IN", "help commands"})
      CHECK(r.out.find(std::string("bricklayer-cli ") + sub) != std::string::npos);
  }
}
