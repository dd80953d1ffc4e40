#include "autopilot/flight_types.h"

namespace hilsim::autopilot {

const char* to_string(FlightMode mode) {
  switch (mode) {
    case FlightMode::kManual:
      return "Manual";
    case FlightMode::kAltitude:
      return "Altitude";
    case FlightMode::kPosition:
      return "Position";
    case FlightMode::kHold:
      return "Hold";
    case FlightMode::kTakeoff:
      return "Takeoff";
    case FlightMode::kMission:
      return "Mission";
    case FlightMode::kReturn:
      return "Return";
    case FlightMode::kLand:
      return "Land";
    case FlightMode::kOffboard:
      return "Offboard";
    case FlightMode::kPrecisionLand:
      return "Precision land";
  }
  return "?";
}

}  // namespace hilsim::autopilot
