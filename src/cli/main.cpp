// bricklayer-cli: convert a model between formats, edit it with the editor's commands, print its
// statistics as JSON, or list the commands.
//   bricklayer-cli convert IN OUT [--subdiv N] [--scale S] [--units mm|cm|m] [--up y|z] [--ascii] [--linear-colours]
//   bricklayer-cli apply IN OUT COMMANDS.json [the options of convert]
//   bricklayer-cli info IN [--subdiv N]
//   bricklayer-cli help [commands [--json]]
// One cube = S units (default: the file's own unit, so one cube is 1 in the file); --up: the
// format's default unless given (STL +Z, the others +Y; glTF is +Y only).
// Exit 0 on success; otherwise non-zero and one line on stderr, and no output file is written
// (files are written whole to a temporary name, then renamed).
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base64.h"
#include "core/edit/commands.h"
#include "core/mesh/poly_mesh.h"
#include "core/shell/shell.h"
#include "core/subdiv/live_surface.h"
#include "core/subdiv/refine.h"
#include "io/format.h"
#include "session/session.h"

namespace {

const char* kUsage =
    "usage: bricklayer-cli convert IN OUT [--subdiv N] [--scale S] [--units mm|cm|m] [--up y|z] [--ascii] [--linear-colours]"
    " | bricklayer-cli apply IN OUT COMMANDS.json [the options of convert]"
    " | bricklayer-cli info IN [--subdiv N] | bricklayer-cli help [commands [--json]]";

const char* kHelp =
    "bricklayer-cli: Bricklayer's models from the command line.\n"
    "\n"
    "  bricklayer-cli convert IN OUT [--subdiv N] [--scale S] [--units mm|cm|m] [--up y|z] [--ascii] [--linear-colours]\n"
    "      Read IN (.brl, .obj, .glb, .gltf, .stl) and write OUT in the format of its extension\n"
    "      (.brl, .obj + .mtl, .stl, .glb, .gltf, .3mf, .fbx). --subdiv N (0-4) subdivides first;\n"
    "      one cube = S --units; --up: the up axis where the format allows; --ascii: ASCII STL;\n"
    "      --linear-colours (or --mtl-linear): linear OBJ and FBX material colours (Blender).\n"
    "  bricklayer-cli apply IN OUT COMMANDS.json [the options of convert]\n"
    "      Open IN as the editor does, run the commands of the JSON array COMMANDS.json (- reads\n"
    "      stdin) in order, and write OUT as convert does (without --subdiv: the level the commands\n"
    "      left shown, 0 unless setSubdivLevel changed it). Prints each command's result, one JSON\n"
    "      object a line. The first failing command stops it: its index (counting from 0) and\n"
    "      the editor's message on stderr, a non-zero exit, nothing written.\n"
    "  bricklayer-cli info IN [--subdiv N]\n"
    "      Print the model's statistics as one JSON object.\n"
    "  bricklayer-cli help commands [--json]\n"
    "      The commands of apply (and of the JS API's run), their arguments and what they do.\n"
    "\n"
    "Exit 0 on success; otherwise non-zero and one line on stderr.\n";

// A command list is parsed whole into JSON values, about ten times its text in memory: capped
// well below the model readers' 512 MiB.
constexpr size_t kMaxCommandsBytes = size_t(64) << 20;

struct Failure {
  std::string message;
  int code;
};

[[noreturn]] void fail(const std::string& msg, int code = 1) { throw Failure{msg, code}; }

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string mebibytes(size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

bl::io::Bytes readFile(const std::string& path, size_t maxBytes = bl::io::kMaxFileBytes) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail("cannot open " + path);
  f.seekg(0, std::ios::end);
  std::streamoff size = f.tellg();
  if (size < 0) fail("cannot read " + path);
  if (size_t(size) > maxBytes) fail(path + ": file is too large (more than " + mebibytes(maxBytes) + ")");
  f.seekg(0);
  bl::io::Bytes b(static_cast<size_t>(size));
  if (size > 0 && !f.read(reinterpret_cast<char*>(b.data()), size)) fail("cannot read " + path);
  return b;
}

// Standard input, read to its end or until it passes maxBytes.
bl::io::Bytes readStdin(size_t maxBytes) {
  bl::io::Bytes b;
  char chunk[1 << 16];
  while (std::cin.read(chunk, sizeof chunk) || std::cin.gcount() > 0) {
    b.insert(b.end(), chunk, chunk + std::cin.gcount());
    if (b.size() > maxBytes) fail("standard input is too large (more than " + mebibytes(maxBytes) + ")");
  }
  if (std::cin.bad()) fail("cannot read standard input");
  return b;
}

std::string dirOf(const std::string& path) {
  size_t s = path.find_last_of('/');
  return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}
std::string stemOf(const std::string& path) {
  size_t s = path.find_last_of('/');
  std::string name = s == std::string::npos ? path : path.substr(s + 1);
  size_t d = name.find_last_of('.');
  return d == std::string::npos || d == 0 ? name : name.substr(0, d);
}

// Writes every file under a temporary name first and renames them only when all are complete,
// so a failure (a full disk, a missing folder) leaves no half-written file and an existing one
// as it was.
void writeFiles(const std::string& out, const std::vector<bl::io::OutputFile>& files) {
  std::vector<std::string> finals, temps;
  auto removeTemps = [&] {
    for (const std::string& t : temps) std::remove(t.c_str());
  };
  for (size_t i = 0; i < files.size(); ++i) {
    finals.push_back(i == 0 ? out : dirOf(out) + files[i].name);
    temps.push_back(finals.back() + ".part");
    std::ofstream f(temps.back(), std::ios::binary | std::ios::trunc);
    if (f) f.write(reinterpret_cast<const char*>(files[i].bytes.data()), std::streamsize(files[i].bytes.size()));
    if (f) f.close();
    if (!f) {
      removeTemps();
      fail("cannot write " + finals.back());
    }
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (std::rename(temps[i].c_str(), finals[i].c_str()) != 0) {
      removeTemps();
      fail("cannot write " + finals[i]);
    }
}

struct Model {
  bl::io::LoadedModel loaded;
  bl::PolyMesh mesh;  // what the exporters write (subdivided when asked)
  size_t cubes = 0;           // unit cells (an entity cube's count too)
  size_t entityCubes = 0;
};

const bl::io::FileFormat* inputFormat(const std::string& path) {
  const bl::io::FileFormat* fmt = bl::io::formatForFileName(path);
  if (!fmt || !fmt->read) fail("unknown input file type: " + path + " (expected .brl, .obj, .glb, .gltf or .stl)");
  return fmt;
}

Model load(const std::string& path, int subdiv) {
  const bl::io::FileFormat* fmt = inputFormat(path);
  bl::io::Bytes bytes = readFile(path);
  bl::Result<bl::io::LoadedModel> r = fmt->read(bytes);
  if (!r.ok()) fail(path + ": " + r.error());
  Model m;
  m.loaded = std::move(r.value());
  if (m.loaded.cubes) {  // cubes: the editor's own surface
    m.cubes = m.loaded.cubes->size();
    m.entityCubes = m.loaded.cubes->entityIds().size();
    m.mesh = bl::subdividedSurface(*m.loaded.cubes, std::max(subdiv, 0));
  } else {  // a free mesh (OBJ, type 2)
    m.mesh = subdiv > 0 ? bl::subdivide(*m.loaded.mesh, subdiv) : *m.loaded.mesh;
  }
  return m;
}

int parseSubdiv(const std::string& v) {
  char* end = nullptr;
  long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < 0 || n > bl::kMaxSubdivLevel)
    fail("--subdiv must be an integer from 0 to " + std::to_string(bl::kMaxSubdivLevel) + ", got '" + v + "'");
  return int(n);
}

double parseScale(const std::string& v) {
  char* end = nullptr;
  double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(s) || s <= 0) fail("--scale must be a number > 0, got '" + v + "'");
  return s;
}

