// Native stand-ins for browser_files.h: downloads become files in the current directory,
// the file picker reads the file named by $BL_OPEN_FILE.
#include "app/web/browser_files.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

namespace bl::app {

bool saveFile(const std::string& name, const std::vector<uint8_t>& bytes, std::string* error) {
  std::ofstream out(name, std::ios::binary);
  if (out) out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) {
    if (error) *error = "could not write " + name;
    std::fprintf(stderr, "bricklayer: could not write %s\n", name.c_str());
    return false;
  }
  std::fprintf(stderr, "bricklayer: wrote %s (%zu bytes)\n", name.c_str(), bytes.size());
  return true;
}

void openFilePicker(const char* accept, std::function<void(std::string name, std::vector<uint8_t> bytes)> onFile) {
  const char* path = std::getenv("BL_OPEN_FILE");
  if (!path || !*path) {
    std::fprintf(stderr, "bricklayer: the native build has no file dialog; set BL_OPEN_FILE=path (accepts %s)\n",
                 accept ? accept : "");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "bricklayer: cannot read %s\n", path);
    return;
  }
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string name = path;
  auto slash = name.find_last_of("/\\");
  if (slash != std::string::npos) name = name.substr(slash + 1);
  onFile(std::move(name), std::move(bytes));
}

namespace {
std::filesystem::path settingsDir() {
  if (const char* d = std::getenv("BL_SETTINGS_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CONFIG_HOME"); d && *d) return std::filesystem::path(d) / "bricklayer";
  if (const char* d = std::getenv("HOME"); d && *d) return std::filesystem::path(d) / ".config" / "bricklayer";
  return {};
}
}  // namespace

std::string loadSetting(const std::string& key) {
  const std::filesystem::path dir = settingsDir();
  if (dir.empty()) return {};
  std::ifstream in(dir / key, std::ios::binary);
  std::string text(kMaxSettingBytes, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  if (in.gcount() <= 0 || size_t(in.gcount()) >= kMaxSettingBytes) return {};
  text.resize(size_t(in.gcount()));
  return text;
}

void storeSetting(const std::string& key, const std::string& value) {
  const std::filesystem::path dir = settingsDir();
  std::error_code ec;
  if (dir.empty() || value.size() >= kMaxSettingBytes) return;
  std::filesystem::create_directories(dir, ec);
  if (ec) return;
  std::ofstream(dir / key, std::ios::binary) << value;
}

}  // namespace bl::app
