// The framework core with an in-process world: what the world's sensors
// report reaches the ground station as MAVLink, and a vehicle stands on
// the box it was spawned on.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "core_test_support.h"
#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "math/rotation.h"
#include "runtime/core.h"

namespace hilsim::runtime {
namespace {

// a UDP socket on 127.0.0.1, as a ground station listens; the OS picks its port
struct Listener {
  int fd = -1;
  int port = 0;
  Listener() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) ADD_FAILURE() << "bind";
    socklen_t n = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
  }
  ~Listener() { close(fd); }
  template <class F>
  void drain(mavlink::Parser& p, F&& on_frame) {
    std::uint8_t buf[4096];
    for (;;) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n <= 0) return;
      p.feed(buf, static_cast<std::size_t>(n), on_frame);
    }
  }
  // the same, with the sender's address of each datagram (hilsim's router, to answer)
  template <class F>
  void drain_from(mavlink::Parser& p, F&& on_frame) {
    std::uint8_t buf[4096];
    for (;;) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) return;
      p.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) { on_frame(f, from); });
    }
  }
  void send_to(const mavlink::Frame& f, const sockaddr_in& to) const {
    sendto(fd, f.data(), f.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
};

TEST(WorldCore, WorldSensorsReportToTheGroundStationAsMavlink) {
  Listener gcs;
  const int port = gcs.port;
  const std::string yaml =
      "scenario: {name: ws, duration_s: 1.0, realtime: false}\n"
      "ground_stations: [udp:127.0.0.1:" +
      std::to_string(port) +
      "]\n"
      "vehicles:\n"
      "  - name: v\n"
      "    model: x500\n"
      "    pose: {north_m: -8, east_m: 15}\n"  // on the platform
      "    companion: none\n"
      "    link: {kind: none, route_mavlink: true}\n"
      "    world_sensors:\n"
      "      ranges: [{name: front, direction_frd: [1, 0, 0], max_m: 40, rate_hz: 25, noise_m: 0}]\n"
      "      lidar: {beams: 36, rate_hz: 5, max_m: 40, noise_m: 0}\n"
      "      areas: {rate_hz: 25}\n"
      "world:\n"
      "  file: obstacles.xml\n"
      "  areas: [{name: deck, center_ned_m: [-8, 15, -2], size_m: [3, 3, 2]}]\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "ws.yaml"), opts);
  // spawned on the platform's top (1.5 m), not the floor under it
  EXPECT_NEAR(core.sessions()[0]->vehicle().truth().state.p_ned_m.z(), -1.5 - 0.2, 0.01);
  core.start();
  mavlink::Parser parser;
  std::map<std::uint32_t, int> seen;
  double front_cm = -1;
  int obstacle_sectors = 0;
  std::string texts;
  auto on_frame = [&](const mavlink::Frame& f) {
    if (f.compid != 158) return;
    ++seen[f.msgid];
    mavlink::DistanceSensor d;
    if (mavlink::unpack(f, d) && d.id == 1) front_cm = d.current_distance;
    mavlink::ObstacleDistance o;
    if (mavlink::unpack(f, o)) {
      obstacle_sectors = 0;
      for (auto v : o.distances) obstacle_sectors += v != 65535 ? 1 : 0;
    }
    mavlink::Statustext t;
    if (mavlink::unpack(f, t)) texts += std::string(t.text.data(), strnlen(t.text.data(), t.text.size())) + ";";
  };
  ASSERT_TRUE(testing::wait_for(
      [&] {
        gcs.drain(parser, on_frame);
        return core.sessions()[0]->finished();
      },
      30));
  core.stop();
  gcs.drain(parser, on_frame);
  // 1 s of sim: 25 range readings, 5 scans, one area event (entered at start)
  EXPECT_GE(seen[mavlink::DistanceSensor::kId], 20);
  EXPECT_GE(seen[mavlink::ObstacleDistance::kId], 4);
  EXPECT_EQ(obstacle_sectors, 36);
  EXPECT_EQ(seen[mavlink::NamedValueInt::kId], 1);
  EXPECT_NE(texts.find("area 'deck': entered"), std::string::npos) << texts;
  // facing north along E = 15 nothing is within 40 m (wall_north ends at E = 10):
  // reported as max + 1 cm, as MAVLink says
  EXPECT_EQ(front_cm, 4001);
}

}  // namespace
}  // namespace hilsim::runtime

