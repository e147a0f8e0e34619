// Zip writer (stored entries) and CRC-32; the layout follows PKWARE's APPNOTE.TXT 4.3.
#include "io/zip_writer.h"

#include <array>

namespace bl::io {
namespace {

// CRC-32 tables for slicing-by-8: t[0] is the classic byte-at-a-time table, t[k][i] the CRC of
// byte i followed by k zero bytes, so eight bytes are folded in with eight lookups at once.
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;
constexpr CrcTables makeCrcTables() {
  CrcTables t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (size_t k = 1; k < 8; ++k)
    for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
  return t;
}
constexpr CrcTables kCrc = makeCrcTables();

uint32_t le32(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

constexpr uint32_t kLocalHeader = 0x04034b50, kCentralHeader = 0x02014b50, kEndRecord = 0x06054b50;
constexpr uint16_t kVersion = 10;        // 1.0: stored entries, nothing newer
constexpr uint16_t kDosTime = 0;         // 00:00:00 ...
constexpr uint16_t kDosDate = (1 << 5) | 1;  // ... on 1980-01-01: the same bytes on every export
constexpr size_t kLocalHeaderSize = 30;
constexpr size_t kZipMax = 0xffffffffu;  // offsets and sizes are 32 bits without Zip64

void put16(Bytes& b, uint32_t v) {
  b.push_back(uint8_t(v));
  b.push_back(uint8_t(v >> 8));
}
void put32(Bytes& b, uint32_t v) {
  put16(b, v & 0xffff);
  put16(b, v >> 16);
}
void set32(Bytes& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
void putName(Bytes& b, const std::string& name) { b.insert(b.end(), name.begin(), name.end()); }

}  // namespace

uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc) {
  crc = ~crc;
  // Eight bytes a step (the 3MF model is tens of megabytes), then the rest a byte at a time.
  for (; size >= 8; data += 8, size -= 8) {
    const uint32_t lo = crc ^ le32(data), hi = le32(data + 4);
    crc = kCrc[7][lo & 0xff] ^ kCrc[6][(lo >> 8) & 0xff] ^ kCrc[5][(lo >> 16) & 0xff] ^ kCrc[4][lo >> 24] ^
          kCrc[3][hi & 0xff] ^ kCrc[2][(hi >> 8) & 0xff] ^ kCrc[1][(hi >> 16) & 0xff] ^ kCrc[0][hi >> 24];
  }
  for (; size > 0; ++data, --size) crc = kCrc[0][(crc ^ *data) & 0xff] ^ (crc >> 8);
  return ~crc;
}

Bytes& ZipWriter::begin(const std::string& name) {
  endEntry();
  Entry e;
  e.name = name;
  e.headerOffset = out_.size();
  // Local header; CRC-32 and sizes (at +14) are filled in by endEntry().
  put32(out_, kLocalHeader);
  put16(out_, kVersion);
  put16(out_, 0);  // flags
  put16(out_, 0);  // method: stored
  put16(out_, kDosTime);
  put16(out_, kDosDate);
  put32(out_, 0);  // CRC-32
  put32(out_, 0);  // compressed size
  put32(out_, 0);  // uncompressed size
  put16(out_, uint32_t(name.size()));
  put16(out_, 0);  // extra field length
  putName(out_, name);
  entries_.push_back(std::move(e));
  open_ = true;
  return out_;
}

void ZipWriter::add(const std::string& name, std::string_view bytes) {
  Bytes& b = begin(name);
  b.insert(b.end(), bytes.begin(), bytes.end());
}

void ZipWriter::endEntry() {
  if (!open_) return;
  open_ = false;
  Entry& e = entries_.back();
  const size_t start = e.headerOffset + kLocalHeaderSize + e.name.size();
  e.size = out_.size() - start;
  e.crc = crc32(out_.data() + start, e.size);
  if (e.size > kZipMax || e.headerOffset > kZipMax) tooBig_ = true;
  set32(out_, e.headerOffset + 14, e.crc);
  set32(out_, e.headerOffset + 18, uint32_t(e.size));
  set32(out_, e.headerOffset + 22, uint32_t(e.size));
}

Result<Bytes> ZipWriter::finish() {
  endEntry();
  const size_t directory = out_.size();
  for (const Entry& e : entries_) {
    put32(out_, kCentralHeader);
    put16(out_, kVersion);  // made by: MS-DOS / FAT attributes, version 1.0
    put16(out_, kVersion);  // needed to extract
    put16(out_, 0);         // flags
    put16(out_, 0);         // method: stored
    put16(out_, kDosTime);
    put16(out_, kDosDate);
    put32(out_, e.crc);
    put32(out_, uint32_t(e.size));
    put32(out_, uint32_t(e.size));
    put16(out_, uint32_t(e.name.size()));
    put16(out_, 0);  // extra field length
    put16(out_, 0);  // comment length
    put16(out_, 0);  // disk number
    put16(out_, 0);  // internal attributes
    put32(out_, 0);  // external attributes
    put32(out_, uint32_t(e.headerOffset));
    putName(out_, e.name);
  }
  const size_t directorySize = out_.size() - directory;
  if (tooBig_ || entries_.size() > 0xffff || out_.size() + 22 > kZipMax)
    return Result<Bytes>::fail("zip: the archive is larger than 4 GiB (Zip64 is not written)");
  put32(out_, kEndRecord);
  put16(out_, 0);  // this disk
  put16(out_, 0);  // disk with the directory
  put16(out_, uint32_t(entries_.size()));
  put16(out_, uint32_t(entries_.size()));
  put32(out_, uint32_t(directorySize));
  put32(out_, uint32_t(directory));
  put16(out_, 0);  // comment length
  return std::move(out_);
}

}  // namespace bl::io
