#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "camera_client/frame_format.h"
#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"

namespace hilsim::camera {
namespace {

FrameHeader rgb_header(std::uint64_t id, std::uint32_t w = 64, std::uint32_t h = 48) {
  FrameHeader f;
  f.format = PixelFormat::kRgb8;
  f.width = w;
  f.height = h;
  f.stride = w * 3;
  f.payload_bytes = f.stride * h;
  f.frame_id = id;
  f.sim_time_ns = static_cast<std::int64_t>(id) * 66666667;
  f.intrinsics = {415.7, 415.7, 32, 24};
  f.vehicle_p_ned_m = {1, 2, -3};
  f.name = "down";
  return f;
}

std::vector<std::uint8_t> pixels(const FrameHeader& h, std::uint8_t seed) {
  std::vector<std::uint8_t> p(h.payload_bytes);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(i * 31 + seed);
  return p;
}

TEST(CameraFrame, HeaderRoundTripsAndBadSizesAreRefused) {
  const FrameHeader h = rgb_header(7);
  std::uint8_t buf[kFrameHeaderSize];
  encode_header(h, buf);
  const auto d = decode_header(buf, sizeof buf);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->frame_id, 7u);
  EXPECT_EQ(d->name, "down");
  EXPECT_EQ(d->vehicle_p_ned_m[2], -3.0);
  EXPECT_EQ(d->intrinsics[0], 415.7);
  FrameHeader bad = h;
  bad.payload_bytes += 1;  // disagrees with stride x height
  encode_header(bad, buf);
  EXPECT_FALSE(decode_header(buf, sizeof buf));
  buf[0] = 'X';
  EXPECT_FALSE(decode_header(buf, sizeof buf));
}

TEST(CameraShm, AReaderGetsTheNewestFrameAndCountsWhatItSkipped) {
  const std::string name = "/hilsim-test-" + std::to_string(getpid());
  ShmFrameWriter w(name, 64 * 48 * 3, 4);
  ShmFrameReader r(name);
  FrameHeader got;
  std::vector<std::uint8_t> px;
  EXPECT_FALSE(r.read_newest(got, px)) << "nothing written yet";
  for (std::uint64_t id = 1; id <= 3; ++id) {
    const FrameHeader h = rgb_header(id);
    ASSERT_TRUE(w.write(h, pixels(h, static_cast<std::uint8_t>(id)).data()));
  }
  ASSERT_TRUE(r.read_newest(got, px));
  EXPECT_EQ(got.frame_id, 3u);
  EXPECT_EQ(px, pixels(got, 3));
  EXPECT_FALSE(r.read_newest(got, px)) << "no newer frame";
  for (std::uint64_t id = 4; id <= 9; ++id) {
    const FrameHeader h = rgb_header(id);
    w.write(h, pixels(h, static_cast<std::uint8_t>(id)).data());
  }
  ASSERT_TRUE(r.read_newest(got, px));
  EXPECT_EQ(got.frame_id, 9u);
  EXPECT_EQ(r.skipped(), 5u);
  EXPECT_FALSE(w.write(rgb_header(10, 640, 480), pixels(rgb_header(10, 640, 480), 0).data())) << "too big for a slot";
  EXPECT_THROW(ShmFrameReader("/hilsim-no-such-ring"), std::runtime_error);
}

// a simulator that crashed leaves its ring behind; a reader that opened it must learn
// that the next simulator made a new one (it would otherwise wait on the dead one forever)
TEST(CameraShm, AReaderLearnsWhenItsRingWasReplacedOrRemoved) {
  const std::string name = "/hilsim-test-replaced-" + std::to_string(getpid());
  auto first = std::make_unique<ShmFrameWriter>(name, 64 * 48 * 3, 2);
  ShmFrameReader r(name);
  EXPECT_FALSE(r.replaced());
  ShmFrameWriter second(name, 64 * 48 * 3, 2);  // replaces the name while the first still maps its ring
  EXPECT_TRUE(r.replaced());
  ASSERT_TRUE(second.write(rgb_header(7), pixels(rgb_header(7), 7).data()));
  FrameHeader got;
  std::vector<std::uint8_t> px;
  EXPECT_FALSE(r.read_newest(got, px)) << "the old ring gets nothing";
  ShmFrameReader fresh(name);
  EXPECT_FALSE(fresh.replaced());
  ASSERT_TRUE(fresh.read_newest(got, px));
  EXPECT_EQ(got.frame_id, 7u);
  first.reset();  // the name is the second's now: the first must leave it alone
  EXPECT_FALSE(fresh.replaced());
  ASSERT_TRUE(second.write(rgb_header(8), pixels(rgb_header(8), 8).data()));
  ASSERT_TRUE(fresh.read_newest(got, px));
  EXPECT_EQ(got.frame_id, 8u);
}

TEST(CameraShm, AReaderLearnsWhenItsRingIsRemoved) {
  const std::string name = "/hilsim-test-removed-" + std::to_string(getpid());
  auto w = std::make_unique<ShmFrameWriter>(name, 64 * 48 * 3, 2);
  ShmFrameReader r(name);
  w.reset();
  EXPECT_TRUE(r.replaced());
}

TEST(CameraShm, AFastWriterNeverHandsAReaderATornFrame) {
  const std::string name = "/hilsim-test-torn-" + std::to_string(getpid());
  ShmFrameWriter w(name, 64 * 48 * 3, 2);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (std::uint64_t id = 1; !stop; ++id) {
      FrameHeader h = rgb_header(id);
      std::vector<std::uint8_t> p(h.payload_bytes, static_cast<std::uint8_t>(id));
      w.write(h, p.data());
    }
  });
  ShmFrameReader r(name);
  int frames = 0;
  FrameHeader got;
  std::vector<std::uint8_t> px;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (frames < 300 && std::chrono::steady_clock::now() < end) {
    if (!r.read_newest(got, px)) continue;
    ++frames;
    // every byte of a frame is its id's: a torn copy would mix two frames
    const auto v = static_cast<std::uint8_t>(got.frame_id);
    for (auto b : px) ASSERT_EQ(b, v);
  }
  stop = true;
  writer.join();
  EXPECT_GT(frames, 0);
}

