// Tests of the generated typed messages (mavlink/messages.h from hilsim.xml).
#include "mavlink/messages.h"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "mavlink/encoder.h"
#include "mavlink/message_table.h"
#include "mavlink/parser.h"
#include "mavlink/test/message_json.h"

namespace hilsim::mavlink {
namespace {

using namespace hilsim::mavlink::testing;

TEST(Messages, AllRequestedMessagesAreTyped) {
  std::set<std::string> names;
  for_each_message_type([&](auto tag) { names.insert(decltype(tag)::type::kName); });
  EXPECT_EQ(names.size(), 51u);
  EXPECT_EQ(kTypedMessageCount, 51u);
  for (const char* n : {"HEARTBEAT",
                        "SYS_STATUS",
                        "SYSTEM_TIME",
                        "HIL_SENSOR",
                        "HIL_GPS",
                        "HIL_STATE_QUATERNION",
                        "HIL_ACTUATOR_CONTROLS",
                        "HIL_OPTICAL_FLOW",
                        "DISTANCE_SENSOR",
                        "OBSTACLE_DISTANCE",
                        "NAMED_VALUE_FLOAT",
                        "NAMED_VALUE_INT",
                        "COMMAND_LONG",
                        "COMMAND_INT",
                        "COMMAND_ACK",
                        "SET_POSITION_TARGET_LOCAL_NED",
                        "POSITION_TARGET_LOCAL_NED",
                        "LANDING_TARGET",
                        "ATTITUDE",
                        "ATTITUDE_QUATERNION",
                        "LOCAL_POSITION_NED",
                        "GLOBAL_POSITION_INT",
                        "GPS_RAW_INT",
                        "PARAM_REQUEST_LIST",
                        "PARAM_REQUEST_READ",
                        "PARAM_VALUE",
                        "PARAM_SET",
                        "MISSION_REQUEST_LIST",
                        "MISSION_COUNT",
                        "MISSION_REQUEST_INT",
                        "MISSION_ITEM_INT",
                        "MISSION_ACK",
                        "MISSION_CURRENT",
                        "MISSION_ITEM_REACHED",
                        "MISSION_CLEAR_ALL",
                        "TIMESYNC",
                        "EXTENDED_SYS_STATE",
                        "HOME_POSITION",
                        "AUTOPILOT_VERSION",
                        "MANUAL_CONTROL",
                        "STATUSTEXT",
                        "CAMERA_INFORMATION",
                        "VIDEO_STREAM_INFORMATION",
                        "CAMERA_SETTINGS",
                        "STORAGE_INFORMATION",
                        "CAMERA_CAPTURE_STATUS",
                        "CAMERA_IMAGE_CAPTURED",
                        "GIMBAL_MANAGER_INFORMATION",
                        "GIMBAL_MANAGER_STATUS",
                        "GIMBAL_MANAGER_SET_ATTITUDE",
                        "GIMBAL_DEVICE_ATTITUDE_STATUS"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}

// mavgen computes crc_extra, lengths and target offsets from the XML by
// itself; the table holds the reference's values: they must agree
TEST(Messages, GeneratedConstantsMatchTheReferenceTable) {
  for_each_message_type([](auto tag) {
    using M = typename decltype(tag)::type;
    const MessageInfo* info = message_info(M::kId);
    ASSERT_NE(info, nullptr) << M::kName;
    EXPECT_STREQ(info->name, M::kName);
    EXPECT_EQ(info->crc_extra, M::kCrcExtra) << M::kName;
    EXPECT_EQ(info->min_len, M::kMinLen) << M::kName;
    EXPECT_EQ(info->max_len, M::kMaxLen) << M::kName;
    EXPECT_EQ(info->target_system_offset, M::kTargetSystemOffset) << M::kName;
    EXPECT_EQ(info->target_component_offset, M::kTargetComponentOffset) << M::kName;
    // field metadata tiles the payload exactly
    std::size_t base = 0, all = 0;
    for (const FieldInfo& f : M::kFields) {
      const std::size_t size = f.element_size * (f.array_len ? f.array_len : 1);
      all += size;
      if (!f.extension) base += size;
      EXPECT_LE(f.offset + size, M::kMaxLen) << M::kName << "." << f.name;
    }
    EXPECT_EQ(base, M::kMinLen) << M::kName;
    EXPECT_EQ(all, M::kMaxLen) << M::kName;
  });
}

TEST(Messages, WireOffsetsSpotChecks) {
  auto offset = [](const auto& fields, const char* name) {
    for (const FieldInfo& f : fields) {
      if (std::strcmp(f.name, name) == 0) return static_cast<int>(f.offset);
    }
    return -1;
  };
  EXPECT_EQ(offset(HilSensor::kFields, "fields_updated"), 60);
  EXPECT_EQ(offset(HilSensor::kFields, "id"), 64);
  EXPECT_EQ(offset(HilGps::kFields, "yaw"), 37);
  EXPECT_EQ(offset(HilActuatorControls::kFields, "flags"), 8);
  EXPECT_EQ(offset(HilActuatorControls::kFields, "mode"), 80);
  EXPECT_EQ(offset(CameraInformation::kFields, "cam_definition_uri"), 95);
  EXPECT_EQ(offset(VideoStreamInformation::kFields, "uri"), 53);
  EXPECT_EQ(offset(AutopilotVersion::kFields, "uid"), 8);
  EXPECT_EQ(offset(ManualControl::kFields, "target"), 10);
}

TEST(Messages, EncodeLayoutOfHilSensor) {
  HilSensor s;
  s.time_usec = 0x0102030405060708ull;
  s.xacc = 1.0f;
  s.fields_updated = 0x80001FFFu;
  s.id = 3;
  std::uint8_t out[HilSensor::kMaxLen];
  ASSERT_EQ(s.encode(out), 65u);
  EXPECT_EQ(out[0], 0x08);
  EXPECT_EQ(out[7], 0x01);
  EXPECT_EQ(out[11], 0x3F);  // 1.0f = 0x3F800000, high byte last
  EXPECT_EQ(out[10], 0x80);
  EXPECT_EQ(out[60], 0xFF);
  EXPECT_EQ(out[63], 0x80);
  EXPECT_EQ(out[64], 3);
}

TEST(Messages, RoundTripRandomValuesEveryMessage) {
  Rng rng(20240601);
  for_each_message_type([&](auto tag) {
    using M = typename decltype(tag)::type;
    for (int i = 0; i < 50; ++i) {
      const M msg = random_message<M>(rng);
      std::array<std::uint8_t, M::kMaxLen> buf{};
      ASSERT_EQ(msg.encode(buf.data()), M::kMaxLen);
      const M back = M::decode(buf.data(), buf.size());
      ASSERT_EQ(json_diff(fields_json(msg), fields_json(back)), "") << M::kName;
      // through a frame: v2 truncated, v1 where the id fits (extensions read as zero)
      const Frame f2 = pack(msg, 1, 1, 0, 2);
      ASSERT_EQ(json_diff(fields_json(msg), fields_json(M::decode(f2.payload(), f2.payload_len))), "") << M::kName;
      if constexpr (M::kId < 256) {
        const Frame f1 = pack(msg, 1, 1, 0, 1);
        EXPECT_EQ(f1.payload_len, M::kMinLen);
        ASSERT_EQ(json_diff(fields_json(without_extensions(msg)), fields_json(M::decode(f1.payload(), f1.payload_len))),
                  "")
            << M::kName;
      }
    }
  });
}

TEST(Messages, DecodeZeroFillsShortPayloads) {
  GpsRawInt g;
  g.time_usec = 77;
  g.satellites_visible = 12;
  g.yaw = 1234;  // extension
  std::array<std::uint8_t, GpsRawInt::kMaxLen> buf{};
  g.encode(buf.data());
  const GpsRawInt v1 = GpsRawInt::decode(buf.data(), GpsRawInt::kMinLen);
  EXPECT_EQ(v1.satellites_visible, 12);
  EXPECT_EQ(v1.yaw, 0);
  const GpsRawInt none = GpsRawInt::decode(buf.data(), 0);
  EXPECT_EQ(none.time_usec, 0u);
  const GpsRawInt longer = GpsRawInt::decode(buf.data(), 255);  // longer than max: extra ignored
  EXPECT_EQ(longer.yaw, 1234);
}

TEST(Messages, TextAndDispatch) {
  Statustext st;
  st.severity = 6;
  set_text(st.text, "preflight ok");
  const Frame f = pack(st, 1, 1, 9);
  Parser p;
  int seen = 0;
  p.feed(f.raw.data(), f.raw_len, [&](const Frame& fr) {
    const bool typed = visit_message(fr, [&](const auto& msg) {
      using M = std::decay_t<decltype(msg)>;
      if constexpr (std::is_same_v<M, Statustext>) {
        EXPECT_EQ(text_of(msg.text), "preflight ok");
        EXPECT_EQ(msg.severity, 6);
        ++seen;
      } else {
        ADD_FAILURE() << "dispatched to " << M::kName;
      }
    });
    EXPECT_TRUE(typed);
  });
  EXPECT_EQ(seen, 1);
  Statustext out;
  EXPECT_TRUE(unpack(f, out));
  EXPECT_EQ(out, st);
  Heartbeat hb;
  EXPECT_FALSE(unpack(f, hb));
}

}  // namespace
}  // namespace hilsim::mavlink