#include "runtime/remote_world.h"
#include "runtime/world_server.h"
#include "sim/collision_shape.h"
#include "sim/model_preset.h"
#include "sim/vehicle.h"

namespace hilsim::runtime {
namespace {

// a world server on its own thread, on an OS-assigned port
struct ServerThread {
  std::unique_ptr<WorldServer> server;
  std::thread thread;
  explicit ServerThread(const world::WorldConfig& c) {
    WorldServerOptions o;
    o.port = 0;
    o.world = c;
    o.quiet = true;
    server = std::make_unique<WorldServer>(o);
    thread = std::thread([this] { server->run(); });
  }
  ~ServerThread() {
    server->stop();
    thread.join();
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(server->control_port()); }
};

world::WorldConfig obstacles_world() {
  world::WorldConfig c;
  c.file = std::string(HILSIM_SOURCE_DIR) + "/worlds/obstacles.xml";
  return c;
}

sim::VehicleSetup wall_run_setup() {
  sim::VehicleSetup s;
  s.initial.p_ned_m = Vec3(23.0, 0.3, -3);
  s.initial.v_ned_m_s = Vec3(5, 0, 0);  // at wall_north
  s.start_on_ground = false;
  return s;
}

TEST(RemoteWorld, ALockstepRunThroughHilsimWorldMatchesTheInProcessWorldBitForBit) {
  const world::WorldConfig wc = obstacles_world();
  sim::ActuatorInput u;
  u.armed = true;
  for (int i = 0; i < 4; ++i) u.controls[static_cast<std::size_t>(i)] = 0.73;

  // in-process
  world::VehicleEntry e;
  e.name = "x500";
  e.shape = sim::load_collision_shape("x500");
  e.initial = wall_run_setup().initial;
  world::World w(wc, {e});
  world::WorldCoupling coupling(w.make_view(0), e.shape, 1.0 / 250);
  sim::Vehicle local(sim::load_model("x500"), wall_run_setup(), &coupling.view());
  coupling.before_step(0);
  coupling.after_step(0, local.truth().state);

  // through the protocol
  ServerThread server(wc);
  world::proto::CreateVehicle req;
  req.name = "x500";
  req.model = "x500";
  req.p_ned_m = e.initial.p_ned_m;
  auto link = connect_vehicle(server.address(), req);
  sim::Vehicle remote(sim::load_model("x500"), wall_run_setup(), link.get());
  link->exchange(0, remote.truth().state, true);

  int impacts_local = 0, impacts_remote = 0;
  for (int k = 0; k < 500; ++k) {
    local.step(u, coupling.before_step(local.time_ns() + local.period_ns()));
    coupling.after_step(local.time_ns(), local.truth().state);
    for (int i = 0; i < coupling.reaction().event_count(); ++i) impacts_local += coupling.reaction().events()[i].begin;
    remote.step(u, link->wrench());
    link->exchange(remote.time_ns(), remote.truth().state, true);
    for (int i = 0; i < link->event_count(); ++i) impacts_remote += link->event(i).begin;
    ASSERT_EQ(local.truth().state.p_ned_m, remote.truth().state.p_ned_m) << "step " << k;
    ASSERT_EQ(local.truth().state.q_ned_body.coeffs(), remote.truth().state.q_ned_body.coeffs()) << "step " << k;
  }
  EXPECT_GE(impacts_local, 1) << "the run must reach the wall to prove anything";
  EXPECT_EQ(impacts_local, impacts_remote);
  EXPECT_EQ(link->stats().timeouts, 0u);
  EXPECT_LT(local.truth().state.p_ned_m.x(), 24.8);
}

TEST(RemoteWorld, BadRequestsGetANamedErrorAndGarbageIsCounted) {
  ServerThread server(obstacles_world());
  world::proto::CreateVehicle req;
  req.name = "ghost";
  req.model = "no_such_preset";
  try {
    connect_vehicle(server.address(), req, 2.0);
    FAIL() << "an unknown preset was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_preset"), std::string::npos) << e.what();
  }
  // garbage at the control port: counted, the server keeps serving
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(server.server->control_port());
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char junk[] = "HSWP\x01\x63garbage";
  for (int i = 0; i < 10; ++i) sendto(fd, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  close(fd);
  ASSERT_TRUE(testing::wait_for([&] { return server.server->stats().rejected >= 10; }, 10));
  req.name = "real";
  req.model = "x500";
  EXPECT_NO_THROW(connect_vehicle(server.address(), req, 2.0));
  // nothing listening: a clear error, not a hang
  try {
    connect_vehicle("127.0.0.1:1", req, 0.5);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is hilsim-world running"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hilsim::runtime

#include <filesystem>
#include <fstream>

namespace hilsim::runtime {
namespace {

TEST(WorldCore, ARotorDiscThatStrikesAnObstacleBreaksWhenThePresetSaysSo) {
  // x500 with rotor strikes on, resting on the floor; a box swings into its front rotors
  const std::string dir = ::testing::TempDir();
  std::ifstream base(std::string(HILSIM_SOURCE_DIR) + "/models/presets/x500.yaml");
  std::ofstream preset(dir + "/x500_fragile.yaml");
  preset << base.rdbuf() << "\ncollision:\n  rotor_strike_breaks_rotor: true\n";
  preset.close();
  const std::string yaml =
      "scenario: {name: strike, duration_s: 1.5, realtime: false}\n"
      "ground_stations: []\n"
      "vehicles:\n  - {name: v, model: " +
      dir +
      "/x500_fragile.yaml, companion: none, link: {kind: none}}\n"
      "world:\n  file: flat.xml\n  objects:\n"
      "    - {name: ram, shape: box, size_m: [0.3, 0.8, 0.3], position_ned_m: [0.75, 0, -0.25],\n"
      "       motion: {type: oscillate, axis_ned: [-1, 0, 0], amplitude_m: 0.35, period_s: 2}}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "strike.yaml"), opts);
  core.start();
  ASSERT_TRUE(testing::wait_for([&] { return core.sessions()[0]->finished(); }, 30));
  core.stop();
  const SessionStats& st = core.sessions()[0]->stats();
  EXPECT_GE(st.impacts, 1u);
  EXPECT_GE(st.broken_rotors, 1u) << "the front rotors are in the box's way";
  EXPECT_LE(st.broken_rotors, 2u) << "only the front two can be reached";
  std::filesystem::remove(dir + "/x500_fragile.yaml");
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(RemoteWorld, TheControlPortCreatesDrivesAndDeletesObjectsLoadsWorldsAndSetsSensors) {
  ServerThread server(obstacles_world());
  world::proto::CreateVehicle req;
  req.name = "probe";
  req.model = "x500";
  req.p_ned_m = Vec3(5, -5, -10);
  auto link = connect_vehicle(server.address(), req);
  WorldControl ctl(server.address());
  const sim::RigidBodyState hover{Vec3(5, -5, -10), Vec3::Zero(), Quat::Identity(), Vec3::Zero()};
  TimeNs t = 0;
  auto ground = [&] {
    t += 4 * kNsPerMs;
    link->exchange(t, hover, true);
    return link->ground_z_below_ned_m(hover.p_ned_m);
  };
  EXPECT_NEAR(ground(), 0.0, 1e-9);
  EXPECT_EQ(ctl.hello().vehicles, 1);

  // a 2 m box under the vehicle: the ground below is its top
  ctl.create_object("{name: crate, shape: box, size_m: [2, 2, 2], position_ned_m: [5, -5, -1]}");
  EXPECT_NEAR(ground(), -2.0, 1e-9);
  try {
    ctl.create_object("{name: crate, shape: box, size_m: [1, 1, 1]}");
    FAIL() << "a duplicate name was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exists"), std::string::npos) << e.what();
  }
  ctl.delete_object("crate");
  EXPECT_NEAR(ground(), 0.0, 1e-9);

  // a driven disc, moved under the vehicle from outside
  ctl.create_object(
      "{name: lift, shape: cylinder, radius_m: 1, height_m: 0.2, position_ned_m: [0, 0, -0.1], driven: true}");
  EXPECT_NEAR(ground(), 0.0, 1e-9);
  world::proto::DriveObject d;
  d.name = "lift";
  d.p_ned_m = Vec3(5, -5, -4.1);
  ctl.drive(d);
  EXPECT_NEAR(ground(), -4.2, 1e-9);
  EXPECT_THROW(
      ctl.drive(world::proto::DriveObject{"ghost", 0, Vec3::Zero(), Quat::Identity(), Vec3::Zero(), Vec3::Zero()}),
      std::runtime_error);

  // world sensors switched on from outside: SENSORS arrive
  ctl.set_sensors(link->vehicle_id(), "ranges: [{direction_frd: [0, 0, 1], rate_hz: 250, noise_m: 0, max_m: 40}]");
  ground();
  ground();
  EXPECT_GE(link->stats().sensors, 1u);
  EXPECT_TRUE(link->sensors().ranges[0].valid);
  EXPECT_NEAR(link->sensors().ranges[0].distance_m, 10.0 - 4.2, 1e-6);

  // another world: the platform's spot is open ground now
  ctl.load_world("{file: flat.xml}");
  EXPECT_NEAR(ground(), 0.0, 1e-9);
  EXPECT_THROW(ctl.load_world("{file: nowhere.xml}"), std::runtime_error);
  EXPECT_NEAR(ground(), 0.0, 1e-9) << "a failed load keeps the world that was";
}

}  // namespace
}  // namespace hilsim::runtime

#include <cstring>

#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"

namespace hilsim::runtime {
namespace {

std::uint64_t fnv1a(const std::vector<std::uint8_t>& b) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint8_t c : b) h = (h ^ c) * 1099511628211ull;
  return h;
}

// one run of a camera over a moving box; the frames' hashes by frame id
std::map<std::uint64_t, std::uint64_t> camera_run(std::uint64_t* udp_frames) {
  camera::UdpFrameReceiver rx("127.0.0.1", 0);  // the OS picks the port the camera sends to
  const int udp_port = rx.port();
  const std::string yaml =
      "scenario: {name: cam, duration_s: 1.0, realtime: false}\n"
      "ground_stations: []\n"
      "vehicles:\n"
      "  - name: camv\n"
      "    model: x500\n"
      "    companion: none\n"
      "    link: {kind: none}\n"
      "    cameras:\n"
      "      - {name: down, width: 160, height: 120, fov_deg: 90, rate_hz: 25, position_frd_m: [0, 0, 0.25],\n"
      "         udp: 127.0.0.1:" +
      std::to_string(udp_port) +
      "}\n"
      "world:\n"
      "  file: landing.xml\n"
      "  objects:\n"
      "    - {name: bob, shape: box, size_m: [0.1, 0.1, 0.05], position_ned_m: [0.2, 0, -0.03], rgba: [1, 0, 0, 1],\n"
      "       collide: false, motion: {type: oscillate, axis_ned: [0, 1, 0], amplitude_m: 0.15, period_s: 0.8}}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "cam.yaml"), opts);
  camera::ShmFrameReader shm(CameraService::shm_name("camv", "down"));
  core.start();
  std::map<std::uint64_t, std::uint64_t> hashes;
  camera::FrameHeader h;
  std::vector<std::uint8_t> px;
  auto poll = [&] {
    while (shm.read_newest(h, px)) hashes[h.frame_id] = fnv1a(px) ^ static_cast<std::uint64_t>(h.sim_time_ns);
    while (rx.receive(h, px, 0)) {}
  };
  testing::wait_for(
      [&] {
        poll();
        return core.sessions()[0]->finished();
      },
      60);
  core.stop();
  poll();
  *udp_frames = rx.frames();
  EXPECT_EQ(core.cameras()->stats(0, 0).frames, 25u) << "after the steps at t = 0.04, 0.08, ..., 1.0 s (25 Hz)";
  EXPECT_EQ(core.cameras()->stats(0, 0).dropped, 0u);
  return hashes;
}

TEST(Cameras, LockstepFramesAreAFunctionOfSimTimeAndReachShmAndUdpReaders) {
  std::uint64_t udp1 = 0, udp2 = 0;
  const auto a = camera_run(&udp1);
  const auto b = camera_run(&udp2);
  ASSERT_GE(a.size(), 10u) << "the shm reader saw too few frames";
  int compared = 0;
  for (const auto& [id, hash] : a) {
    const auto it = b.find(id);
    if (it == b.end()) continue;
    EXPECT_EQ(hash, it->second) << "frame " << id << " differs between two runs";
    ++compared;
  }
  EXPECT_GE(compared, 10);
  EXPECT_GE(udp1, 23u) << "loopback UDP frames (25 sent)";
  EXPECT_GE(udp2, 23u);
}

}  // namespace
}  // namespace hilsim::runtime

