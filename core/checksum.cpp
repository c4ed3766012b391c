#include "core/checksum.h"

#include <array>

namespace ebba {
namespace {
constexpr std::uint64_t kPoly = 0xC96C5795D7870F42ull;  // ECMA-182, reflected

std::array<std::uint64_t, 256> makeTable() {
  std::array<std::uint64_t, 256> t{};
  for (std::uint64_t i = 0; i < 256; ++i) {
    std::uint64_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ kPoly : c >> 1;
    t[i] = c;
  }
  return t;
}
}  // namespace

std::uint64_t crc64(std::string_view bytes, std::uint64_t crc) {
  static const std::array<std::uint64_t, 256> table = makeTable();
  crc = ~crc;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xff] ^ (crc >> 8);
  return ~crc;
}

std::string crc64Hex(std::uint64_t crc) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, crc >>= 4) s[static_cast<size_t>(i)] = digits[crc & 0xf];
  return s;
}

std::optional<std::uint64_t> parseCrc64Hex(std::string_view hex) {
  if (hex.size() != 16) return std::nullopt;
  std::uint64_t v = 0;
  for (char c : hex) {
    int d;
    if (c >= '0' && c <= '9') {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else {
      return std::nullopt;
    }
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  return v;
}

}  // namespace ebba
