#include "router/link_signing.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/clock.h"
#include "io/reactor.h"
#include "io/udp.h"
#include "mavlink/encoder.h"
#include "mavlink/parser.h"
#include "router/endpoint_link.h"
#include "router/tlog.h"

namespace hilsim::router {
namespace {

namespace fs = std::filesystem;

std::string key_file(const std::string& name, const std::string& text, unsigned mode) {
  const fs::path dir = fs::path(::testing::TempDir()) / "hilsim_signing_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text << "\n";
  ::chmod(path.c_str(), mode);
  return path;
}

std::string error_of(const std::string& path) {
  try {
    (void)load_signing_key(path, 0);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LinkSigning, KeyFilesMustBeTheOwnersAndHoldHexOrAPassphrase) {
  const std::string pass = key_file("pass.key", "correct horse battery staple", 0600);
  EXPECT_EQ(load_signing_key(pass, 3).secret, mavlink::secret_from_passphrase("correct horse battery staple"));
  EXPECT_EQ(load_signing_key(pass, 3).link_id, 3);
  std::string hex;
  for (int i = 0; i < 32; ++i) hex += "0123456789abcdef"[i % 16], hex += "fedcba9876543210"[i % 16];
  const mavlink::SigningKey k = load_signing_key(key_file("hex.key", hex, 0400), 0);
  EXPECT_EQ(k.secret[0], 0x0f);
  EXPECT_EQ(k.secret[1], 0x1e);
  EXPECT_NE(error_of(key_file("open.key", "secret", 0644)).find("mode 0644"), std::string::npos);
  EXPECT_NE(error_of(key_file("open.key", "secret", 0644)).find("chmod 600"), std::string::npos);
  EXPECT_NE(error_of(key_file("group.key", "secret", 0640)).find("others"), std::string::npos);
  EXPECT_NE(error_of(key_file("empty.key", "", 0600)).find("empty"), std::string::npos);
  EXPECT_NE(error_of("/nonexistent/gcs.key").find("No such file"), std::string::npos);
  EXPECT_NE(error_of(::testing::TempDir()).find("not a regular file"), std::string::npos);
}

mavlink::Frame heartbeat(std::uint8_t sysid, std::uint8_t compid, std::uint8_t seq) {
  const std::uint8_t payload[9] = {0, 0, 0, 0, 6, 8, 0, 4, 3};
  return mavlink::encode_frame(0, payload, sizeof payload, sysid, compid, seq);
}

// a ground-station link that requires signing: its unsigned and wrongly signed
// frames are rejected and counted, its signed ones routed; what the router
// sends it is signed with the link's key (and verifies with it)
TEST(EndpointHub, ASignedLinkRejectsUnsignedFramesAndSignsWhatItSends) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);
  AttachOptions signed_gcs;
  signed_gcs.signing.key_file = key_file("gcs.key", "hilsim gcs key", 0600);
  signed_gcs.signing.sign_outgoing = true;
  signed_gcs.signing.link_id = 7;
  auto& gcs_side = hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "gcs", "127.0.0.1", 0), signed_gcs);
  auto& veh_side = hub.attach(std::make_unique<io::UdpServerEndpoint>(reactor, "veh", "127.0.0.1", 0));
  io::UdpClientEndpoint gcs(reactor, "g", "127.0.0.1", gcs_side.local_port());
  io::UdpClientEndpoint veh(reactor, "v", "127.0.0.1", veh_side.local_port());

  mavlink::SigningKey right{mavlink::secret_from_passphrase("hilsim gcs key"), 1};
  mavlink::SigningKey wrong{mavlink::secret_from_passphrase("guess"), 1};
  mavlink::SignatureVerifier gcs_verifier({right}, {.require_signing = true});
  int from_gcs_at_vehicle = 0, at_gcs = 0, at_gcs_verified = 0;
  mavlink::Parser pv, pg;
  veh.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
    pv.feed(d, n, [&](const mavlink::Frame& f) { from_gcs_at_vehicle += f.sysid == 255; });
  });
  gcs.set_receiver([&](io::Endpoint&, const std::uint8_t* d, std::size_t n) {
    pg.feed(d, n, [&](const mavlink::Frame& f) {
      ++at_gcs;
      at_gcs_verified +=
          f.is_signed() && mavlink::signature_link_id(f) == 7 && mavlink::is_accepted(gcs_verifier.check(f));
    });
  });
  auto pump = [&](int ms) {
    const TimeNs end = io::monotonic_now_ns() + ms * kNsPerMs;
    while (io::monotonic_now_ns() < end) reactor.run_once(2);
  };
  auto signed_by = [&](const mavlink::SigningKey& k, std::uint8_t seq) {
    mavlink::Frame f = heartbeat(255, 190, seq);
    mavlink::sign_frame(f, k, mavlink::signing_timestamp_from_unix_us(unix_time_us()) + seq);
    return f;
  };
  // the vehicle speaks first so the router's UDP server knows it; the GCS's first
  // signed frame makes the GCS side learn its peer
  for (int i = 0; i < 3; ++i) {
    const mavlink::Frame hv = heartbeat(1, 1, static_cast<std::uint8_t>(i));
    veh.send(hv.data(), hv.size());
    const mavlink::Frame hs = signed_by(right, static_cast<std::uint8_t>(i));
    gcs.send(hs.data(), hs.size());
    pump(20);
  }
  from_gcs_at_vehicle = 0;
  at_gcs = at_gcs_verified = 0;
  for (int i = 0; i < 10; ++i) {
    const mavlink::Frame plain = heartbeat(255, 190, static_cast<std::uint8_t>(100 + i));
    gcs.send(plain.data(), plain.size());
    const mavlink::Frame forged = signed_by(wrong, static_cast<std::uint8_t>(100 + i));
    gcs.send(forged.data(), forged.size());
    const mavlink::Frame good = signed_by(right, static_cast<std::uint8_t>(100 + i));
    gcs.send(good.data(), good.size());
    const mavlink::Frame hv = heartbeat(1, 1, static_cast<std::uint8_t>(100 + i));
    veh.send(hv.data(), hv.size());
    pump(5);
  }
  pump(100);
  EXPECT_EQ(from_gcs_at_vehicle, 10) << "only the well-signed frames reach the vehicle";
  EXPECT_EQ(at_gcs, 10);
  EXPECT_EQ(at_gcs_verified, 10) << "what the GCS gets is signed with the link's key";
  const std::string stats = hub.format_stats();
  EXPECT_NE(stats.find("signed (required): in 13 accepted, 10 unsigned rejected, 10 bad signature"), std::string::npos)
      << stats;
}

}  // namespace
}  // namespace hilsim::router