#include <gst/app/gstappsink.h>
#include <gst/gst.h>

namespace hilsim::runtime {
namespace {

TEST(Cameras, AGroundStationDecodesTheRtpH264Video) {
  gst_init(nullptr, nullptr);
  const int port = testing::port_base() + 20;
  const std::string rx_text = "udpsrc port=" + std::to_string(port) +
                              " caps=\"application/x-rtp,media=video,encoding-name=H264,payload=96,clock-rate=90000\""
                              " ! rtph264depay ! avdec_h264 ! appsink name=sink sync=false max-buffers=100";
  GError* err = nullptr;
  GstElement* rx = gst_parse_launch(rx_text.c_str(), &err);
  ASSERT_TRUE(rx && !err) << (err ? err->message : "");
  GstElement* sink = gst_bin_get_by_name(GST_BIN(rx), "sink");
  ASSERT_NE(gst_element_set_state(rx, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);

  const std::string yaml =
      "scenario: {name: video, duration_s: 2.0, realtime: false}\n"
      "ground_stations: []\n"
      "vehicles:\n"
      "  - name: vid\n"
      "    model: x500\n"
      "    companion: none\n"
      "    link: {kind: none}\n"
      "    cameras:\n"
      "      - {name: down, width: 320, height: 240, fov_deg: 80, rate_hz: 25, shm: false, video: 127.0.0.1:" +
      std::to_string(port) + "}\nworld: {file: landing.xml}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "video.yaml"), opts);
  core.start();
  int decoded = 0, width = 0, height = 0;
  auto pull = [&](GstClockTime timeout) {
    while (GstSample* s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), timeout)) {
      ++decoded;
      GstStructure* st = gst_caps_get_structure(gst_sample_get_caps(s), 0);
      gst_structure_get_int(st, "width", &width);
      gst_structure_get_int(st, "height", &height);
      gst_sample_unref(s);
      timeout = 0;
    }
  };
  testing::wait_for(
      [&] {
        pull(10 * GST_MSECOND);
        return core.sessions()[0]->finished();
      },
      60);
  core.stop();
  pull(500 * GST_MSECOND);
  gst_element_set_state(rx, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(rx);
  const std::uint64_t sent = core.cameras()->stats(0, 0).frames;
  EXPECT_EQ(sent, 50u);
  EXPECT_GE(decoded, static_cast<int>(0.9 * static_cast<double>(sent))) << "decoded " << decoded << " of " << sent;
  EXPECT_EQ(width, 320);
  EXPECT_EQ(height, 240);
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(Cameras, AGroundStationDiscoversTheCameraAndItsStreamThroughTheRouter) {
  const int gcs_port = testing::port_base() + 25;
  const int video_port = testing::port_base() + 26;
  const std::string yaml =
      "scenario: {name: discover, duration_s: 3.0, realtime: false}\n"
      "ground_stations: [udp:127.0.0.1:" +
      std::to_string(gcs_port) +
      "]\n"
      "vehicles:\n"
      "  - name: disc\n"
      "    model: x500\n"
      "    companion: none\n"
      "    link: {kind: none, route_mavlink: true}\n"
      "    cameras:\n"
      "      - {name: down, width: 160, height: 120, fov_deg: 60, rate_hz: 5, shm: false, video: 127.0.0.1:" +
      std::to_string(video_port) + "}\nworld: {file: flat.xml}\n";
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in me{};
  me.sin_family = AF_INET;
  me.sin_port = htons(static_cast<std::uint16_t>(gcs_port));
  me.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&me), sizeof me), 0);
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "discover.yaml"), opts);
  core.start();
  mavlink::Parser parser;
  sockaddr_in hilsim{};
  bool heard = false, acked = false, requested = false;
  std::string uri, model;
  mavlink::CameraInformation info;
  std::uint8_t seq = 0;
  auto send_request = [&](std::uint32_t msgid) {
    mavlink::CommandLong c;
    c.target_system = 1;
    c.target_component = 100;
    c.command = 512;  // MAV_CMD_REQUEST_MESSAGE
    c.param1 = static_cast<float>(msgid);
    const mavlink::Frame f = mavlink::pack(c, 255, 190, seq++);
    sendto(fd, f.data(), f.size(), 0, reinterpret_cast<sockaddr*>(&hilsim), sizeof hilsim);
  };
  testing::wait_for(
      [&] {
        std::uint8_t buf[2048];
        sockaddr_in from{};
        socklen_t len = sizeof from;
        ssize_t n;
        while ((n = recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len)) > 0) {
          parser.feed(buf, static_cast<std::size_t>(n), [&](const mavlink::Frame& f) {
            mavlink::Heartbeat hb;
            if (mavlink::unpack(f, hb) && f.compid == 100 && hb.type == 30 && !heard) {
              heard = true;
              hilsim = from;
            }
            mavlink::CommandAck a;
            if (mavlink::unpack(f, a) && f.compid == 100 && a.command == 512 && a.result == 0) acked = true;
            mavlink::VideoStreamInformation v;
            if (mavlink::unpack(f, v)) uri = std::string(v.uri.data(), strnlen(v.uri.data(), v.uri.size()));
            mavlink::CameraInformation ci;
            if (mavlink::unpack(f, ci)) {
              model = std::string(reinterpret_cast<const char*>(ci.model_name.data()));
              info = ci;
            }
          });
        }
        if (heard && !requested) {
          send_request(269);
          send_request(259);
          requested = true;
        }
        return (!uri.empty() && !model.empty()) || core.sessions()[0]->finished();
      },
      30);
  core.stop();
  close(fd);
  EXPECT_TRUE(heard) << "no camera heartbeat (component 100, MAV_TYPE_CAMERA)";
  EXPECT_TRUE(acked);
  EXPECT_EQ(uri, "udp://0.0.0.0:" + std::to_string(video_port));
  EXPECT_EQ(model, "down");
  // the calibration a receiver recovers: f = focal_length / sensor size * resolution
  const double f_px = 60.0 / std::tan(30.0 * M_PI / 180.0);  // 120 rows over a 60 degree vertical view
  EXPECT_EQ(info.resolution_h, 160);
  EXPECT_EQ(info.resolution_v, 120);
  EXPECT_NEAR(info.focal_length / info.sensor_size_h * info.resolution_h, f_px, 1e-3);
  EXPECT_NEAR(info.focal_length / info.sensor_size_v * info.resolution_v, f_px, 1e-3);
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(Cameras, AGimbalCommandFromTheGroundStationPointsTheCameraAtItsSlewRate) {
  Listener gcs_socket;  // the ground station's socket, on a port the OS picks
  const int gcs_port = gcs_socket.port;
  const std::string yaml =
      "scenario: {name: gimbal, duration_s: 3.0, realtime: false}\n"
      "ground_stations: [udp:127.0.0.1:" +
      std::to_string(gcs_port) +
      "]\n"
      "vehicles:\n"
      "  - name: gim\n"
      "    model: x500\n"
      "    companion: none\n"
      "    link: {kind: none, route_mavlink: true}\n"
      "    cameras:\n"
      "      - {name: front, width: 96, height: 64, fov_deg: 60, rate_hz: 25,\n"
      "         gimbal: {mode: stabilized, pitch_deg: -90}}\n"
      "world: {file: flat.xml}\n";
  const int fd = gcs_socket.fd;
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "gimbal.yaml"), opts);
  camera::ShmFrameReader shm(CameraService::shm_name("gim", "front"));
  core.start();
  mavlink::Parser parser;
  sockaddr_in hilsim{};
  bool heard = false, sent = false, acked = false, sent_v2 = false;
  int attitude_status = 0;
  double azimuth_deg = 0;
  std::int64_t sent_at_ns = 0;
  double pitch_deg = -90, first_pitch_after = 0;
  std::int64_t reached_ns = -1;
  camera::FrameHeader h;
  std::vector<std::uint8_t> px;
  testing::wait_for(
      [&] {
        gcs_socket.drain_from(parser, [&](const mavlink::Frame& f, const sockaddr_in& from) {
          mavlink::Heartbeat hb;
          if (mavlink::unpack(f, hb) && f.compid == 100 && !heard) {
            heard = true;
            hilsim = from;
          }
          mavlink::CommandAck a;
          if (mavlink::unpack(f, a) && f.compid == 100 && a.command == 1000 && a.result == 0) acked = true;
          if (f.msgid == mavlink::GimbalDeviceAttitudeStatus::kId && f.compid == 100) ++attitude_status;
        });
        if (heard && !sent) {
          mavlink::CommandLong c;
          c.target_system = 1;
          c.target_component = 100;
          c.command = 1000;  // MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW
          c.param1 = -45;  // pitch
          c.param2 = 0;  // yaw, relative to the heading
          const mavlink::Frame f = mavlink::pack(c, 255, 190, 0);
          sendto(fd, f.data(), f.size(), 0, reinterpret_cast<sockaddr*>(&hilsim), sizeof hilsim);
          sent = true;
          sent_at_ns = h.sim_time_ns;
        }
        if (reached_ns >= 0 && !sent_v2) {
          // then gimbal protocol v2: 20 degrees down, yaw locked to East
          mavlink::GimbalManagerSetAttitude m;
          m.target_system = 1;
          m.target_component = 100;
          m.flags = mavlink::GIMBAL_MANAGER_FLAGS_YAW_LOCK;
          const Quat q = quat_from_euler({0.0, -20.0 * kPi / 180.0, 90.0 * kPi / 180.0});
          m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                 static_cast<float>(q.z())};
          m.angular_velocity_x = m.angular_velocity_y = m.angular_velocity_z = NAN;
          const mavlink::Frame f = mavlink::pack(m, 255, 190, 1);
          sendto(fd, f.data(), f.size(), 0, reinterpret_cast<sockaddr*>(&hilsim), sizeof hilsim);
          sent_v2 = true;
        }
        while (shm.read_newest(h, px)) {
          const Quat q(h.camera_q[0], h.camera_q[1], h.camera_q[2], h.camera_q[3]);
          const Vec3 axis = q * Vec3::UnitX();
          pitch_deg = -std::asin(axis.z()) * 180.0 / kPi;
          azimuth_deg = std::atan2(axis.y(), axis.x()) * 180.0 / kPi;
          if (sent && first_pitch_after == 0 && pitch_deg > -89) first_pitch_after = pitch_deg;
          if (reached_ns < 0 && std::abs(pitch_deg + 45) < 0.5) reached_ns = h.sim_time_ns;
        }
        return core.sessions()[0]->finished();
      },
      30);
  core.stop();
  EXPECT_TRUE(acked);
  ASSERT_GE(reached_ns, 0);
  // 45 degrees at 90 deg/s: at least half a second after the command
  EXPECT_GE(reached_ns - sent_at_ns, s_to_ns(0.45));
  EXPECT_GT(first_pitch_after, -89.0);
  EXPECT_LT(first_pitch_after, -46.0) << "it slews, it does not jump";
  EXPECT_TRUE(sent_v2);
  EXPECT_NEAR(pitch_deg, -20, 0.5) << "GIMBAL_MANAGER_SET_ATTITUDE: 20 degrees down at the end";
  EXPECT_NEAR(azimuth_deg, 90, 0.5) << "looking East";
  EXPECT_GE(attitude_status, 5) << "GIMBAL_DEVICE_ATTITUDE_STATUS at 5 Hz";
}

}  // namespace
}  // namespace hilsim::runtime

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "runtime/image_capture.h"

