#include "autopilot/parameter_table.h"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace hilsim::autopilot {
namespace {

constexpr bool kFromAirframe = true;

// clang-format off
constexpr ParameterSpec kTable[] = {
    {"MC_ROLLRATE_P", ParamType::kReal32, 18.0, 0.0, 100.0, "(rad/s^2)/(rad/s)", "rate loop", "roll rate P"},
    {"MC_ROLLRATE_I", ParamType::kReal32, 8.0, 0.0, 100.0, "(rad/s^2)/rad", "rate loop", "roll rate I"},
    {"MC_ROLLRATE_D", ParamType::kReal32, 0.25, 0.0, 5.0, "s", "rate loop", "roll rate D on measurement"},
    {"MC_ROLLRATE_FF", ParamType::kReal32, 0.0, 0.0, 10.0, "1/s", "rate loop", "roll rate feed-forward"},
    {"MC_RR_INT_LIM", ParamType::kReal32, 10.0, 0.0, 100.0, "rad/s^2", "rate loop", "roll rate integrator limit"},
    {"MC_PITCHRATE_P", ParamType::kReal32, 18.0, 0.0, 100.0, "(rad/s^2)/(rad/s)", "rate loop", "pitch rate P"},
    {"MC_PITCHRATE_I", ParamType::kReal32, 8.0, 0.0, 100.0, "(rad/s^2)/rad", "rate loop", "pitch rate I"},
    {"MC_PITCHRATE_D", ParamType::kReal32, 0.25, 0.0, 5.0, "s", "rate loop", "pitch rate D on measurement"},
    {"MC_PITCHRATE_FF", ParamType::kReal32, 0.0, 0.0, 10.0, "1/s", "rate loop", "pitch rate feed-forward"},
    {"MC_PR_INT_LIM", ParamType::kReal32, 10.0, 0.0, 100.0, "rad/s^2", "rate loop", "pitch rate integrator limit"},
    {"MC_YAWRATE_P", ParamType::kReal32, 8.0, 0.0, 100.0, "(rad/s^2)/(rad/s)", "rate loop", "yaw rate P"},
    {"MC_YAWRATE_I", ParamType::kReal32, 3.0, 0.0, 100.0, "(rad/s^2)/rad", "rate loop", "yaw rate I"},
    {"MC_YAWRATE_D", ParamType::kReal32, 0.0, 0.0, 5.0, "s", "rate loop", "yaw rate D on measurement"},
    {"MC_YAWRATE_FF", ParamType::kReal32, 0.0, 0.0, 10.0, "1/s", "rate loop", "yaw rate feed-forward"},
    {"MC_YR_INT_LIM", ParamType::kReal32, 5.0, 0.0, 100.0, "rad/s^2", "rate loop", "yaw rate integrator limit"},
    {"IMU_DGYRO_CUTOFF", ParamType::kReal32, 30.0, 5.0, 200.0, "Hz", "rate loop", "rate D-term low-pass cutoff"},
    {"MC_ROLL_P", ParamType::kReal32, 6.5, 0.0, 12.0, "1/s", "attitude loop", "roll angle P"},
    {"MC_PITCH_P", ParamType::kReal32, 6.5, 0.0, 12.0, "1/s", "attitude loop", "pitch angle P"},
    {"MC_YAW_P", ParamType::kReal32, 2.8, 0.0, 5.0, "1/s", "attitude loop", "yaw angle P"},
    {"MC_YAW_WEIGHT", ParamType::kReal32, 0.4, 0.0, 1.0, "", "attitude loop", "yaw weight in the attitude error"},
    {"MC_ROLLRATE_MAX", ParamType::kReal32, 220.0, 0.0, 1800.0, "deg/s", "attitude loop", "max roll rate"},
    {"MC_PITCHRATE_MAX", ParamType::kReal32, 220.0, 0.0, 1800.0, "deg/s", "attitude loop", "max pitch rate"},
    {"MC_YAWRATE_MAX", ParamType::kReal32, 200.0, 0.0, 1800.0, "deg/s", "attitude loop", "max yaw rate"},
    {"MPC_XY_P", ParamType::kReal32, 1.2, 0.0, 2.0, "1/s", "position and velocity loops", "horizontal position P"},
    {"MPC_Z_P", ParamType::kReal32, 1.0, 0.0, 2.0, "1/s", "position and velocity loops", "vertical position P"},
    {"MPC_XY_VEL_P_ACC", ParamType::kReal32, 3.0, 1.2, 5.0, "(m/s^2)/(m/s)", "position and velocity loops", "horizontal velocity P"},
    {"MPC_XY_VEL_I_ACC", ParamType::kReal32, 1.5, 0.0, 60.0, "(m/s^2)/m", "position and velocity loops", "horizontal velocity I"},
    {"MPC_XY_VEL_D_ACC", ParamType::kReal32, 0.3, 0.0, 2.0, "s", "position and velocity loops", "horizontal velocity D"},
    {"MPC_Z_VEL_P_ACC", ParamType::kReal32, 4.0, 2.0, 15.0, "(m/s^2)/(m/s)", "position and velocity loops", "vertical velocity P"},
    {"MPC_Z_VEL_I_ACC", ParamType::kReal32, 2.0, 0.2, 3.0, "(m/s^2)/m", "position and velocity loops", "vertical velocity I"},
    {"MPC_Z_VEL_D_ACC", ParamType::kReal32, 0.0, 0.0, 2.0, "s", "position and velocity loops", "vertical velocity D"},
    {"MPC_XY_VEL_MAX", ParamType::kReal32, 12.0, 0.0, 20.0, "m/s", "position and velocity loops", "max horizontal speed"},
    {"MPC_XY_CRUISE", ParamType::kReal32, 5.0, 0.0, 20.0, "m/s", "position and velocity loops", "auto-mode horizontal speed"},
    {"MPC_Z_VEL_MAX_UP", ParamType::kReal32, 3.0, 0.5, 8.0, "m/s", "position and velocity loops", "max climb speed"},
    {"MPC_Z_VEL_MAX_DN", ParamType::kReal32, 1.5, 0.5, 4.0, "m/s", "position and velocity loops", "max descent speed"},
    {"MPC_ACC_HOR", ParamType::kReal32, 3.0, 2.0, 15.0, "m/s^2", "position and velocity loops", "horizontal acceleration limit"},
    {"MPC_ACC_UP_MAX", ParamType::kReal32, 4.0, 2.0, 15.0, "m/s^2", "position and velocity loops", "upward acceleration limit"},
    {"MPC_ACC_DOWN_MAX", ParamType::kReal32, 3.0, 2.0, 15.0, "m/s^2", "position and velocity loops", "downward acceleration limit"},
    {"MPC_TILTMAX_AIR", ParamType::kReal32, 45.0, 20.0, 89.0, "deg", "position and velocity loops", "max tilt in flight"},
    {"MPC_TILTMAX_LND", ParamType::kReal32, 12.0, 10.0, 89.0, "deg", "position and velocity loops", "max tilt on takeoff and landing"},
    {"SYS_AUTOSTART", ParamType::kInt32, 0, 0, 9999999, "", "airframe", "airframe id (informational: the airframe is chosen at start)", kFromAirframe},
    {"MPC_THR_HOVER", ParamType::kReal32, 0, 0.1, 0.9, "normalised", "hover thrust", "hover thrust", kFromAirframe},
    {"MPC_USE_HTE", ParamType::kInt32, 1, 0, 1, "", "hover thrust", "use the hover thrust estimator"},
    {"HTE_HT_NOISE", ParamType::kReal32, 0.0036, 0.0001, 1.0, "1/sqrt(s)", "hover thrust", "hover thrust process noise"},
    {"HTE_HT_ERR_INIT", ParamType::kReal32, 0.1, 0.0, 1.0, "", "hover thrust", "hover thrust initial error (1 sigma)"},
    {"HTE_ACC_GATE", ParamType::kReal32, 3.0, 1.0, 10.0, "sigma", "hover thrust", "hover thrust estimator acceleration gate"},
    {"HTE_THR_RANGE", ParamType::kReal32, 0.2, 0.0, 0.4, "", "hover thrust", "hover thrust kept within MPC_THR_HOVER +/- this"},
    {"HTE_VXY_THR", ParamType::kReal32, 10.0, 1.0, 20.0, "m/s", "hover thrust", "no hover thrust update above this horizontal speed"},
    {"HTE_VZ_THR", ParamType::kReal32, 2.0, 1.0, 10.0, "m/s", "hover thrust", "no hover thrust update above this vertical speed"},
    {"MPC_THR_MIN", ParamType::kReal32, 0.12, 0.05, 1.0, "normalised", "position and velocity loops", "min collective thrust in flight"},
    {"MPC_THR_MAX", ParamType::kReal32, 1.0, 0.0, 1.0, "normalised", "position and velocity loops", "max collective thrust"},
    {"MPC_LAND_SPEED", ParamType::kReal32, 0.7, 0.6, 2.0, "m/s", "position and velocity loops", "landing descent speed"},
    {"MPC_LAND_ALT1", ParamType::kReal32, 10.0, 0.0, 122.0, "m", "position and velocity loops", "slow down below this height when landing"},
    {"MPC_LAND_ALT2", ParamType::kReal32, 5.0, 0.0, 122.0, "m", "position and velocity loops", "land speed below this height"},
    {"MPC_LAND_ALT3", ParamType::kReal32, 1.0, 0.0, 122.0, "m", "position and velocity loops", "crawl below this height with a rangefinder"},
    {"MPC_LAND_CRWL", ParamType::kReal32, 0.3, 0.1, 1.0, "m/s", "position and velocity loops", "crawl descent speed"},
    {"MPC_TKO_SPEED", ParamType::kReal32, 1.5, 1.0, 5.0, "m/s", "position and velocity loops", "takeoff climb speed"},
    {"MPC_TKO_RAMP_T", ParamType::kReal32, 1.0, 0.0, 5.0, "s", "position and velocity loops", "takeoff thrust ramp time"},
    {"MPC_VEL_MANUAL", ParamType::kReal32, 10.0, 3.0, 20.0, "m/s", "position and velocity loops", "manual (position mode) max horizontal speed"},
    {"MPC_MAN_TILT_MAX", ParamType::kReal32, 35.0, 0.0, 90.0, "deg", "position and velocity loops", "manual max tilt"},
    {"MPC_MAN_Y_MAX", ParamType::kReal32, 150.0, 0.0, 400.0, "deg/s", "position and velocity loops", "manual max yaw rate"},
    {"MPC_HOLD_DZ", ParamType::kReal32, 0.1, 0.0, 1.0, "", "position and velocity loops", "stick deadzone"},
    {"MPC_YAWRAUTO_MAX", ParamType::kReal32, 45.0, 0.0, 360.0, "deg/s", "position and velocity loops", "auto-mode max yaw rate"},
    {"MIS_TAKEOFF_ALT", ParamType::kReal32, 2.5, 0.0, 1000.0, "m", "navigation", "default takeoff altitude above home"},
    {"NAV_ACC_RAD", ParamType::kReal32, 2.0, 0.05, 200.0, "m", "navigation", "waypoint acceptance radius"},
    {"NAV_MC_ALT_RAD", ParamType::kReal32, 0.8, 0.05, 200.0, "m", "navigation", "waypoint vertical acceptance"},
    {"RTL_RETURN_ALT", ParamType::kReal32, 60.0, 0.0, 1000.0, "m", "navigation", "return altitude above home"},
    {"RTL_DESCEND_ALT", ParamType::kReal32, 30.0, 2.0, 1000.0, "m", "navigation", "descend to this height above home before landing"},
    {"RTL_LAND_DELAY", ParamType::kReal32, 0.0, -1.0, 300.0, "s", "navigation", "hover before landing at home (-1 forever)"},
    {"LNDMC_Z_VEL_MAX", ParamType::kReal32, 0.25, 0.1, 10.0, "m/s", "landing detection, arming", "landed: max vertical speed"},
    {"LNDMC_XY_VEL_MAX", ParamType::kReal32, 1.5, 0.0, 10.0, "m/s", "landing detection, arming", "landed: max horizontal speed"},
    {"LNDMC_TRIG_TIME", ParamType::kReal32, 1.0, 0.1, 10.0, "s", "landing detection, arming", "landed: time the conditions must hold"},
    {"LNDMC_LOW_T_THR", ParamType::kReal32, 0.3, 0.1, 0.9, "", "landing detection, arming", "landed: low-thrust fraction between min and hover"},
    {"COM_DISARM_LAND", ParamType::kReal32, 2.0, -1.0, 20.0, "s", "landing detection, arming", "auto-disarm after landing (<= 0 off)"},
    {"COM_DISARM_PRFLT", ParamType::kReal32, 10.0, -1.0, 20.0, "s", "landing detection, arming", "auto-disarm when not taking off (<= 0 off)"},
    {"COM_OF_LOSS_T", ParamType::kReal32, 0.5, 0.0, 60.0, "s", "landing detection, arming", "offboard setpoint timeout"},
    {"COM_RC_LOSS_T", ParamType::kReal32, 0.5, 0.0, 35.0, "s", "landing detection, arming", "manual control timeout"},
    {"COM_ARM_WO_GPS", ParamType::kInt32, 0, 0, 1, "", "landing detection, arming", "allow arming without GPS (manual modes)"},
    {"PLD_BTOUT", ParamType::kReal32, 5.0, 0.0, 50.0, "s", "precision landing", "landing target timeout"},
    {"PLD_HACC_RAD", ParamType::kReal32, 0.2, 0.0, 10.0, "m", "precision landing", "horizontal acceptance over the target"},
    {"PLD_FAPPR_ALT", ParamType::kReal32, 0.1, 0.0, 10.0, "m", "precision landing", "final approach height"},
    {"PLD_SRCH_TOUT", ParamType::kReal32, 10.0, 0.0, 100.0, "s", "precision landing", "landing target search timeout"},
    {"LTEST_MEAS_UNC", ParamType::kReal32, 0.02, 0.0001, 1.0, "m per m distance", "precision landing", "target measurement uncertainty"},
    {"EKF2_GYR_NOISE", ParamType::kReal32, 0.015, 0.0001, 0.1, "rad/s", "estimator", "gyro noise"},
    {"EKF2_ACC_NOISE", ParamType::kReal32, 0.35, 0.01, 1.0, "m/s^2", "estimator", "accelerometer noise"},
    {"EKF2_GYR_B_NOISE", ParamType::kReal32, 1e-3, 0.0, 0.01, "rad/s per sqrt(s)", "estimator", "gyro bias random walk"},
    {"EKF2_ACC_B_NOISE", ParamType::kReal32, 3e-3, 0.0, 0.1, "m/s^2 per sqrt(s)", "estimator", "accel bias random walk"},
    {"EKF2_GPS_P_NOISE", ParamType::kReal32, 0.5, 0.01, 10.0, "m", "estimator", "GPS position noise floor"},
    {"EKF2_GPS_V_NOISE", ParamType::kReal32, 0.1, 0.01, 5.0, "m/s", "estimator", "GPS velocity noise"},
    {"EKF2_BARO_NOISE", ParamType::kReal32, 0.5, 0.01, 15.0, "m", "estimator", "barometric height noise"},
    {"EKF2_HEAD_NOISE", ParamType::kReal32, 0.3, 0.01, 1.0, "rad", "estimator", "magnetic heading noise"},
    {"EKF2_RNG_NOISE", ParamType::kReal32, 0.1, 0.01, 1.0, "m", "estimator", "rangefinder noise"},
    {"EKF2_GPS_DELAY", ParamType::kReal32, 0.0, 0.0, 500.0, "ms", "estimator", "GPS measurement delay"},
    {"EKF2_GPS_P_GATE", ParamType::kReal32, 5.0, 1.0, 10.0, "sigma", "estimator", "GPS position innovation gate"},
    {"EKF2_GPS_V_GATE", ParamType::kReal32, 5.0, 1.0, 10.0, "sigma", "estimator", "GPS velocity innovation gate"},
    {"EKF2_BARO_GATE", ParamType::kReal32, 5.0, 1.0, 10.0, "sigma", "estimator", "baro innovation gate"},
    {"EKF2_HDG_GATE", ParamType::kReal32, 5.0, 1.0, 10.0, "sigma", "estimator", "heading innovation gate"},
    {"EKF2_RNG_GATE", ParamType::kReal32, 5.0, 1.0, 10.0, "sigma", "estimator", "rangefinder innovation gate"},
    {"EKF2_REQ_EPH", ParamType::kReal32, 3.0, 2.0, 100.0, "m", "estimator", "required GPS eph"},
    {"EKF2_REQ_EPV", ParamType::kReal32, 5.0, 2.0, 100.0, "m", "estimator", "required GPS epv"},
    {"EKF2_REQ_NSATS", ParamType::kInt32, 6, 4, 12, "", "estimator", "required GPS satellites"},
    {"EKF2_REQ_GPS_H", ParamType::kReal32, 1.0, 0.1, 30.0, "s", "estimator", "GPS checks must pass this long"},
    {"EKF2_HGT_REF", ParamType::kInt32, 0, 0, 1, "", "estimator", "height reference: 0 baro, 1 GPS"},
    {"EKF2_RNG_CTRL", ParamType::kInt32, 1, 0, 1, "", "estimator", "rangefinder height aiding: 0 off, 1 conditional"},
    {"EKF2_RNG_A_HMAX", ParamType::kReal32, 5.0, 1.0, 10.0, "m", "estimator", "max height for rangefinder aiding"},
    {"EKF2_NOAID_TOUT", ParamType::kReal32, 5.0, 0.5, 10.0, "s", "estimator", "position invalid after this long without GPS"},
    {"EKF2_GPS_RST_T", ParamType::kReal32, 1.5, 0.2, 5.0, "s", "estimator", "reset velocity and position to the GPS after its fusion failed this long"},
};
// clang-format on

std::string format_number(double v, ParamType type) {
  char b[32];
  if (type == ParamType::kInt32)
    std::snprintf(b, sizeof b, "%d", static_cast<int>(v));
  else
    std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

std::span<const ParameterSpec> parameter_table() { return kTable; }

void declare_parameters(ParameterSet& set, const Airframe& airframe) {
  for (const ParameterSpec& p : kTable) {
    double def = p.default_value;
    if (p.from_airframe) def = p.type == ParamType::kInt32 ? airframe.id : airframe.hover_thrust;
    std::string description = p.description;
    if (*p.unit) description += std::string(" (") + p.unit + ")";
    set.add(p.name, static_cast<float>(def), p.type, static_cast<float>(p.min), static_cast<float>(p.max),
            std::move(description));
  }
}

std::string parameter_table_markdown() {
  std::string md =
      "# Reference autopilot parameters\n\n"
      "Generated from `src/autopilot/parameter_table.cpp` by `hilsim-autopilot --parameters-md`;\n"
      "ctest `docs.autopilot_parameters` fails when this page and the table differ.\n"
      "Set them over MAVLink's parameter protocol (QGroundControl's parameter editor),\n"
      "with `--params FILE` (`NAME VALUE` lines) or in an airframe file's `parameters:`.\n";
  // one section per group, in the order the groups first appear (the table's order is the protocol's index order)
  std::vector<std::string> groups;
  for (const ParameterSpec& p : kTable)
    if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.emplace_back(p.group);
  for (const std::string& group : groups) {
    md += "\n## " + group +
          "\n\n| name | type | default | unit | min | max | description |\n|---|---|---|---|---|---|---|\n";
    for (const ParameterSpec& p : kTable) {
      if (group != p.group) continue;
      const std::string def = p.from_airframe ? "airframe" : format_number(p.default_value, p.type);
      md += std::string("| `") + p.name + "` | " + (p.type == ParamType::kInt32 ? "int32" : "float") + " | " + def +
            " | " + p.unit + " | " + format_number(p.min, p.type) + " | " + format_number(p.max, p.type) + " | " +
            p.description + " |\n";
    }
  }
  return md;
}

}  // namespace hilsim::autopilot
