#pragma once
// Airframe: what the flight software knows about the vehicle it flies, as a
// PX4 user configures it (SYS_AUTOSTART selects one) — the rotor layout in
// PX4 motor order, the motors' thrust scale, the rate loop's inertia scale,
// the hover thrust and any parameter overrides. It is read from the
// autopilot's own airframe files (airframes/<id>_<name>.yaml), never from the
// simulator's model: the vehicle flown may differ from it, as a real one does.
//
// Thrust curve of an ESC + motor + prop, normalised to full command: either
//   speed linear in the command: s(u) = r + (1 - r) u (r = idle_speed_ratio),
//   F(u) = F_max s(u)^2, so u = (sqrt(F / F_max) - r) / (1 - r);
// or, with a thrust model factor f in [0, 1] (PX4's THR_MDL_FAC),
//   F(u) = F_max ((1 - f) u + f u^2), solved for u;
// u clamped to [0, 1] either way.
// Normalised collective thrust (PX4's MPC_THR_HOVER scale) is
//   T_norm = sum F_i / (n F_max).
//
// Units: SI. Thread safety: a value type; const methods are thread-safe.

#include <string>
#include <utility>
#include <vector>

#include "math/types.h"

namespace hilsim::autopilot {

struct RotorGeometry {
  Vec3 position_body_m = Vec3::Zero();  // FRD, about the centre of mass
  Vec3 axis_body = Vec3(0, 0, -1);  // thrust direction (unit)
  int spin = 1;  // +1 counter-clockwise seen from above, -1 clockwise
};

struct Airframe {
  static constexpr int kMaxRotors = 12;
  int id = 4001;  // SYS_AUTOSTART
  std::string name = "x500";
  std::vector<RotorGeometry> rotors;  // PX4 motor order: rotors[0] is motor 1
  double rotor_max_thrust_n = 8.55;  // per rotor at full command
  double idle_speed_ratio = 0.15;  // rotor speed at command 0 / at command 1
  double thrust_model_factor = -1.0;  // THR_MDL_FAC in [0, 1]; negative: the speed-linear law
  double moment_coefficient_m = 0.016;  // reaction torque per thrust
  double motor_time_constant_s = 0.02;  // for reference (docs, tuning)
  Vec3 rate_loop_inertia_kg_m2 = Vec3(0.0217, 0.0217, 0.04);  // torque scale of the rate loop
  double hover_thrust = 0.59;  // MPC_THR_HOVER default (normalised)
  // PX4-style parameter overrides (name, value), applied over the defaults
  std::vector<std::pair<std::string, double>> parameters;
  std::string source;  // file it was read from (messages)

  int rotor_count() const { return static_cast<int>(rotors.size()); }
  // per rotor thrust at u = 0 and u = 1 (N)
  double rotor_thrust_min_n() const;
  double rotor_thrust_max_n() const { return rotor_max_thrust_n; }
  // u in [0, 1] for a rotor thrust (N), and back
  double command_from_thrust(double thrust_n) const;
  double thrust_from_command(double u) const;
  // collective thrust at full command on all rotors (N, along -z body)
  double max_collective_thrust_n() const;
  // the rotor command u that gives the normalised collective thrust t
  double command_for_normalised_thrust(double t) const;

  // throws std::invalid_argument naming the airframe and the bad field
  void validate() const;

  // built-in layouts with x500 motors: the PX4 quad-X (x500) and hexa-X
  static Airframe quad_x(double arm_m = 0.246);
  static Airframe hexa_x(double arm_m = 0.275);
};

// The autopilot's airframe directories: $HILSIM_AIRFRAME_PATH (colon list),
// then the shipped ones (data_dirs("airframes")).
std::vector<std::string> default_airframe_search_path();
// An airframe by SYS_AUTOSTART id ("4001"), name ("x500"), file stem
// ("4001_x500") or path to a .yaml file; throws ConfigError naming the file,
// line and key of a bad file, or what was searched for a missing one.
Airframe load_airframe(const std::string& id_name_or_path,
                       const std::vector<std::string>& search_dirs = default_airframe_search_path());

}  // namespace hilsim::autopilot
