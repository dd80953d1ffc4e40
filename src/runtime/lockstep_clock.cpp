#include "runtime/lockstep_clock.h"

#include <algorithm>

namespace hilsim::runtime {

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::kWaiting:
      return "waiting";
    case LinkState::kFreeRunning:
      return "free-running";
    case LinkState::kLocked:
      return "locked";
    case LinkState::kStalled:
      return "stalled";
  }
  return "?";
}

void LockstepClock::link_up() { state_ = LinkState::kFreeRunning; }

void LockstepClock::link_down() { state_ = LinkState::kWaiting; }

TimeNs LockstepClock::free_run_period_ns() const {
  // stalled: real time; before the first answer a relaxed pace lets even a
  // slow autopilot answer the message it got
  if (state_ == LinkState::kStalled) return config_.exchange_period_ns;
  return std::max(config_.exchange_period_ns, config_.warmup_period_ns);
}

AnswerVerdict LockstepClock::on_answer(std::uint64_t time_us, TimeNs now_ns) {
  const std::uint64_t window_us =
      state_ == LinkState::kLocked ? 0 : 2 * static_cast<std::uint64_t>(config_.exchange_period_ns / kNsPerUs);
  if (time_us > last_sensor_us_ || time_us + window_us < last_sensor_us_) return AnswerVerdict::kStale;
  AnswerVerdict v = AnswerVerdict::kStep;
  if (state_ != LinkState::kLocked) {
    const bool first = stalls_ == 0 && recoveries_ == 0;
    if (!first) ++recoveries_;
    v = first ? AnswerVerdict::kEngaged : AnswerVerdict::kResumed;
    state_ = LinkState::kLocked;
    pace_wall_ns_ = now_ns;
    pace_sim_us_ = last_sensor_us_;
  }
  last_answer_ns_ = now_ns;
  return v;
}

bool LockstepClock::check_stall(TimeNs now_ns, bool exchange_held) {
  if (state_ != LinkState::kLocked || exchange_held) return false;
  if (now_ns - last_answer_ns_ <= config_.stall_timeout_ns) return false;
  ++stalls_;
  state_ = LinkState::kStalled;
  return true;
}

TimeNs LockstepClock::due_ns(double speed) const {
  if (speed <= 0) return 0;
  const double sim_elapsed_s = static_cast<double>(last_sensor_us_ - pace_sim_us_) * 1e-6;
  return pace_wall_ns_ + s_to_ns(sim_elapsed_s / speed);
}

void LockstepClock::restart_pacing(TimeNs now_ns, bool silence_too) {
  pace_wall_ns_ = now_ns;
  pace_sim_us_ = last_sensor_us_;
  if (silence_too) last_answer_ns_ = now_ns;
}

}  // namespace hilsim::runtime
