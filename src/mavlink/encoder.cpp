#include "mavlink/encoder.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "mavlink/crc.h"
#include "mavlink/message_table.h"

namespace hilsim::mavlink {
namespace {

[[noreturn]] void bad(const RawMessageSpec& spec, const std::string& what) {
  throw std::invalid_argument("mavlink encode msgid " + std::to_string(spec.msgid) + ": " + what);
}

// header, payload and CRC; signing (if any) is left to the caller
Frame build_unsigned(const RawMessageSpec& spec, const std::uint8_t* payload, std::size_t payload_len,
                     std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq, int version, bool will_sign) {
  if (version != 1 && version != 2) bad(spec, "version must be 1 or 2, got " + std::to_string(version));
  if (payload_len > kMaxPayloadLen) bad(spec, "payload of " + std::to_string(payload_len) + " bytes exceeds 255");
  if (payload_len > 0 && payload == nullptr) bad(spec, "payload is null");
  Frame f;
  f.version = static_cast<std::uint8_t>(version);
  f.seq = seq;
  f.sysid = sysid;
  f.compid = compid;
  f.msgid = spec.msgid;
  f.crc_checked = true;
  std::uint8_t* r = f.raw.data();
  std::size_t header_len = 0;
  if (version == 1) {
    if (spec.msgid > 255) bad(spec, "MAVLink 1 carries only msgid 0..255");
    if (will_sign) bad(spec, "MAVLink 1 frames cannot be signed");
    // v1: exactly min_len bytes, extensions dropped, zero-filled if short
    header_len = kHeaderLenV1;
    f.payload_len = spec.min_len;
    std::memset(r + header_len, 0, spec.min_len);
    std::memcpy(r + header_len, payload, std::min<std::size_t>(payload_len, spec.min_len));
    r[0] = kStxV1;
    r[1] = f.payload_len;
    r[2] = seq;
    r[3] = sysid;
    r[4] = compid;
    r[5] = static_cast<std::uint8_t>(spec.msgid);
  } else {
    if (spec.msgid > 0xFFFFFF) bad(spec, "msgid does not fit 24 bits");
    header_len = kHeaderLenV2;
    f.payload_len = static_cast<std::uint8_t>(truncated_length(payload, payload_len));
    f.incompat_flags = will_sign ? kIncompatFlagSigned : 0;
    std::memcpy(r + header_len, payload, f.payload_len);
    r[0] = kStxV2;
    r[1] = f.payload_len;
    r[2] = f.incompat_flags;
    r[3] = 0;
    r[4] = seq;
    r[5] = sysid;
    r[6] = compid;
    r[7] = static_cast<std::uint8_t>(spec.msgid);
    r[8] = static_cast<std::uint8_t>(spec.msgid >> 8);
    r[9] = static_cast<std::uint8_t>(spec.msgid >> 16);
  }
  const std::size_t crc_at = header_len + f.payload_len;
  const std::uint16_t crc = frame_crc(r + 1, crc_at - 1, spec.crc_extra);
  r[crc_at] = static_cast<std::uint8_t>(crc & 0xFF);
  r[crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
  f.raw_len = static_cast<std::uint16_t>(crc_at + kChecksumLen);
  return f;
}

RawMessageSpec spec_from_table(std::uint32_t msgid) {
  const MessageInfo* info = message_info(msgid);
  if (info == nullptr) {
    throw std::invalid_argument("mavlink encode msgid " + std::to_string(msgid) +
                                ": not in the message table (use the RawMessageSpec overload)");
  }
  return RawMessageSpec{msgid, info->crc_extra, info->min_len};
}

}  // namespace

std::size_t truncated_length(const std::uint8_t* payload, std::size_t len) {
  while (len > 1 && payload[len - 1] == 0) --len;
  return len;
}

Frame encode_frame(std::uint32_t msgid, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version, const SigningKey* key,
                   std::uint64_t sign_timestamp) {
  return encode_frame(spec_from_table(msgid), payload, payload_len, sysid, compid, seq, version, key, sign_timestamp);
}

Frame encode_frame(const RawMessageSpec& spec, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version, const SigningKey* key,
                   std::uint64_t sign_timestamp) {
  Frame f = build_unsigned(spec, payload, payload_len, sysid, compid, seq, version, key != nullptr);
  if (key != nullptr) {
    append_signature(f, *key, sign_timestamp);
  }
  return f;
}

Frame encode_frame(const RawMessageSpec& spec, const std::uint8_t* payload, std::size_t payload_len, std::uint8_t sysid,
                   std::uint8_t compid, std::uint8_t seq, int version, const FrameSigner& signer,
                   std::uint64_t sign_timestamp) {
  Frame f = build_unsigned(spec, payload, payload_len, sysid, compid, seq, version, true);
  append_signature(f, signer.key(), sign_timestamp);
  return f;
}

}  // namespace hilsim::mavlink