// The output options convert and apply share.
struct OutputOptions {
  int subdiv = -1;  // -1: not given
  bool ascii = false;
  bl::io::ExportOptions exportOptions;
};

// Takes the output options out of args and returns the rest (the positional arguments).
std::vector<std::string> parseOutputOptions(const std::vector<std::string>& args, OutputOptions& o) {
  std::vector<std::string> pos;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--subdiv" || a == "--scale" || a == "--units" || a == "--up") {
      if (i + 1 >= args.size()) fail(a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--subdiv") {
        o.subdiv = parseSubdiv(v);
      } else if (a == "--scale") {
        o.exportOptions.scale = parseScale(v);
      } else if (a == "--units") {
        o.exportOptions.unit = bl::io::lengthUnitFromName(v);
        if (!o.exportOptions.unit) fail("--units must be mm, cm or m, got '" + v + "'");
      } else {
        o.exportOptions.up = bl::io::upAxisFromName(v);
        if (!o.exportOptions.up) fail("--up must be y or z, got '" + v + "'");
      }
    } else if (a == "--ascii") {
      o.ascii = true;
    } else if (a == "--linear-colours" || a == "--mtl-linear") {
      o.exportOptions.linearColours = true;
    } else if (a.size() > 1 && a[0] == '-') {
      fail("unknown option " + a + "; " + kUsage, 2);
    } else {
      pos.push_back(a);
    }
  }
  return pos;
}

