#include "mavlink/signing.h"

// the SHA256_* functions are marked deprecated in OpenSSL 3 in favour of EVP,
// whose contexts allocate on every init; they remain the allocation-free path
#define OPENSSL_SUPPRESS_DEPRECATED
#include <openssl/sha.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "mavlink/crc.h"
#include "mavlink/message_table.h"

namespace hilsim::mavlink {

// ---------------------------------------------------------------- digest

std::array<std::uint8_t, 32> sha256(std::span<const std::span<const std::uint8_t>> parts) {
  SHA256_CTX ctx;
  bool ok = SHA256_Init(&ctx) == 1;
  for (const auto& part : parts) ok = ok && SHA256_Update(&ctx, part.data(), part.size()) == 1;
  std::array<std::uint8_t, 32> out{};
  ok = ok && SHA256_Final(out.data(), &ctx) == 1;
  if (!ok) throw std::runtime_error("mavlink signing: OpenSSL SHA-256 failed");
  return out;
}

// ---------------------------------------------------------------- helpers

std::array<std::uint8_t, 32> secret_from_passphrase(std::string_view passphrase) {
  const std::span<const std::uint8_t> part(reinterpret_cast<const std::uint8_t*>(passphrase.data()), passphrase.size());
  return sha256(std::span<const std::span<const std::uint8_t>>(&part, 1));
}

std::uint8_t signature_link_id(const Frame& frame) {
  const std::uint8_t* block = frame.signature_block();
  return block ? block[0] : 0;
}

std::uint64_t signature_timestamp(const Frame& frame) {
  const std::uint8_t* block = frame.signature_block();
  if (!block) return 0;
  std::uint64_t ts = 0;
  for (int i = 0; i < 6; ++i) ts |= static_cast<std::uint64_t>(block[1 + i]) << (8 * i);
  return ts;
}

std::array<std::uint8_t, 6> compute_signature(const std::array<std::uint8_t, 32>& secret,
                                              const std::uint8_t* frame_bytes, std::size_t n, std::uint8_t link_id,
                                              std::uint64_t timestamp) {
  std::array<std::uint8_t, 7> tail{};
  tail[0] = link_id;
  for (int i = 0; i < 6; ++i) tail[1 + i] = static_cast<std::uint8_t>(timestamp >> (8 * i));
  const std::span<const std::uint8_t> parts[] = {secret, {frame_bytes, n}, tail};
  const auto hash = sha256(parts);
  std::array<std::uint8_t, 6> sig{};
  std::copy_n(hash.begin(), sig.size(), sig.begin());
  return sig;
}

void append_signature(Frame& frame, const SigningKey& key, std::uint64_t timestamp) {
  if (frame.version != 2) throw std::invalid_argument("mavlink signing: only MAVLink 2 frames can be signed");
  if (!frame.is_signed() || (frame.raw[2] & kIncompatFlagSigned) == 0) {
    throw std::invalid_argument("mavlink signing: frame lacks the signed incompat flag");
  }
  if (timestamp > kMaxSigningTimestamp) {
    throw std::invalid_argument("mavlink signing: timestamp " + std::to_string(timestamp) + " does not fit 48 bits");
  }
  const std::size_t n = kHeaderLenV2 + frame.payload_len + kChecksumLen;
  std::uint8_t* block = frame.raw.data() + n;
  block[0] = key.link_id;
  for (int i = 0; i < 6; ++i) block[1 + i] = static_cast<std::uint8_t>(timestamp >> (8 * i));
  const auto sig = compute_signature(key.secret, frame.raw.data(), n, key.link_id, timestamp);
  std::copy(sig.begin(), sig.end(), block + 7);
  frame.raw_len = static_cast<std::uint16_t>(n + kSignatureLen);
}

void FrameSigner::sign(Frame& frame, std::uint64_t timestamp) const {
  if (frame.version != 2) throw std::invalid_argument("mavlink signing: only MAVLink 2 frames can be signed");
  const MessageInfo* info = message_info(frame.msgid);
  if (info == nullptr) {
    throw std::invalid_argument("mavlink signing: msgid " + std::to_string(frame.msgid) +
                                " is not in the message table, cannot recompute its CRC");
  }
  // the signed flag is covered by the CRC, so set it first and recompute
  frame.incompat_flags |= kIncompatFlagSigned;
  frame.raw[2] = frame.incompat_flags;
  const std::size_t crc_at = kHeaderLenV2 + frame.payload_len;
  const std::uint16_t crc = frame_crc(frame.raw.data() + 1, crc_at - 1, info->crc_extra);
  frame.raw[crc_at] = static_cast<std::uint8_t>(crc & 0xFF);
  frame.raw[crc_at + 1] = static_cast<std::uint8_t>(crc >> 8);
  frame.crc_checked = true;
  append_signature(frame, key_, timestamp);
}

void sign_frame(Frame& frame, const SigningKey& key, std::uint64_t timestamp) {
  FrameSigner signer(key);
  signer.sign(frame, timestamp);
}

// ---------------------------------------------------------------- verifier

const char* to_string(SignatureVerdict verdict) {
  switch (verdict) {
    case SignatureVerdict::kAccepted:
      return "accepted";
    case SignatureVerdict::kUnsignedAccepted:
      return "unsigned accepted";
    case SignatureVerdict::kBadSignature:
      return "bad signature";
    case SignatureVerdict::kReplayed:
      return "replayed or stale timestamp";
    case SignatureVerdict::kUnsignedRejected:
      return "unsigned frame rejected";
    case SignatureVerdict::kStreamsFull:
      return "stream table full";
  }
  return "unknown";
}

SignatureVerifier::SignatureVerifier(std::vector<SigningKey> keys) : SignatureVerifier(std::move(keys), Config{}) {}

SignatureVerifier::SignatureVerifier(std::vector<SigningKey> keys, Config config)
    : keys_(std::move(keys)), config_(config) {
  if (config_.max_streams == 0) throw std::invalid_argument("mavlink SignatureVerifier: max_streams must be > 0");
  std::size_t capacity = 1;
  while (capacity < 2 * config_.max_streams) capacity <<= 1;  // load factor <= 1/2
  streams_.assign(capacity, Stream{});
}

SignatureVerifier::~SignatureVerifier() = default;

void SignatureVerifier::advance_time(std::uint64_t timestamp) { newest_ = std::max(newest_, timestamp); }

bool SignatureVerifier::signature_matches(const Frame& frame) {
  const std::uint8_t* block = frame.signature_block();
  const std::size_t n = kHeaderLenV2 + frame.payload_len + kChecksumLen;
  const std::uint8_t link_id = block[0];
  const std::uint64_t ts = signature_timestamp(frame);
  auto try_key = [&](const SigningKey& key) {
    const auto sig = compute_signature(key.secret, frame.raw.data(), n, link_id, ts);
    return std::equal(sig.begin(), sig.end(), block + 7);
  };
  // keys registered for this link first, then the others
  for (const SigningKey& key : keys_) {
    if (key.link_id == link_id && try_key(key)) return true;
  }
  for (const SigningKey& key : keys_) {
    if (key.link_id != link_id && try_key(key)) return true;
  }
  return false;
}

SignatureVerifier::Stream* SignatureVerifier::find(std::uint32_t key) {
  const std::size_t mask = streams_.size() - 1;
  for (std::size_t i = (static_cast<std::size_t>(key) * 2654435761u) & mask;; i = (i + 1) & mask) {
    if (streams_[i].key == key) return &streams_[i];
    if (streams_[i].key == 0) return nullptr;
  }
}

SignatureVerifier::Stream* SignatureVerifier::insert(std::uint32_t key) {
  if (stream_count_ >= config_.max_streams) return nullptr;
  const std::size_t mask = streams_.size() - 1;
  std::size_t i = (static_cast<std::size_t>(key) * 2654435761u) & mask;
  while (streams_[i].key != 0) i = (i + 1) & mask;
  streams_[i].key = key;
  ++stream_count_;
  return &streams_[i];
}

SignatureVerdict SignatureVerifier::check(const Frame& frame) {
  if (!frame.is_signed()) {
    if (config_.require_signing) {
      ++counters_.unsigned_rejected;
      return SignatureVerdict::kUnsignedRejected;
    }
    ++counters_.unsigned_accepted;
    return SignatureVerdict::kUnsignedAccepted;
  }
  if (!signature_matches(frame)) {
    ++counters_.bad_signature;
    return SignatureVerdict::kBadSignature;
  }
  const std::uint64_t ts = signature_timestamp(frame);
  const std::uint32_t key = ((static_cast<std::uint32_t>(signature_link_id(frame)) << 16) |
                             (static_cast<std::uint32_t>(frame.sysid) << 8) | frame.compid) +
                            1;
  Stream* stream = find(key);
  if (stream == nullptr) {
    // a new stream may start at most one minute behind the newest known time
    if (ts + kNewStreamWindow < newest_) {
      ++counters_.replayed;
      return SignatureVerdict::kReplayed;
    }
    stream = insert(key);
    if (stream == nullptr) {
      ++counters_.streams_full;
      return SignatureVerdict::kStreamsFull;
    }
  } else if (ts <= stream->last_timestamp) {
    ++counters_.replayed;
    return SignatureVerdict::kReplayed;
  }
  stream->last_timestamp = ts;
  newest_ = std::max(newest_, ts);
  ++counters_.accepted;
  return SignatureVerdict::kAccepted;
}

}  // namespace hilsim::mavlink
