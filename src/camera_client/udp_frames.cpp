#include "camera_client/udp_frames.h"

#include "camera_client/le_bytes.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hilsim::camera {
namespace {

constexpr std::uint32_t kChunkMagic = 0x4B435348;

sockaddr_in address(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host == "localhost" ? "127.0.0.1" : host.c_str(), &a.sin_addr) != 1) {
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_INET;
    if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
      throw std::runtime_error("camera: cannot resolve '" + host + "'");
    a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
    freeaddrinfo(res);
  }
  return a;
}

}  // namespace

using le::get_u16;
using le::get_u32;
using le::get_u64;
using le::put_u16;
using le::put_u32;
using le::put_u64;

UdpFrameSender::UdpFrameSender(const std::string& host, std::uint16_t port) {
  const sockaddr_in a = address(host, port);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error("camera: cannot send frames to " + host + ":" + std::to_string(port) + ": " +
                             std::strerror(errno));
  const int sndbuf = 4 << 20;
  setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
}

UdpFrameSender::~UdpFrameSender() {
  if (fd_ >= 0) close(fd_);
}

bool UdpFrameSender::send(const FrameHeader& header, const std::uint8_t* payload) {
  const std::size_t total = kFrameHeaderSize + header.payload_bytes;
  const std::size_t chunks = (total + kChunkPayload - 1) / kChunkPayload;
  if (chunks > 0xFFFF) return false;
  buf_.resize(chunks * (kChunkHeaderSize + kChunkPayload));
  std::uint8_t head[kFrameHeaderSize];
  encode_header(header, head);
  std::vector<mmsghdr> msgs(chunks);
  std::vector<iovec> iov(chunks);
  for (std::size_t c = 0; c < chunks; ++c) {
    std::uint8_t* d = buf_.data() + c * (kChunkHeaderSize + kChunkPayload);
    put_u32(d, kChunkMagic);
    put_u16(d + 4, 1);
    put_u16(d + 6, header.camera);
    put_u64(d + 8, header.frame_id);
    put_u16(d + 16, static_cast<std::uint16_t>(c));
    put_u16(d + 18, static_cast<std::uint16_t>(chunks));
    put_u32(d + 20, static_cast<std::uint32_t>(total));
    const std::size_t off = c * kChunkPayload, len = std::min(kChunkPayload, total - off);
    // the frame's bytes: the header, then the pixels
    for (std::size_t k = 0; k < len;) {
      const std::size_t at = off + k;
      if (at < kFrameHeaderSize) {
        const std::size_t m = std::min(len - k, kFrameHeaderSize - at);
        std::memcpy(d + kChunkHeaderSize + k, head + at, m);
        k += m;
      } else {
        const std::size_t m = len - k;
        std::memcpy(d + kChunkHeaderSize + k, payload + (at - kFrameHeaderSize), m);
        k += m;
      }
    }
    iov[c] = {d, kChunkHeaderSize + len};
    msgs[c] = {};
    msgs[c].msg_hdr.msg_iov = &iov[c];
    msgs[c].msg_hdr.msg_iovlen = 1;
  }
  std::size_t sent = 0;
  while (sent < chunks) {
    const int n = sendmmsg(fd_, msgs.data() + sent, static_cast<unsigned>(chunks - sent), 0);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      ++failures_;
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  datagrams_ += chunks;
  return true;
}

UdpFrameReceiver::UdpFrameReceiver(const std::string& host, std::uint16_t port) {
  const sockaddr_in a = address(host, port);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int rcvbuf = 8 << 20;
  setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  if (fd_ < 0 || bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw std::runtime_error("camera: cannot receive frames on " + host + ":" + std::to_string(port) + ": " +
                             std::strerror(errno));
  sockaddr_in b{};
  socklen_t len = sizeof b;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&b), &len);
  port_ = ntohs(b.sin_port);
}

UdpFrameReceiver::~UdpFrameReceiver() {
  if (fd_ >= 0) close(fd_);
}

bool UdpFrameReceiver::on_datagram(const std::uint8_t* d, std::size_t n, FrameHeader& header,
                                   std::vector<std::uint8_t>& payload) {
  if (n < kChunkHeaderSize || get_u32(d) != kChunkMagic || get_u16(d + 4) != 1) {
    ++bad_;
    return false;
  }
  const std::uint16_t camera = get_u16(d + 6);
  const std::uint64_t id = get_u64(d + 8);
  const std::uint16_t chunk = get_u16(d + 16), chunks = get_u16(d + 18);
  const std::uint32_t total = get_u32(d + 20);
  const std::size_t len = n - kChunkHeaderSize;
  const std::size_t off = static_cast<std::size_t>(chunk) * kChunkPayload;
  if (chunks == 0 || chunk >= chunks || total < kFrameHeaderSize || total > kMaxFrameBytes ||
      (total + kChunkPayload - 1) / kChunkPayload != chunks || off + len > total ||
      (chunk + 1 < chunks && len != kChunkPayload)) {
    ++bad_;
    return false;
  }
  auto it = partial_.find(camera);
  if (it == partial_.end()) {
    if (partial_.size() >= kMaxCameras) {
      ++bad_;
      return false;
    }
    it = partial_.emplace(camera, Partial{}).first;
  }
  Partial& p = it->second;
  if (p.chunks == 0 || id != p.frame_id) {
    if (p.chunks != 0 && id < p.frame_id) return false;  // a straggler of an older frame
    if (partial_bytes_ - p.bytes + total > kMaxPartialBytes) {
      ++bad_;
      return false;
    }
    if (p.chunks != 0 && p.received < p.chunks) ++lost_;  // the older one will never complete
    partial_bytes_ = partial_bytes_ - p.bytes + total;
    p.frame_id = id;
    p.bytes = total;
    p.chunks = chunks;
    p.received = 0;
    p.data.assign(total, 0);
    p.have.assign(chunks, false);
  }
  if (p.bytes != total || p.chunks != chunks) {
    ++bad_;
    return false;
  }
  if (p.have[chunk]) return false;
  std::memcpy(p.data.data() + off, d + kChunkHeaderSize, len);
  p.have[chunk] = true;
  if (++p.received < p.chunks) return false;
  const auto h = decode_header(p.data.data(), p.data.size());
  if (!h || kFrameHeaderSize + h->payload_bytes != p.bytes) {
    ++bad_;
    p.chunks = 0;
    return false;
  }
  header = *h;
  payload.assign(p.data.begin() + kFrameHeaderSize, p.data.end());
  ++frames_;
  return true;
}

bool UdpFrameReceiver::receive(FrameHeader& header, std::vector<std::uint8_t>& payload, int timeout_ms) {
  std::uint8_t buf[2048];
  for (;;) {
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n > 0) {
      if (on_datagram(buf, static_cast<std::size_t>(n), header, payload)) return true;
      continue;
    }
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
  }
}

}  // namespace hilsim::camera
