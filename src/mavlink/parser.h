#pragma once
// Incremental MAVLink 1/2 stream parser.
//
// Input: bytes in any chunking (feed) or one at a time (push). Output: whole
// frames, each with its raw bytes for unchanged forwarding.
//   - CRC-16/MCRF4XX with the message's crc_extra from the message table.
//   - v2 frames of any payload length 0..255 are accepted (shorter than
//     min_len: the decoder zero-fills; longer than max_len: CRC over the wire bytes).
//   - unknown msgid: passed through with crc_checked = false (counted), unless
//     Config::accept_unknown_msgid is false (then dropped like a bad CRC).
//   - unknown incompat_flags bits: dropped and counted.
//   - with a SignatureVerifier attached, signed frames must verify (and
//     unsigned ones are dropped if it requires signing); failures are counted.
// Resynchronisation: a candidate that fails (bad CRC, bad flags, bad
// signature) gives up only its STX byte; scanning resumes at the next byte, so a
// real frame hidden inside a false start is still found. Bytes that end up in
// no delivered frame are counted in garbage_bytes, so at any time
//   bytes == sum of delivered raw_len + garbage_bytes + buffered().
//
// Hot path: no allocation, no virtual call. Bytes are copied once into a
// fixed 4 KiB window (compacted when full); a candidate frame never needs more
// than kMaxFrameSize of it.
// Thread safety: one parser per byte stream, single-threaded.

#include <cstddef>
#include <cstdint>
#include <utility>

#include "mavlink/frame.h"
#include "mavlink/sequence_tracker.h"

namespace hilsim::mavlink {

class SignatureVerifier;

struct ParserCounters {
  std::uint64_t frames_ok = 0;  // frames delivered (including unknown msgid)
  std::uint64_t bytes = 0;  // bytes given to the parser
  std::uint64_t crc_errors = 0;  // candidates with a known msgid and a wrong CRC
  std::uint64_t incompat_rejected = 0;  // v2 candidates with unknown incompat_flags bits
  std::uint64_t garbage_bytes = 0;  // bytes not part of any delivered frame
  std::uint64_t unknown_msgid = 0;  // delivered (or dropped, see Config) without a CRC check
  std::uint64_t signature_errors = 0;  // dropped by the SignatureVerifier
};

class Parser {
 public:
  struct Config {
    bool accept_unknown_msgid = true;  // a router forwards them; an endpoint may not want them
  };

  Parser() = default;
  explicit Parser(Config config) : config_(config) {}

  // Non-owning; nullptr (default) disables signature checks. The verifier must outlive the parser.
  void set_signature_verifier(SignatureVerifier* verifier) { verifier_ = verifier; }

  // Parses n bytes, calling on_frame(const Frame&) for each complete frame in order.
  template <class F>
  void feed(const std::uint8_t* data, std::size_t n, F&& on_frame) {
    while (n > 0) {
      const std::size_t k = append(data, n);
      data += k;
      n -= k;
      while (extract()) on_frame(static_cast<const Frame&>(frame_));
    }
  }

  // Appends one byte; true when frame() holds a newly completed frame. After a
  // resync one byte can complete more than one frame: then call next() until it
  // returns false to collect the others (feed() does this by itself).
  bool push(std::uint8_t byte) {
    append(&byte, 1);
    return extract();
  }
  bool next() { return extract(); }

  // the last delivered frame; valid until the next push/next/feed
  const Frame& frame() const { return frame_; }

  const ParserCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = ParserCounters{}; }
  // drops buffered bytes (counted as garbage) and starts hunting for an STX again
  void reset();
  // bytes held for an incomplete candidate frame
  std::size_t buffered() const { return tail_ - head_; }

 private:
  std::size_t append(const std::uint8_t* data, std::size_t n);
  bool extract();
  void discard(std::size_t n);
  void consume(std::size_t n);

  static constexpr std::size_t kWindowSize = 4096;

  Config config_{};
  SignatureVerifier* verifier_ = nullptr;
  std::uint8_t buf_[kWindowSize]{};
  std::size_t head_ = 0;  // first unparsed byte
  std::size_t tail_ = 0;  // one past the last byte received
  Frame frame_{};
  ParserCounters counters_{};
};

}  // namespace hilsim::mavlink
