#pragma once
// LockstepClock: the lockstep synchronization of one vehicle (paper §4,
// Fig. 7) as a pure state machine. It owns no socket, timer or clock: every
// input carries its time, every answer says what to do and when, so the
// vehicle session turns its decisions into steps and reactor timers and the
// tests drive it with a fake clock.
//
//   waiting --link_up--> free-running --answer to the last sensor--> locked
//   locked --no answer within the timeout--> stalled --answer--> locked
//   any --link_down--> waiting
//
// Free-running and stalled: the vehicle steps on a timer so that neither
// side waits for the other (at the warm-up pace before the first lock, at
// real-time pace after a stall). Locked: only the answer to the newest
// sensor message (same time_usec) steps; while not locked, an answer up to
// two exchange periods old also engages (a slow autopilot may lag a tick).
//
// Speed cap (real-time factor `speed`, 0 = none): a locked exchange runs no
// earlier than pace_start_wall + (sim - pace_start_sim) / speed. The
// reference restarts at the first lock, at a new speed and after a pause.
//
// Thread safety: none; the session's thread.

#include <cstdint>

#include "common/time.h"

namespace hilsim::runtime {

enum class LinkState { kWaiting, kFreeRunning, kLocked, kStalled };
const char* to_string(LinkState);

struct LockstepConfig {
  TimeNs exchange_period_ns = 4 * kNsPerMs;
  TimeNs stall_timeout_ns = kNsPerS;  // no answer this long while locked: stalled
  TimeNs warmup_period_ns = 20 * kNsPerMs;  // free-running pace before the first lock
};

enum class AnswerVerdict {
  kStale,  // answers an older sensor message: keep its controls, do not step
  kEngaged,  // first answer: lockstep engaged, step
  kResumed,  // the autopilot answered again after a stall: step
  kStep,  // locked: step
};

class LockstepClock {
 public:
  explicit LockstepClock(const LockstepConfig& config) : config_(config) {}

  LinkState state() const { return state_; }
  // free-running until the first answer
  void link_up();
  void link_down();
  // the period of the free-running timer in the current state
  TimeNs free_run_period_ns() const;

  // the sensor message for sim time time_us went out
  void sensor_sent(std::uint64_t time_us) { last_sensor_us_ = time_us; }
  std::uint64_t last_sensor_us() const { return last_sensor_us_; }

  // an actuator message answering sensor time time_us arrived at now_ns
  AnswerVerdict on_answer(std::uint64_t time_us, TimeNs now_ns);

  // watchdog: true when the autopilot is declared stalled now (locked and
  // silent for the timeout); `exchange_held` (a speed-cap wait or a pause) is
  // the simulator's own doing, not the autopilot's silence
  bool check_stall(TimeNs now_ns, bool exchange_held);

  // speed cap: the earliest wall time of the next locked exchange; nothing
  // before it when speed <= 0
  TimeNs due_ns(double speed) const;
  // pace from (now_ns, the last sensor time); `silence_too` restarts the
  // stall timeout as well (a pause was not the autopilot's silence)
  void restart_pacing(TimeNs now_ns, bool silence_too);

  std::uint64_t stalls() const { return stalls_; }
  std::uint64_t recoveries() const { return recoveries_; }

 private:
  LockstepConfig config_;
  LinkState state_ = LinkState::kWaiting;
  std::uint64_t last_sensor_us_ = 0;
  TimeNs last_answer_ns_ = 0;
  TimeNs pace_wall_ns_ = 0;
  std::uint64_t pace_sim_us_ = 0;
  std::uint64_t stalls_ = 0, recoveries_ = 0;
};

}  // namespace hilsim::runtime
