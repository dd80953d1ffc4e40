#include "web/web_server.h"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "web/test/web_fixture.h"

namespace hilsim::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
using testing::RunningCore;

struct Reply {
  int status = 0;
  std::string type, body;
};

// a plain HTTP/1.1 client (Beast's, not the server's code)
Reply request(std::uint16_t port, http::verb verb, const std::string& target, const std::string& body = "",
              const std::string& bearer = "") {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!bearer.empty()) req.set(http::field::authorization, "Bearer " + bearer);
  if (verb == http::verb::post) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
    req.prepare_payload();
  }
  http::write(stream, req);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(stream, buf, res);
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]), res.body()};
}

TEST(WebServer, ParsesTheWebAddress) {
  EXPECT_EQ(parse_web_address("8080").address, "127.0.0.1");
  EXPECT_EQ(parse_web_address(":9000").port, 9000);
  EXPECT_EQ(parse_web_address("0.0.0.0:8080").address, "0.0.0.0");
  EXPECT_THROW(parse_web_address("localhost:80a"), std::invalid_argument);
  EXPECT_THROW(parse_web_address("example.org:80"), std::invalid_argument);
  EXPECT_THROW(parse_web_address("70000"), std::invalid_argument);
}

TEST(WebServer, ControlNeedsTheTokenWhenThereIsOne) {
  RunningCore rc;
  {
    // bound beyond loopback (all interfaces; this test talks to it on 127.0.0.1) and no token given
    WebOptions o;
    o.address = "0.0.0.0";
    o.port = 0;
    WebServer server(*rc.core, o);
    server.start();
    const std::string url = server.url();
    const auto at = url.find("?token=");
    ASSERT_NE(at, std::string::npos) << "the URL carries the token it made: " << url;
    const std::string token = url.substr(at + 7);
    EXPECT_EQ(token.size(), 32u);
    const std::string gps = R"({"vehicle": 0, "fault": "gps_loss"})";
    const Reply none = request(server.port(), http::verb::post, "/api/fault", gps);
    EXPECT_EQ(none.status, 401);
    EXPECT_NE(json::parse(none.body)["error"].get<std::string>().find("token"), std::string::npos);
    EXPECT_EQ(request(server.port(), http::verb::post, "/api/fault", gps, "wrong-token-xxxxxxxxxxxxxxxxxxxxx").status,
              401);
    EXPECT_FALSE(rc.alpha().control().gps_lost.load()) << "nothing done without the token";
    EXPECT_EQ(request(server.port(), http::verb::get, "/api/scene").status, 200) << "looking needs no token";
    EXPECT_EQ(request(server.port(), http::verb::post, "/api/fault", gps, token).status, 200);
    EXPECT_TRUE(rc.alpha().control().gps_lost.load());
    EXPECT_EQ(
        request(server.port(), http::verb::post, "/api/fault?token=" + token, R"({"vehicle": 0, "fault": "clear"})")
            .status,
        200)
        << "or in the query";
    server.stop();
  }
  {
    // loopback: open unless a token is given
    WebOptions o;
    o.port = 0;
    o.token = "s3cret-token";
    WebServer server(*rc.core, o);
    server.start();
    EXPECT_NE(server.url().find("?token=s3cret-token"), std::string::npos);
    EXPECT_EQ(request(server.port(), http::verb::post, "/api/sim", R"({"action": "speed", "speed": 2})").status, 401);
    server.stop();
  }
}

