#pragma once
// TxQueue: bounded FIFO of whole frames waiting to be written, backed by
// one preallocated byte ring and one ring of frame lengths. Frames lie
// back-to-back in the byte ring (possibly wrapping), so everything queued is
// at most two iovecs. push() never allocates and never splits: a frame is
// accepted whole or refused.
//
// Stream writers use peek_bytes()/consume_bytes(): a partial write advances
// an offset inside the front frame, so the unsent rest of a started frame
// stays at the front until it is done. Datagram writers use
// peek_front()/pop().
//
// Thread safety: none; one thread (the reactor's).

#include <sys/uio.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hilsim::io {

class TxQueue {
 public:
  // max_frames and max_bytes may be 0 (a queue that refuses everything)
  TxQueue(std::size_t max_frames, std::size_t max_bytes);

  // false when the frame does not fit (frames or bytes), or len == 0
  bool push(const std::uint8_t* frame, std::size_t len);

  bool empty() const { return frames_ == 0; }
  std::size_t frames() const { return frames_; }
  // bytes still to write (queued bytes minus what was written of the front frame)
  std::size_t pending_bytes() const { return used_bytes_ - front_offset_; }
  std::size_t max_frames() const { return lengths_.size(); }
  std::size_t max_bytes() const { return bytes_.size(); }
  // bytes of the front frame already written (stream use)
  std::size_t front_offset() const { return front_offset_; }

  // stream use: all unsent bytes as up to two iovecs; returns their count (0 if empty)
  int peek_bytes(iovec out[2]) const;
  // stream use: n bytes were written; pops finished frames, returns how many
  std::size_t consume_bytes(std::size_t n);

  // datagram use: the whole front frame as up to two iovecs (0 if empty)
  int peek_front(iovec out[2]) const;
  std::size_t front_length() const;
  void pop();
  // datagram use, batched: up to max frames from the front, frame i as
  // counts[i] (1 or 2) iovecs at iov[2 * i]; returns how many frames
  std::size_t peek_frames(iovec* iov, int* counts, std::size_t max) const;

  // drop everything; returns the number of frames dropped
  std::size_t clear();

 private:
  int spans(std::size_t start, std::size_t len, iovec out[2]) const;

  std::vector<std::uint8_t> bytes_;
  std::vector<std::uint32_t> lengths_;
  std::size_t head_byte_ = 0;  // start of the front frame in bytes_
  std::size_t used_bytes_ = 0;  // bytes of all queued frames
  std::size_t head_frame_ = 0;  // index of the front frame in lengths_
  std::size_t frames_ = 0;
  std::size_t front_offset_ = 0;
};

}  // namespace hilsim::io
