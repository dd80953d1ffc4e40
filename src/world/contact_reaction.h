#pragma once
// Turns a vehicle's contacts with the world into the spring-damper reaction
// the vehicle model receives (paper §5.1: hit normal + impulse -> reaction),
// and tracks contact episodes for the collision log.
//
// Per geom pair in contact (its n contact points share the pair's constants):
//   F_n = max(0, k d - c v_n) / n      d: depth, v_n: relative normal speed (< 0 approaching)
//   F_t = -min(mu F_n, c_t |v_t|) v_t / |v_t|
// applied at each contact point (force in NED, torque about the centre of
// mass in body axes). The reaction found at the end of step k acts over step
// k+1 (impact latency: one sim period), so it is an explicit force; k, c and
// c_t are capped for each point at what an explicit step can carry for the
// point's effective mass m_eff = 1 / (1/m + |r x n|^2 / I_n):
//   k <= m_eff / (4 dt^2),  c, c_t <= m_eff / (2 dt)
// (the caps apply only when the preset gives mass and inertia).
//
// Thread safety: none; one per vehicle, on its sim thread.

#include <array>
#include <cstdint>
#include <memory>

#include "common/time.h"
#include "sim/collision_shape.h"
#include "sim/vehicle_state.h"
#include "world/world.h"

namespace hilsim::world {

struct CollisionEvent {
  TimeNs sim_time_ns = 0;
  bool begin = true;  // false: the contact with this obstacle ended
  int obstacle_geom = -1;
  int vehicle_geom = 0;  // index into the shape's geoms (first contact)
  Vec3 normal_ned = Vec3::Zero();  // at the first contact
  double approach_speed_m_s = 0;  // at the first contact (>= 0)
  double impulse_n_s = 0;  // end events: the normal impulse over the episode
  std::array<char, 32> obstacle{};  // its name, when known (filled by whoever reports it)
  int broken_rotor = -1;  // the rotor this hit broke (preset rotor_strike_breaks_rotor), or -1
};

class ContactReaction {
 public:
  static constexpr int kMaxEpisodes = 16;
  static constexpr int kMaxEvents = 32;

  ContactReaction(const sim::CollisionShape& shape, double dt_s);

  // the wrench for the next step from the contacts found at state x, time t
  sim::ExternalWrench evaluate(TimeNs t_ns, const WorldContact* contacts, int count, const sim::RigidBodyState& x);

  // episodes that began or ended in the last evaluate()
  const CollisionEvent* events() const { return events_; }
  int event_count() const { return event_count_; }
  // totals
  std::uint64_t impacts() const { return impacts_; }
  double max_depth_m() const { return max_depth_m_; }

 private:
  struct Episode {
    int obstacle_geom = -1;
    double impulse_n_s = 0;
    bool seen = false;
  };
  sim::CollisionShape shape_;
  double dt_s_;
  Episode episodes_[kMaxEpisodes];
  int episode_count_ = 0;
  CollisionEvent events_[kMaxEvents];
  int event_count_ = 0;
  std::uint64_t impacts_ = 0;
  double max_depth_m_ = 0;
};

// A vehicle's coupling to the world around its model's step:
//   w = coupling.before_step(t_end);   // objects to the step's end; the reaction to apply
//   vehicle.step(u, w);
//   coupling.after_step(t, state);     // contacts at the new state -> next reaction
class WorldCoupling {
 public:
  WorldCoupling(std::unique_ptr<VehicleWorld> view, const sim::CollisionShape& shape, double dt_s);

  const sim::ExternalWrench& before_step(TimeNs t_end_ns);
  int after_step(TimeNs t_ns, const sim::RigidBodyState& x);

  VehicleWorld& view() { return *view_; }
  const VehicleWorld& view() const { return *view_; }
  const ContactReaction& reaction() const { return reaction_; }
  const sim::ExternalWrench& wrench() const { return wrench_; }

 private:
  std::unique_ptr<VehicleWorld> view_;
  ContactReaction reaction_;
  sim::ExternalWrench wrench_;
};

}  // namespace hilsim::world
