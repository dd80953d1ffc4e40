#include "autopilot/parameter_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace hilsim::autopilot {
namespace {

TEST(ParameterTable, EveryEntryIsAValidParameter) {
  std::set<std::string> names;
  for (const ParameterSpec& p : parameter_table()) {
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(names.insert(p.name).second) << "declared twice";
    EXPECT_LE(std::string(p.name).size(), Parameter::kMaxNameLength);
    EXPECT_LE(p.min, p.max);
    if (!p.from_airframe) {
      EXPECT_GE(p.default_value, p.min);
      EXPECT_LE(p.default_value, p.max);
    }
    if (p.type == ParamType::kInt32) {
      EXPECT_EQ(p.default_value, std::floor(p.default_value));
    }
    EXPECT_NE(std::string(p.description), "");
    EXPECT_NE(std::string(p.group), "");
  }
  EXPECT_GT(names.size(), 100u);
}

TEST(ParameterTable, DeclaresTheSetWithTheAirframesDefaults) {
  Airframe af = Airframe::quad_x();
  af.id = 4001;
  af.hover_thrust = 0.42;
  ParameterSet set;
  declare_parameters(set, af);
  ASSERT_EQ(set.size(), parameter_table().size());
  // the table's order is the parameter protocol's index order
  for (std::size_t i = 0; i < set.size(); ++i) EXPECT_EQ(set.at(i).name, parameter_table()[i].name);
  EXPECT_EQ(set.get("SYS_AUTOSTART"), 4001.0f);
  EXPECT_FLOAT_EQ(set.get("MPC_THR_HOVER"), 0.42f);
  EXPECT_FLOAT_EQ(set.get("MC_ROLL_P"), 6.5f);
  // the unit reaches the description the ground station shows
  EXPECT_EQ(set.find("MPC_XY_VEL_MAX")->description, "max horizontal speed (m/s)");
  EXPECT_EQ(set.find("EKF2_REQ_NSATS")->type, ParamType::kInt32);
}

TEST(ParameterTable, MarkdownHasARowPerParameter) {
  const std::string md = parameter_table_markdown();
  for (const ParameterSpec& p : parameter_table())
    EXPECT_NE(md.find(std::string("| `") + p.name + "` |"), std::string::npos) << p.name;
  EXPECT_NE(md.find("## rate loop"), std::string::npos);
  EXPECT_NE(md.find("| `MPC_THR_HOVER` | float | airframe | normalised |"), std::string::npos);
}

}  // namespace
}  // namespace hilsim::autopilot
