#pragma once
// Joins io endpoints to a Router. Each endpoint gets a MAVLink parser per
// byte stream; a TCP server's accepted clients each become their own link
// (so routes are learned per client) and leave the router when they
// disconnect. Malformed bytes are counted by the parsers and dropped.
//
//   io::Reactor reactor;
//   Router router;
//   EndpointHub hub(router);
//   hub.attach(io::make_endpoint(reactor, io::parse_endpoint_spec("udp-server:127.0.0.1:14550")));
//   reactor.run();
//
// Thread safety: none; the reactor's thread (which is also the router's).

#include <memory>
#include <string>
#include <vector>

#include "io/endpoint.h"
#include "mavlink/parser.h"
#include "router/link_impairment.h"
#include "router/link_signing.h"
#include "router/router.h"

namespace hilsim::router {

// A router link over one io endpoint (or one accepted TCP client).
class EndpointLink final : public Link {
 public:
  EndpointLink(std::string name, io::Endpoint& endpoint) : Link(std::move(name)), endpoint_(&endpoint) {}
  bool send_frame(const mavlink::Frame& frame) override;
  std::string description() const override { return endpoint_->description(); }
  io::Endpoint& endpoint() const { return *endpoint_; }
  mavlink::Parser parser;
  // link impairments (router/link_impairment.h), when configured: frames to
  // the endpoint / from it pass through these
  std::unique_ptr<ImpairedPath> tx_impaired, rx_impaired;
  // MAVLink 2 signing on this link (router/link_signing.h), when configured
  std::unique_ptr<LinkSigning> signing;

 private:
  io::Endpoint* endpoint_;
};

struct AttachOptions {
  Filter in_filter, out_filter;
  ImpairmentConfig impair_in;  // frames from the endpoint to the router
  ImpairmentConfig impair_out;  // frames from the router to the endpoint
  SigningConfig signing;  // key file, require, sign_outgoing
  bool observe_only = false;  // Link::observe_only
};

class EndpointHub {
 public:
  explicit EndpointHub(Router& router) : router_(router) {}
  ~EndpointHub();
  EndpointHub(const EndpointHub&) = delete;
  EndpointHub& operator=(const EndpointHub&) = delete;

  // takes ownership of the endpoint and routes everything it receives
  io::Endpoint& attach(std::unique_ptr<io::Endpoint> endpoint, const AttachOptions& options = {});

  // links now attached (TCP clients included)
  std::vector<const EndpointLink*> links() const;
  // parser counters summed over every link, past and present
  mavlink::ParserCounters parser_totals() const;
  // endpoint and parser statistics, one line per endpoint
  std::string format_stats() const;

 private:
  struct Attached {
    std::unique_ptr<io::Endpoint> endpoint;
    AttachOptions options;
    std::unique_ptr<EndpointLink> link;  // datagram endpoints, TCP clients, serial
    std::vector<std::unique_ptr<EndpointLink>> client_links;  // TCP server: one per client
  };
  EndpointLink& make_link(Attached& a, io::Endpoint& ep, const std::string& name);
  void on_bytes(Attached& a, io::Endpoint& from, const std::uint8_t* data, std::size_t len);
  void on_link_event(Attached& a, io::Endpoint& link, io::LinkEvent event);
  void retire_counters(const EndpointLink& link);

  Router& router_;
  std::vector<std::unique_ptr<Attached>> attached_;
  mavlink::ParserCounters gone_{};  // counters of links already removed
};

}  // namespace hilsim::router
