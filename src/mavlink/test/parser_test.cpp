#include "mavlink/parser.h"

#include <gtest/gtest.h>

#include <vector>

#include "mavlink/crc.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/signing.h"
#include "mavlink/test/test_util.h"

namespace hilsim::mavlink {
namespace {

using testing::from_hex;

const char* kHeartbeatV2 = "fd 09 00 00 00 01 01 00 00 00 00 00 00 00 02 0c 01 03 03 08 2d";
const char* kHeartbeatV1 = "fe 09 00 01 01 00 00 00 00 00 02 0c 01 03 03 92 ee";
const char* kSignedHeartbeat =
    "fd 09 01 00 00 01 01 00 00 00 00 00 00 00 02 0c 01 03 03 ef d5 01 00 e0 6f 9e 75 19 54 d4 28 89 16 70";

std::vector<Frame> parse_all(Parser& p, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  p.feed(bytes.data(), bytes.size(), [&](const Frame& f) { out.push_back(f); });
  return out;
}

std::vector<std::uint8_t> bytes_of(const Frame& f) { return {f.raw.begin(), f.raw.begin() + f.raw_len}; }

void append(std::vector<std::uint8_t>& v, const std::vector<std::uint8_t>& w) { v.insert(v.end(), w.begin(), w.end()); }

// the bytes accounting invariant of the parser
void expect_accounting(const Parser& p, std::uint64_t delivered_bytes) {
  const ParserCounters& c = p.counters();
  EXPECT_EQ(c.bytes, delivered_bytes + c.garbage_bytes + p.buffered());
}

TEST(Parser, DecodesTestVectors) {
  Parser p;
  auto bytes = from_hex(kHeartbeatV2);
  append(bytes, from_hex(kHeartbeatV1));
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].version, 2);
  EXPECT_EQ(frames[0].msgid, 0u);
  EXPECT_EQ(frames[0].sysid, 1);
  EXPECT_EQ(frames[0].compid, 1);
  EXPECT_EQ(frames[0].payload_len, 9);
  EXPECT_TRUE(frames[0].crc_checked);
  EXPECT_EQ(frames[1].version, 1);
  EXPECT_EQ(frames[1].raw_len, 17);
  const Heartbeat hb = Heartbeat::decode(frames[1].payload(), frames[1].payload_len);
  EXPECT_EQ(hb.type, 2);
  EXPECT_EQ(hb.autopilot, 12);
  EXPECT_EQ(hb.system_status, 3);
  EXPECT_EQ(p.counters().frames_ok, 2u);
  EXPECT_EQ(p.counters().garbage_bytes, 0u);
  EXPECT_EQ(p.counters().bytes, bytes.size());
}

TEST(Parser, CommandLongAndSignedVector) {
  Parser p;
  auto bytes = from_hex(
      "fd 20 00 00 07 ff be 4c 00 00 00 00 14 43 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00 "
      "00 00 00 00 00 00 00 02 01 01 f8 d3");
  append(bytes, from_hex(kSignedHeartbeat));
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].msgid, 76u);
  EXPECT_EQ(frames[0].seq, 7);
  EXPECT_EQ(frames[0].sysid, 255);
  EXPECT_EQ(frames[0].compid, 190);
  const CommandLong cmd = CommandLong::decode(frames[0].payload(), frames[0].payload_len);
  EXPECT_EQ(cmd.param1, 148.0f);
  EXPECT_EQ(cmd.command, 512);
  EXPECT_EQ(cmd.confirmation, 0);  // zero-filled from the truncated byte
  EXPECT_TRUE(frames[1].is_signed());
  EXPECT_EQ(frames[1].raw_len, 34);
  EXPECT_EQ(signature_link_id(frames[1]), 1);
  EXPECT_EQ(signature_timestamp(frames[1]), 27992960000000ull);
}

