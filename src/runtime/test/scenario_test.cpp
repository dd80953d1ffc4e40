#include "runtime/scenario.h"

#include <gtest/gtest.h>

namespace hilsim::runtime {
namespace {

TEST(Scenario, ParsesAFleetWithPx4Numbering) {
  const Scenario sc = parse_scenario(R"(
scenario:
  name: fleet
  sim_rate_hz: 500
  sync: lockstep
  seed: 7
vehicles:
  - name: lead
    model: x500
    link: {kind: px4-sitl}
  - name: wing
    model: iris
    count: 3
    formation: {shape: line, spacing_m: 5}
    pose: {north_m: 10}
)",
                                     "fleet.yaml");
  ASSERT_EQ(sc.vehicles.size(), 4u);
  EXPECT_EQ(sc.sim_rate_hz, 500);
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_EQ(sc.vehicles[0].name, "lead");
  EXPECT_EQ(sc.vehicles[0].sysid, 1);
  EXPECT_EQ(sc.vehicles[0].link.port, 4560);
  EXPECT_EQ(sc.vehicles[0].companion, "udp:127.0.0.1:14540");
  EXPECT_EQ(sc.vehicles[3].name, "wing3");
  EXPECT_EQ(sc.vehicles[3].instance, 3);
  EXPECT_EQ(sc.vehicles[3].sysid, 4);
  EXPECT_EQ(sc.vehicles[3].link.port, 4563);
  EXPECT_EQ(sc.vehicles[3].companion, "udp:127.0.0.1:14543");
  EXPECT_DOUBLE_EQ(sc.vehicles[3].pose.east_m, 10.0);
  EXPECT_DOUBLE_EQ(sc.vehicles[3].pose.north_m, 10.0);
  ASSERT_EQ(sc.ground_stations.size(), 1u);
  EXPECT_EQ(sc.ground_stations[0].spec, "udp:127.0.0.1:14550");
}

TEST(Scenario, GridAndCircleFormations) {
  const Scenario sc = parse_scenario(R"(
vehicles:
  - {name: g, count: 9, formation: {shape: grid, spacing_m: 3}}
  - {name: c, count: 4, formation: {shape: circle, radius_m: 10}}
)",
                                     "f.yaml");
  ASSERT_EQ(sc.vehicles.size(), 13u);
  EXPECT_DOUBLE_EQ(sc.vehicles[4].pose.north_m, 3.0);  // row 1, column 1 of a 3x3 grid
  EXPECT_DOUBLE_EQ(sc.vehicles[4].pose.east_m, 3.0);
  EXPECT_NEAR(sc.vehicles[10].pose.east_m, 10.0, 1e-9);  // 90 degrees round the circle
  EXPECT_EQ(sc.vehicles[12].sysid, 13);
}

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, BadFilesNameFileLineAndKey) {
  std::string e = error_of("scenario:\n  sim_rate_hz: 5\nvehicles:\n  - {name: a}\n");
  EXPECT_NE(e.find("bad.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("scenario.sim_rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("[50, 10000]"), std::string::npos) << e;

  e = error_of("scenario:\n  sync: fast\nvehicles:\n  - {name: a}\n");
  EXPECT_NE(e.find("lockstep"), std::string::npos) << e;

  e = error_of("scenario: {}\n");
  EXPECT_NE(e.find("missing required key 'vehicles'"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a}\n  - {name: a, instance: 5}\n");
  EXPECT_NE(e.find("duplicate vehicle name 'a'"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a, colour: red}\n");
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("colour"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a, link: {kind: px4-hitl}}\n");
  EXPECT_NE(e.find("needs 'device'"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a, link: {kind: px4-hitl, device: /dev/ttyACM0, ground_truth: true}}\n");
  EXPECT_NE(e.find("ground truth"), std::string::npos) << e;
}

TEST(Scenario, EngineOnlyFleetsMayPassSystemId255AndOthersMayNot) {
  const Scenario sc =
      parse_scenario("vehicles:\n  - {name: e, count: 1000, companion: none, link: {kind: none}}\n", "fleet.yaml");
  ASSERT_EQ(sc.vehicles.size(), 1000u);
  EXPECT_EQ(sc.vehicles[254].sysid, 255);
  EXPECT_EQ(sc.vehicles[255].sysid, 0);  // no MAVLink identity: kept off the router
  EXPECT_EQ(sc.vehicles[999].sysid, 0);
  EXPECT_EQ(sc.vehicles[999].name, "e1000");
  // vehicles that speak MAVLink cannot
  const std::string e = error_of("vehicles:\n  - {name: v, count: 300, link: {kind: px4-sitl, port: any}}\n");
  EXPECT_NE(e.find("past system id 255"), std::string::npos) << e;
}

TEST(Scenario, AnyPortLeavesThePortToTheOs) {
  const Scenario sc =
      parse_scenario("vehicles:\n  - {name: v, count: 3, link: {kind: px4-sitl, port: any}}\n", "a.yaml");
  ASSERT_EQ(sc.vehicles.size(), 3u);
  for (const VehicleConfig& v : sc.vehicles) {
    EXPECT_TRUE(v.link.any_port);
    EXPECT_EQ(v.link.port, 0);  // bound to 0: the OS picks, no duplicates to refuse
  }
  const std::string e = error_of("vehicles:\n  - {name: a, link: {kind: px4-sitl-udp, port: any}}\n");
  EXPECT_NE(e.find("'any' needs a link hilsim listens on"), std::string::npos) << e;
}

TEST(Scenario, HitlDefaultsAndPorts) {
  const Scenario sc = parse_scenario(
      "vehicles:\n  - {name: b, link: {kind: px4-hitl, device: /dev/ttyUSB0}}\n"
      "  - {name: a, link: {kind: ardupilot-json}}\n",
      "h.yaml");
  EXPECT_EQ(sc.vehicles[0].link.baud, 921600);
  EXPECT_FALSE(sc.vehicles[0].link.send_ground_truth);
  EXPECT_EQ(sc.vehicles[1].link.port, 9012);
  EXPECT_EQ(default_link_port(LinkKind::kArduPilotJson, 0), 9002);
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(Scenario, WorldSectionIsReadAndItsErrorsNameThePlace) {
  const Scenario sc = parse_scenario(
      "vehicles:\n  - {name: a}\nworld:\n  file: obstacles.xml\n  objects:\n"
      "    - {name: box1, shape: box, size_m: [1, 2, 3], position_ned_m: [4, 5, -1.5], tag: mine}\n"
      "    - {name: car, shape: cylinder, radius_m: 1, height_m: 2,\n"
      "       motion: {type: path, waypoints_ned_m: [[0, 0, -1], [5, 0, -1]], speed_m_s: 2}}\n",
      "w.yaml");
  ASSERT_TRUE(sc.has_world);
  EXPECT_NE(sc.world.file.find("obstacles.xml"), std::string::npos);
  ASSERT_EQ(sc.world.objects.size(), 2u);
  EXPECT_EQ(sc.world.objects[0].tag, "mine");
  EXPECT_EQ(sc.world.objects[1].motion.type, world::ObjectMotion::Type::kPath);
  EXPECT_FALSE(parse_scenario("vehicles:\n  - {name: a}\n", "w.yaml").has_world);
  EXPECT_EQ(sc.world.lighting, "as-is");
  EXPECT_EQ(parse_scenario("vehicles:\n  - {name: a}\nworld: {lighting: dusk}\n", "w.yaml").world.lighting, "dusk");

  std::string e = error_of("vehicles:\n  - {name: a}\nworld: {lighting: sunny}\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown lighting preset 'sunny' (one of: as-is, noon, morning"), std::string::npos) << e;

  // the sun from the clock, at the origin's latitude
  const Scenario sun = parse_scenario(
      "scenario: {origin: {lat_deg: -33.9, lon_deg: 151.2}}\nvehicles:\n  - {name: a}\n"
      "world: {time_of_day: \"17:45\", date: \"03-01\"}\n",
      "w.yaml");
  ASSERT_TRUE(sun.world.solar_hours);
  EXPECT_DOUBLE_EQ(*sun.world.solar_hours, 17.75);
  EXPECT_EQ(sun.world.day_of_year, 60);
  EXPECT_DOUBLE_EQ(sun.world.latitude_deg, -33.9);
  e = error_of("vehicles:\n  - {name: a}\nworld: {time_of_day: \"25:00\"}\n");
  EXPECT_NE(e.find("world.time_of_day"), std::string::npos) << e;
  EXPECT_NE(e.find("expected HH:MM"), std::string::npos) << e;
  e = error_of("vehicles:\n  - {name: a}\nworld: {time_of_day: \"12:00\", date: \"02-30\"}\n");
  EXPECT_NE(e.find("expected MM-DD"), std::string::npos) << e;
  e = error_of("vehicles:\n  - {name: a}\nworld: {time_of_day: \"12:00\", lighting: dusk}\n");
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  // per-run looks
  const Scenario looks = parse_scenario(
      "vehicles:\n  - {name: a}\nworld: {randomize: {seed: 5, geoms: [pad, \"crate_*\"], colour: 0.2}}\n", "w.yaml");
  EXPECT_EQ(looks.world.randomize.seed, 5u);
  EXPECT_EQ(looks.world.randomize.geoms.size(), 2u);
  EXPECT_TRUE(looks.world.randomize.any());
  e = error_of("vehicles:\n  - {name: a}\nworld: {randomize: {geoms: [pad]}}\n");
  EXPECT_NE(e.find("nothing to change"), std::string::npos) << e;
  e = error_of("vehicles:\n  - {name: a}\nworld: {randomize: {geoms: [\"c*x\"], colour: 0.1}}\n");
  EXPECT_NE(e.find("world.randomize.geoms[0]"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a}\nworld: {file: no_such_world.xml}\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("world file 'no_such_world.xml' not found"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a}\nworld:\n  objects:\n    - {name: t, shape: torus}\n");
  EXPECT_NE(e.find("bad.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("world.objects[0].shape"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a}\nworld:\n  sounds:\n    - {name: s, attached_to: ghost}\n");
  EXPECT_NE(e.find("no object named 'ghost'"), std::string::npos) << e;

  e = error_of("vehicles:\n  - {name: a}\nworld:\n  objects:\n    - {name: b, shape: box}\n");
  EXPECT_NE(e.find("size_m"), std::string::npos) << e;
}

}  // namespace
}  // namespace hilsim::runtime
