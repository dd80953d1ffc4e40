#pragma once
// MAVLink 2 message signing: a 13-byte block after the CRC holding link_id,
// a 48-bit timestamp (10 us units since 2015-01-01 00:00 UTC) and the first
// 6 bytes of SHA-256(secret[32] + header + payload + crc + link_id + timestamp).
// SHA-256 comes from OpenSSL libcrypto.
//
// No clock is read here: the caller passes every timestamp in.
//
// Thread safety: SignatureVerifier is a single-owner object (stream table);
// FrameSigner holds only its key; the free functions are reentrant.
// Nothing here allocates per frame.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "mavlink/frame.h"

namespace hilsim::mavlink {

struct SigningKey {
  std::array<std::uint8_t, 32> secret{};
  std::uint8_t link_id = 0;  // written into frames this key signs
};

// the 32-byte secret as Mission Planner and node-mavlink derive it: SHA-256(passphrase)
std::array<std::uint8_t, 32> secret_from_passphrase(std::string_view passphrase);

// signing timestamps: 10 us units since 2015-01-01 00:00:00 UTC (Unix 1420070400 s)
inline constexpr std::uint64_t kSigningEpochUnixUs = 1420070400ull * 1000000ull;
inline constexpr std::uint64_t kMaxSigningTimestamp = (1ull << 48) - 1;
// 0 for times before the signing epoch
constexpr std::uint64_t signing_timestamp_from_unix_us(std::uint64_t unix_us) {
  return unix_us <= kSigningEpochUnixUs ? 0 : (unix_us - kSigningEpochUnixUs) / 10;
}
constexpr std::uint64_t unix_us_from_signing_timestamp(std::uint64_t timestamp) {
  return timestamp * 10 + kSigningEpochUnixUs;
}

// fields of the signature block of a signed frame (0 when unsigned)
std::uint8_t signature_link_id(const Frame& frame);
std::uint64_t signature_timestamp(const Frame& frame);

// SHA-256 (OpenSSL libcrypto) of the concatenation of the parts. Uses the
// low-level SHA256_* functions with the state on the stack: no allocation
// (OpenSSL 3's EVP interface allocates a provider context on every init).
std::array<std::uint8_t, 32> sha256(std::span<const std::span<const std::uint8_t>> parts);

// the 6 signature bytes for frame bytes [0, n) (header, payload and CRC of a frame
// whose incompat_flags already has the signed bit) followed by link_id and timestamp
std::array<std::uint8_t, 6> compute_signature(const std::array<std::uint8_t, 32>& secret,
                                              const std::uint8_t* frame_bytes, std::size_t n, std::uint8_t link_id,
                                              std::uint64_t timestamp);

// Appends the signature block to a v2 frame whose signed flag and CRC are
// already in place (raw_len = header + payload + CRC). Throws
// std::invalid_argument for a v1 or unflagged frame or a timestamp >= 2^48.
void append_signature(Frame& frame, const SigningKey& key, std::uint64_t timestamp);

// Signs outgoing v2 frames with one key.
class FrameSigner {
 public:
  explicit FrameSigner(const SigningKey& key) : key_(key) {}
  // Turns an unsigned or signed v2 frame into one signed with this key and
  // `timestamp` (10 us units, < 2^48): sets the signed flag, recomputes the
  // CRC (the msgid must be in the message table) and appends the signature.
  // Throws std::invalid_argument for a v1 frame, an unknown msgid or a timestamp >= 2^48.
  void sign(Frame& frame, std::uint64_t timestamp) const;
  const SigningKey& key() const { return key_; }

 private:
  SigningKey key_;
};

// Same without keeping a FrameSigner.
void sign_frame(Frame& frame, const SigningKey& key, std::uint64_t timestamp);

struct SignatureCounters {
  std::uint64_t accepted = 0;  // signed, valid, fresh
  std::uint64_t unsigned_accepted = 0;  // unsigned while signing is optional
  std::uint64_t bad_signature = 0;  // no key reproduces the signature
  std::uint64_t replayed = 0;  // timestamp not newer than the stream's last, or too old for a new stream
  std::uint64_t unsigned_rejected = 0;  // unsigned while signing is required
  std::uint64_t streams_full = 0;  // a new stream found the stream table full
};

enum class SignatureVerdict : std::uint8_t {
  kAccepted,
  kUnsignedAccepted,
  kBadSignature,
  kReplayed,
  kUnsignedRejected,
  kStreamsFull,
};
const char* to_string(SignatureVerdict verdict);
inline bool is_accepted(SignatureVerdict v) {
  return v == SignatureVerdict::kAccepted || v == SignatureVerdict::kUnsignedAccepted;
}

// Verifies incoming frames against a set of keys with replay protection.
//
// A signed frame passes when some key reproduces its signature (keys whose
// link_id equals the frame's link_id are tried first) and its timestamp is
// newer than the last one accepted on its stream (link_id, sysid, compid).
// A stream seen for the first time must not be more than one minute
// (6,000,000 units) behind the newest timestamp the verifier knows: the
// largest accepted so far or the local time given to advance_time().
// Streams live in a fixed table sized at construction (no allocation later).
class SignatureVerifier {
 public:
  struct Config {
    bool require_signing = false;  // reject unsigned frames
    std::size_t max_streams = 1024;
  };
  static constexpr std::uint64_t kNewStreamWindow = 6000000;  // one minute in 10 us units

  explicit SignatureVerifier(std::vector<SigningKey> keys);
  SignatureVerifier(std::vector<SigningKey> keys, Config config);
  ~SignatureVerifier();
  SignatureVerifier(const SignatureVerifier&) = delete;
  SignatureVerifier& operator=(const SignatureVerifier&) = delete;

  SignatureVerdict check(const Frame& frame);

  // local time in signing units (e.g. signing_timestamp_from_unix_us(now)); only moves forward
  void advance_time(std::uint64_t timestamp);
  std::uint64_t newest_timestamp() const { return newest_; }

  const SignatureCounters& counters() const { return counters_; }
  const Config& config() const { return config_; }
  std::size_t stream_count() const { return stream_count_; }

 private:
  struct Stream {
    std::uint64_t last_timestamp = 0;
    std::uint32_t key = 0;  // (link_id << 16 | sysid << 8 | compid) + 1, 0 = empty slot
  };
  bool signature_matches(const Frame& frame);
  Stream* find(std::uint32_t key);
  Stream* insert(std::uint32_t key);  // nullptr when the table is full

  std::vector<SigningKey> keys_;
  Config config_;
  std::vector<Stream> streams_;  // open addressing, capacity a power of two
  std::size_t stream_count_ = 0;
  std::uint64_t newest_ = 0;
  SignatureCounters counters_;
};

}  // namespace hilsim::mavlink
