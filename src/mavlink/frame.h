#pragma once
// One MAVLink frame exactly as it is (or will be) on the wire, plus the
// header fields decoded from it. The parser fills frames from a byte stream,
// the encoder builds them from a payload; a router forwards `raw` unchanged.
//
// Layout (see docs/protocols/mavlink.md):
//   v2: fd len iflags cflags seq sysid compid msgid(3, LE) payload crc(2) [signature(13)]
//   v1: fe len seq sysid compid msgid payload crc(2)
//
// Thread safety: a plain value type.

#include <array>
#include <cstddef>
#include <cstdint>

namespace hilsim::mavlink {

inline constexpr std::size_t kMaxFrameSize = 280;  // v2 signed with a 255-byte payload
inline constexpr std::uint8_t kStxV1 = 0xFE;
inline constexpr std::uint8_t kStxV2 = 0xFD;
inline constexpr std::size_t kHeaderLenV1 = 6;
inline constexpr std::size_t kHeaderLenV2 = 10;
inline constexpr std::size_t kChecksumLen = 2;
inline constexpr std::size_t kSignatureLen = 13;  // link_id(1) timestamp(6) signature(6)
inline constexpr std::size_t kMaxPayloadLen = 255;
// incompat_flags bits this implementation understands; any other bit drops the frame
inline constexpr std::uint8_t kIncompatFlagSigned = 0x01;
inline constexpr std::uint8_t kKnownIncompatFlags = kIncompatFlagSigned;

struct Frame {
  std::array<std::uint8_t, kMaxFrameSize> raw{};  // the frame's bytes, [0, raw_len)
  std::uint16_t raw_len = 0;
  std::uint8_t version = 2;  // 1 (STX 0xFE) or 2 (STX 0xFD)
  std::uint8_t incompat_flags = 0;  // always 0 for v1
  std::uint8_t compat_flags = 0;  // always 0 for v1
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;  // 24 bits in v2, 8 bits in v1
  std::uint8_t payload_len = 0;  // bytes on the wire (v2: after truncation)
  bool crc_checked = false;  // false when msgid is unknown (no crc_extra): passed through unchecked

  bool is_signed() const { return version == 2 && (incompat_flags & kIncompatFlagSigned) != 0; }
  std::size_t header_len() const { return version == 1 ? kHeaderLenV1 : kHeaderLenV2; }
  const std::uint8_t* payload() const { return raw.data() + header_len(); }
  std::uint8_t* payload() { return raw.data() + header_len(); }
  // checksum as sent (low byte first on the wire)
  std::uint16_t checksum() const {
    const std::size_t at = header_len() + payload_len;
    return static_cast<std::uint16_t>(raw[at] | (raw[at + 1] << 8));
  }
  // the 13 signature bytes (link_id, timestamp, signature); nullptr when unsigned
  const std::uint8_t* signature_block() const {
    return is_signed() ? raw.data() + header_len() + payload_len + kChecksumLen : nullptr;
  }
  const std::uint8_t* data() const { return raw.data(); }
  std::size_t size() const { return raw_len; }
};

// target of a frame from the message table's offsets: 0 (broadcast) when the
// message has no such field, the offset lies past payload_len (truncated or
// v1 without extensions), or the msgid is unknown.
std::uint8_t target_system(const Frame& frame);
std::uint8_t target_component(const Frame& frame);

}  // namespace hilsim::mavlink
