// hilsim-camera: an example companion-side reader of hilsim's camera frames
// (camera_client/). It prints, once a second, the frame rate, the newest
// frame's sim time and size, and the latency from render to here.
//   hilsim-camera shm /hilsim-VEHICLE-CAMERA     frames through shared memory (same machine)
//   hilsim-camera udp HOST:PORT                  frames over UDP (camera `udp:` in the scenario)
//   [--frames N]                                 stop after N frames (exit 0), else run until Ctrl-C
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "camera_client/frame_format.h"
#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"

int main(int argc, char** argv) {
  using namespace hilsim::camera;
  if (argc < 3 || (std::string(argv[1]) != "shm" && std::string(argv[1]) != "udp")) {
    std::fprintf(stderr, "usage: hilsim-camera shm /hilsim-VEHICLE-CAMERA | udp HOST:PORT [--frames N]\n");
    return 2;
  }
  long want = -1;
  if (argc >= 5 && std::string(argv[3]) == "--frames") want = std::atol(argv[4]);
  try {
    std::unique_ptr<ShmFrameReader> shm;
    std::unique_ptr<UdpFrameReceiver> udp;
    const std::string where = argv[2];
    if (std::string(argv[1]) == "shm") {
      shm = std::make_unique<ShmFrameReader>(where);
    } else {
      const auto colon = where.rfind(':');
      if (colon == std::string::npos) throw std::runtime_error("expected HOST:PORT, got '" + where + "'");
      udp = std::make_unique<UdpFrameReceiver>(where.substr(0, colon),
                                               static_cast<std::uint16_t>(std::atoi(where.c_str() + colon + 1)));
    }
    FrameHeader h;
    std::vector<std::uint8_t> px;
    long total = 0, in_second = 0;
    double latency_sum_ms = 0;
    auto next = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (;;) {
      const bool got = shm ? shm->read_newest(h, px) : udp->receive(h, px, 50);
      if (got) {
        ++total;
        ++in_second;
        latency_sum_ms += static_cast<double>(wall_clock_ns() - h.wall_time_ns) / 1e6;
        if (want > 0 && total >= want) {
          std::printf("hilsim-camera: %ld frames, last id %llu at sim %.3f s, %ux%u\n", total,
                      static_cast<unsigned long long>(h.frame_id), static_cast<double>(h.sim_time_ns) / 1e9, h.width,
                      h.height);
          return 0;
        }
      } else if (shm) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (std::chrono::steady_clock::now() >= next) {
        // a quiet second: has the simulator that wrote this ring gone and a new one made its own?
        if (shm && in_second == 0 && shm->replaced()) {
          try {
            shm = std::make_unique<ShmFrameReader>(where);
            std::printf("hilsim-camera: %s was replaced: reading the new ring\n", where.c_str());
          } catch (const std::exception&) {  // gone for now: keep the old one and ask again next second
          }
        }
        std::printf("hilsim-camera: %ld frames/s, '%s' frame %llu at sim %.3f s, %ux%u, delivery %.2f ms mean\n",
                    in_second, h.name.c_str(), static_cast<unsigned long long>(h.frame_id),
                    static_cast<double>(h.sim_time_ns) / 1e9, h.width, h.height,
                    in_second > 0 ? latency_sum_ms / static_cast<double>(in_second) : 0.0);
        std::fflush(stdout);
        in_second = 0;
        latency_sum_ms = 0;
        next += std::chrono::seconds(1);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-camera: error: %s\n", e.what());
    return 1;
  }
}
