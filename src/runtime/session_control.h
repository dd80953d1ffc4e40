#pragma once
// What other threads (the web view's control API, scripts) may change in a
// running vehicle session, and what they may read of it without stopping it.
//
// SessionControl: commands. Written by any thread (atomics, relaxed: each
// field stands alone), read by the session's thread at every exchange, so a
// command acts within one exchange period. Nothing here allocates or locks.
//   pause / step   lockstep only: the session holds the autopilot's answer
//                  and sends no sensors (the autopilot's clock stops too);
//                  step_until_us lets it run to that sim time while paused
//   speed          the lockstep real-time-factor cap (0: unlimited)
//   faults         GPS loss (no HIL_GPS), motors failed (bit i: channel i
//                  stops), sensor white noise times noise_scale, link cut
//                  (nothing sent or read on the autopilot link until the
//                  wall-clock time), a wind gust (request with a sequence
//                  number, applied once at the session's sim time);
//                  fault_requests: the rest of the scenario's fault kinds,
//                  on the session's sim clock
//
// ViewSample: the session's newest state for viewers, published after every
// exchange through a SeqLock (one writer, any readers).

#include <atomic>
#include <cstdint>

#include "common/spsc_queue.h"
#include "common/time.h"
#include "runtime/fault_schedule.h"

namespace hilsim::runtime {

struct SessionControl {
  std::atomic<bool> paused{false};
  std::atomic<std::uint64_t> step_until_us{0};
  std::atomic<double> speed{0.0};
  std::atomic<bool> gps_lost{false};
  std::atomic<std::uint32_t> failed_motors{0};
  std::atomic<float> noise_scale{1.0f};
  std::atomic<TimeNs> link_cut_until_ns{0};  // monotonic wall clock
  // gust: fields first, then the sequence number (release) that makes it new
  std::atomic<float> gust_n{0}, gust_e{0}, gust_d{0}, gust_duration_s{2.0f};
  std::atomic<std::uint32_t> gust_seq{0};
  // any fault of runtime/fault_schedule.h, started at its at_s (< 0: the
  // session's sim time when it takes it); one producer (the control API)
  SpscQueue<FaultSpec> fault_requests{16};
  // a new value ends every active fault, scheduled or requested
  std::atomic<std::uint32_t> clear_faults_seq{0};

  void request_gust(float n_m_s, float e_m_s, float d_m_s, float duration_s) {
    gust_n.store(n_m_s, std::memory_order_relaxed);
    gust_e.store(e_m_s, std::memory_order_relaxed);
    gust_d.store(d_m_s, std::memory_order_relaxed);
    gust_duration_s.store(duration_s, std::memory_order_relaxed);
    gust_seq.fetch_add(1, std::memory_order_release);
  }
};

struct ViewSample {
  std::uint64_t sim_time_us = 0;
  float p_ned_m[3] = {0, 0, 0};
  float v_ned_m_s[3] = {0, 0, 0};
  float q_ned_body[4] = {1, 0, 0, 0};  // w x y z
  float motors[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // the held actuator commands, 0..1
  float wind_ned_m_s[3] = {0, 0, 0};
  bool armed = false;
  bool paused = false;  // held by a pause
  std::uint8_t link_state = 0;  // LinkState
  std::uint64_t impacts = 0;
  // last exchange: actuator received -> sensors sent (-1: none); when the speed cap
  // held the answer, from its release (the cap's wait is deliberate, not latency)
  std::int64_t l_sim_ns = -1;
  std::int64_t t_sns_ns = -1;  // last sensor period (wall)
};

}  // namespace hilsim::runtime
