#pragma once
// CommandHandler: MAVLink commands (COMMAND_LONG / COMMAND_INT, MAV_CMD)
// that act on the FlightController, turned into its calls. The services
// answer every command with COMMAND_ACK (result = the CommandOutcome's,
// whose values are MAV_RESULT's) and a STATUSTEXT carrying the reason of a
// refusal.
//
//   ARM_DISARM (400)        param1 1 arm / 0 disarm, param2 21196 = force
//   NAV_TAKEOFF (22)        param7 altitude (AMSL; NaN = MIS_TAKEOFF_ALT)
//   NAV_LAND (21), NAV_RETURN_TO_LAUNCH (20)
//   MISSION_START (300)     param1 first item
//   DO_SET_MODE (176)       param1 base mode with CUSTOM_MODE_ENABLED, param2 PX4 main mode,
//                           param3 PX4 sub mode (see telemetry.h)
//   DO_REPOSITION (192)     param5/6 lat/lon, param7 altitude; NaN (COMMAND_INT: INT32_MAX
//                           for x/y) keeps the present value
//   DO_PAUSE_CONTINUE (193) param1 0 hold, 1 continue the mission
//   DO_SET_MISSION_CURRENT (224) param1 item
//   anything else           MAV_RESULT_UNSUPPORTED (no STATUSTEXT)
// REQUEST_MESSAGE, SET_MESSAGE_INTERVAL and REQUEST_AUTOPILOT_CAPABILITIES
// concern the link, not the vehicle: MavlinkServices answers those itself.
//
// Altitudes: COMMAND_LONG carries AMSL (MAV_FRAME_GLOBAL); COMMAND_INT uses
// its frame (GLOBAL*/GLOBAL_INT: AMSL, *RELATIVE_ALT*: above home).
// Thread safety: none; the services' thread.

#include <cstdint>

#include "autopilot/flight_controller.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {

inline constexpr std::uint16_t kMavCmdDoPauseContinue = mavlink::MAV_CMD_DO_PAUSE_CONTINUE;
inline constexpr std::uint16_t kMavCmdDoSetMissionCurrent = mavlink::MAV_CMD_DO_SET_MISSION_CURRENT;
inline constexpr float kArmForceMagic = 21196.0f;

// one command from either message, with params 5..7 in degrees / metres
struct CommandRequest {
  std::uint16_t command = 0;
  int frame = 0;  // MAV_FRAME; COMMAND_LONG: GLOBAL
  double param[7] = {0, 0, 0, 0, 0, 0, 0};
  bool from_command_int = false;
  std::uint8_t confirmation = 0;

  static CommandRequest from_long(const mavlink::CommandLong& msg);
  static CommandRequest from_int(const mavlink::CommandInt& msg);
};

class CommandHandler {
 public:
  explicit CommandHandler(FlightController& controller) : fc_(controller) {}

  CommandOutcome execute(const CommandRequest& request);

  // AMSL altitude of param7 of a positional command; NaN stays NaN
  static double altitude_msl(const CommandRequest& request, const Status& status);

 private:
  CommandOutcome set_mode(const CommandRequest& request);

  FlightController& fc_;
};

}  // namespace hilsim::autopilot
