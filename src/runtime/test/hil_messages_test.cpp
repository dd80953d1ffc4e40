#include "runtime/hil_messages.h"

#include <gtest/gtest.h>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"

namespace hilsim::runtime {
namespace {

TEST(HilPublisher, HilSensorCarriesTheOutputsAndPx4Bits) {
  sim::SensorOutputs s;
  s.imu.accel_frd_m_s2 = Vec3(0.1, -0.2, -9.8);
  s.imu.gyro_frd_rad_s = Vec3(0.01, 0.02, 0.03);
  s.mag.field_frd_gauss = Vec3(0.21, 0.01, 0.43);
  s.baro.pressure_hpa = 955.0;
  s.baro.temperature_c = 12.0;
  s.baro.pressure_altitude_m = 488.0;
  const std::uint32_t updated = sim::sensor_updated::kImu | sim::sensor_updated::kBaro;
  HilPublisher pub(3);
  const mavlink::Frame f = pub.hil_sensor(s, updated, 123456);
  mavlink::HilSensor m;
  ASSERT_TRUE(mavlink::unpack(f, m));
  EXPECT_EQ(f.sysid, 3);
  EXPECT_EQ(m.time_usec, 123456u);
  EXPECT_FLOAT_EQ(m.zacc, -9.8f);
  EXPECT_FLOAT_EQ(m.zgyro, 0.03f);
  EXPECT_FLOAT_EQ(m.xmag, 0.21f);
  EXPECT_FLOAT_EQ(m.abs_pressure, 955.0f);
  EXPECT_EQ(m.fields_updated, 0x1A3Fu);  // accel, gyro, baro groups complete; no mag
  // every sim flag maps to its whole group
  EXPECT_EQ(hil_fields_updated(sim::sensor_updated::kAll), 0x1FFFu);
  EXPECT_EQ(hil_fields_updated(sim::sensor_updated::kMag), 0x1C0u);
  EXPECT_EQ(hil_fields_updated(sim::sensor_updated::kAirspeed), 0x400u);
  EXPECT_EQ(hil_fields_updated(0), 0u);
  // sequence numbers advance per frame on the link
  EXPECT_EQ(pub.hil_sensor(s, updated, 1).seq, f.seq + 1);
}

TEST(HilPublisher, HilGpsUnitsAndCourse) {
  sim::GpsSample g;
  g.lat_deg = 47.397742;
  g.lon_deg = 8.545594;
  g.alt_msl_m = 488.5;
  g.v_ned_m_s = Vec3(1.0, -2.0, 0.5);
  g.ground_speed_m_s = std::sqrt(5.0);
  g.course_deg = 296.565;
  g.fix_type = 3;
  g.eph_m = 0.9;
  g.epv_m = 1.8;
  g.satellites_visible = 10;
  HilPublisher pub(1);
  mavlink::HilGps m;
  ASSERT_TRUE(mavlink::unpack(pub.hil_gps(g, 5), m));
  EXPECT_EQ(m.lat, 473977420);
  EXPECT_EQ(m.lon, 85455940);
  EXPECT_EQ(m.alt, 488500);
  EXPECT_EQ(m.vn, 100);
  EXPECT_EQ(m.ve, -200);
  EXPECT_EQ(m.vd, 50);
  EXPECT_EQ(m.eph, 90);
  EXPECT_EQ(m.epv, 180);
  EXPECT_EQ(m.cog, 29657);
  EXPECT_EQ(m.fix_type, 3);
  g.ground_speed_m_s = 0.0;  // standing still: course unknown
  ASSERT_TRUE(mavlink::unpack(pub.hil_gps(g, 6), m));
  EXPECT_EQ(m.cog, 65535);
}

TEST(ActuatorControls, DecodesModeFlagsAndClampsBadValues) {
  mavlink::HilActuatorControls m;
  m.time_usec = 4000;
  m.mode = 129;
  m.flags = 1;
  m.controls[0] = 0.5f;
  m.controls[1] = std::numeric_limits<float>::quiet_NaN();
  m.controls[2] = 7.0f;
  const auto c = decode_actuator_controls(mavlink::pack(m, 1, 1, 0));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->time_usec, 4000u);
  EXPECT_TRUE(c->input.armed);
  EXPECT_TRUE(c->lockstep);
  EXPECT_DOUBLE_EQ(c->input.controls[0], 0.5);
  EXPECT_DOUBLE_EQ(c->input.controls[1], 0.0);
  EXPECT_DOUBLE_EQ(c->input.controls[2], 1.0);
  mavlink::Heartbeat hb;
  EXPECT_FALSE(decode_actuator_controls(mavlink::pack(hb, 1, 1, 0)).has_value());
}

TEST(HilPublisher, GroundTruthAndDistance) {
  sim::KinematicSample t;
  t.state.p_ned_m = Vec3(10, 0, -5);
  t.state.v_ned_m_s = Vec3(2, 0, 0);
  const geo::Geodesy geo({47.0, 8.0, 500.0});
  HilPublisher pub(1);
  mavlink::HilStateQuaternion q;
  ASSERT_TRUE(
      mavlink::unpack(pub.hil_state_quaternion(t, geo, Vec3(0, 0, -kStandardGravity), Vec3::Zero(), 1.225, 9), q));
  EXPECT_FLOAT_EQ(q.attitude_quaternion[0], 1.0f);
  EXPECT_NEAR(q.alt, 505000, 2);
  EXPECT_GT(q.lat, 470000000);
  EXPECT_EQ(q.vx, 200);
  EXPECT_EQ(q.true_airspeed, 200);
  EXPECT_EQ(q.zacc, -1000);
  sim::RangeSample r;
  r.distance_m = 4.2;
  r.valid = true;
  r.min_distance_m = 0.1;
  r.max_distance_m = 40;
  mavlink::DistanceSensor d;
  ASSERT_TRUE(mavlink::unpack(pub.distance_sensor(r, 2000000), d));
  EXPECT_EQ(d.current_distance, 420);
  EXPECT_EQ(d.orientation, 25);
  EXPECT_EQ(d.time_boot_ms, 2000u);
}

}  // namespace
}  // namespace hilsim::runtime