TEST(WebServer, ServesScenePageStateAndTheControlApi) {
  RunningCore rc;
  WebOptions o;
  o.port = 0;
  WebServer server(*rc.core, o);
  server.start();
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");

  const Reply scene = request(server.port(), http::verb::get, "/api/scene");
  ASSERT_EQ(scene.status, 200);
  const json s = json::parse(scene.body);
  ASSERT_EQ(s["vehicles"].size(), 1u);
  EXPECT_EQ(s["vehicles"][0]["name"], "alpha");
  EXPECT_GE(s["vehicles"][0]["shape"].size(), 9u) << "body, 4 arms, 4 rotor discs";
  bool cart = false;
  for (const json& g : s["geoms"]) cart = cart || (g["name"] == "cart" && g["object"] == 0);
  EXPECT_TRUE(cart);

  // the vehicle's pose in ENU: it starts 1 m north, 2 m east
  ASSERT_TRUE(rc.wait_for([&] { return rc.alpha().view().sim_time_us > 0; }));
  const json st = json::parse(request(server.port(), http::verb::get, "/api/state").body);
  ASSERT_EQ(st["vehicles"].size(), 1u);
  EXPECT_NEAR(st["vehicles"][0]["p"][0].get<double>(), 2.0, 0.05);
  EXPECT_NEAR(st["vehicles"][0]["p"][1].get<double>(), 1.0, 0.05);
  EXPECT_EQ(st["objects"].size(), 2u);

  const Reply page = request(server.port(), http::verb::get, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.type.find("text/html"), std::string::npos);
  EXPECT_NE(page.body.find("app.js"), std::string::npos);
  EXPECT_EQ(request(server.port(), http::verb::get, "/app.js").status, 200);
  EXPECT_EQ(request(server.port(), http::verb::get, "/../CMakeLists.txt").status, 404);
  EXPECT_EQ(request(server.port(), http::verb::get, "/api/nothing").status, 404);

  const Reply bad = request(server.port(), http::verb::post, "/api/fault", R"({"vehicle": 0, "fault": "meteor"})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(json::parse(bad.body)["error"].get<std::string>().find("meteor"), std::string::npos);
  const Reply good = request(server.port(), http::verb::post, "/api/fault", R"({"vehicle": 0, "fault": "gps_loss"})");
  EXPECT_EQ(good.status, 200);
  EXPECT_TRUE(rc.alpha().control().gps_lost.load());
  server.stop();
}

TEST(WebServer, WebSocketSendsTheSceneThenStatesAtTheConfiguredRate) {
  RunningCore rc;
  WebOptions o;
  o.port = 0;
  o.state_hz = 20;
  WebServer server(*rc.core, o);
  server.start();
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  ws.handshake("127.0.0.1", "/ws");
  beast::flat_buffer buf;
  ws.read(buf);
  const json first = json::parse(beast::buffers_to_string(buf.data()));
  EXPECT_EQ(first["type"], "scene");
  EXPECT_EQ(first["readonly"], false);
  EXPECT_EQ(first["scene"]["vehicles"][0]["name"], "alpha");
  // states for one second of wall time
  int states = 0;
  double first_sim = -1, last_sim = -1;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    buf.consume(buf.size());
    ws.read(buf);
    const json m = json::parse(beast::buffers_to_string(buf.data()));
    ASSERT_EQ(m["type"], "state");
    ++states;
    if (first_sim < 0) first_sim = m["sim_s"];
    last_sim = m["sim_s"];
  }
  EXPECT_GE(states, 12);
  EXPECT_LE(states, 24);
  EXPECT_GT(last_sim, first_sim) << "the states show the simulation moving";
  const json stats = json::parse(request(server.port(), http::verb::get, "/api/stats").body);
  ASSERT_EQ(stats["clients"].size(), 1u);
  EXPECT_GT(stats["clients"][0]["bytes_sent"].get<double>(), 1000.0);
  // a second tab at the same time gets the scene and states too
  websocket::stream<beast::tcp_stream> tab2(io);
  beast::get_lowest_layer(tab2).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server.port()));
  tab2.handshake("127.0.0.1", "/ws");
  beast::flat_buffer b2;
  tab2.read(b2);
  EXPECT_EQ(json::parse(beast::buffers_to_string(b2.data()))["type"], "scene");
  b2.consume(b2.size());
  tab2.read(b2);
  EXPECT_EQ(json::parse(beast::buffers_to_string(b2.data()))["type"], "state");
  buf.consume(buf.size());
  ws.read(buf);
  EXPECT_EQ(json::parse(beast::buffers_to_string(buf.data()))["type"], "state");
  EXPECT_EQ(json::parse(request(server.port(), http::verb::get, "/api/stats").body)["clients"].size(), 2u);
  tab2.close(websocket::close_code::normal);
  ws.close(websocket::close_code::normal);
  server.stop();
}

TEST(WebServer, ABusyPortIsAClearError) {
  RunningCore rc;
  WebOptions o;
  o.port = 0;
  WebServer first(*rc.core, o);
  o.port = first.port();
  try {
    WebServer second(*rc.core, o);
    FAIL() << "a second server bound the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(o.port)), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hilsim::web