TEST(CameraUdp, AFrameIsChunkedAndReassembledAndALostChunkDropsOnlyItsFrame) {
  UdpFrameReceiver rx("127.0.0.1", 0);
  UdpFrameSender tx("127.0.0.1", rx.port());
  const FrameHeader big = rgb_header(1, 640, 480);
  const auto px = pixels(big, 9);
  ASSERT_TRUE(tx.send(big, px.data()));
  EXPECT_EQ(tx.datagrams(), (kFrameHeaderSize + px.size() + kChunkPayload - 1) / kChunkPayload);
  FrameHeader got;
  std::vector<std::uint8_t> out;
  ASSERT_TRUE(rx.receive(got, out, 2000));
  EXPECT_EQ(got.frame_id, 1u);
  EXPECT_EQ(out, px);

  // frame 2 loses its last chunk (hand-made: all chunks but one), frame 3 arrives whole
  {
    UdpFrameReceiver probe("127.0.0.1", 0);
    UdpFrameSender to_probe("127.0.0.1", probe.port());
    // capture frame 2's datagrams by sending them to a socket we read raw
    const int raw = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(raw, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(raw, reinterpret_cast<sockaddr*>(&a), &len);
    UdpFrameSender to_raw("127.0.0.1", ntohs(a.sin_port));
    const FrameHeader f2 = rgb_header(2);
    to_raw.send(f2, pixels(f2, 2).data());
    std::vector<std::vector<std::uint8_t>> dgrams;
    std::uint8_t buf[2048];
    for (std::uint64_t k = 0; k < to_raw.datagrams(); ++k) {
      const ssize_t n = recv(raw, buf, sizeof buf, 0);
      dgrams.emplace_back(buf, buf + n);
    }
    close(raw);
    // forward all but the last chunk to rx
    const int fwd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    dst.sin_port = htons(rx.port());
    for (std::size_t k = 0; k + 1 < dgrams.size(); ++k)
      sendto(fwd, dgrams[k].data(), dgrams[k].size(), 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst);
    close(fwd);
  }
  const FrameHeader f3 = rgb_header(3);
  tx.send(f3, pixels(f3, 3).data());
  ASSERT_TRUE(rx.receive(got, out, 2000));
  EXPECT_EQ(got.frame_id, 3u);
  EXPECT_EQ(out, pixels(f3, 3));
  EXPECT_EQ(rx.lost_frames(), 1u);
  EXPECT_EQ(rx.frames(), 2u);
}

// chunk datagrams written by hand, as a forger would
std::vector<std::uint8_t> chunk(std::uint16_t camera, std::uint64_t id, std::uint16_t k, std::uint16_t chunks,
                                std::uint32_t total, std::size_t len) {
  std::vector<std::uint8_t> d(kChunkHeaderSize + len, 0x5A);
  auto put = [&](std::size_t at, std::uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) d[at + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(v >> (8 * b));
  };
  put(0, 0x4B435348u, 4);
  put(4, 1, 2);
  put(6, camera, 2);
  put(8, id, 8);
  put(16, k, 2);
  put(18, chunks, 2);
  put(20, total, 4);
  return d;
}

TEST(CameraUdp, ForgedDatagramsAreCountedAndCannotGrowTheReceiversMemory) {
  UdpFrameReceiver rx{UdpFrameReceiver::Unbound{}};
  FrameHeader h;
  std::vector<std::uint8_t> out;
  // the first chunk of a large frame for each of 1000 camera ids
  const std::uint32_t total = 8u << 20;
  const auto chunks = static_cast<std::uint16_t>((total + kChunkPayload - 1) / kChunkPayload);
  for (std::uint16_t cam = 0; cam < 1000; ++cam) {
    const auto d = chunk(cam, 1, 0, chunks, total, kChunkPayload);
    EXPECT_FALSE(rx.on_datagram(d.data(), d.size(), h, out));
  }
  EXPECT_LE(rx.cameras_tracked(), kMaxCameras);
  EXPECT_LE(rx.partial_bytes(), kMaxPartialBytes);
  EXPECT_EQ(rx.bad_datagrams(), 1000u - kMaxPartialBytes / total);  // past the byte budget: dropped, counted
  // malformed headers: short, wrong magic, wrong version, chunk past the count, size past the limit
  std::vector<std::vector<std::uint8_t>> bad = {std::vector<std::uint8_t>(10, 0), chunk(1, 1, 0, 1, 100, 50)};
  bad.back()[0] ^= 1;
  bad.push_back(chunk(1, 1, 0, 1, 100, 50));
  bad.back()[4] = 2;
  bad.push_back(chunk(1, 1, 3, 2, 2000, 100));
  bad.push_back(chunk(1, 1, 0, 60000, kMaxFrameBytes + 1, kChunkPayload));
  const std::uint64_t before = rx.bad_datagrams();
  for (const auto& d : bad) EXPECT_FALSE(rx.on_datagram(d.data(), d.size(), h, out));
  EXPECT_EQ(rx.bad_datagrams(), before + bad.size());
  EXPECT_EQ(rx.frames(), 0u);
}

}  // namespace
}  // namespace hilsim::camera
