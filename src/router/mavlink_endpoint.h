#pragma once
// MavlinkEndpoint: an io endpoint spoken in MAVLink frames — the building
// block each program's MAVLink link is made of (the core's PX4 link,
// hilsim-autopilot's HIL / ground-station / offboard links, the companion's
// link). It owns the endpoint and one parser for its byte stream: bytes in
// any chunking come out as whole frames with the reactor's receive time;
// malformed bytes are counted by the parser and dropped; a link that goes
// down starts again with an empty parser (no half frame of the old
// connection is taken for the start of the next). Frames out go whole into
// the endpoint's transmit queue. (The Router's EndpointHub parses per TCP
// client instead: one server endpoint there carries many byte streams.)
//
//   MavlinkEndpoint gcs(reactor, io::make_endpoint(reactor, spec),
//                       [&](const mavlink::Frame& f, TimeNs rx_ns) { handle(f); });
//   gcs.send(mavlink::pack(heartbeat, sysid, compid, seq++));
//
// Thread safety: none; the reactor's thread.

#include <functional>
#include <memory>

#include "common/time.h"
#include "io/endpoint.h"
#include "io/reactor.h"
#include "mavlink/frame.h"
#include "mavlink/parser.h"
#include "router/link_impairment.h"

namespace hilsim::router {

class MavlinkEndpoint {
 public:
  using FrameHandler = std::function<void(const mavlink::Frame& frame, TimeNs rx_ns)>;
  // false drops a read's bytes unparsed (e.g. a link-cut fault)
  using InputGate = std::function<bool(TimeNs rx_ns)>;

  MavlinkEndpoint(io::Reactor& reactor, std::unique_ptr<io::Endpoint> endpoint, FrameHandler on_frame);
  MavlinkEndpoint(const MavlinkEndpoint&) = delete;
  MavlinkEndpoint& operator=(const MavlinkEndpoint&) = delete;

  void set_input_gate(InputGate gate) { gate_ = std::move(gate); }
  // called after each read's frames (e.g. to flush what they made the program queue)
  void set_after_read(std::function<void()> handler) { after_read_ = std::move(handler); }
  // the endpoint's up / down events (the parser is already reset on a down)
  void set_link_handler(io::Endpoint::LinkHandler handler) { link_handler_ = std::move(handler); }

  // impair the link (router/link_impairment.h): `in` the frames the peer
  // sends (delivered late, with their release time as rx time), `out` the
  // frames sent to it. A config with nothing set leaves that way alone.
  void impair(const ImpairmentConfig& in, const ImpairmentConfig& out);
  const ImpairedPath* rx_impaired() const { return rx_impaired_.get(); }
  const ImpairedPath* tx_impaired() const { return tx_impaired_.get(); }

  // queue one frame; false when the endpoint refused it (counted in its
  // stats). On an impaired link: true once the impairment took it.
  bool send(const mavlink::Frame& frame) {
    if (tx_impaired_) {
      tx_impaired_->push(frame);
      return true;
    }
    return endpoint_->send(frame.data(), frame.size());
  }

  io::Endpoint& endpoint() { return *endpoint_; }
  const io::Endpoint& endpoint() const { return *endpoint_; }
  // for a signature verifier (mavlink/signing.h)
  mavlink::Parser& parser() { return parser_; }
  const mavlink::ParserCounters& parser_counters() const { return parser_.counters(); }

 private:
  io::Reactor& reactor_;
  std::unique_ptr<io::Endpoint> endpoint_;
  FrameHandler on_frame_;
  InputGate gate_;
  std::function<void()> after_read_;
  io::Endpoint::LinkHandler link_handler_;
  mavlink::Parser parser_;
  std::unique_ptr<ImpairedPath> rx_impaired_, tx_impaired_;
};

}  // namespace hilsim::router
