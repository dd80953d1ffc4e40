#pragma once
// Navigator: what each flight mode asks of the control cascade, PX4's
// navigator and flight tasks in one place — hold (brake, then hold where
// stopped), takeoff, land (descent speed by height: MPC_LAND_ALT1/2/3),
// return (climb, return, descend, loiter, land), missions (MissionExecutor),
// precision landing (LandingTargetFilter + PrecisionLanding), offboard
// setpoints, and the manual modes (stabilised, altitude, position). It holds
// each mode's state and the yaw setpoint; which mode runs, and when a mode
// may start, is the Commander's.
//
// In: the estimate, home, offboard / landing-target / manual inputs. Out:
// one FlightDemand per control cycle. Hot path: allocates nothing (events
// only on state changes). Thread safety: none.

#include <optional>

#include "autopilot/flight_context.h"
#include "autopilot/mission_executor.h"
#include "autopilot/precision_landing.h"

namespace hilsim::autopilot {

class Estimator;

class Navigator {
 public:
  Navigator(const FlightSettings& settings, const FlightClock& clock, EventQueue& events, const Estimator& estimator,
            const Home& home);

  // one cycle of `mode`; *next_mode is set when the mode has finished (a takeoff reached its height)
  FlightDemand navigate(FlightMode mode, bool landed, double dt, std::optional<FlightMode>* next_mode);
  // the manual modes scale thrust between these (the cascade's limits and hover thrust)
  void set_thrust_range(double thrust_min, double hover_thrust, double thrust_max) {
    thrust_min_ = thrust_min;
    hover_thrust_ = hover_thrust;
    thrust_max_ = thrust_max;
  }

  // mode entry (called by the Commander)
  void on_mode_entered();
  void begin_hold(bool latch_here);
  void begin_land();
  void start_land_here();
  void begin_rtl();
  void begin_takeoff(double target_z_ned_m);
  void begin_precision_land();
  void begin_offboard();
  void begin_manual();
  void hold_at(const Vec3& p_ned_m);
  void reset_yaw(double yaw_rad) { yaw_sp_ = yaw_rad; }

  // inputs
  void on_position_target(const PositionTarget& target);
  void on_landing_target(const LandingTargetInput& target);
  void on_manual(const ManualInput& manual);
  bool offboard_fresh() const {
    return offboard_.valid && clock_.fresh_or_newer(offboard_.rx_us, s_.offboard_timeout_s);
  }
  bool manual_fresh() const { return manual_valid_ && clock_.fresh_or_newer(manual_rx_us_, s_.manual_timeout_s); }

  MissionExecutor& mission() { return mission_; }
  const MissionExecutor& mission() const { return mission_; }
  LandingTargetFilter& target_filter() { return target_filter_; }
  const LandingTargetFilter& target_filter() const { return target_filter_; }
  PrecisionLanding& precision_landing() { return precland_; }
  double yaw_setpoint_rad() const { return yaw_sp_; }

 private:
  enum class RtlPhase { kClimb, kReturn, kDescend, kLoiter, kLand };
  struct Offboard {
    Vec3 p = Vec3::Constant(kNaN), v = Vec3::Constant(kNaN), a = Vec3::Constant(kNaN);
    double yaw = kNaN, yaw_rate = kNaN;
    std::uint64_t rx_us = 0;
    bool valid = false;
  };

  void hold_demand(FlightDemand& d, double dt);
  void land_demand(FlightDemand& d, const Vec3& point, bool goto_first, bool descend, double dt,
                   double descent_scale = 1.0);
  void rtl_demand(FlightDemand& d, double dt);
  void mission_demand(FlightDemand& d, double dt);
  void offboard_demand(FlightDemand& d, double dt);
  void manual_demand(FlightDemand& d, double dt);
  void precland_demand(FlightDemand& d, double dt);
  double descent_speed() const;
  void yaw_towards(double target_yaw, double dt);

  const FlightSettings& s_;
  const FlightClock& clock_;
  EventQueue& events_;
  const Estimator& est_;
  const Home& home_;
  MissionExecutor mission_;
  LandingTargetFilter target_filter_;
  PrecisionLanding precland_;

  // this cycle
  FlightMode mode_ = FlightMode::kHold;
  bool landed_ = true;
  double thrust_min_ = 0.12, hover_thrust_ = 0.5, thrust_max_ = 1.0;

  // the modes' state
  Vec3 hold_point_ = Vec3::Zero();
  bool hold_latched_ = false;
  double hold_speed_ = 5.0;
  double takeoff_target_z_ = 0.0;
  Vec3 takeoff_xy_ = Vec3::Zero();
  double land_hold_z_ = 0.0;
  bool land_descending_ = false;
  RtlPhase rtl_phase_ = RtlPhase::kClimb;
  Vec3 rtl_start_ = Vec3::Zero();
  double rtl_alt_z_ = 0.0;
  double rtl_phase_since_s_ = 0.0;
  NavCommand::Kind nav_kind_prev_ = NavCommand::Kind::kNone;
  int nav_seq_prev_ = -2;
  Offboard offboard_;
  Vec3 offboard_hold_ = Vec3::Zero();
  ManualInput manual_;
  std::uint64_t manual_rx_us_ = 0;
  bool manual_valid_ = false;
  bool manual_xy_latched_ = false, manual_z_latched_ = false;
  double yaw_sp_ = 0.0;
  double yaw_rate_ff_ = 0.0;
};

}  // namespace hilsim::autopilot
