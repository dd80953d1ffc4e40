#pragma once
// RemoteWorld: the framework core's end of the world protocol, for a world
// served by hilsim-world (scenario `world: {address: host:port}`).
//
// connect_vehicle() asks the server's control port for a vehicle (retrying
// until it answers or a deadline passes) and gets back the vehicle's
// channel; the RemoteWorldLink it returns belongs to the vehicle's sim
// thread. After each step the session sends the pose; in lockstep it waits
// for the REACTION to that pose (bounded by a timeout that is counted, never
// hidden), so the run does not depend on the wall clock; in real-time modes
// it never waits and applies the newest reaction that has arrived.
//
// A world that stops answering (its process killed, the host gone) is
// declared lost after kLostAfterTimeouts timeouts in a row: the vehicle then
// steps on without contacts, without waiting (the ground stays where it was
// last reported), and the link asks the control port for its vehicle again
// once a second, without blocking; a world that answers (the same server
// after a stall, or a new hilsim-world on the address) gets the vehicle back
// and lockstep waits resume. lost() and the lost/reconnects counters tell
// the session, which logs both.
//
// The link is also the vehicle's sim::WorldQuery: the ground below is the
// one the world reported for the last pose, and rays meet that ground as a
// level plane (obstacles are the world's business: its contacts and world
// sensors come back on the channel).
//
// Thread safety: connect_vehicle() on the controlling thread; a link on its
// vehicle's sim thread only.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/relaxed_counter.h"
#include "world/contact_reaction.h"
#include "world/protocol.h"
#include "world/world_sensors.h"

namespace hilsim::runtime {

struct RemoteWorldStats {
  RelaxedCounter poses_sent, reactions, timeouts, stale, rejected, events, sensors;
  RelaxedCounter lost, reconnects;  // the world declared lost / got back
  RelaxedCounter round_trip_ns_total;  // lockstep waits, summed
  RelaxedCounter server_ns_total;  // what the world reported spending
};

class RemoteWorldLink final : public sim::WorldQuery {
 public:
  static constexpr int kMaxEvents = 32;
  static constexpr int kLostAfterTimeouts = 3;
  static constexpr TimeNs kRetryPeriodNs = kNsPerS;
  ~RemoteWorldLink() override;
  RemoteWorldLink(const RemoteWorldLink&) = delete;
  RemoteWorldLink& operator=(const RemoteWorldLink&) = delete;

  // send the pose at t; with wait, block (up to timeout) for its reaction
  void exchange(TimeNs t_ns, const sim::RigidBodyState& x, bool wait);
  // the reaction to apply over the next step (the newest one received)
  const sim::ExternalWrench& wrench() const { return wrench_; }
  // contacts the world found for the pose of the newest reaction
  int contacts() const { return contacts_; }
  // collision events and sensor outputs that arrived with the last reactions
  int event_count() const { return event_count_; }
  const world::CollisionEvent& event(int i) const { return events_[i]; }
  bool sensors_updated() const { return sensors_updated_; }
  const world::WorldSensorOutputs& sensors() const { return sensors_; }
  const RemoteWorldStats& stats() const { return stats_; }
  std::uint16_t vehicle_id() const { return id_; }
  // no answer from the world (see above): stepping without it, reconnecting
  bool lost() const { return lost_; }

  double ground_z_ned_m(double, double) const override { return ground_z_; }
  double ground_z_below_ned_m(const Vec3&) const override { return ground_z_; }
  std::optional<double> raycast(const Vec3& origin, const Vec3& dir, double max_range_m) const override;

 private:
  friend std::unique_ptr<RemoteWorldLink> connect_vehicle(const std::string&, const world::proto::CreateVehicle&,
                                                          double, double);
  RemoteWorldLink(int fd, std::uint16_t id, double timeout_s, double ground_z);
  void receive(std::uint32_t want_seq, bool wait);
  void try_reconnect();
  void on_datagram(const std::uint8_t* d, std::size_t n, std::uint32_t want_seq, bool* got);

  int fd_;
  std::uint16_t id_;
  // for asking again after a loss
  std::string host_;
  std::uint16_t control_port_ = 0;
  world::proto::CreateVehicle request_;
  bool lost_ = false;
  int timeouts_in_a_row_ = 0;
  int control_fd_ = -1;
  TimeNs next_retry_ns_ = 0;
  double timeout_s_;
  std::uint32_t seq_ = 0;
  double ground_z_;
  sim::ExternalWrench wrench_;
  int contacts_ = 0;
  world::CollisionEvent events_[kMaxEvents];
  int event_count_ = 0;
  bool sensors_updated_ = false;
  world::WorldSensorOutputs sensors_;
  RemoteWorldStats stats_;
};

// Requests on a world's control port (a program that drives objects, edits
// the world or switches sensors). Each waits for the answer; throws
// std::runtime_error with the server's error text or on no answer.
class WorldControl {
 public:
  explicit WorldControl(const std::string& control_address, double timeout_s = 2.0);
  ~WorldControl();
  WorldControl(const WorldControl&) = delete;
  WorldControl& operator=(const WorldControl&) = delete;
  world::proto::WorldInfo hello();
  void create_object(const std::string& object_yaml);
  void delete_object(const std::string& name);
  void load_world(const std::string& world_yaml);
  void set_sensors(std::uint16_t vehicle, const std::string& world_sensors_yaml);
  void drive(const world::proto::DriveObject& pose);

 private:
  // send, wait for the answer with the same seq; returns its size in in_
  std::size_t request(const std::uint8_t* out, std::size_t n, std::uint32_t seq);
  void expect_ack(std::size_t n, const char* what);
  std::string address_;
  int fd_ = -1;
  double timeout_s_;
  std::uint32_t seq_ = 100;
  std::uint8_t in_[world::proto::kMaxDatagram + 1];
};

// throws std::runtime_error naming the address and what the server said
std::unique_ptr<RemoteWorldLink> connect_vehicle(const std::string& control_address,
                                                 const world::proto::CreateVehicle& request,
                                                 double connect_timeout_s = 5.0, double reply_timeout_s = 1.0);

}  // namespace hilsim::runtime
