// CRC-64 (ECMA-182 polynomial, reflected, as in xz) of bytes: the checksum EBBA writes into its
// model files and CSV exports and verifies on load, so a flipped bit or a cut-off copy is an
// error instead of a model that loads and predicts nonsense.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ebba {

std::uint64_t crc64(std::string_view bytes, std::uint64_t crc = 0);
// 16 lower-case hex digits.
std::string crc64Hex(std::uint64_t crc);
std::optional<std::uint64_t> parseCrc64Hex(std::string_view hex);

}  // namespace ebba
