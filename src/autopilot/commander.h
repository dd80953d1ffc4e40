#pragma once
// Commander: PX4's commander for the reference autopilot — arming and its
// pre-arm checks, the flight-mode state machine (which mode may start, and
// what entering it sets up in the Navigator), the failsafes (position lost:
// land; offboard setpoints lost: hold; manual control lost: hold or land),
// the landed state with its takeoff / landing events, auto-disarm, home, and
// the MAV_SYS_STATUS_SENSOR bits.
//
// Commands return a CommandOutcome (MAV_RESULT + the reason for a refusal,
// which the services send as STATUSTEXT). Hot path: update() and failsafes()
// allocate nothing unless an event is queued. Thread safety: none.

#include <cstdint>
#include <string>
#include <vector>

#include "autopilot/control_cascade.h"
#include "autopilot/flight_context.h"
#include "autopilot/landing_detector.h"
#include "autopilot/navigator.h"

namespace hilsim::autopilot {

class Estimator;

class Commander {
 public:
  Commander(const FlightSettings& settings, const FlightClock& clock, EventQueue& events, const Estimator& estimator,
            Navigator& navigator, ControlCascade& cascade, Home& home);

  // sensor arrivals, for the pre-arm checks and the health bits
  void on_mag(std::uint64_t t_us) { last_mag_us_ = t_us; }
  void on_baro(std::uint64_t t_us) { last_baro_us_ = t_us; }
  // after the estimator took it: home is set at the first position
  void on_gps(const GpsInput& gps);
  void on_range(const RangeInput& range);

  // one cycle: landed state (with its events) and auto-disarm
  void update_landed_state();
  // before the navigator runs: the failsafes may change the mode
  void failsafes();
  // the navigator finished its mode
  void mode_finished(FlightMode next) { enter_mode(next); }

  CommandOutcome arm(bool force);
  CommandOutcome disarm(bool force);
  CommandOutcome takeoff(double altitude_rel_m);
  CommandOutcome land();
  CommandOutcome return_to_launch();
  CommandOutcome hold();
  CommandOutcome start_mission(int first_item);
  CommandOutcome set_mode(FlightMode mode);
  CommandOutcome reposition(double lat_deg, double lon_deg, double alt_msl_m);
  void set_mission(std::vector<MissionItem> items);
  CommandOutcome set_current_mission_item(int seq);

  bool armed() const { return armed_; }
  bool landed() const { return landed_; }
  FlightMode mode() const { return mode_; }
  const LandingDetector& landing_detector() const { return land_detector_; }
  LandingDetector& landing_detector() { return land_detector_; }
  // MAV_SYS_STATUS_SENSOR present / health bits and the summary
  void sensor_status(std::uint32_t* present, std::uint32_t* health, bool* sensors_ok) const;

 private:
  // why arming is refused, or null (a static string: no allocation, so it can run every cycle)
  const char* arming_refusal() const;
  void do_arm(const char* how);
  void do_disarm(const std::string& why);
  void set_home();
  void enter_mode(FlightMode m);
  void start_land();

  const FlightSettings& s_;
  const FlightClock& clock_;
  EventQueue& events_;
  const Estimator& est_;
  Navigator& nav_;
  ControlCascade& cascade_;
  Home& home_;
  LandingDetector land_detector_;

  std::uint64_t last_mag_us_ = 0, last_baro_us_ = 0, last_gps_us_ = 0, last_range_us_ = 0;
  GpsInput last_gps_;
  bool range_present_ = false;

  bool armed_ = false;
  double armed_at_s_ = 0.0;
  bool flown_since_arm_ = false;
  bool landed_ = true;
  double landed_since_s_ = 0.0;
  FlightMode mode_ = FlightMode::kHold;
};

}  // namespace hilsim::autopilot
