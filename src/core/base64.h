// Base64 (RFC 4648, the standard alphabet, with padding): PNG bytes in the JS API, in BRL files
// and in glTF data: URIs.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace bl {

std::string base64Encode(const uint8_t* data, size_t size);
inline std::string base64Encode(const std::vector<uint8_t>& bytes) { return base64Encode(bytes.data(), bytes.size()); }
// Refuses characters outside the alphabet and bad padding; ASCII whitespace is skipped.
Result<std::vector<uint8_t>> base64Decode(std::string_view text);

}  // namespace bl
