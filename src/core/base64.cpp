#include "core/base64.h"

namespace bl {

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
int valueOf(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
}  // namespace

std::string base64Encode(const uint8_t* b, size_t size) {
  std::string s;
  s.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const uint32_t v = (uint32_t(b[i]) << 16) | (uint32_t(b[i + 1]) << 8) | b[i + 2];
    s += kAlphabet[v >> 18];
    s += kAlphabet[(v >> 12) & 63];
    s += kAlphabet[(v >> 6) & 63];
    s += kAlphabet[v & 63];
  }
  if (i < size) {
    uint32_t v = uint32_t(b[i]) << 16;
    if (i + 1 < size) v |= uint32_t(b[i + 1]) << 8;
    s += kAlphabet[v >> 18];
    s += kAlphabet[(v >> 12) & 63];
    s += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    s += '=';
  }
  return s;
}

Result<std::vector<uint8_t>> base64Decode(std::string_view text) {
  std::vector<uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  uint32_t acc = 0;
  int bits = 0, padding = 0;
  size_t symbols = 0;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') {
      ++padding;
      ++symbols;
      continue;
    }
    const int v = valueOf(c);
    if (v < 0 || padding > 0) return Result<std::vector<uint8_t>>::fail("not base64: unexpected '" + std::string(1, c) + "'");
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    ++symbols;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t(acc >> bits));
    }
  }
  if (symbols % 4 != 0 || padding > 2) return Result<std::vector<uint8_t>>::fail("not base64: its length is not a multiple of 4");
  return out;
}

}  // namespace bl
