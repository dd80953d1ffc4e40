#pragma once
// WorldServer: the synthetic world as a process of its own (hilsim-world,
// paper §5.1, Fig. 10), speaking the world protocol (world/protocol.h,
// docs/protocols/world.md) on a control port and one UDP channel per vehicle.
//
// CREATE_VEHICLE adds a vehicle (its model preset's collision shape, its
// world sensors) and rebuilds the MuJoCo model with it; a repeated CREATE
// with the same name answers with the existing channel (clients retry). On a
// channel, each POSE is answered at once, in order: an EVENT per contact
// episode that began or ended, SENSORS when world sensors fired at that sim
// time, and REACTION (the wrench for the next step, the ground below). The work
// per pose is what the in-process world does, in the same order, so a
// lockstep run gives the same numbers either way.
//
// CREATE_OBJECT / DELETE_OBJECT / LOAD_WORLD rebuild the model too (a failed
// rebuild restores the previous world and answers ERROR); SET_SENSORS
// replaces a vehicle's world sensors (empty text stops them).
//
// Thread safety: none; one thread calls run_once()/run(). stop() and the
// stats may be used from others.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/relaxed_counter.h"
#include "world/contact_reaction.h"
#include "world/protocol.h"
#include "world/world.h"
#include "world/world_sensors.h"

namespace hilsim::runtime {

struct WorldServerOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = world::proto::kDefaultControlPort;  // 0: the OS picks
  world::WorldConfig world;
  std::string name = "world";  // reported in WORLD_INFO
  double sim_rate_hz = 250.0;  // the clients' step rate (contact reaction and sensor timing)
  bool quiet = false;
};

struct WorldServerStats {
  RelaxedCounter datagrams, rejected, out_of_order, foreign_peers, poses, replies, errors_sent;
};

class WorldServer {
 public:
  // binds the control port; throws std::runtime_error naming the address
  explicit WorldServer(const WorldServerOptions& options);
  ~WorldServer();
  WorldServer(const WorldServer&) = delete;
  WorldServer& operator=(const WorldServer&) = delete;

  std::uint16_t control_port() const { return control_port_; }
  // serve whatever arrived, waiting up to timeout_ms for the first datagram
  void run_once(int timeout_ms);
  // until stop()
  void run();
  void stop() { stop_.store(true); }
  const WorldServerStats& stats() const { return stats_; }
  std::size_t vehicle_count() const { return vehicles_.size(); }
  const world::World* world() const { return world_.get(); }

 private:
  struct Vehicle {
    std::string name, model;
    world::VehicleEntry entry;
    world::WorldSensorsConfig sensors_config;
    int fd = -1;
    std::uint16_t port = 0;
    bool has_peer = false;
    unsigned char peer[16]{};  // sockaddr_in of the one client
    std::uint32_t last_seq = 0;
    bool any_pose = false;
    std::unique_ptr<world::VehicleWorld> view;
    std::unique_ptr<world::ContactReaction> reaction;
    std::unique_ptr<world::WorldSensors> sensors;
    std::uint32_t out_seq = 0;
  };
  void on_control(const std::uint8_t* d, std::size_t n, const void* from, unsigned from_len);
  void on_channel(Vehicle& v, const std::uint8_t* d, std::size_t n, const void* from, unsigned from_len);
  void rebuild();
  // CREATE_OBJECT, DELETE_OBJECT, LOAD_WORLD, SET_SENSORS; throws what is wrong
  void apply_text_request(world::proto::Type type, std::uint16_t vehicle, const std::string& text);
  void reply(int fd, const void* to, unsigned to_len, const std::uint8_t* d, std::size_t n);
  void send_error(const void* to, unsigned to_len, std::uint32_t seq, std::uint16_t code, const std::string& text);
  void log(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

  WorldServerOptions options_;
  int control_fd_ = -1;
  std::uint16_t control_port_ = 0;
  std::vector<std::unique_ptr<Vehicle>> vehicles_;
  std::unique_ptr<world::World> world_;
  std::atomic<bool> stop_{false};
  WorldServerStats stats_;
};

}  // namespace hilsim::runtime
