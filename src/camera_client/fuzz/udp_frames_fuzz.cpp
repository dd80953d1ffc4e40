// libFuzzer target: datagrams as the camera UDP receiver gets them from the
// network. The input is split into datagrams at each 0xFF 0x00 0xFF marker,
// so one run can build up and abandon partial frames. Must never crash,
// read out of bounds or hold more than its memory bounds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "camera_client/udp_frames.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilsim::camera;
  static UdpFrameReceiver rx{UdpFrameReceiver::Unbound{}};
  FrameHeader header;
  std::vector<std::uint8_t> payload;
  std::size_t start = 0;
  for (std::size_t i = 0; i + 2 < size; ++i) {
    if (data[i] == 0xFF && data[i + 1] == 0x00 && data[i + 2] == 0xFF) {
      rx.on_datagram(data + start, i - start, header, payload);
      start = i + 3;
      i += 2;
    }
  }
  if (start <= size) rx.on_datagram(data + start, size - start, header, payload);
  if (rx.cameras_tracked() > kMaxCameras || rx.partial_bytes() > kMaxPartialBytes) std::abort();
  return 0;
}
