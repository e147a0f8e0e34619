// Native stand-ins for browser_files.h: downloads become files in the current directory,
// the file picker reads the file named by $BL_OPEN_FILE.
#include "app/web/browser_files.h"

#include <cstdio>
#include <cstdlib>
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

}  // namespace bl::app
