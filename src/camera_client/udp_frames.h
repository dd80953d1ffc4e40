#pragma once
// Camera frames over UDP to another machine: each frame (header + pixels,
// frame_format.h) is cut into chunks of at most 1400 bytes, each datagram
// a 24-byte chunk header — magic 0x4B435348 ("HSCK"), version u16 (1),
// camera u16, frame id u64, chunk u16, chunks u16, frame bytes u32 — and
// its bytes. The receiver reassembles one frame per camera; a newer frame
// id abandons an incomplete older one (counted as lost), so a lost chunk
// drops only its frame. Nothing is retransmitted. The receiver keeps
// partial frames for at most kMaxCameras camera ids, each at most
// kMaxFrameBytes, together at most kMaxPartialBytes: a datagram past those
// is counted bad and dropped, so forged datagrams cannot grow its memory.
//
// Thread safety: none; one thread per sender or receiver.

#include <netinet/in.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "camera_client/frame_format.h"

namespace hilsim::camera {

inline constexpr std::size_t kChunkHeaderSize = 24;
inline constexpr std::size_t kChunkPayload = 1400 - kChunkHeaderSize;
inline constexpr std::size_t kMaxCameras = 16;  // per receiver
inline constexpr std::uint32_t kMaxFrameBytes = 64u << 20;  // 4K float depth fits
inline constexpr std::size_t kMaxPartialBytes = 2 * std::size_t{kMaxFrameBytes};

class UdpFrameSender {
 public:
  // to HOST:PORT; throws std::runtime_error naming the address
  UdpFrameSender(const std::string& host, std::uint16_t port);
  ~UdpFrameSender();
  UdpFrameSender(const UdpFrameSender&) = delete;
  UdpFrameSender& operator=(const UdpFrameSender&) = delete;
  // all chunks, batched (sendmmsg); false when any could not be sent
  bool send(const FrameHeader& header, const std::uint8_t* payload);
  std::uint64_t datagrams() const { return datagrams_; }
  std::uint64_t failures() const { return failures_; }

 private:
  int fd_ = -1;
  std::vector<std::uint8_t> buf_;
  std::uint64_t datagrams_ = 0, failures_ = 0;
};

class UdpFrameReceiver {
 public:
  // binds HOST:PORT (port 0: the OS picks, see port())
  UdpFrameReceiver(const std::string& host, std::uint16_t port);
  ~UdpFrameReceiver();
  UdpFrameReceiver(const UdpFrameReceiver&) = delete;
  UdpFrameReceiver& operator=(const UdpFrameReceiver&) = delete;
  std::uint16_t port() const { return port_; }
  // waits up to timeout_ms for datagrams; true when a whole frame is ready in header/payload
  bool receive(FrameHeader& header, std::vector<std::uint8_t>& payload, int timeout_ms);
  std::uint64_t frames() const { return frames_; }
  std::uint64_t lost_frames() const { return lost_; }
  std::uint64_t bad_datagrams() const { return bad_; }
  // one datagram as received (receive() calls it; tests and the fuzz target
  // feed it directly): true when it completed a frame, now in header/payload
  bool on_datagram(const std::uint8_t* d, std::size_t n, FrameHeader& header, std::vector<std::uint8_t>& payload);
  std::size_t cameras_tracked() const { return partial_.size(); }
  std::size_t partial_bytes() const { return partial_bytes_; }
  // a receiver with no socket, for on_datagram alone
  struct Unbound {};
  explicit UdpFrameReceiver(Unbound) {}

 private:
  struct Partial {
    std::uint64_t frame_id = 0;
    std::uint32_t bytes = 0;
    std::uint16_t chunks = 0, received = 0;
    std::vector<std::uint8_t> data;
    std::vector<bool> have;
  };
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::map<std::uint16_t, Partial> partial_;  // per camera
  std::uint64_t frames_ = 0, lost_ = 0, bad_ = 0;
  std::size_t partial_bytes_ = 0;  // sum of the partial frames' sizes
};

}  // namespace hilsim::camera
