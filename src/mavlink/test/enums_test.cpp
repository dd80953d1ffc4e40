#include "mavlink/enums.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace hilsim::mavlink {
namespace {

TEST(Enums, ValuesAndWidthsFromTheSpecification) {
  EXPECT_EQ(MAV_CMD_REQUEST_MESSAGE, 512);
  EXPECT_EQ(MAV_CMD_COMPONENT_ARM_DISARM, 400);
  EXPECT_EQ(MAV_RESULT_IN_PROGRESS, 5);
  EXPECT_EQ(MAV_TYPE_QUADROTOR, 2);
  EXPECT_EQ(MAV_AUTOPILOT_PX4, 12);
  EXPECT_EQ(MAV_MODE_FLAG_SAFETY_ARMED, 0x80);
  EXPECT_EQ(MAV_STATE_ACTIVE, 4);
  EXPECT_EQ(MAV_FRAME_LOCAL_NED, 1);
  EXPECT_EQ(MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, 6);
  EXPECT_EQ(MAV_MISSION_INVALID_SEQUENCE, 13);
  EXPECT_EQ(MAV_PARAM_TYPE_REAL32, 9);
  EXPECT_EQ(MAV_SEVERITY_INFO, 6);
  EXPECT_EQ(MAV_LANDED_STATE_IN_AIR, 2);
  EXPECT_EQ(HIL_SENSOR_UPDATED_RESET, 0x80000000u);
  EXPECT_EQ(HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP, 1);
  EXPECT_EQ(POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE, 0x800);
  EXPECT_EQ(GPS_FIX_TYPE_3D_FIX, 3);
  EXPECT_EQ(MAV_COMP_ID_AUTOPILOT1, 1);
  EXPECT_EQ(MAV_COMP_ID_MISSIONPLANNER, 190);
  EXPECT_EQ(MAV_VTOL_STATE_MC, 3);
  // values added from common.xml for the reference autopilot
  EXPECT_EQ(MAV_SYS_STATUS_SENSOR_3D_GYRO, 0x1u);
  EXPECT_EQ(MAV_SYS_STATUS_SENSOR_AHRS, 0x200000u);
  EXPECT_EQ(MAV_SYS_STATUS_SENSOR_PREARM_CHECK, 0x10000000u);
  EXPECT_EQ(MAV_FRAME_MISSION, 2);
  EXPECT_EQ(MAV_CMD_NAV_LOITER_TURNS, 18);
  EXPECT_EQ(MAV_CMD_NAV_LAST, 95);
  EXPECT_EQ(MAV_CMD_DO_CHANGE_SPEED, 178);
  EXPECT_EQ(MAV_CMD_DO_PAUSE_CONTINUE, 193);
  EXPECT_EQ(MAV_CMD_DO_SET_MISSION_CURRENT, 224);
  static_assert(std::is_same_v<std::underlying_type_t<MavSysStatusSensor>, std::uint32_t>);
  static_assert(std::is_same_v<std::underlying_type_t<MavCmd>, std::uint16_t>);
  static_assert(std::is_same_v<std::underlying_type_t<HilSensorUpdatedFlags>, std::uint32_t>);
  static_assert(std::is_same_v<std::underlying_type_t<MavProtocolCapability>, std::uint64_t>);
}

}  // namespace
}  // namespace hilsim::mavlink
