// Export jobs: the work of Session::exportFiles on copies, in steps that tell their progress,
// and the plain byte layout that carries a job to the export worker.
#include "session/export_job.h"

#include <cstring>
#include <optional>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/base64.h"
#include "core/mesh/poly_mesh.h"
#include "core/shell/shell.h"
#include "core/subdiv/live_surface.h"
#include "core/subdiv/refine.h"

namespace bl {

size_t ExportJob::outputFaces() const {
  if (cubes) return (baseFaces ? baseFaces : cubes->size() * 6) * (size_t(1) << (2 * level));
  if (mesh) return mesh->faceCount() * (size_t(1) << (2 * subdiv));  // quads after the first step
  return 0;
}

Result<std::vector<io::OutputFile>> runExportJob(const ExportJob& job, const ExportProgress& progress) {
  using R = Result<std::vector<io::OutputFile>>;
  const auto tell = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  const io::FileFormat* fmt = io::formatById(job.format);
  if (!fmt || !fmt->write) return R::fail("unknown export format '" + job.format + "'");
  constexpr double kStepMs = 50.0;
  io::ExportInput in;
  PolyMesh written;
  if (job.cubes) {
    // The same steps as a big model's open in the editor: the shell, then the surface.
    Shell shell;
    shell.beginRebuild(*job.cubes);
    tell("Building the shell", 0.0);
    while (!shell.continueRebuild(*job.cubes, kStepMs)) tell("Building the shell", shell.rebuildProgress());
    if (job.level > 0) {
      LiveSurface surface;
      const std::string stage = "Subdividing to level " + std::to_string(job.level);
      surface.beginBuild(shell, job.level);
      tell(stage, 0.0);
      while (!surface.continueBuild(shell, *job.cubes, kStepMs)) tell(stage, surface.buildProgress());
      surface.toPolyMesh(written);
    } else {
      std::vector<Shell::FaceSource> sources;
      shell.buildMesh(*job.cubes, written, sources);
      if (std::string(fmt->id) == "brl") in.cubes = &*job.cubes;  // BRL type 1: the cubes themselves
    }
  } else if (job.mesh) {
    if (job.subdiv > 0) {
      tell("Subdividing " + std::to_string(job.subdiv) + (job.subdiv == 1 ? " time" : " times"), 0.0);
      written = subdivide(*job.mesh, job.subdiv);
    } else {
      written = *job.mesh;
    }
  } else {
    return R::fail("export: the job holds no model");
  }
  in.mesh = &written;
  in.atlas = job.atlas ? &*job.atlas : nullptr;
  in.materials = &job.materials;
  tell("Writing " + io::shortName(*fmt), 1.0);
  return fmt->write(in, job.options);
}

// ---- the byte layout: "BLXJ", a JSON header's length and text, then the arrays it counts ----

namespace {
constexpr char kMagic[4] = {'B', 'L', 'X', 'J'};
static_assert(std::is_trivially_copyable_v<Cube> && std::is_trivially_copyable_v<FaceData> &&
                  std::is_trivially_copyable_v<glm::dvec3>,
              "jobs carry these as plain bytes");

template <class T>
void putArray(io::Bytes& out, const std::vector<T>& v) {
  const auto* p = reinterpret_cast<const uint8_t*>(v.data());
  out.insert(out.end(), p, p + v.size() * sizeof(T));
}

// Reads the next n items, or fails when the buffer is shorter.
class Reader {
 public:
  explicit Reader(const io::Bytes& b) : b_(b) {}
  template <class T>
  bool take(std::vector<T>& v, size_t n) {
    if (n > (b_.size() - at_) / sizeof(T)) return false;
    v.resize(n);
    if (n) std::memcpy(v.data(), b_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return true;
  }
  bool done() const { return at_ == b_.size(); }
  size_t at_ = 0;

 private:
  const io::Bytes& b_;
};
}  // namespace

io::Bytes packExportJob(const ExportJob& job) {
  nlohmann::json h = {{"format", job.format}, {"scale", job.options.scale}, {"linearColours", job.options.linearColours},
                      {"baseName", job.options.baseName}, {"level", job.level}, {"subdiv", job.subdiv}};
  if (job.options.unit) h["unit"] = io::lengthUnitName(*job.options.unit);
  if (job.options.up) h["up"] = io::upAxisName(*job.options.up);
  if (job.cubes) h["cubes"] = job.cubes->size();
  // The look as a BRL file would keep it: the PNG (base64) and the materials' fields.
  if (job.atlas && !job.atlas->empty()) h["texture"] = {{"tileSize", job.atlas->tileSize}, {"png", base64Encode(job.atlas->pngBytes())}};
  for (const MaterialLibrary::Entry& e : job.materials.entries()) {
    const Material& m = e.material;
    h["materials"].push_back({{"id", e.id}, {"name", m.name},
                              {"values", {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a, m.metallic, m.roughness,
                                          m.emissive.x, m.emissive.y, m.emissive.z, m.emissiveStrength, m.transmission}}});
  }
  if (job.mesh) {
    h["positions"] = job.mesh->positions.size();
    h["faceStart"] = job.mesh->faceStart.size();
    h["corners"] = job.mesh->corners.size();
    h["cornerOnBaseEdge"] = job.mesh->cornerOnBaseEdge.size();
    h["faces"] = job.mesh->faces.size();
    h["cornerTile"] = job.mesh->cornerTile.size();
  }
  const std::string text = h.dump();
  io::Bytes out(kMagic, kMagic + 4);
  const uint32_t n = uint32_t(text.size());
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(n >> (8 * i)));
  out.insert(out.end(), text.begin(), text.end());
  if (job.cubes) putArray(out, job.cubes->cubes());
  if (job.mesh) {
    putArray(out, job.mesh->positions);
    putArray(out, job.mesh->faceStart);
    putArray(out, job.mesh->corners);
    putArray(out, job.mesh->cornerOnBaseEdge);
    putArray(out, job.mesh->faces);
    putArray(out, job.mesh->cornerTile);
  }
  return out;
}

Result<ExportJob> unpackExportJob(const io::Bytes& bytes) {
  using R = Result<ExportJob>;
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 4) != 0) return R::fail("export job: not a job");
  const uint32_t n = uint32_t(bytes[4]) | uint32_t(bytes[5]) << 8 | uint32_t(bytes[6]) << 16 | uint32_t(bytes[7]) << 24;
  if (n > bytes.size() - 8) return R::fail("export job: the header is cut off");
  const nlohmann::json h = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + n, nullptr, false);
  if (!h.is_object()) return R::fail("export job: the header is not JSON");
  // The header's fields, each of its type (no exceptions: the wasm builds have none).
  const auto count = [&](const char* k) -> std::optional<size_t> {
    if (!h.contains(k) || !h[k].is_number_unsigned()) return std::nullopt;
    return h[k].get<size_t>();
  };
  const auto text = [&](const char* k) { return h.contains(k) && h[k].is_string() ? h[k].get<std::string>() : std::string(); };
  const auto level = [&](const char* k) {
    return h.contains(k) && h[k].is_number_integer() ? h[k].get<int>() : -1;
  };
  ExportJob job;
  job.format = text("format");
  job.options.baseName = text("baseName");
  if (!h.contains("scale") || !h["scale"].is_number() || !h.contains("linearColours") || !h["linearColours"].is_boolean())
    return R::fail("export job: the header lacks its options");
  job.options.scale = h["scale"].get<double>();
  job.options.linearColours = h["linearColours"].get<bool>();
  if (h.contains("unit") && !(job.options.unit = io::lengthUnitFromName(text("unit")))) return R::fail("export job: unknown unit");
  if (h.contains("up") && !(job.options.up = io::upAxisFromName(text("up")))) return R::fail("export job: unknown up axis");
  job.level = level("level");
  job.subdiv = level("subdiv");
  if (job.level < 0 || job.level > kMaxSubdivLevel || job.subdiv < 0 || job.subdiv > kMaxSubdivLevel)
    return R::fail("export job: level out of range");
  if (h.contains("texture")) {
    const nlohmann::json& t = h["texture"];
    if (!t.is_object() || !t.contains("tileSize") || !t["tileSize"].is_number_integer() || !t.contains("png") || !t["png"].is_string())
      return R::fail("export job: a broken texture");
    Result<std::vector<uint8_t>> png = base64Decode(t["png"].get<std::string>());
    if (!png.ok()) return R::fail("export job: texture: " + png.error());
    Result<TextureAtlas> atlas = atlasFromPng(png->data(), png->size(), t["tileSize"].get<int>());
    if (!atlas.ok()) return R::fail("export job: texture: " + atlas.error());
    job.atlas = std::move(*atlas);
  }
  if (h.contains("materials")) {
    std::vector<MaterialLibrary::Entry> entries;
    if (!h["materials"].is_array()) return R::fail("export job: broken materials");
    for (const nlohmann::json& m : h["materials"]) {
      if (!m.is_object() || !m.contains("id") || !m["id"].is_number_unsigned() || !m.contains("name") || !m["name"].is_string() ||
          !m.contains("values") || !m["values"].is_array() || m["values"].size() != 11)
        return R::fail("export job: a broken material");
      float v[11];
      for (size_t i = 0; i < 11; ++i) {
        if (!m["values"][i].is_number()) return R::fail("export job: a broken material");
        v[i] = m["values"][i].get<float>();
      }
      Material mat;
      mat.name = m["name"].get<std::string>();
      mat.baseColor = {v[0], v[1], v[2], v[3]};
      mat.metallic = v[4];
      mat.roughness = v[5];
      mat.emissive = {v[6], v[7], v[8]};
      mat.emissiveStrength = v[9];
      mat.transmission = v[10];
      entries.push_back({MaterialId(m["id"].get<unsigned>()), mat});
    }
    job.materials.restore(std::move(entries));
  }
  Reader r(bytes);
  r.at_ = 8 + size_t(n);
  if (h.contains("cubes")) {
    std::vector<Cube> cubes;
    const std::optional<size_t> nc = count("cubes");
    if (!nc || *nc > CubeGrid::kMaxCubes || !r.take(cubes, *nc)) return R::fail("export job: the cubes are cut off");
    CubeGrid grid;
    grid.reserve(cubes.size());
    for (const Cube& c : cubes) {
      if (!CubeGrid::inBounds(c.cell)) return R::fail("export job: a cube out of bounds");
      grid.put(c);
    }
    if (std::string why = grid.checkEntities(); !why.empty()) return R::fail("export job: " + why);
    job.cubes = std::move(grid);
  }
  if (h.contains("positions")) {
    PolyMesh m;
    const auto np = count("positions"), ns = count("faceStart"), nk = count("corners"), ne = count("cornerOnBaseEdge"),
               nf = count("faces"), nt = count("cornerTile");
    if (!np || !ns || !nk || !ne || !nf || !nt || !r.take(m.positions, *np) || !r.take(m.faceStart, *ns) ||
        !r.take(m.corners, *nk) || !r.take(m.cornerOnBaseEdge, *ne) || !r.take(m.faces, *nf) || !r.take(m.cornerTile, *nt))
      return R::fail("export job: the mesh is cut off");
    const Status valid = validateMesh(m);
    if (!valid.ok()) return R::fail("export job: " + valid.error);
    job.mesh = std::move(m);
  }
  if (!r.done()) return R::fail("export job: bytes left over");
  if (job.cubes.has_value() == job.mesh.has_value()) return R::fail("export job: it must hold cubes or a mesh");
  return job;
}

}  // namespace bl
