// Robustness: a million random and mutated buffers through one parser.
#include "mavlink/parser.h"

#include <gtest/gtest.h>

#include <vector>

#include "mavlink/crc.h"
#include "mavlink/encoder.h"
#include "mavlink/message_table.h"
#include "mavlink/messages.h"
#include "mavlink/test/message_json.h"

namespace hilsim::mavlink {
namespace {

using namespace hilsim::mavlink::testing;

std::vector<std::vector<std::uint8_t>> valid_frames(Rng& rng) {
  std::vector<std::vector<std::uint8_t>> out;
  const SigningKey key{secret_from_passphrase("fuzz"), 2};
  for_each_message_type([&](auto tag) {
    using M = typename decltype(tag)::type;
    for (int r = 0; r < 4; ++r) {
      const M msg = random_message<M>(rng);
      const int version = (M::kId < 256 && r == 0) ? 1 : 2;
      const Frame f = r == 3 ? pack(msg, 1, 1, static_cast<std::uint8_t>(r), 2, &key, 1000 + r)
                             : pack(msg, 1, 1, static_cast<std::uint8_t>(r), version);
      out.emplace_back(f.raw.begin(), f.raw.begin() + f.raw_len);
    }
  });
  return out;
}

// every delivered frame is self-consistent
void check_frame(const Frame& f) {
  ASSERT_TRUE(f.version == 1 || f.version == 2);
  const std::size_t expected_len = f.header_len() + f.payload_len + kChecksumLen + (f.is_signed() ? kSignatureLen : 0);
  ASSERT_EQ(f.raw_len, expected_len);
  ASSERT_EQ(f.raw[0], f.version == 2 ? kStxV2 : kStxV1);
  ASSERT_EQ(f.crc_checked, message_info(f.msgid) != nullptr);
  if (f.crc_checked) {
    const std::uint16_t crc =
        frame_crc(f.raw.data() + 1, f.header_len() - 1 + f.payload_len, message_info(f.msgid)->crc_extra);
    ASSERT_EQ(crc, f.checksum());
  }
  if (f.version == 2) {
    ASSERT_EQ(f.incompat_flags & ~kKnownIncompatFlags, 0);
  }
}

TEST(ParserRobustness, MillionRandomAndMutatedBuffers) {
  Rng rng(99);
  const auto frames = valid_frames(rng);
  Parser parser;
  std::uint64_t delivered = 0, delivered_bytes = 0, pristine_sent = 0, pristine_seen = 0;
  bool expect_pristine = false;
  std::vector<std::uint8_t> buf;
  buf.reserve(600);
  const auto on_frame = [&](const Frame& f) {
    check_frame(f);
    ++delivered;
    delivered_bytes += f.raw_len;
    if (expect_pristine && f.raw_len == buf.size() && std::equal(buf.begin(), buf.end(), f.raw.begin())) {
      ++pristine_seen;
    }
  };
  for (int i = 0; i < 1000000; ++i) {
    const auto& a = frames[rng.next_u64() % frames.size()];
    const auto& b = frames[rng.next_u64() % frames.size()];
    buf.clear();
    expect_pristine = false;
    switch (rng.next_u64() % 6) {
      case 0: {  // random bytes
        const std::size_t n = rng.next_u64() % 64;
        for (std::size_t k = 0; k < n; ++k) buf.push_back(static_cast<std::uint8_t>(rng.next_u64()));
        break;
      }
      case 1: {  // bit and byte flips
        buf = a;
        const int flips = 1 + static_cast<int>(rng.next_u64() % 3);
        for (int k = 0; k < flips; ++k)
          buf[rng.next_u64() % buf.size()] ^= static_cast<std::uint8_t>(1 + rng.next_u64() % 255);
        break;
      }
      case 2:  // truncation
        buf.assign(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(rng.next_u64() % a.size()));
        break;
      case 3: {  // splice of two frames
        const std::size_t cut_a = rng.next_u64() % a.size(), cut_b = rng.next_u64() % b.size();
        buf.assign(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(cut_a));
        buf.insert(buf.end(), b.begin() + static_cast<std::ptrdiff_t>(cut_b), b.end());
        break;
      }
      case 4: {  // random bytes rich in start bytes
        const std::size_t n = rng.next_u64() % 64;
        for (std::size_t k = 0; k < n; ++k) {
          const std::uint64_t r = rng.next_u64();
          buf.push_back(r % 4 == 0 ? kStxV2 : r % 4 == 1 ? kStxV1 : static_cast<std::uint8_t>(r >> 8));
        }
        break;
      }
      default:  // a pristine frame after a reset must come out exactly
        parser.reset();
        buf = a;
        expect_pristine = true;
        ++pristine_sent;
        break;
    }
    parser.feed(buf.data(), buf.size(), on_frame);
    if (HasFatalFailure()) return;
  }
  const ParserCounters& c = parser.counters();
  EXPECT_EQ(c.frames_ok, delivered);
  EXPECT_EQ(c.bytes, delivered_bytes + c.garbage_bytes + parser.buffered());
  EXPECT_EQ(pristine_seen, pristine_sent);
  EXPECT_GT(c.crc_errors, 10000u);
  EXPECT_GT(c.incompat_rejected, 1000u);
  EXPECT_GT(c.garbage_bytes, 1000000u);
  EXPECT_GT(delivered, pristine_sent);  // intact frames inside mutated buffers are found too
  RecordProperty("frames_ok", static_cast<int>(c.frames_ok));
  RecordProperty("crc_errors", static_cast<int>(c.crc_errors));
  RecordProperty("unknown_msgid", static_cast<int>(c.unknown_msgid));
}

}  // namespace
}  // namespace hilsim::mavlink
