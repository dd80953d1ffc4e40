#pragma once
// MAVLink 2 signing on a router link (a ground station's, a companion's):
// frames that come in must carry a valid, fresh signature made with the
// link's key (unsigned ones are rejected and counted, when required), and,
// when asked, frames the router sends out on the link are signed with it.
// Frames on the other links are never touched.
//
//   signing: {key_file: gcs.key, require: true, sign_outgoing: true, link_id: 1}
//
// The key file must be readable by its owner only (mode 0600 or stricter: a
// key is a password). It holds one line: 64 hex digits are the 32-byte
// secret itself; any other text is a passphrase whose SHA-256 is the secret,
// as QGroundControl, MAVProxy (`signing setup PASSPHRASE`), Mission Planner
// and node-mavlink derive it.
//
// Thread safety: load_signing_key is a free function; a LinkSigning belongs
// to the router's thread.

#include <cstdint>
#include <memory>
#include <string>

#include "mavlink/frame.h"
#include "mavlink/signing.h"

namespace hilsim::router {

struct SigningConfig {
  std::string key_file;  // empty: no signing on this link
  bool require = true;  // reject unsigned frames coming in
  bool sign_outgoing = false;  // sign what the router sends out on the link
  std::uint8_t link_id = 0;  // in the signatures this end makes
  bool any() const { return !key_file.empty(); }
};

// throws std::runtime_error naming the file: missing, not a regular file,
// readable or writable by group or others, empty
mavlink::SigningKey load_signing_key(const std::string& path, std::uint8_t link_id);

struct SigningCounters {
  std::uint64_t signed_out = 0;  // frames signed on their way out
  std::uint64_t unsignable = 0;  // MAVLink 1 frames (or unknown ids) that cannot be signed: not sent
};

class LinkSigning {
 public:
  explicit LinkSigning(const SigningConfig& config);  // loads the key; throws as load_signing_key

  // for the link's parser (Parser::set_signature_verifier); call
  // advance_time() with the wall clock before feeding it
  mavlink::SignatureVerifier& verifier() { return *verifier_; }
  const mavlink::SignatureVerifier& verifier() const { return *verifier_; }
  void advance_time(std::uint64_t unix_us);
  // a signed copy of an outgoing frame in `out`; false when it cannot be signed
  bool sign(const mavlink::Frame& frame, std::uint64_t unix_us, mavlink::Frame& out);

  const SigningConfig& config() const { return config_; }
  const SigningCounters& counters() const { return counters_; }

 private:
  SigningConfig config_;
  std::unique_ptr<mavlink::SignatureVerifier> verifier_;
  mavlink::FrameSigner signer_;
  std::uint64_t last_timestamp_ = 0;
  SigningCounters counters_;
};

}  // namespace hilsim::router
