// libFuzzer target for the MAVLink stream parser (cmake --preset fuzz;
// run: build-fuzz/src/mavlink/mavlink_parser_fuzz -max_total_time=30).
// The input is split into chunks by its first byte so chunk boundaries are
// fuzzed too; every delivered frame is checked for self-consistency, and the
// byte accounting invariant must hold at the end. Signed frames go through a
// verifier so the signing path is exercised as well.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "mavlink/crc.h"
#include "mavlink/frame.h"
#include "mavlink/message_table.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "mavlink/signing.h"

namespace {

using namespace hilsim::mavlink;

void check(bool ok) {
  if (!ok) std::abort();
}

void check_frame(const Frame& f) {
  check(f.version == 1 || f.version == 2);
  check(f.raw_len == f.header_len() + f.payload_len + kChecksumLen + (f.is_signed() ? kSignatureLen : 0));
  check(f.raw_len <= kMaxFrameSize);
  if (const MessageInfo* info = message_info(f.msgid)) {
    check(f.crc_checked);
    check(frame_crc(f.raw.data() + 1, f.header_len() - 1 + f.payload_len, info->crc_extra) == f.checksum());
  }
  // decoding any payload length must be safe
  visit_message(f, [](const auto& msg) { (void)msg; });
  (void)target_system(f);
  (void)target_component(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // a fresh verifier per input keeps runs deterministic
  SignatureVerifier verifier({SigningKey{secret_from_passphrase("fuzz"), 1}},
                             SignatureVerifier::Config{.max_streams = 16});
  Parser parser;
  if (size > 0 && (data[0] & 1)) parser.set_signature_verifier(&verifier);
  std::uint64_t delivered = 0;
  const std::size_t chunk = size > 0 ? 1 + data[0] % 97 : 1;
  for (std::size_t pos = 0; pos < size; pos += chunk) {
    const std::size_t n = pos + chunk <= size ? chunk : size - pos;
    parser.feed(data + pos, n, [&](const Frame& f) {
      check_frame(f);
      delivered += f.raw_len;
    });
  }
  const ParserCounters& c = parser.counters();
  check(c.bytes == size);
  check(c.bytes == delivered + c.garbage_bytes + parser.buffered());
  return 0;
}
