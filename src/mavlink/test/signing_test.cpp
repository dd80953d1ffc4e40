#include "mavlink/signing.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "mavlink/test/test_util.h"

namespace hilsim::mavlink {
namespace {

using testing::to_hex;

const char* kSignedHeartbeat =
    "fd 09 01 00 00 01 01 00 00 00 00 00 00 00 02 0c 01 03 03 ef d5 01 00 e0 6f 9e 75 19 54 d4 28 89 16 70";

Heartbeat vector_heartbeat() {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 1;
  hb.system_status = 3;
  return hb;
}

SigningKey key_of(const char* passphrase, std::uint8_t link_id) {
  return {secret_from_passphrase(passphrase), link_id};
}

TEST(Signing, PassphraseSecretIsSha256) {
  // SHA-256("secret"), as Mission Planner and node-mavlink derive keys
  EXPECT_EQ(to_hex(secret_from_passphrase("secret")),
            "2b b8 0d 53 7b 1d a3 e3 8b d3 03 61 aa 85 56 86 bd e0 ea cd 71 62 fe f6 a2 5f e9 7b f5 27 a2 5b");
}

TEST(Signing, Sha256OfPartsIsTheDigestOfTheirConcatenation) {
  const std::uint8_t a[] = {'a'}, bc[] = {'b', 'c'};
  const std::span<const std::uint8_t> parts[] = {a, bc};
  // FIPS 180-2 example: SHA-256("abc")
  EXPECT_EQ(to_hex(sha256(parts)),
            "ba 78 16 bf 8f 01 cf ea 41 41 40 de 5d ae 22 23 b0 03 61 a3 96 17 7a 9c b4 10 ff 61 f2 00 15 ad");
}

TEST(Signing, TimestampConversion) {
  EXPECT_EQ(signing_timestamp_from_unix_us(1420070400ull * 1000000ull), 0u);
  EXPECT_EQ(signing_timestamp_from_unix_us(1420070400ull * 1000000ull + 25), 2u);
  EXPECT_EQ(signing_timestamp_from_unix_us(1000), 0u);  // before 2015
  EXPECT_EQ(unix_us_from_signing_timestamp(27992960000000ull), 1700000000ull * 1000000ull);
}

TEST(Signing, SignerReproducesTestVectorFromAnUnsignedFrame) {
  Frame f = pack(vector_heartbeat(), 1, 1, 0);
  FrameSigner signer(key_of("secret", 1));
  signer.sign(f, 27992960000000ull);
  EXPECT_EQ(to_hex(f.raw.data(), f.raw_len), kSignedHeartbeat);
  EXPECT_EQ(signature_link_id(f), 1);
  EXPECT_EQ(signature_timestamp(f), 27992960000000ull);
  // re-signing replaces the old signature
  signer.sign(f, 27992960000001ull);
  EXPECT_EQ(f.raw_len, 34);
  EXPECT_EQ(signature_timestamp(f), 27992960000001ull);
}

TEST(Signing, SignerRejectsWhatItCannotSign) {
  FrameSigner signer(key_of("k", 0));
  Frame v1 = pack(vector_heartbeat(), 1, 1, 0, 1);
  EXPECT_THROW(signer.sign(v1, 1), std::invalid_argument);
  const std::uint8_t p[] = {1};
  Frame unknown = encode_frame(RawMessageSpec{777777, 1, 1}, p, 1, 1, 1, 0);
  EXPECT_THROW(signer.sign(unknown, 1), std::invalid_argument);
}

Frame signed_frame(const SigningKey& key, std::uint64_t ts, std::uint8_t sysid = 1, std::uint8_t compid = 1) {
  return pack(vector_heartbeat(), sysid, compid, 0, 2, &key, ts);
}

TEST(SignatureVerifier, AcceptsAnyConfiguredKey) {
  const SigningKey a = key_of("alpha", 1), b = key_of("bravo", 2), c = key_of("charlie", 3);
  SignatureVerifier v({a, b});
  EXPECT_EQ(v.check(signed_frame(a, 100)), SignatureVerdict::kAccepted);
  EXPECT_EQ(v.check(signed_frame(b, 100)), SignatureVerdict::kAccepted);  // other link: its own stream
  EXPECT_EQ(v.check(signed_frame(c, 200)), SignatureVerdict::kBadSignature);
  // a key used on a link other than its own still verifies
  SigningKey b_on_link_9 = b;
  b_on_link_9.link_id = 9;
  EXPECT_EQ(v.check(signed_frame(b_on_link_9, 300)), SignatureVerdict::kAccepted);
  EXPECT_EQ(v.counters().accepted, 3u);
  EXPECT_EQ(v.counters().bad_signature, 1u);
  EXPECT_EQ(v.stream_count(), 3u);
}

TEST(SignatureVerifier, ReplayProtectionPerStream) {
  const SigningKey k = key_of("secret", 1);
  SignatureVerifier v({k});
  EXPECT_EQ(v.check(signed_frame(k, 1000)), SignatureVerdict::kAccepted);
  EXPECT_EQ(v.check(signed_frame(k, 1000)), SignatureVerdict::kReplayed);  // same timestamp
  EXPECT_EQ(v.check(signed_frame(k, 999)), SignatureVerdict::kReplayed);  // older
  EXPECT_EQ(v.check(signed_frame(k, 1001)), SignatureVerdict::kAccepted);
  // another sender on the same link is another stream
  EXPECT_EQ(v.check(signed_frame(k, 500, 2, 1)), SignatureVerdict::kAccepted);
  EXPECT_EQ(v.counters().replayed, 2u);
  EXPECT_EQ(v.newest_timestamp(), 1001u);
}

TEST(SignatureVerifier, NewStreamMustBeWithinOneMinute) {
  const SigningKey k = key_of("secret", 1);
  SignatureVerifier v({k});
  const std::uint64_t now = 27992960000000ull;
  v.advance_time(now);
  EXPECT_EQ(v.check(signed_frame(k, now - 6000001, 1, 1)), SignatureVerdict::kReplayed);
  EXPECT_EQ(v.check(signed_frame(k, now - 6000000, 2, 1)), SignatureVerdict::kAccepted);
  EXPECT_EQ(v.check(signed_frame(k, now - 10, 3, 1)), SignatureVerdict::kAccepted);
  v.advance_time(now - 100);  // time never moves back
  EXPECT_EQ(v.newest_timestamp(), now);
}

TEST(SignatureVerifier, UnsignedPolicyAndStreamLimit) {
  const SigningKey k = key_of("secret", 1);
  SignatureVerifier optional({k});
  EXPECT_EQ(optional.check(pack(vector_heartbeat(), 1, 1, 0)), SignatureVerdict::kUnsignedAccepted);
  SignatureVerifier strict({k}, SignatureVerifier::Config{.require_signing = true, .max_streams = 2});
  EXPECT_EQ(strict.check(pack(vector_heartbeat(), 1, 1, 0)), SignatureVerdict::kUnsignedRejected);
  EXPECT_EQ(strict.check(signed_frame(k, 10, 1)), SignatureVerdict::kAccepted);
  EXPECT_EQ(strict.check(signed_frame(k, 10, 2)), SignatureVerdict::kAccepted);
  EXPECT_EQ(strict.check(signed_frame(k, 10, 3)), SignatureVerdict::kStreamsFull);
  EXPECT_EQ(strict.check(signed_frame(k, 11, 1)), SignatureVerdict::kAccepted);  // known streams go on
  EXPECT_EQ(strict.counters().unsigned_rejected, 1u);
  EXPECT_EQ(strict.counters().streams_full, 1u);
  EXPECT_STREQ(to_string(SignatureVerdict::kReplayed), "replayed or stale timestamp");
}

TEST(SignatureVerifier, TamperedHeaderFailsEvenWithFixedCrc) {
  const SigningKey k = key_of("secret", 1);
  Frame f = signed_frame(k, 42);
  // change sysid and recompute the CRC: the signature still covers the old header
  FrameSigner attacker(key_of("not the key", 1));
  f.sysid = 7;
  f.raw[5] = 7;
  attacker.sign(f, 42);
  SignatureVerifier v({k});
  EXPECT_EQ(v.check(f), SignatureVerdict::kBadSignature);
}

}  // namespace
}  // namespace hilsim::mavlink
