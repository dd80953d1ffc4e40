#pragma once
// CRC-16/MCRF4XX (the "X.25" checksum of MAVLink): reflected polynomial
// 0x8408, initial value 0xFFFF, no final xor. Table driven, one lookup per byte.
//
// Thread safety: pure functions over a constant table.

#include <array>
#include <cstddef>
#include <cstdint>

namespace hilsim::mavlink {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

namespace detail {
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    std::uint16_t crc = static_cast<std::uint16_t>(i);
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 1u) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408u) : static_cast<std::uint16_t>(crc >> 1);
    table[i] = crc;
  }
  return table;
}
inline constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();
}  // namespace detail

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  return static_cast<std::uint16_t>((crc >> 8) ^ detail::kCrcTable[(crc ^ byte) & 0xFFu]);
}

constexpr std::uint16_t crc_accumulate(const std::uint8_t* data, std::size_t n, std::uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

// checksum of a frame: bytes after the STX up to the end of the payload, then crc_extra
constexpr std::uint16_t frame_crc(const std::uint8_t* after_stx, std::size_t n, std::uint8_t crc_extra) {
  return crc_accumulate(crc_extra, crc_accumulate(after_stx, n, kCrcInit));
}

}  // namespace hilsim::mavlink
