#pragma once
// HIL_SENSOR fields_updated groups, from the generated MAVLink enum
// (enums.h): PX4 takes a sensor from HIL_SENSOR only when all the bits of
// its group are set.

#include <cstdint>

#include "mavlink/enums.h"

namespace hilsim::mavlink::hil_sensor_fields {

inline constexpr std::uint32_t kAccel = HIL_SENSOR_UPDATED_XACC | HIL_SENSOR_UPDATED_YACC | HIL_SENSOR_UPDATED_ZACC;
inline constexpr std::uint32_t kGyro = HIL_SENSOR_UPDATED_XGYRO | HIL_SENSOR_UPDATED_YGYRO | HIL_SENSOR_UPDATED_ZGYRO;
inline constexpr std::uint32_t kMag = HIL_SENSOR_UPDATED_XMAG | HIL_SENSOR_UPDATED_YMAG | HIL_SENSOR_UPDATED_ZMAG;
inline constexpr std::uint32_t kAbsPressure = HIL_SENSOR_UPDATED_ABS_PRESSURE;
inline constexpr std::uint32_t kDiffPressure = HIL_SENSOR_UPDATED_DIFF_PRESSURE;
inline constexpr std::uint32_t kPressureAlt = HIL_SENSOR_UPDATED_PRESSURE_ALT;
inline constexpr std::uint32_t kTemperature = HIL_SENSOR_UPDATED_TEMPERATURE;
// the barometer's three fields come together
inline constexpr std::uint32_t kBaro = kAbsPressure | kPressureAlt | kTemperature;

}  // namespace hilsim::mavlink::hil_sensor_fields
