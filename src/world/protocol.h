#pragma once
// The world protocol (paper §5.1, Fig. 10): how the framework core talks to
// a world in another process (hilsim-world) or on another machine.
// docs/protocols/world.md is the reference; this is its codec — bytes in,
// values out, no sockets.
//
// UDP, little-endian, one message per datagram (at most kMaxDatagram bytes):
//   header (16 bytes): magic "HSWP" (u32 0x50575348), version u8 (1), type u8,
//                      vehicle u16, seq u32, payload length u16, reserved u16 (0)
// Control port (default UDP 14700): HELLO -> WORLD_INFO, CREATE_VEHICLE ->
// VEHICLE_CREATED (with the vehicle's channel port) or ERROR, DELETE_VEHICLE
// -> ACK, DRIVE_OBJECT (a driven object's pose) -> ACK, CREATE_OBJECT /
// DELETE_OBJECT / LOAD_WORLD / SET_SENSORS (YAML text) -> ACK or ERROR.
// Vehicle channel (one UDP port per vehicle, one peer): POSE in (sim time,
// state, seq increasing), and for each pose, stamped with its seq: an EVENT
// per collision episode that began or ended, SENSORS when world sensors
// fired, and last the REACTION (the wrench for the next step, the ground
// below), so a client that has the reaction has all of that pose's news. A datagram that is short, has another magic or version, a length
// that disagrees with its size, an unknown type or (on a channel) a seq not
// above the last is rejected and counted, never acted on.
//
// Thread safety: pure functions.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "common/time.h"
#include "math/types.h"
#include "world/world_sensors.h"

namespace hilsim::world::proto {

inline constexpr std::uint32_t kMagic = 0x50575348;  // "HSWP" on the wire
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 16;
inline constexpr std::size_t kMaxDatagram = 1472;  // one Ethernet frame of UDP payload
inline constexpr std::uint16_t kDefaultControlPort = 14700;

enum class Type : std::uint8_t {
  kHello = 1,
  kWorldInfo = 2,
  kCreateVehicle = 3,
  kVehicleCreated = 4,
  kDeleteVehicle = 5,
  kAck = 6,
  kError = 7,
  kDriveObject = 8,
  kCreateObject = 9,  // YAML of one world.objects entry
  kDeleteObject = 10,  // name
  kLoadWorld = 11,  // YAML of a world: section (the vehicles stay)
  kSetSensors = 12,  // YAML of a vehicle's world_sensors: section; empty: stop them
  kPose = 16,
  kReaction = 17,
  kEvent = 18,
  kSensors = 19,
};
const char* type_name(Type t);

struct Header {
  Type type = Type::kHello;
  std::uint16_t vehicle = 0;
  std::uint32_t seq = 0;
  std::uint16_t payload_len = 0;
};

enum class Rejection { kNone, kTooShort, kBadMagic, kBadVersion, kBadLength, kUnknownType, kBadPayload };
const char* rejection_name(Rejection r);

// header of a datagram; nullopt (and why) when it is not a v1 message
std::optional<Header> decode_header(const std::uint8_t* data, std::size_t len, Rejection* why = nullptr);

struct WorldInfo {
  std::string name;  // <= 63 bytes
  std::uint16_t vehicles = 0, objects = 0;
  std::uint32_t obstacle_geoms = 0;
};
struct CreateVehicle {
  std::string name;  // <= 31
  std::string model;  // preset name or path, <= 255
  Vec3 p_ned_m = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  std::string world_sensors_yaml;  // the vehicle's world_sensors section (may be empty)
};
struct VehicleCreated {
  std::uint16_t channel_port = 0;
};
struct Error {
  std::uint16_t code = 0;
  std::string text;
};
struct DriveObject {
  std::string name;
  TimeNs sim_time_ns = 0;
  Vec3 p_ned_m = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 v_ned_m_s = Vec3::Zero();
  Vec3 omega_body_rad_s = Vec3::Zero();
};
struct Pose {
  TimeNs sim_time_ns = 0;
  Vec3 p_ned_m = Vec3::Zero();
  Vec3 v_ned_m_s = Vec3::Zero();
  Quat q_ned_body = Quat::Identity();
  Vec3 omega_body_rad_s = Vec3::Zero();
};
struct Reaction {
  TimeNs sim_time_ns = 0;  // of the pose it answers
  Vec3 force_ned_n = Vec3::Zero();
  Vec3 torque_body_n_m = Vec3::Zero();
  double ground_z_below_ned_m = 0;  // first surface below the pose
  std::uint16_t contacts = 0;
  std::uint16_t events = 0;  // EVENT datagrams that follow
  std::uint32_t server_ns = 0;  // time the world spent on this pose
};
struct Event {
  TimeNs sim_time_ns = 0;
  bool begin = true;
  std::string obstacle;  // <= 31
  Vec3 normal_ned = Vec3::Zero();
  double approach_speed_m_s = 0, impulse_n_s = 0;
};

// a YAML text request (CREATE_OBJECT, DELETE_OBJECT, LOAD_WORLD, SET_SENSORS)
struct TextRequest {
  std::string text;
};

// encoders write header + payload into out (kMaxDatagram bytes) and return the size
// (0 when it does not fit a datagram)
std::size_t encode_hello(std::uint8_t* out, std::uint32_t seq);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const WorldInfo& m);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const CreateVehicle& m);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const VehicleCreated& m);
std::size_t encode_delete(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle);
std::size_t encode_ack(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const Error& m);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, const DriveObject& m);
std::size_t encode_text(std::uint8_t* out, Type type, std::uint32_t seq, std::uint16_t vehicle,
                        const std::string& text);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Pose& m);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Reaction& m);
std::size_t encode(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const Event& m);
// sensors: what fired at this update, with the config that says how many of each
std::size_t encode_sensors(std::uint8_t* out, std::uint32_t seq, std::uint16_t vehicle, const WorldSensorsConfig& c,
                           std::size_t sounds, std::size_t areas, const WorldSensorOutputs& o);

// decoders take the whole datagram (header checked by the caller); nullopt: bad payload
std::optional<WorldInfo> decode_world_info(const std::uint8_t* d, std::size_t len);
std::optional<CreateVehicle> decode_create_vehicle(const std::uint8_t* d, std::size_t len);
std::optional<VehicleCreated> decode_vehicle_created(const std::uint8_t* d, std::size_t len);
std::optional<Error> decode_error(const std::uint8_t* d, std::size_t len);
std::optional<DriveObject> decode_drive_object(const std::uint8_t* d, std::size_t len);
std::optional<TextRequest> decode_text(const std::uint8_t* d, std::size_t len);
std::optional<Pose> decode_pose(const std::uint8_t* d, std::size_t len);
std::optional<Reaction> decode_reaction(const std::uint8_t* d, std::size_t len);
std::optional<Event> decode_event(const std::uint8_t* d, std::size_t len);
// sensors into `o` (only the parts present); false: bad payload
bool decode_sensors(const std::uint8_t* d, std::size_t len, WorldSensorOutputs& o, std::size_t* ranges = nullptr,
                    std::size_t* lidar_beams = nullptr, std::size_t* sounds = nullptr);

}  // namespace hilsim::world::proto
