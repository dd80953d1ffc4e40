#include "mavlink/parser.h"

#include <algorithm>
#include <cstring>

#include "mavlink/crc.h"
#include "mavlink/message_table.h"
#include "mavlink/signing.h"

namespace hilsim::mavlink {

std::size_t Parser::append(const std::uint8_t* data, std::size_t n) {
  if (tail_ == kWindowSize) {
    // move the unparsed rest (less than one frame after extract() said "need
    // more") to the front of the window
    const std::size_t rest = tail_ - head_;
    std::memmove(buf_, buf_ + head_, rest);
    head_ = 0;
    tail_ = rest;
  }
  const std::size_t k = std::min(n, kWindowSize - tail_);
  std::memcpy(buf_ + tail_, data, k);
  tail_ += k;
  counters_.bytes += k;
  return k;
}

void Parser::consume(std::size_t n) {
  head_ += n;
  if (head_ == tail_) head_ = tail_ = 0;
}

void Parser::discard(std::size_t n) {
  counters_.garbage_bytes += n;
  consume(n);
}

void Parser::reset() { discard(tail_ - head_); }

bool Parser::extract() {
  for (;;) {
    // hunt for a start byte
    std::size_t skip = head_;
    while (skip < tail_ && buf_[skip] != kStxV2 && buf_[skip] != kStxV1) ++skip;
    if (skip > head_) discard(skip - head_);
    const std::uint8_t* c = buf_ + head_;  // the candidate
    const std::size_t avail = tail_ - head_;

    // enough header to know the frame's length?
    const bool v2 = avail > 0 && c[0] == kStxV2;
    if (avail < (v2 ? 3u : 2u)) return false;
    const std::size_t payload_len = c[1];
    std::uint8_t incompat = 0;
    if (v2) {
      incompat = c[2];
      if ((incompat & ~kKnownIncompatFlags) != 0) {
        ++counters_.incompat_rejected;
        discard(1);
        continue;
      }
    }
    const std::size_t header_len = v2 ? kHeaderLenV2 : kHeaderLenV1;
    const bool is_signed = (incompat & kIncompatFlagSigned) != 0;
    const std::size_t total = header_len + payload_len + kChecksumLen + (is_signed ? kSignatureLen : 0);
    if (avail < total) return false;

    // checksum with the message's crc_extra; unknown ids cannot be checked
    const std::uint32_t msgid = v2 ? static_cast<std::uint32_t>(c[7] | (c[8] << 8) | (c[9] << 16)) : c[5];
    const MessageInfo* info = message_info(msgid);
    if (info != nullptr) {
      const std::uint16_t wire_crc =
          static_cast<std::uint16_t>(c[header_len + payload_len] | (c[header_len + payload_len + 1] << 8));
      if (frame_crc(c + 1, header_len - 1 + payload_len, info->crc_extra) != wire_crc) {
        ++counters_.crc_errors;
        discard(1);
        continue;
      }
    } else {
      ++counters_.unknown_msgid;
      if (!config_.accept_unknown_msgid) {
        discard(1);
        continue;
      }
    }

    // decode the header into the output frame
    std::memcpy(frame_.raw.data(), c, total);
    frame_.raw_len = static_cast<std::uint16_t>(total);
    frame_.version = v2 ? 2 : 1;
    frame_.incompat_flags = incompat;
    frame_.compat_flags = v2 ? c[3] : 0;
    frame_.seq = v2 ? c[4] : c[2];
    frame_.sysid = v2 ? c[5] : c[3];
    frame_.compid = v2 ? c[6] : c[4];
    frame_.msgid = msgid;
    frame_.payload_len = static_cast<std::uint8_t>(payload_len);
    frame_.crc_checked = info != nullptr;

    if (verifier_ != nullptr && !is_accepted(verifier_->check(frame_))) {
      // a well-formed frame that fails authentication is dropped whole
      ++counters_.signature_errors;
      discard(total);
      continue;
    }

    consume(total);
    ++counters_.frames_ok;
    return true;
  }
}

}  // namespace hilsim::mavlink
