#pragma once
// WebServer: the live view's HTTP + WebSocket server (docs/web.md), inside
// the hilsim process on a thread of its own. Boost.Beast over Boost.Asio
// (Debian libboost-dev, header-only): a maintained HTTP/WebSocket
// implementation, so hilsim parses no HTTP itself.
//
//   GET  /                    the page (static assets from the data dir's web/)
//   GET  /api/scene           world geometry, vehicles, cameras (view_model.h)
//   GET  /api/state           the state now
//   GET  /api/texture/N.png   a world texture
//   GET  /api/camera/V/C.jpg  the newest frame of vehicle V's camera C (JPEG)
//   GET  /api/stats           clients and bytes sent per client
//   POST /api/sim|fault|drive the control API (control_api.h)
//   GET  /ws                  WebSocket: a "scene" text message, then "state"
//                             messages at `state_hz` and camera frames as
//                             binary messages ([u8 vehicle][u8 camera][JPEG])
//                             at `camera_hz`
//
// Off the hot paths: the server reads the core's published snapshots and
// never waits on a sim, router or world thread; a slow client gets the
// newest state when its last write is done (states are dropped, never
// queued), so memory per client is bounded.
//
// Thread safety: construct, start() and stop() from the controlling thread;
// everything else runs on the server's thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "runtime/core.h"

namespace hilsim::web {

struct WebOptions {
  std::string address = "127.0.0.1";  // loopback unless given
  std::uint16_t port = 8080;  // 0: the OS picks one (tests)
  bool readonly = false;  // --web-readonly: the control API answers 403
  // control (POST) needs this token (Authorization: Bearer TOKEN, or ?token=):
  // bound beyond loopback with none given, the server makes a random one
  // (url() carries it); on loopback none is needed unless given (--web-token)
  std::string token;
  std::string assets_dir;  // empty: <data dir>/web
  double state_hz = 30;
  double camera_hz = 5;
  int camera_width = 320;  // camera frames are scaled to this width for the page
};

// "127.0.0.1:8080", ":8080", "8080" or "0.0.0.0:8080"; throws std::invalid_argument naming the text
WebOptions parse_web_address(const std::string& text);

class WebServer {
 public:
  // binds the address (throws std::runtime_error naming it and the cause); the core must outlive the server
  WebServer(runtime::FrameworkCore& core, const WebOptions& options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  void start();
  void stop();
  std::uint16_t port() const;
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hilsim::web
