#include "world/contact_reaction.h"

#include <algorithm>
#include <cmath>

namespace hilsim::world {

ContactReaction::ContactReaction(const sim::CollisionShape& shape, double dt_s) : shape_(shape), dt_s_(dt_s) {}

sim::ExternalWrench ContactReaction::evaluate(TimeNs t_ns, const WorldContact* contacts, int count,
                                              const sim::RigidBodyState& x) {
  event_count_ = 0;
  sim::ExternalWrench w;
  const sim::CollisionReactionParams& p = shape_.reaction;
  const Mat3 R = x.q_ned_body.normalized().toRotationMatrix();
  const bool capped = shape_.mass_kg > 0 && shape_.inertia_body_kg_m2.determinant() > 0;
  const Mat3 inertia_inv = capped ? Mat3(shape_.inertia_body_kg_m2.inverse()) : Mat3::Zero();
  for (int e = 0; e < episode_count_; ++e) episodes_[e].seen = false;

  Vec3 torque_ned = Vec3::Zero();
  for (int i = 0; i < count; ++i) {
    const WorldContact& c = contacts[i];
    // points sharing this contact's pair
    int n_pair = 0;
    for (int j = 0; j < count; ++j) n_pair += contacts[j].pair == c.pair ? 1 : 0;
    const Vec3 r = c.point_ned_m - x.p_ned_m;
    const Vec3 v_point = x.v_ned_m_s + (R * x.omega_body_rad_s).cross(r);
    const Vec3 v_rel = v_point - c.obstacle_velocity_ned_m_s;
    const Vec3& n = c.normal_ned;
    const double v_n = v_rel.dot(n);

    double k = p.stiffness_n_m / n_pair, damp = p.damping_n_s_m / n_pair, ct = p.tangential_damping_n_s_m / n_pair;
    if (capped) {
      const Vec3 rxn_body = R.transpose() * r.cross(n);
      const double m_eff = 1.0 / (1.0 / shape_.mass_kg + rxn_body.dot(inertia_inv * rxn_body)) / n_pair;
      k = std::min(k, m_eff / (4.0 * dt_s_ * dt_s_));
      damp = std::min(damp, m_eff / (2.0 * dt_s_));
      ct = std::min(ct, m_eff / (2.0 * dt_s_));
    }
    const double f_n = std::max(0.0, k * c.depth_m - damp * v_n);
    Vec3 f = f_n * n;
    const Vec3 v_t = v_rel - v_n * n;
    const double vt = v_t.norm();
    if (vt > 1e-9) f -= std::min(p.friction_coefficient * f_n, ct * vt) * (v_t / vt);
    w.force_ned_n += f;
    torque_ned += r.cross(f);
    max_depth_m_ = std::max(max_depth_m_, c.depth_m);

    // contact episodes, one per obstacle geom
    int e = 0;
    while (e < episode_count_ && episodes_[e].obstacle_geom != c.obstacle_geom) ++e;
    if (e == episode_count_ && episode_count_ < kMaxEpisodes) {
      episodes_[episode_count_++] = Episode{c.obstacle_geom, 0.0, false};
      ++impacts_;
      if (event_count_ < kMaxEvents) {
        CollisionEvent& ev = events_[event_count_++];
        ev = CollisionEvent{};
        ev.sim_time_ns = t_ns;
        ev.begin = true;
        ev.obstacle_geom = c.obstacle_geom;
        ev.vehicle_geom = c.vehicle_geom;
        ev.normal_ned = n;
        ev.approach_speed_m_s = std::max(0.0, -v_n);
      }
    }
    if (e < episode_count_) {
      episodes_[e].seen = true;
      episodes_[e].impulse_n_s += f_n * dt_s_;
    }
  }
  // episodes without a contact this step have ended
  for (int e = 0; e < episode_count_;) {
    if (episodes_[e].seen) {
      ++e;
      continue;
    }
    if (event_count_ < kMaxEvents) {
      CollisionEvent& ev = events_[event_count_++];
      ev = CollisionEvent{};
      ev.sim_time_ns = t_ns;
      ev.begin = false;
      ev.obstacle_geom = episodes_[e].obstacle_geom;
      ev.impulse_n_s = episodes_[e].impulse_n_s;
    }
    episodes_[e] = episodes_[--episode_count_];
  }
  w.torque_body_n_m = R.transpose() * torque_ned;
  return w;
}

WorldCoupling::WorldCoupling(std::unique_ptr<VehicleWorld> view, const sim::CollisionShape& shape, double dt_s)
    : view_(std::move(view)), reaction_(shape, dt_s) {}

const sim::ExternalWrench& WorldCoupling::before_step(TimeNs t_end_ns) {
  view_->set_time(t_end_ns);
  return wrench_;
}

int WorldCoupling::after_step(TimeNs t_ns, const sim::RigidBodyState& x) {
  view_->set_vehicle_state(t_ns, x);
  const int n = view_->collide();
  wrench_ = reaction_.evaluate(t_ns, view_->contacts(), n, x);
  return n;
}

}  // namespace hilsim::world