// The writer for OUT's extension, checked against the options that apply to one format only.
const bl::io::FileFormat* outputFormat(const std::string& out, const OutputOptions& o) {
  const bl::io::FileFormat* fmt = bl::io::formatForFileName(out);
  if (!fmt || !fmt->write) fail("unknown output file type: " + out + " (expected .brl .obj .stl .glb .gltf .3mf .fbx)");
  if (o.ascii) {
    if (std::string(fmt->id) != "stl") fail("--ascii applies to .stl output only");
    fmt = bl::io::formatById("stl-ascii");
  }
  if (o.exportOptions.linearColours && std::string(fmt->id) != "obj" && std::string(fmt->id) != "fbx")
    fail("--linear-colours (--mtl-linear) applies to .obj and .fbx output only");
  return fmt;
}

int cmdConvert(const std::vector<std::string>& args) {
  OutputOptions o;
  std::vector<std::string> pos = parseOutputOptions(args, o);
  if (pos.size() != 2) fail(std::string("convert needs IN and OUT; ") + kUsage, 2);
  const std::string& out = pos[1];
  const bl::io::FileFormat* fmt = outputFormat(out, o);
  Model m = load(pos[0], o.subdiv);
  bl::io::ExportInput in;
  in.mesh = &m.mesh;
  if (m.loaded.cubes && o.subdiv <= 0) in.cubes = &*m.loaded.cubes;
  in.atlas = m.loaded.atlas ? &*m.loaded.atlas : nullptr;
  in.materials = &m.loaded.materials;
  bl::io::ExportOptions opt = o.exportOptions;
  opt.baseName = stemOf(out);
  auto files = fmt->write(in, opt);
  if (!files.ok()) fail(out + ": " + files.error());
  writeFiles(out, *files);
  return 0;
}

// "command 3 (counting from 0)": how apply's messages name a command of the list.
std::string commandAt(size_t index) { return "command " + std::to_string(index) + " (counting from 0)"; }

// The command list: a JSON array of command objects, each with a known "op". Checked whole
// before the model is opened, so a typo late in the list costs nothing; the arguments are the
// editor's to check, when the command runs.
nlohmann::json readCommandList(const std::string& path) {
  const std::string name = path == "-" ? std::string("standard input") : path;
  bl::io::Bytes bytes = path == "-" ? readStdin(kMaxCommandsBytes) : readFile(path, kMaxCommandsBytes);
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 2, column 7: ..."
    size_t start = what.find("] ");
    fail(name + ": not valid JSON: " + (start == std::string::npos ? what : what.substr(start + 2)));
  }
  if (!list.is_array())
    fail(name + ": expected a JSON array of commands, like [{\"op\": \"selectAll\"}, {\"op\": \"extrude\"}], got " +
         std::string(list.type_name()));
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& c = list[i];
    if (!c.is_object()) fail(name + ": " + commandAt(i) + " is " + c.type_name() + ", not an object like {\"op\": \"extrude\"}");
    auto op = c.find("op");
    if (op == c.end()) fail(name + ": " + commandAt(i) + " has no \"op\"");
    if (!op->is_string()) fail(name + ": " + commandAt(i) + ": \"op\" must be a string, not " + op->type_name());
    if (!bl::findCommand(op->get<std::string>()))
      fail(name + ": " + commandAt(i) + ": unknown op '" + op->get<std::string>() + "' (bricklayer-cli help commands lists them)");
  }
  return list;
}

