#pragma once
// The camera frame format shared by hilsim (writer) and companion programs
// (readers): a fixed 256-byte little-endian header, then the pixels.
// docs/protocols/camera.md is the reference.
//
//   offset type   field
//   0      u32    magic 0x46435348 ("HSCF")
//   4      u16    version (1)
//   6      u16    pixel format: 1 RGB8 (3 bytes/px, top row first),
//                 2 DEPTH_F32 (metres along the optical axis, +inf: nothing),
//                 3 DEPTH_U16_MM (millimetres, 0: nothing)
//   8      u16    vehicle index, 10 u16 camera index
//   12     u32    width, 16 u32 height, 20 u32 stride (bytes per row)
//   24     u64    frame id (per camera, from 1)
//   32     i64    sim time ns of the pose the frame shows
//   40     i64    wall time ns when it was rendered (CLOCK_REALTIME)
//   48     f64 x4 fx, fy, cx, cy (pixels)
//   80     f64 x3 vehicle position NED m, 104 f64 x4 vehicle attitude (w, x, y, z)
//   136    f64 x3 camera position NED m,  160 f64 x4 camera attitude (w, x, y, z; camera x = optical axis)
//   192    u32    payload bytes (stride * height)
//   196    char[32] camera name (NUL padded)
//   228    f32 x4 lens distortion k1 k2 p1 p2 (radial-tangential; 0: pinhole)
//   244    reserved (0) to 256
//
// Thread safety: pure functions.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace hilsim::camera {

inline constexpr std::uint32_t kFrameMagic = 0x46435348;
inline constexpr std::uint16_t kFrameVersion = 1;
inline constexpr std::size_t kFrameHeaderSize = 256;

enum class PixelFormat : std::uint16_t { kRgb8 = 1, kDepthF32 = 2, kDepthU16Mm = 3 };
std::size_t bytes_per_pixel(PixelFormat f);

struct FrameHeader {
  PixelFormat format = PixelFormat::kRgb8;
  std::uint16_t vehicle = 0, camera = 0;
  std::uint32_t width = 0, height = 0, stride = 0;
  std::uint64_t frame_id = 0;
  std::int64_t sim_time_ns = 0;
  std::int64_t wall_time_ns = 0;
  std::array<double, 4> intrinsics{};  // fx, fy, cx, cy
  std::array<double, 3> vehicle_p_ned_m{};
  std::array<double, 4> vehicle_q{1, 0, 0, 0};
  std::array<double, 3> camera_p_ned_m{};
  std::array<double, 4> camera_q{1, 0, 0, 0};
  std::uint32_t payload_bytes = 0;
  std::string name;  // <= 31 bytes
  std::array<float, 4> distortion{};  // k1 k2 p1 p2, all 0 for a pinhole
};

void encode_header(const FrameHeader& h, std::uint8_t* out);  // kFrameHeaderSize bytes
// nullopt for another magic or version, or sizes that disagree
std::optional<FrameHeader> decode_header(const std::uint8_t* in, std::size_t len);

// CLOCK_REALTIME, ns (for latency across processes and machines)
std::int64_t wall_clock_ns();

}  // namespace hilsim::camera
