#pragma once
// FlightController: hilsim's reference multirotor flight software, flying
// like a PX4 board so that scenarios run end to end with no hardware.
//
// Inputs: the sensors as the HIL link delivers them (on_imu / on_mag /
// on_baro / on_gps / on_range; never ground truth), commands (arm, takeoff,
// modes, missions), offboard setpoints, landing targets and manual sticks.
// Output: update(t_us), called once after each IMU sample, runs one control
// cycle and returns the actuator commands in [0, 1] in PX4 motor order
// (controls[0] = motor 1), all zero when disarmed.
//
// Inside (each piece in its own file): Estimator (error-state EKF on
// IMU + mag + baro + GPS + rangefinder, delayed-GPS handling),
// PositionControl -> AttitudeControl -> RateControl (PX4's cascade), Mixer
// (PX4 order, roll/pitch before yaw), MissionExecutor, LandingDetector.
//
// Frames and units: local NED (origin = first good GPS fix), body FRD,
// SI units, times in microseconds of the sensor clock (HIL time_usec).
// Hot path: on_imu / update allocate nothing (events, which carry strings,
// are queued only on state changes).
// Thread safety: none; one thread drives a FlightController.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "autopilot/airframe.h"
#include "autopilot/flight_types.h"
#include "autopilot/parameters.h"
#include "math/types.h"

namespace hilsim::autopilot {

class Estimator;

struct FlightControllerConfig {
  Airframe airframe = Airframe::quad_x();  // geometry (mixer), thrust curve, hover thrust, overrides
  // decimal year for the magnetic declination (World Magnetic Model); no wall clock in here
  double magnetic_decimal_year = 2026.0;
  // optional "NAME VALUE" file applied over the defaults at construction
  std::string parameter_file;
};

class FlightController {
 public:
  // config: airframe geometry (mixer), gains and limits come from parameters()
  explicit FlightController(const FlightControllerConfig& config);
  ~FlightController();
  FlightController(FlightController&&) noexcept;
  FlightController& operator=(FlightController&&) noexcept;
  FlightController(const FlightController&) = delete;
  FlightController& operator=(const FlightController&) = delete;

  void on_imu(const ImuInput& imu);
  void on_mag(const MagInput& mag);
  void on_baro(const BaroInput& baro);
  void on_gps(const GpsInput& gps);
  void on_range(const RangeInput& range);
  // one control cycle at t_us (call after each IMU sample); actuator outputs in [0,1], PX4 motor order
  const std::array<double, 16>& update(std::uint64_t t_us);
  int motor_count() const;

  CommandOutcome arm(bool force = false);
  CommandOutcome disarm(bool force = false);
  CommandOutcome takeoff(double altitude_rel_m);  // NAN: MIS_TAKEOFF_ALT param
  CommandOutcome land();
  CommandOutcome return_to_launch();
  CommandOutcome hold();
  CommandOutcome start_mission(int first_item = 0);
  CommandOutcome set_mode(FlightMode mode);
  // NAN in any component keeps the present value
  CommandOutcome reposition(double lat_deg, double lon_deg, double alt_msl_m);
  void set_mission(std::vector<MissionItem> items);  // replaces the stored mission
  const std::vector<MissionItem>& mission() const;
  CommandOutcome set_current_mission_item(int seq);
  void on_position_target(const PositionTarget& target);  // offboard setpoints
  void on_landing_target(const LandingTargetInput& target);
  void on_manual(const ManualInput& manual);

  const Status& status() const;
  // the state estimator (diagnostics and tests)
  const Estimator& estimator() const;
  // events since the last call (moves them out)
  std::vector<Event> take_events();
  // the parameters (name -> value) the services expose; set() validates and applies
  ParameterSet& parameters();
  const ParameterSet& parameters() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilsim::autopilot