namespace hilsim::runtime {
namespace {

TEST(Cameras, AnImageCaptureFromTheGroundStationWritesAGeotaggedJpegAndAnnouncesIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hilsim_capture_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Listener gcs_socket;
  const std::string yaml =
      "scenario: {name: capture, duration_s: 3.0, realtime: false,\n"
      "           origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488.0}}\n"
      "ground_stations: [udp:127.0.0.1:" +
      std::to_string(gcs_socket.port) +
      "]\n"
      "vehicles:\n"
      "  - name: cap\n"
      "    model: x500\n"
      "    companion: none\n"
      "    pose: {north_m: 10, east_m: -5}\n"
      "    link: {kind: none, route_mavlink: true}\n"
      "    cameras:\n"
      "      - {name: down, width: 160, height: 120, fov_deg: 60, rate_hz: 10, shm: false,\n"
      "         gimbal: {mode: stabilized, pitch_deg: -45, yaw_deg: 90}, capture_dir: " +
      dir.string() + "}\nworld: {file: flat.xml}\n";
  RunOptions opts;
  opts.quiet = true;
  FrameworkCore core(parse_scenario(yaml, "capture.yaml"), opts);
  core.start();
  mavlink::Parser parser;
  sockaddr_in hilsim{};
  bool heard = false, sent = false, acked = false, asked_status = false;
  std::vector<mavlink::CameraImageCaptured> captured;
  std::vector<mavlink::CameraCaptureStatus> status;
  testing::wait_for(
      [&] {
        gcs_socket.drain_from(parser, [&](const mavlink::Frame& f, const sockaddr_in& from) {
          mavlink::Heartbeat hb;
          if (mavlink::unpack(f, hb) && f.compid == 100 && !heard) {
            heard = true;
            hilsim = from;
          }
          mavlink::CommandAck a;
          if (mavlink::unpack(f, a) && f.compid == 100 && a.command == 2000 && a.result == 0) acked = true;
          mavlink::CameraImageCaptured c;
          if (mavlink::unpack(f, c) && f.compid == 100) captured.push_back(c);
          mavlink::CameraCaptureStatus s;
          if (mavlink::unpack(f, s) && f.compid == 100) status.push_back(s);
        });
        auto send = [&](std::uint16_t command, float p1, float p2, float p3, float p4) {
          mavlink::CommandLong c;
          c.target_system = 1;
          c.target_component = 100;
          c.command = command;
          c.param1 = p1, c.param2 = p2, c.param3 = p3, c.param4 = p4;
          gcs_socket.send_to(mavlink::pack(c, 255, 190, 0), hilsim);
        };
        if (heard && !sent) {
          send(2000, 0, 0.5f, 2, 0);  // MAV_CMD_IMAGE_START_CAPTURE: two images half a second apart
          sent = true;
        }
        if (captured.size() >= 2 && !asked_status) {
          send(512, 262, 0, 0, 0);  // CAMERA_CAPTURE_STATUS
          asked_status = true;
        }
        return (asked_status && !status.empty()) || core.sessions()[0]->finished();
      },
      30);
  core.stop();
  EXPECT_TRUE(acked);
  ASSERT_EQ(captured.size(), 2u);
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0].image_count, 2);
  EXPECT_EQ(status[0].image_status, 0) << "done after two";
  EXPECT_EQ(core.cameras()->stats(0, 0).images, 2u);
  const geo::Geodesy geodesy({47.397742, 8.545594, 488.0});
  for (int i = 0; i < 2; ++i) {
    const mavlink::CameraImageCaptured& c = captured[static_cast<std::size_t>(i)];
    EXPECT_EQ(c.image_index, i);
    EXPECT_EQ(c.capture_result, 1);
    const std::string url(c.file_url.data());
    ASSERT_EQ(url.rfind("file://", 0), 0u) << url;
    const std::string path = url.substr(7);
    EXPECT_EQ(path, (dir / ("cap_down_000" + std::to_string(i) + ".jpg")).string());
    ASSERT_TRUE(fs::exists(path));
    std::ifstream in(path, std::ios::binary);
    unsigned char soi[2] = {};
    in.read(reinterpret_cast<char*>(soi), 2);
    EXPECT_TRUE(soi[0] == 0xFF && soi[1] == 0xD8) << "a JPEG";
    // the geotag: where the camera was (10 m N, 5 m W of the origin, on the ground), in the file and the message
    const geo::GeodeticPosition where = geodesy.geodetic_from_ned(Vec3(10, -5, 0));
    const auto tag = read_jpeg_geotag(path);
    ASSERT_TRUE(tag);
    EXPECT_NEAR(tag->lat_deg, where.lat_deg, 2e-7);  // about 2 cm
    EXPECT_NEAR(tag->lon_deg, where.lon_deg, 3e-7);
    EXPECT_NEAR(tag->alt_amsl_m, 488.0, 0.5);
    EXPECT_NEAR(tag->heading_deg, 90.0, 1.0) << "looking East";
    EXPECT_EQ(tag->width, 160);
    EXPECT_EQ(tag->height, 120);
    EXPECT_EQ(tag->make, "hilsim");
    EXPECT_EQ(tag->model, "down");
    EXPECT_NE(tag->description.find("cap/down image " + std::to_string(i)), std::string::npos) << tag->description;
    EXPECT_NEAR(c.lat * 1e-7, where.lat_deg, 2e-7);
    EXPECT_NEAR(c.lon * 1e-7, where.lon_deg, 3e-7);
    EXPECT_NEAR(c.alt * 1e-3, 488.0, 0.5);
    // q: the camera's attitude, 45 degrees down towards the East
    const Vec3 axis = Quat(c.q[0], c.q[1], c.q[2], c.q[3]) * Vec3::UnitX();
    EXPECT_NEAR(axis.y(), std::sqrt(0.5), 0.02);
    EXPECT_NEAR(axis.z(), std::sqrt(0.5), 0.02);
  }
  EXPECT_GE(captured[1].time_boot_ms - captured[0].time_boot_ms, 500u) << "half a second apart in sim time";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hilsim::runtime
