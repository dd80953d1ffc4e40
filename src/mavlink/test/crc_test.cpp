#include "mavlink/crc.h"

#include <gtest/gtest.h>

#include <cstring>

namespace hilsim::mavlink {
namespace {

// bitwise reference implementation, the formula of the MAVLink specification
std::uint16_t crc_bitwise(const std::uint8_t* data, std::size_t n, std::uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t tmp = static_cast<std::uint8_t>(data[i] ^ (crc & 0xFF));
    tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

TEST(Crc, CheckValueOfCrc16Mcrf4xx) {
  // the catalogue check value of CRC-16/MCRF4XX over "123456789" is 0x6F91
  const char* s = "123456789";
  EXPECT_EQ(crc_accumulate(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s), kCrcInit), 0x6F91);
}

TEST(Crc, TableMatchesBitwiseFormula) {
  std::uint8_t data[256];
  for (int i = 0; i < 256; ++i) data[i] = static_cast<std::uint8_t>(i * 37 + 11);
  for (std::size_t n : {0u, 1u, 7u, 64u, 256u}) {
    EXPECT_EQ(crc_accumulate(data, n, kCrcInit), crc_bitwise(data, n, kCrcInit)) << n;
  }
}

TEST(Crc, HeartbeatTestVector) {
  // fd 09 00 00 00 01 01 00 00 00 | 00 00 00 00 02 0c 01 03 03 | crc 08 2d, crc_extra 50
  const std::uint8_t after_stx[] = {0x09, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00,
                                    0x00, 0x00, 0x00, 0x00, 0x02, 0x0c, 0x01, 0x03, 0x03};
  EXPECT_EQ(frame_crc(after_stx, sizeof(after_stx), 50), 0x2D08);
}

}  // namespace
}  // namespace hilsim::mavlink
