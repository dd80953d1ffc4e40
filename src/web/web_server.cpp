#include "web/web_server.h"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "camera_client/shm_ring.h"
#include "common/data_dirs.h"
#include "runtime/camera_service.h"
#include "web/control_api.h"
#include "web/json_text.h"
#include "web/view_model.h"

namespace hilsim::web {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
namespace fs = std::filesystem;

const char* content_type(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg") return "image/jpeg";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".json" || ext == ".map") return "application/json";
  return "application/octet-stream";
}

// one camera's shared-memory ring, opened when first needed
struct CameraFeed {
  std::uint8_t vehicle = 0, camera = 0;
  std::string vehicle_name, camera_name, shm_name;
  std::unique_ptr<camera::ShmFrameReader> reader;
  std::vector<std::uint8_t> pixels;
  camera::FrameHeader header;
  std::shared_ptr<const std::string> jpeg;  // newest encoded frame
  std::uint64_t jpeg_frame_id = 0;
  bool have_frame = false;
};

}  // namespace

WebOptions parse_web_address(const std::string& text) {
  WebOptions o;
  std::string host = "127.0.0.1", port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = colon == 0 ? "127.0.0.1" : text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  std::size_t used = 0;
  long p = -1;
  try {
    p = std::stol(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (port.empty() || used != port.size() || p < 0 || p > 65535)
    throw std::invalid_argument("--web: expected [ADDRESS:]PORT (e.g. 127.0.0.1:8080), got '" + text + "'");
  boost::system::error_code ec;
  asio::ip::make_address(host, ec);
  if (ec) throw std::invalid_argument("--web: '" + host + "' is not an IP address (in '" + text + "')");
  o.address = host;
  o.port = static_cast<std::uint16_t>(p);
  return o;
}

struct WebServer::Impl {
  runtime::FrameworkCore& core;
  WebOptions options;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer state_timer{io}, drive_timer{io}, camera_timer{io};
  std::thread thread;
  ViewModel view;
  ControlApi control;
  std::string assets_dir;
  std::vector<CameraFeed> feeds;
  std::uint16_t bound_port = 0;

  struct WsClient;
  std::map<std::uint64_t, std::weak_ptr<WsClient>> clients;
  std::uint64_t next_client = 1;
  std::uint64_t clients_total = 0;
  std::shared_ptr<const std::string> latest_state;

  // the token a POST must carry (empty: none), compared in constant time
  bool authorized(const http::request<http::string_body>& req) const {
    const std::string& want = options.token;
    if (want.empty()) return true;
    std::string got;
    const auto auth = req.find(http::field::authorization);
    if (auth != req.end() && auth->value().starts_with("Bearer ")) got = std::string(auth->value().substr(7));
    const std::string target(req.target());
    const auto q = target.find("token=");
    if (got.empty() && q != std::string::npos && q > 0 && (target[q - 1] == '?' || target[q - 1] == '&'))
      got = target.substr(q + 6,
                          target.find('&', q) == std::string::npos ? std::string::npos : target.find('&', q) - q - 6);
    if (got.size() != want.size()) return false;
    unsigned char diff = 0;
    for (std::size_t i = 0; i < want.size(); ++i) diff |= static_cast<unsigned char>(got[i] ^ want[i]);
    return diff == 0;
  }

  Impl(runtime::FrameworkCore& c, const WebOptions& o) : core(c), options(o), view(c), control(c, o.readonly) {
    const bool loopback = options.address.rfind("127.", 0) == 0 || options.address == "::1";
    if (!loopback && options.token.empty()) {
      // beyond loopback control is never open: a random token, printed with the URL
      std::random_device rd;
      char hex[33];
      for (int i = 0; i < 4; ++i) std::snprintf(hex + 8 * i, 9, "%08x", static_cast<unsigned>(rd()));
      options.token = hex;
    }
    assets_dir = o.assets_dir;
    if (assets_dir.empty()) {
      const std::vector<std::string> dirs = data_dirs("web");
      if (!dirs.empty()) assets_dir = dirs.front();
    }
    const auto& sessions = core.sessions();
    for (std::size_t v = 0; v < sessions.size(); ++v)
      for (std::size_t k = 0; k < sessions[v]->config().cameras.size(); ++k) {
        const render::CameraConfig& cam = sessions[v]->config().cameras[k];
        if (!cam.shm) continue;
        CameraFeed f;
        f.vehicle = static_cast<std::uint8_t>(v);
        f.camera = static_cast<std::uint8_t>(k);
        f.vehicle_name = sessions[v]->name();
        f.camera_name = cam.name;
        f.shm_name = runtime::CameraService::shm_name(f.vehicle_name, cam.name);
        feeds.push_back(std::move(f));
      }
    const asio::ip::address address = asio::ip::make_address(o.address);
    const tcp::endpoint ep(address, o.port);
    boost::system::error_code ec;
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error("web view: cannot listen on " + o.address + ":" + std::to_string(o.port) + ": " +
                               ec.message());
    bound_port = acceptor.local_endpoint().port();
  }

  // ---- camera frames -------------------------------------------------------
  // newest frame of a feed, JPEG at the page's width (nullptr when none yet)
  std::shared_ptr<const std::string> camera_jpeg(CameraFeed& f) {
    if (!f.reader) {
      try {
        f.reader = std::make_unique<camera::ShmFrameReader>(f.shm_name);
      } catch (const std::exception&) {
        return f.jpeg;  // the camera service has not made its ring yet
      }
    }
    if (f.reader->read_newest(f.header, f.pixels)) f.have_frame = true;
    if (!f.have_frame || (f.jpeg && f.jpeg_frame_id == f.header.frame_id)) return f.jpeg;
    if (f.header.format != camera::PixelFormat::kRgb8) return f.jpeg;
    const cv::Mat rgb(static_cast<int>(f.header.height), static_cast<int>(f.header.width), CV_8UC3, f.pixels.data(),
                      f.header.stride);
    cv::Mat bgr, small;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const int w = std::min(options.camera_width, static_cast<int>(f.header.width));
    const int h = static_cast<int>(std::lround(static_cast<double>(f.header.height) * w / f.header.width));
    cv::resize(bgr, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    std::vector<std::uint8_t> out;
    cv::imencode(".jpg", small, out, {cv::IMWRITE_JPEG_QUALITY, 75});
    f.jpeg = std::make_shared<const std::string>(out.begin(), out.end());
    f.jpeg_frame_id = f.header.frame_id;
    return f.jpeg;
  }

  // ---- WebSocket clients ---------------------------------------------------
  struct WsClient : std::enable_shared_from_this<WsClient> {
    Impl& server;
    std::uint64_t id;
    websocket::stream<beast::tcp_stream> ws;
    beast::flat_buffer in;
    bool writing = false;
    std::shared_ptr<const std::string> pending_text;  // newest state (or the scene first)
    std::vector<std::shared_ptr<const std::string>> pending_frames;  // per feed, newest
    std::shared_ptr<const std::string> in_flight;
    std::uint64_t bytes_sent = 0, messages = 0, states_dropped = 0;
    double connected_s = 0;

    WsClient(Impl& s, std::uint64_t i, tcp::socket socket) : server(s), id(i), ws(std::move(socket)) {
      pending_frames.resize(server.feeds.size());
    }
    void start(http::request<http::string_body> req) {
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return;
        self->connected_s = self->server.core.elapsed_s();
        self->server.clients[self->id] = self;
        ++self->server.clients_total;
        self->send_text(std::make_shared<const std::string>(self->server.scene_message()));
        self->read();
      });
    }
    void read() {
      // the page sends nothing the server needs (controls go over HTTP); reading keeps pings answered
      ws.async_read(in, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
          self->server.clients.erase(self->id);
          return;
        }
        self->in.consume(self->in.size());
        self->read();
      });
    }
    void send_text(std::shared_ptr<const std::string> m) {
      if (pending_text) ++states_dropped;  // a newer state replaces one never sent
      pending_text = std::move(m);
      pump();
    }
    void send_frame(std::size_t feed, std::shared_ptr<const std::string> m) {
      pending_frames[feed] = std::move(m);
      pump();
    }
    void pump() {
      if (writing) return;
      std::shared_ptr<const std::string> next;
      bool binary = false;
      if (pending_text) {
        next = std::move(pending_text);
        pending_text.reset();
      } else {
        for (auto& f : pending_frames)
          if (f) {
            next = std::move(f);
            f.reset();
            binary = true;
            break;
          }
      }
      if (!next) return;
      writing = true;
      in_flight = next;
      ws.binary(binary);
      ws.async_write(asio::buffer(*in_flight), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
        self->writing = false;
        self->in_flight.reset();
        if (ec) {
          self->server.clients.erase(self->id);
          return;
        }
        self->bytes_sent += n;
        ++self->messages;
        self->pump();
      });
    }
  };

  std::string scene_message() const {
    return std::string("{\"type\":\"scene\",\"readonly\":") + (options.readonly ? "true" : "false") +
           ",\"scene\":" + view.scene_json() + "}";
  }

  void broadcast_state() {
    if (clients.empty()) {
      latest_state.reset();  // nobody watching: /api/state builds its own when asked
      return;
    }
    latest_state = std::make_shared<const std::string>(view.state_json());
    for (auto it = clients.begin(); it != clients.end();) {
      if (auto c = it->second.lock()) {
        c->send_text(latest_state);
        ++it;
      } else {
        it = clients.erase(it);
      }
    }
  }

  void broadcast_cameras() {
    if (clients.empty()) return;
    for (std::size_t i = 0; i < feeds.size(); ++i) {
      const std::uint64_t before = feeds[i].jpeg_frame_id;
      auto jpeg = camera_jpeg(feeds[i]);
      if (!jpeg || (feeds[i].jpeg_frame_id == before && before != 0)) continue;
      auto msg = std::make_shared<std::string>();
      msg->reserve(jpeg->size() + 2);
      msg->push_back(static_cast<char>(feeds[i].vehicle));
      msg->push_back(static_cast<char>(feeds[i].camera));
      msg->append(*jpeg);
      std::shared_ptr<const std::string> m = std::move(msg);
      for (auto& [id, weak] : clients)
        if (auto c = weak.lock()) c->send_frame(i, m);
    }
  }

  std::string stats_json() const {
    json list = json::array();
    const double now = core.elapsed_s();
    for (const auto& [id, weak] : clients)
      if (auto c = weak.lock()) {
        const double age = std::max(1e-3, now - c->connected_s);
        list.push_back({{"id", id},
                        {"connected_s", age},
                        {"bytes_sent", c->bytes_sent},
                        {"messages", c->messages},
                        {"states_dropped", c->states_dropped},
                        {"bytes_per_s", static_cast<double>(c->bytes_sent) / age}});
      }
    return json{{"clients", list},
                {"clients_total", clients_total},
                {"state_hz", options.state_hz},
                {"camera_hz", options.camera_hz},
                {"state_bytes", latest_state ? latest_state->size() : 0},
                {"status_texts_dropped", core.telemetry().dropped_texts()},
                {"readonly", options.readonly}}
        .dump();
  }

  // ---- timers --------------------------------------------------------------
  template <typename F>
  void every(asio::steady_timer& t, double hz, F f) {
    t.expires_after(std::chrono::microseconds(static_cast<long>(1e6 / hz)));
    t.async_wait([this, &t, hz, f](beast::error_code ec) {
      if (ec) return;
      f();
      every(t, hz, f);
    });
  }

  // ---- HTTP ----------------------------------------------------------------
  struct HttpSession : std::enable_shared_from_this<HttpSession> {
    Impl& server;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    std::optional<http::request_parser<http::string_body>> parser;  // a fresh one per request

    HttpSession(Impl& s, tcp::socket socket) : server(s), stream(std::move(socket)) {}
    void read() {
      stream.expires_after(std::chrono::seconds(30));
      parser.emplace();
      parser->body_limit(64 * 1024);
      http::async_read(stream, buffer, *parser, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {  // end of stream, timeout, or a request hilsim will not read (too large, malformed)
          if (ec != http::error::end_of_stream && ec != beast::error::timeout) self->bad_request(ec);
          beast::error_code ignored;
          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->handle(self->parser->release());
      });
    }
    void bad_request(const beast::error_code& ec) {
      // answered synchronously: the connection closes after it
      http::response<http::string_body> res{http::status::bad_request, 11};
      res.set(http::field::content_type, "application/json");
      res.body() = json_text(json{{"error", "bad request: " + ec.message()}});
      res.keep_alive(false);
      res.prepare_payload();
      beast::error_code ignored;
      stream.expires_after(std::chrono::seconds(2));
      http::write(stream, res, ignored);
    }
    void handle(http::request<http::string_body> req) {
      if (websocket::is_upgrade(req)) {
        if (req.target() != "/ws") return reply(req, 404, "application/json", "{\"error\":\"WebSocket only at /ws\"}");
        auto c = std::make_shared<WsClient>(server, server.next_client++, stream.release_socket());
        c->start(std::move(req));
        return;
      }
      std::string target(req.target());
      const auto q = target.find('?');
      if (q != std::string::npos) target.resize(q);
      if (req.method() == http::verb::post) {
        if (!server.authorized(req))
          return reply(req, 401, "application/json",
                       json{{"error",
                             "control needs the server's token (Authorization: Bearer TOKEN or ?token=TOKEN; "
                             "hilsim printed the view's URL with it)"}}
                           .dump());
        const ApiResponse r = server.control.post(target, req.body());
        return reply(req, r.status, "application/json", r.body);
      }
      if (req.method() != http::verb::get && req.method() != http::verb::head)
        return reply(req, 405, "application/json", "{\"error\":\"GET or POST only\"}");
      if (target == "/api/scene") return reply(req, 200, "application/json", server.view.scene_json());
      if (target == "/api/state")
        return reply(req, 200, "application/json",
                     server.latest_state ? *server.latest_state : server.view.state_json());
      if (target == "/api/stats") return reply(req, 200, "application/json", server.stats_json());
      if (target.rfind("/api/texture/", 0) == 0) {
        std::size_t i = 0;
        if (std::sscanf(target.c_str(), "/api/texture/%zu.png", &i) == 1 && i < server.view.texture_count())
          return reply(req, 200, "image/png", server.view.texture_png(i), "max-age=3600");
        return reply(req, 404, "application/json", "{\"error\":\"no such texture\"}");
      }
      if (target.rfind("/api/camera/", 0) == 0) {
        for (CameraFeed& f : server.feeds)
          if (target == "/api/camera/" + f.vehicle_name + "/" + f.camera_name + ".jpg") {
            auto jpeg = server.camera_jpeg(f);
            if (!jpeg) return reply(req, 503, "application/json", "{\"error\":\"no frame yet\"}");
            return reply(req, 200, "image/jpeg", *jpeg, "no-store");
          }
        return reply(req, 404, "application/json", "{\"error\":\"no such camera\"}");
      }
      if (target.rfind("/api/", 0) == 0)
        return reply(req, 404, "application/json", json_text(json{{"error", "no such endpoint: GET " + target}}));
      return serve_file(req, target);
    }
    void serve_file(const http::request<http::string_body>& req, std::string target) {
      if (target == "/") target = "/index.html";
      if (target.find("..") != std::string::npos || server.assets_dir.empty())
        return reply(req, 404, "text/plain", "not found\n");
      const fs::path path = fs::path(server.assets_dir) / target.substr(1);
      std::ifstream in(path, std::ios::binary);
      if (!in) return reply(req, 404, "text/plain", "not found: " + target + "\n");
      std::ostringstream s;
      s << in.rdbuf();
      reply(req, 200, content_type(path.string()), s.str(), "no-cache");
    }
    void reply(const http::request<http::string_body>& req, int status, const char* type, std::string body,
               const char* cache = "no-store") {
      auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(status), req.version());
      res->set(http::field::server, "hilsim");
      res->set(http::field::content_type, type);
      res->set(http::field::cache_control, cache);
      res->keep_alive(req.keep_alive());
      res->body() = req.method() == http::verb::head ? std::string() : std::move(body);
      res->prepare_payload();
      http::async_write(stream, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
        if (ec || !res->keep_alive()) {
          beast::error_code ignored;
          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->read();
      });
    }
  };

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed: stopping
      std::make_shared<HttpSession>(*this, std::move(socket))->read();
      accept();
    });
  }
};

WebServer::WebServer(runtime::FrameworkCore& core, const WebOptions& options)
    : impl_(std::make_unique<Impl>(core, options)) {}

WebServer::~WebServer() { stop(); }

void WebServer::start() {
  Impl& s = *impl_;
  s.accept();
  s.every(s.state_timer, s.options.state_hz, [&s] { s.broadcast_state(); });
  s.every(s.drive_timer, 50.0, [&s] { s.control.tick(s.core.elapsed_s()); });
  if (!s.feeds.empty()) s.every(s.camera_timer, s.options.camera_hz, [&s] { s.broadcast_cameras(); });
  s.thread = std::thread([&s] {
    pthread_setname_np(pthread_self(), "hilsim-web");
    s.io.run();
  });
}

void WebServer::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->io.stop();
  impl_->thread.join();
}

std::uint16_t WebServer::port() const { return impl_->bound_port; }

std::string WebServer::url() const {
  const std::string host = impl_->options.address == "0.0.0.0" ? "127.0.0.1" : impl_->options.address;
  const std::string& token = impl_->options.token;
  return "http://" + host + ":" + std::to_string(impl_->bound_port) + "/" + (token.empty() ? "" : "?token=" + token);
}

}  // namespace hilsim::web
