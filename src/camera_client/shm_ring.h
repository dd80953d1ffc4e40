#pragma once
// Camera frames through POSIX shared memory on one machine: a ring of slots
// the simulator writes and any number of companion programs read.
//
// Layout (docs/protocols/camera.md): a 64-byte ring header — magic
// 0x52435348 ("HSCR"), version u16 (1), slots u16, slot_bytes u32 (frame
// header + largest payload), then at offset 16 the writer's frame count
// (an atomic u64) — then `slots` slots, each an atomic u64 sequence (odd
// while the slot is being written) and slot_bytes of frame (header + pixels).
//
// The writer never waits: it overwrites the oldest slot. A reader copies the
// newest complete frame and checks the slot's sequence before and after: a
// frame overwritten while it was copied is dropped, never returned torn. A
// slow reader skips frames; it never slows the writer.
//
// Thread safety: one writer per ring; a reader object per reading thread.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "camera_client/frame_format.h"

namespace hilsim::camera {

class ShmFrameWriter {
 public:
  // creates (or replaces) /dev/shm/NAME; throws std::runtime_error naming it
  ShmFrameWriter(const std::string& name, std::size_t max_payload_bytes, int slots = 4);
  ~ShmFrameWriter();
  ShmFrameWriter(const ShmFrameWriter&) = delete;
  ShmFrameWriter& operator=(const ShmFrameWriter&) = delete;
  // header.payload_bytes bytes of pixels; false when they do not fit a slot
  bool write(const FrameHeader& header, const std::uint8_t* payload);
  const std::string& name() const { return name_; }
  std::uint64_t frames() const;

 private:
  std::string name_;
  std::uint64_t dev_ = 0, ino_ = 0;  // to unlink only our own ring, not a newer writer's
  void* base_ = nullptr;
  std::size_t size_ = 0, slot_bytes_ = 0;
  int slots_ = 0;
};

class ShmFrameReader {
 public:
  // opens an existing ring; throws std::runtime_error naming it
  explicit ShmFrameReader(const std::string& name);
  ~ShmFrameReader();
  ShmFrameReader(const ShmFrameReader&) = delete;
  ShmFrameReader& operator=(const ShmFrameReader&) = delete;
  // the newest complete frame if it is newer than the last one read
  bool read_newest(FrameHeader& header, std::vector<std::uint8_t>& payload);
  std::uint64_t skipped() const { return skipped_; }  // frames written but never read
  std::uint64_t torn() const { return torn_; }  // copies dropped because the writer overtook them
  // true when NAME is gone or now names another ring: the simulator that wrote this one
  // stopped (or crashed, leaving it behind) and a new one made its own. Open a new reader
  // then; this one would wait forever on a ring nobody writes. One shm_open + fstat.
  bool replaced() const;

 private:
  std::string name_;
  std::uint64_t dev_ = 0, ino_ = 0;
  void* base_ = nullptr;
  std::size_t size_ = 0, slot_bytes_ = 0;
  int slots_ = 0;
  std::uint64_t last_count_ = 0, skipped_ = 0, torn_ = 0;
};

}  // namespace hilsim::camera
