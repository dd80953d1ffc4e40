#pragma once
// Serializer: builds a complete Frame (header, payload, CRC, optional
// signature) from a message id and its serialized payload.
//
//   v2: trailing zero bytes of the payload are dropped, but never the first
//       byte (a message with a payload keeps len >= 1).
//   v1: the payload is exactly min_len bytes (extensions dropped, zero-filled
//       if shorter); msgid must be < 256; never signed.
//
// Errors (unknown msgid, v1 with msgid >= 256, payload over 255 bytes, signing
// a v1 frame, bad version) throw std::invalid_argument naming the problem.
//
// Thread safety: reentrant functions; nothing allocates.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mavlink/frame.h"
#include "mavlink/signing.h"

namespace hilsim::mavlink {

// payload length after v2 truncation: trailing zeros dropped, first byte kept
std::size_t truncated_length(const std::uint8_t* payload, std::size_t len);

// Builds a frame of a message in the message table (crc_extra and min_len from there).
Frame encode_frame(std::uint32_t msgid, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version = 2, const SigningKey* key = nullptr,
                   std::uint64_t sign_timestamp = 0);

// Same for any message: the caller supplies crc_extra and the v1 length.
struct RawMessageSpec {
  std::uint32_t msgid = 0;
  std::uint8_t crc_extra = 0;
  std::uint8_t min_len = 0;  // MAVLink 1 payload length
};
Frame encode_frame(const RawMessageSpec& spec, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version = 2, const SigningKey* key = nullptr,
                   std::uint64_t sign_timestamp = 0);
// same, signing with a FrameSigner's key
Frame encode_frame(const RawMessageSpec& spec, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version, const FrameSigner& signer,
                   std::uint64_t sign_timestamp);

// Typed convenience: T is a generated message struct (mavlink/messages.h).
template <class T>
RawMessageSpec spec_of() {
  return RawMessageSpec{T::kId, T::kCrcExtra, static_cast<std::uint8_t>(T::kMinLen)};
}
template <class T>
Frame pack(const T& msg, std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq, int version = 2,
           const SigningKey* key = nullptr, std::uint64_t sign_timestamp = 0) {
  std::array<std::uint8_t, T::kMaxLen> buf;
  const std::size_t n = msg.encode(buf.data());
  return encode_frame(spec_of<T>(), buf.data(), n, sysid, compid, seq, version, key, sign_timestamp);
}
template <class T>
Frame pack(const T& msg, std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq, int version,
           const FrameSigner& signer, std::uint64_t sign_timestamp) {
  std::array<std::uint8_t, T::kMaxLen> buf;
  const std::size_t n = msg.encode(buf.data());
  return encode_frame(spec_of<T>(), buf.data(), n, sysid, compid, seq, version, signer, sign_timestamp);
}

// Typed decode of a frame: false when the msgid differs (out is untouched).
template <class T>
bool unpack(const Frame& frame, T& out) {
  if (frame.msgid != T::kId) return false;
  out = T::decode(frame.payload(), frame.payload_len);
  return true;
}

}  // namespace hilsim::mavlink