TEST(Parser, PushByteAtATimeMatchesFeed) {
  auto bytes = from_hex(kHeartbeatV2);
  append(bytes, from_hex(kSignedHeartbeat));
  append(bytes, from_hex(kHeartbeatV1));
  Parser p;
  std::vector<std::uint16_t> lens;
  for (std::uint8_t b : bytes) {
    if (p.push(b)) {
      lens.push_back(p.frame().raw_len);
      while (p.next()) lens.push_back(p.frame().raw_len);
    }
  }
  EXPECT_EQ(lens, (std::vector<std::uint16_t>{21, 34, 17}));
}

TEST(Parser, SkipsGarbageAndCountsIt) {
  std::vector<std::uint8_t> bytes = {0x00, 0x11, 0x22};
  append(bytes, from_hex(kHeartbeatV2));
  append(bytes, {0x33, 0x44});
  append(bytes, from_hex(kHeartbeatV1));
  Parser p;
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(p.counters().garbage_bytes, 5u);
  expect_accounting(p, 21 + 17);
}

TEST(Parser, BadCrcIsCountedAndDropped) {
  auto bad = from_hex(kHeartbeatV2);
  bad[14] ^= 0x01;  // flip a payload bit
  auto bytes = bad;
  append(bytes, from_hex(kHeartbeatV2));
  Parser p;
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(p.counters().crc_errors, 1u);
  EXPECT_EQ(p.counters().garbage_bytes, 21u);
  expect_accounting(p, 21);
}

TEST(Parser, FindsFramesHiddenInsideAFalseStart) {
  // a false v2 header claiming a 40-byte HEARTBEAT swallows two real frames;
  // its CRC fails and the rescan from the byte after its STX finds both
  std::vector<std::uint8_t> bytes = {0xFD, 40, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00};
  append(bytes, from_hex(kHeartbeatV2));
  append(bytes, from_hex(kHeartbeatV1));
  append(bytes, {0x55, 0x66, 0x77, 0x88, 0x99, 0xAA});  // 10 + 21 + 17 + 6 = 54 >= 52 bytes of the false frame
  Parser p;
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].version, 2);
  EXPECT_EQ(frames[1].version, 1);
  EXPECT_EQ(p.counters().crc_errors, 1u);
  EXPECT_EQ(p.counters().garbage_bytes, 10u + 6u);
  expect_accounting(p, 21 + 17);

  // byte by byte: the byte that completes the false frame releases both frames
  Parser q;
  int got = 0;
  for (std::uint8_t b : bytes) {
    if (q.push(b)) {
      ++got;
      while (q.next()) ++got;
    }
  }
  EXPECT_EQ(got, 2);
}

TEST(Parser, AcceptsZeroLengthAndOverlongV2Payloads) {
  // node-mavlink sends an all-zero HEARTBEAT with len 0
  std::vector<std::uint8_t> zero = {0xFD, 0x00, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00};
  const std::uint16_t crc = frame_crc(zero.data() + 1, 9, Heartbeat::kCrcExtra);
  zero.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  zero.push_back(static_cast<std::uint8_t>(crc >> 8));
  // a HEARTBEAT with 3 bytes more than its max_len (a newer dialect's extensions)
  std::uint8_t longer[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const Frame lf = encode_frame(RawMessageSpec{0, Heartbeat::kCrcExtra, 9}, longer, 12, 1, 1, 0);
  auto bytes = zero;
  append(bytes, bytes_of(lf));
  Parser p;
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].payload_len, 0);
  EXPECT_TRUE(frames[0].crc_checked);
  const Heartbeat hb = Heartbeat::decode(frames[0].payload(), frames[0].payload_len);
  EXPECT_EQ(hb.mavlink_version, 0);
  EXPECT_EQ(frames[1].payload_len, 12);
  EXPECT_TRUE(frames[1].crc_checked);
}