// Opens IN in a Session, runs the commands through Session::run (the editor's own path: menus and
// the JS API run them the same way) and exports through Session::exportFiles.
int cmdApply(const std::vector<std::string>& args) {
  OutputOptions o;
  std::vector<std::string> pos = parseOutputOptions(args, o);
  if (pos.size() != 3) fail(std::string("apply needs IN, OUT and COMMANDS.json; ") + kUsage, 2);
  const std::string &inPath = pos[0], &out = pos[1], &commandsPath = pos[2];
  const bl::io::FileFormat* fmt = outputFormat(out, o);
  nlohmann::json list = readCommandList(commandsPath);
  const std::string listName = commandsPath == "-" ? std::string("standard input") : commandsPath;

  inputFormat(inPath);
  bl::Session session;
  bl::Json opened = session.load(readFile(inPath), inPath);
  if (!opened.value("ok", false)) fail(inPath + ": " + opened.value("error", std::string("cannot open")));

  for (size_t i = 0; i < list.size(); ++i) {
    // loadTexture's path (relative to the working directory) is read here: the editor takes bytes.
    if (list[i].is_object() && list[i].value("op", std::string()) == "loadTexture" && list[i].contains("path") &&
        list[i]["path"].is_string()) {
      const bl::io::Bytes png = readFile(list[i]["path"].get<std::string>());
      list[i].erase("path");
      list[i]["png"] = bl::base64Encode(png);
    }
    bl::Json result = session.run(list[i]);
    if (!result.value("ok", false))
      fail(listName + ": " + commandAt(i) + ", " + list[i]["op"].get<std::string>() + ", failed: " +
           result.value("error", std::string("no reason given")) + "; " + out + " not written");
    std::cout << result.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }

  bl::ExportRequest request;
  request.format = fmt->id;
  request.scale = o.exportOptions.scale;
  request.unit = o.exportOptions.unit;
  request.up = o.exportOptions.up;
  request.linearColours = o.exportOptions.linearColours;
  request.subdiv = o.subdiv;  // -1: the level the commands left shown
  request.baseName = stemOf(out);
  auto files = session.exportFiles(request);
  if (!files.ok()) fail(out + ": " + files.error());
  writeFiles(out, *files);
  return 0;
}

// The registry as text: a line "name - help [undoable]" per command, its arguments indented below.
int cmdHelpCommands(const std::vector<std::string>& args) {
  bool json = false;
  for (const std::string& a : args) {
    if (a == "--json") json = true;
    else fail("help commands takes only --json, got '" + a + "'", 2);
  }
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const bl::CommandInfo& c : bl::commands())
      list.push_back({{"name", c.name}, {"args", c.args}, {"help", c.help}, {"label", c.label}, {"shortcut", c.shortcut},
                      {"undoable", c.undoable}});
    std::cout << list.dump(2) << "\n";
    return 0;
  }
  std::cout << "Commands of bricklayer-cli apply (and of the editor's JS API, bricklayer.run): a JSON object\n"
               "{\"op\": NAME, ARGUMENT: VALUE, ...}; an optional argument shows its default (name=default),\n"
               "\"selection\" meaning the current selection. Cells and faces are [x, y, z] and [x, y, z, dir].\n\n";
  for (const bl::CommandInfo& c : bl::commands()) {
    std::cout << c.name << " - " << c.help << (c.undoable ? " [undoable]" : "") << "\n";
    std::cout << "    arguments: " << c.args << "\n";
  }
  return 0;
}

int cmdInfo(const std::vector<std::string>& args) {
  std::vector<std::string> pos;
  int subdiv = 0;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--subdiv") {
      if (i + 1 >= args.size()) fail(a + " needs a value");
      subdiv = parseSubdiv(args[++i]);
    } else if (a.size() > 1 && a[0] == '-') {
      fail("unknown option " + a + "; " + kUsage, 2);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 1) fail(std::string("info needs IN; ") + kUsage, 2);
  Model m = load(pos[0], subdiv);
  bl::MeshStats s = bl::analyze(m.mesh);
  std::set<std::array<float, 4>> colors;  // the distinct face colours (sRGB, alpha), for export checks
  for (const bl::FaceData& f : m.mesh.faces) colors.insert({f.color.r, f.color.g, f.color.b, f.color.a});
  nlohmann::json j = {{"cubes", m.cubes},
                      {"entityCubes", m.entityCubes},
                      {"vertices", s.vertices},
                      {"edges", s.edges},
                      {"faces", s.faces},
                      {"triangles", s.triangles},
                      {"shells", s.shells},
                      {"closed", s.closed},
                      {"manifold", s.manifold},
                      {"oriented", s.oriented},
                      {"volume", s.volume},
                      {"colors", colors},
                      {"bbox",
                       {{"min", {s.bboxMin.x, s.bboxMin.y, s.bboxMin.z}},
                        {"max", {s.bboxMax.x, s.bboxMax.y, s.bboxMax.z}}}}};
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) fail(kUsage, 2);
    std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "convert") return cmdConvert(args);
    if (cmd == "apply") return cmdApply(args);
    if (cmd == "info") return cmdInfo(args);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      if (!args.empty() && args[0] == "commands") return cmdHelpCommands({args.begin() + 1, args.end()});
      if (!args.empty()) fail("help knows only 'commands', got '" + args[0] + "'", 2);
      std::cout << kHelp;
      return 0;
    }
    fail("unknown command '" + cmd + "'; " + kUsage, 2);
  } catch (const Failure& f) {
    std::cerr << "bricklayer-cli: " << oneLine(f.message) << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "bricklayer-cli: " << oneLine(e.what()) << "\n";
    return 1;
  }
}
