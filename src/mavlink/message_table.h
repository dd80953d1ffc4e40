#pragma once
// Static table of every MAVLink message a router or parser may meet: the
// common.xml set (with standard.xml and minimal.xml) and the messages that
// ardupilotmega.xml and its includes add. Per message: crc_extra (needed to
// check a frame's CRC), payload lengths without/with extensions, and the
// payload offsets of target_system/target_component (for routing).
//
// The rows live in message_table.inc, generated once from the reference by
// tools/mavgen/table_from_reference.py and committed.
//
// Thread safety: immutable data; every function may be called from any thread.
// Lookup is a binary search over a sorted constant array: no allocation.

#include <cstddef>
#include <cstdint>
#include <span>

namespace hilsim::mavlink {

enum class Dialect : std::uint8_t {
  kCommon,  // common.xml, standard.xml, minimal.xml
  kArdupilotmega,  // ardupilotmega.xml and the files it includes
};

struct MessageInfo {
  std::uint32_t msgid;
  const char* name;
  std::uint8_t crc_extra;
  std::uint8_t min_len;  // payload length without extensions (= MAVLink 1 length)
  std::uint8_t max_len;  // payload length with all extensions
  std::int16_t target_system_offset;  // -1 = no such field
  std::int16_t target_component_offset;  // -1 = no such field
  Dialect dialect;
};

// nullptr for an unknown msgid
const MessageInfo* message_info(std::uint32_t msgid);

// every row, sorted by msgid
std::span<const MessageInfo> message_table();

// row counts, for tests and documentation
inline constexpr std::size_t kCommonMessageCount = 234;
inline constexpr std::size_t kArdupilotmegaExtraMessageCount = 91;

}  // namespace hilsim::mavlink
