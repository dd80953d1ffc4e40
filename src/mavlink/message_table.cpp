#include "mavlink/message_table.h"

#include <algorithm>
#include <array>

namespace hilsim::mavlink {
namespace {

constexpr MessageInfo kTable[] = {
#include "mavlink/message_table.inc"
};

constexpr bool sorted_unique() {
  for (std::size_t i = 1; i < std::size(kTable); ++i) {
    if (kTable[i - 1].msgid >= kTable[i].msgid) return false;
  }
  return true;
}
static_assert(sorted_unique(), "message_table.inc must be sorted by msgid without duplicates");
static_assert(std::size(kTable) == kCommonMessageCount + kArdupilotmegaExtraMessageCount);

}  // namespace

const MessageInfo* message_info(std::uint32_t msgid) {
  // binary search over the sorted rows
  const auto* begin = std::begin(kTable);
  const auto* end = std::end(kTable);
  const auto* it =
      std::lower_bound(begin, end, msgid, [](const MessageInfo& m, std::uint32_t id) { return m.msgid < id; });
  return (it != end && it->msgid == msgid) ? it : nullptr;
}

std::span<const MessageInfo> message_table() { return std::span<const MessageInfo>(kTable); }

}  // namespace hilsim::mavlink
