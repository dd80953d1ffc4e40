#include "router/mavlink_endpoint.h"

namespace hilsim::router {

MavlinkEndpoint::MavlinkEndpoint(io::Reactor& reactor, std::unique_ptr<io::Endpoint> endpoint, FrameHandler on_frame)
    : reactor_(reactor), endpoint_(std::move(endpoint)), on_frame_(std::move(on_frame)) {
  endpoint_->set_receiver([this](io::Endpoint&, const std::uint8_t* data, std::size_t len) {
    const TimeNs rx_ns = reactor_.now_ns();
    if (gate_ && !gate_(rx_ns)) return;
    parser_.feed(data, len, [&](const mavlink::Frame& f) {
      if (rx_impaired_)
        rx_impaired_->push(f);
      else
        on_frame_(f, rx_ns);
    });
    if (after_read_) after_read_();
  });
  endpoint_->set_link_handler([this](io::Endpoint& ep, io::LinkEvent event) {
    if (event == io::LinkEvent::kDown) parser_.reset();
    if (link_handler_) link_handler_(ep, event);
  });
}

void MavlinkEndpoint::impair(const ImpairmentConfig& in, const ImpairmentConfig& out) {
  rx_impaired_.reset();
  tx_impaired_.reset();
  if (in.any())
    rx_impaired_ = std::make_unique<ImpairedPath>(reactor_, in, [this](const mavlink::Frame& f, TimeNs release_ns) {
      on_frame_(f, release_ns);
      if (after_read_) after_read_();
    });
  if (out.any())
    tx_impaired_ = std::make_unique<ImpairedPath>(
        reactor_, out, [this](const mavlink::Frame& f, TimeNs) { endpoint_->send(f.data(), f.size()); });
}

}  // namespace hilsim::router
