#include "camera_client/frame_format.h"

#include "camera_client/le_bytes.h"

#include <time.h>

#include <bit>
#include <cmath>
#include <cstring>

namespace hilsim::camera {
namespace {

using le::get_u16;
using le::get_u32;
using le::get_u64;
using le::put_u16;
using le::put_u32;
using le::put_u64;

void put_f64(std::uint8_t* p, double v) { put_u64(p, std::bit_cast<std::uint64_t>(v)); }
double get_f64(const std::uint8_t* p) { return std::bit_cast<double>(get_u64(p)); }
void put_f32(std::uint8_t* p, float v) { put_u32(p, std::bit_cast<std::uint32_t>(v)); }
float get_f32(const std::uint8_t* p) { return std::bit_cast<float>(get_u32(p)); }

}  // namespace

std::size_t bytes_per_pixel(PixelFormat f) {
  switch (f) {
    case PixelFormat::kRgb8:
      return 3;
    case PixelFormat::kDepthF32:
      return 4;
    case PixelFormat::kDepthU16Mm:
      return 2;
  }
  return 0;
}

void encode_header(const FrameHeader& h, std::uint8_t* o) {
  std::memset(o, 0, kFrameHeaderSize);
  put_u32(o + 0, kFrameMagic);
  put_u16(o + 4, kFrameVersion);
  put_u16(o + 6, static_cast<std::uint16_t>(h.format));
  put_u16(o + 8, h.vehicle);
  put_u16(o + 10, h.camera);
  put_u32(o + 12, h.width);
  put_u32(o + 16, h.height);
  put_u32(o + 20, h.stride);
  put_u64(o + 24, h.frame_id);
  put_u64(o + 32, static_cast<std::uint64_t>(h.sim_time_ns));
  put_u64(o + 40, static_cast<std::uint64_t>(h.wall_time_ns));
  for (int i = 0; i < 4; ++i) put_f64(o + 48 + 8 * i, h.intrinsics[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) put_f64(o + 80 + 8 * i, h.vehicle_p_ned_m[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 4; ++i) put_f64(o + 104 + 8 * i, h.vehicle_q[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) put_f64(o + 136 + 8 * i, h.camera_p_ned_m[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 4; ++i) put_f64(o + 160 + 8 * i, h.camera_q[static_cast<std::size_t>(i)]);
  put_u32(o + 192, h.payload_bytes);
  std::memcpy(o + 196, h.name.data(), std::min<std::size_t>(h.name.size(), 31));
  for (int i = 0; i < 4; ++i) put_f32(o + 228 + 4 * i, h.distortion[static_cast<std::size_t>(i)]);
}

std::optional<FrameHeader> decode_header(const std::uint8_t* p, std::size_t len) {
  if (len < kFrameHeaderSize || get_u32(p) != kFrameMagic || get_u16(p + 4) != kFrameVersion) return std::nullopt;
  FrameHeader h;
  const std::uint16_t f = get_u16(p + 6);
  if (f < 1 || f > 3) return std::nullopt;
  h.format = static_cast<PixelFormat>(f);
  h.vehicle = get_u16(p + 8);
  h.camera = get_u16(p + 10);
  h.width = get_u32(p + 12);
  h.height = get_u32(p + 16);
  h.stride = get_u32(p + 20);
  h.frame_id = get_u64(p + 24);
  h.sim_time_ns = static_cast<std::int64_t>(get_u64(p + 32));
  h.wall_time_ns = static_cast<std::int64_t>(get_u64(p + 40));
  for (int i = 0; i < 4; ++i) h.intrinsics[static_cast<std::size_t>(i)] = get_f64(p + 48 + 8 * i);
  for (int i = 0; i < 3; ++i) h.vehicle_p_ned_m[static_cast<std::size_t>(i)] = get_f64(p + 80 + 8 * i);
  for (int i = 0; i < 4; ++i) h.vehicle_q[static_cast<std::size_t>(i)] = get_f64(p + 104 + 8 * i);
  for (int i = 0; i < 3; ++i) h.camera_p_ned_m[static_cast<std::size_t>(i)] = get_f64(p + 136 + 8 * i);
  for (int i = 0; i < 4; ++i) h.camera_q[static_cast<std::size_t>(i)] = get_f64(p + 160 + 8 * i);
  h.payload_bytes = get_u32(p + 192);
  char name[32] = {};
  std::memcpy(name, p + 196, 31);
  h.name = name;
  for (int i = 0; i < 4; ++i) h.distortion[static_cast<std::size_t>(i)] = get_f32(p + 228 + 4 * i);
  // sizes must agree: no reader trusts a payload length it cannot check
  if (h.width == 0 || h.height == 0 || h.width > 8192 || h.height > 8192) return std::nullopt;
  if (h.stride < h.width * bytes_per_pixel(h.format)) return std::nullopt;
  if (static_cast<std::uint64_t>(h.stride) * h.height != h.payload_bytes) return std::nullopt;
  return h;
}

std::int64_t wall_clock_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace hilsim::camera
