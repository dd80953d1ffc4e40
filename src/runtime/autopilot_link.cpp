#include "runtime/autopilot_link.h"

#include "runtime/ardupilot_link.h"
#include "runtime/px4_hil_link.h"

namespace hilsim::runtime {

std::unique_ptr<AutopilotLink> make_autopilot_link(const VehicleConfig& config, int actuator_count) {
  switch (config.link.kind) {
    case LinkKind::kNone:
      return nullptr;
    case LinkKind::kPx4SitlTcp:
    case LinkKind::kPx4SitlUdp:
    case LinkKind::kPx4HitlSerial:
      return std::make_unique<Px4HilLink>(config);
    case LinkKind::kArduPilotJson:
      return std::make_unique<ArduPilotJsonLink>(config, actuator_count);
  }
  return nullptr;
}

}  // namespace hilsim::runtime
