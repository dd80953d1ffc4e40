#pragma once
// The reference autopilot's parameters, declared once: name (PX4's where
// PX4 has one), MAVLink type, default, unit, range, group and description.
// From this table come the ParameterSet the flight controller runs on (and
// so the parameter protocol: PARAM_VALUE index, type, value), the defaults,
// and docs/autopilot-parameters.md (`hilsim-autopilot --parameters-md`,
// checked against the page by ctest). PX4 keeps the same facts in each
// module's module.yaml.
//
// Thread safety: constant data.

#include <span>
#include <string>

#include "autopilot/airframe.h"
#include "autopilot/parameters.h"

namespace hilsim::autopilot {

struct ParameterSpec {
  const char* name;
  ParamType type;
  double default_value;  // unused when from_airframe
  double min, max;
  const char* unit;  // SI or PX4's (deg, deg/s, ms); "" when none
  const char* group;
  const char* description;
  bool from_airframe = false;  // the default is the airframe's (SYS_AUTOSTART, MPC_THR_HOVER)
};

std::span<const ParameterSpec> parameter_table();

// the table's parameters with their defaults (the airframe's where marked);
// throws std::invalid_argument for a table entry ParameterSet refuses
void declare_parameters(ParameterSet& set, const Airframe& airframe);

// the table as a Markdown page, one section per group
std::string parameter_table_markdown();

}  // namespace hilsim::autopilot
