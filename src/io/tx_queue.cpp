#include "io/tx_queue.h"

#include <algorithm>
#include <cstring>

namespace hilsim::io {

TxQueue::TxQueue(std::size_t max_frames, std::size_t max_bytes) : bytes_(max_bytes), lengths_(max_frames) {}

bool TxQueue::push(const std::uint8_t* frame, std::size_t len) {
  if (len == 0 || frames_ == lengths_.size() || len > bytes_.size() - used_bytes_) return false;
  // copy in at the tail, wrapping at the end of the ring
  const std::size_t cap = bytes_.size();
  const std::size_t tail = (head_byte_ + used_bytes_) % cap;
  const std::size_t first = std::min(len, cap - tail);
  std::memcpy(bytes_.data() + tail, frame, first);
  if (first < len) std::memcpy(bytes_.data(), frame + first, len - first);
  lengths_[(head_frame_ + frames_) % lengths_.size()] = static_cast<std::uint32_t>(len);
  used_bytes_ += len;
  ++frames_;
  return true;
}

int TxQueue::spans(std::size_t start, std::size_t len, iovec out[2]) const {
  if (len == 0) return 0;
  const std::size_t cap = bytes_.size();
  const std::size_t first = std::min(len, cap - start);
  out[0].iov_base = const_cast<std::uint8_t*>(bytes_.data() + start);
  out[0].iov_len = first;
  if (first == len) return 1;
  out[1].iov_base = const_cast<std::uint8_t*>(bytes_.data());
  out[1].iov_len = len - first;
  return 2;
}

int TxQueue::peek_bytes(iovec out[2]) const {
  if (frames_ == 0) return 0;
  return spans((head_byte_ + front_offset_) % bytes_.size(), used_bytes_ - front_offset_, out);
}

std::size_t TxQueue::consume_bytes(std::size_t n) {
  std::size_t done = 0;
  n = std::min(n, pending_bytes());
  while (n > 0) {
    const std::size_t rest = front_length() - front_offset_;
    if (n < rest) {
      front_offset_ += n;
      break;
    }
    n -= rest;
    pop();
    ++done;
  }
  return done;
}

int TxQueue::peek_front(iovec out[2]) const {
  if (frames_ == 0) return 0;
  return spans(head_byte_, front_length(), out);
}

std::size_t TxQueue::peek_frames(iovec* iov, int* counts, std::size_t max) const {
  const std::size_t n = std::min(max, frames_);
  std::size_t start = head_byte_;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t len = lengths_[(head_frame_ + i) % lengths_.size()];
    counts[i] = spans(start, len, iov + 2 * i);
    start = (start + len) % bytes_.size();
  }
  return n;
}

std::size_t TxQueue::front_length() const { return frames_ == 0 ? 0 : lengths_[head_frame_]; }

void TxQueue::pop() {
  if (frames_ == 0) return;
  const std::size_t len = lengths_[head_frame_];
  head_byte_ = (head_byte_ + len) % bytes_.size();
  used_bytes_ -= len;
  head_frame_ = (head_frame_ + 1) % lengths_.size();
  --frames_;
  front_offset_ = 0;
  // an empty ring starts over at 0, so small frames stay contiguous
  if (frames_ == 0) {
    head_byte_ = 0;
    head_frame_ = 0;
  }
}

std::size_t TxQueue::clear() {
  const std::size_t dropped = frames_;
  head_byte_ = used_bytes_ = head_frame_ = frames_ = front_offset_ = 0;
  return dropped;
}

}  // namespace hilsim::io
