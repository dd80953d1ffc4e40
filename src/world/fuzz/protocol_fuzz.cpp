// libFuzzer target: any datagram through the world protocol's decoders must
// be accepted or rejected, never crash, read out of bounds or loop.
// Build with -DHILSIM_BUILD_FUZZ=ON (clang); run: world_protocol_fuzz -runs=1000000
#include <cstddef>
#include <cstdint>

#include "world/protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hilsim::world;
  proto::Rejection why;
  const auto h = proto::decode_header(data, size, &why);
  if (!h) return 0;
  switch (h->type) {
    case proto::Type::kWorldInfo:
      (void)proto::decode_world_info(data, size);
      break;
    case proto::Type::kCreateVehicle:
      (void)proto::decode_create_vehicle(data, size);
      break;
    case proto::Type::kVehicleCreated:
      (void)proto::decode_vehicle_created(data, size);
      break;
    case proto::Type::kError:
      (void)proto::decode_error(data, size);
      break;
    case proto::Type::kDriveObject:
      (void)proto::decode_drive_object(data, size);
      break;
    case proto::Type::kPose:
      (void)proto::decode_pose(data, size);
      break;
    case proto::Type::kReaction:
      (void)proto::decode_reaction(data, size);
      break;
    case proto::Type::kEvent:
      (void)proto::decode_event(data, size);
      break;
    case proto::Type::kSensors: {
      WorldSensorOutputs o;
      (void)proto::decode_sensors(data, size, o);
      break;
    }
    case proto::Type::kCreateObject:
    case proto::Type::kDeleteObject:
    case proto::Type::kLoadWorld:
    case proto::Type::kSetSensors:
      (void)proto::decode_text(data, size);
      break;
    default:
      break;
  }
  return 0;
}
