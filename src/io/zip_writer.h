// A zip archive of stored (uncompressed) entries, what 3MF's package (OPC) needs: local
// headers, the central directory, the end record, CRC-32 (PKWARE's APPNOTE.TXT, version 1.0
// features only: no Zip64, no compression, no data descriptors). Stored rather than deflated:
// neither build links zlib, and the wasm build fetches no Emscripten port.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "io/format.h"

namespace bl::io {

// CRC-32 as zip, PNG and gzip use it (polynomial 0xEDB88320, reflected); `crc` continues a
// running value (start with 0).
uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

// Entries are written straight into one buffer: begin() writes the local header and returns
// the archive, the caller appends the entry's bytes to it, and the next begin() or finish()
// completes the header (CRC-32 and sizes). No copy of a big entry is made.
class ZipWriter {
 public:
  Bytes& begin(const std::string& name);
  void add(const std::string& name, std::string_view bytes);
  // The archive, or a message if it outgrows what a zip without Zip64 holds (4 GiB, 65535 entries).
  Result<Bytes> finish();

 private:
  struct Entry {
    std::string name;
    size_t headerOffset = 0;
    uint32_t crc = 0;
    size_t size = 0;
  };
  void endEntry();
  Bytes out_;
  std::vector<Entry> entries_;
  bool open_ = false;
  bool tooBig_ = false;
};

}  // namespace bl::io