TEST(Parser, UnknownMsgidPassesThroughUnchecked) {
  const std::uint8_t payload[] = {1, 2, 3, 4};
  const Frame u = encode_frame(RawMessageSpec{0x123456, 99, 4}, payload, 4, 3, 4, 5);
  Parser p;
  const auto frames = parse_all(p, bytes_of(u));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_FALSE(frames[0].crc_checked);
  EXPECT_EQ(frames[0].msgid, 0x123456u);
  EXPECT_EQ(bytes_of(frames[0]), bytes_of(u));
  EXPECT_EQ(p.counters().unknown_msgid, 1u);

  Parser strict(Parser::Config{.accept_unknown_msgid = false});
  EXPECT_TRUE(parse_all(strict, bytes_of(u)).empty());
  EXPECT_GE(strict.counters().unknown_msgid, 1u);
}

TEST(Parser, RejectsUnknownIncompatFlags) {
  // a valid-CRC frame with incompat flag 0x02, which no one has defined
  std::vector<std::uint8_t> f = {0xFD, 0x01, 0x02, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00, 0x05};
  const std::uint16_t crc = frame_crc(f.data() + 1, 10, Heartbeat::kCrcExtra);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  append(f, from_hex(kHeartbeatV2));
  Parser p;
  const auto frames = parse_all(p, f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].raw_len, 21);
  EXPECT_EQ(p.counters().incompat_rejected, 1u);
}

TEST(Parser, VerifiesSignaturesWhenAVerifierIsAttached) {
  SigningKey key{secret_from_passphrase("secret"), 1};
  SignatureVerifier verifier({key}, SignatureVerifier::Config{.require_signing = true});
  Parser p;
  p.set_signature_verifier(&verifier);
  auto tampered = from_hex(kSignedHeartbeat);
  tampered.back() ^= 0x01;
  auto bytes = from_hex(kSignedHeartbeat);
  append(bytes, tampered);
  append(bytes, from_hex(kHeartbeatV2));  // unsigned: rejected, signing required
  append(bytes, from_hex(kSignedHeartbeat));  // replay of the first
  const auto frames = parse_all(p, bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(frames[0].is_signed());
  EXPECT_EQ(p.counters().signature_errors, 3u);
  EXPECT_EQ(verifier.counters().accepted, 1u);
  EXPECT_EQ(verifier.counters().bad_signature, 1u);
  EXPECT_EQ(verifier.counters().unsigned_rejected, 1u);
  EXPECT_EQ(verifier.counters().replayed, 1u);
}

TEST(Parser, ResetDropsAPartialFrame) {
  auto bytes = from_hex(kHeartbeatV2);
  Parser p;
  p.feed(bytes.data(), 10, [](const Frame&) { FAIL(); });
  EXPECT_EQ(p.buffered(), 10u);
  p.reset();
  EXPECT_EQ(p.buffered(), 0u);
  EXPECT_EQ(p.counters().garbage_bytes, 10u);
  EXPECT_EQ(parse_all(p, bytes).size(), 1u);
}

TEST(Parser, ManyFramesInArbitraryChunks) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 300; ++i) {
    HilSensor s;
    s.time_usec = static_cast<std::uint64_t>(i) * 4000;
    s.xacc = 0.1f * static_cast<float>(i);
    s.zacc = -9.81f;
    s.fields_updated = 0x1FFF;
    append(stream, bytes_of(pack(s, 1, 1, static_cast<std::uint8_t>(i), i % 3 == 0 ? 1 : 2)));
  }
  Parser p;
  std::size_t pos = 0, chunk = 1, n = 0;
  std::uint64_t last_t = 0;
  while (pos < stream.size()) {
    const std::size_t k = std::min(chunk, stream.size() - pos);
    p.feed(stream.data() + pos, k, [&](const Frame& f) {
      const HilSensor s = HilSensor::decode(f.payload(), f.payload_len);
      if (n > 0) {
        EXPECT_EQ(s.time_usec, last_t + 4000);
      }
      last_t = s.time_usec;
      ++n;
    });
    pos += k;
    chunk = chunk * 7 % 301 + 1;
  }
  EXPECT_EQ(n, 300u);
  EXPECT_EQ(p.counters().garbage_bytes, 0u);
  EXPECT_EQ(p.buffered(), 0u);
}

}  // namespace
}  // namespace hilsim::mavlink
