#include "router/endpoint_link.h"

#include <algorithm>
#include <cstdio>

#include "io/clock.h"
#include "io/tcp.h"
#include "router/tlog.h"

namespace hilsim::router {
namespace {

void add_counters(mavlink::ParserCounters& sum, const mavlink::ParserCounters& c) {
  sum.frames_ok += c.frames_ok;
  sum.bytes += c.bytes;
  sum.crc_errors += c.crc_errors;
  sum.incompat_rejected += c.incompat_rejected;
  sum.garbage_bytes += c.garbage_bytes;
  sum.unknown_msgid += c.unknown_msgid;
  sum.signature_errors += c.signature_errors;
}

}  // namespace

bool EndpointLink::send_frame(const mavlink::Frame& frame) {
  const mavlink::Frame* out = &frame;
  mavlink::Frame signed_frame;
  if (signing && signing->config().sign_outgoing) {
    if (!signing->sign(frame, unix_time_us(), signed_frame)) return false;  // counted: cannot be signed
    out = &signed_frame;
  }
  if (tx_impaired) {
    tx_impaired->push(*out);  // the link took it; the air may lose it
    return true;
  }
  return endpoint_->send(out->data(), out->size());
}

EndpointHub::~EndpointHub() {
  for (auto& a : attached_) {
    if (a->link) router_.remove_link(*a->link);
    for (auto& l : a->client_links) router_.remove_link(*l);
  }
}

EndpointLink& EndpointHub::make_link(Attached& a, io::Endpoint& ep, const std::string& name) {
  auto link = std::make_unique<EndpointLink>(name, ep);
  link->in_filter = a.options.in_filter;
  link->out_filter = a.options.out_filter;
  link->observe_only = a.options.observe_only;
  if (a.options.signing.any()) {
    link->signing = std::make_unique<LinkSigning>(a.options.signing);
    link->parser.set_signature_verifier(&link->signing->verifier());
  }
  if (a.options.impair_out.any())
    link->tx_impaired = std::make_unique<ImpairedPath>(
        ep.reactor(), a.options.impair_out, [&ep](const mavlink::Frame& f, TimeNs) { ep.send(f.data(), f.size()); });
  if (a.options.impair_in.any()) {
    EndpointLink* l = link.get();
    link->rx_impaired = std::make_unique<ImpairedPath>(
        ep.reactor(), a.options.impair_in,
        [this, l](const mavlink::Frame& f, TimeNs due_ns) { router_.route(*l, f, due_ns); });
  }
  router_.add_link(*link);
  EndpointLink& ref = *link;
  if (&ep == a.endpoint.get())
    a.link = std::move(link);
  else
    a.client_links.push_back(std::move(link));
  return ref;
}

io::Endpoint& EndpointHub::attach(std::unique_ptr<io::Endpoint> endpoint, const AttachOptions& options) {
  auto a = std::make_unique<Attached>();
  a->endpoint = std::move(endpoint);
  a->options = options;
  Attached& ref = *a;
  const bool is_server = dynamic_cast<io::TcpServerEndpoint*>(ref.endpoint.get()) != nullptr;
  if (!is_server) make_link(ref, *ref.endpoint, ref.endpoint->name());
  ref.endpoint->set_receiver(
      [this, &ref](io::Endpoint& from, const std::uint8_t* data, std::size_t len) { on_bytes(ref, from, data, len); });
  ref.endpoint->set_link_handler([this, &ref](io::Endpoint& link, io::LinkEvent ev) { on_link_event(ref, link, ev); });
  attached_.push_back(std::move(a));
  return *ref.endpoint;
}

void EndpointHub::on_bytes(Attached& a, io::Endpoint& from, const std::uint8_t* data, std::size_t len) {
  EndpointLink* link = nullptr;
  if (a.link && &a.link->endpoint() == &from) {
    link = a.link.get();
  } else {
    for (auto& l : a.client_links)
      if (&l->endpoint() == &from) link = l.get();
  }
  if (!link) return;
  const TimeNs rx_ns = io::monotonic_now_ns();
  if (link->signing) link->signing->advance_time(unix_time_us());  // a new stream may not replay old frames
  link->parser.feed(data, len, [&](const mavlink::Frame& f) {
    if (link->rx_impaired)
      link->rx_impaired->push(f);
    else
      router_.route(*link, f, rx_ns);
  });
}

void EndpointHub::retire_counters(const EndpointLink& link) { add_counters(gone_, link.parser.counters()); }

void EndpointHub::on_link_event(Attached& a, io::Endpoint& ep, io::LinkEvent event) {
  if (&ep == a.endpoint.get()) {
    // the endpoint itself went down: routes through it are stale
    if (event == io::LinkEvent::kDown && a.link) {
      router_.remove_link(*a.link);
      router_.add_link(*a.link);
      a.link->parser.reset();
    }
    return;
  }
  // a TCP server's client came or went
  if (event == io::LinkEvent::kUp) {
    const auto* conn = dynamic_cast<const io::TcpConnection*>(&ep);
    make_link(a, ep, a.endpoint->name() + "<" + (conn ? conn->peer_address() : std::string("client")) + ">");
    return;
  }
  auto it =
      std::find_if(a.client_links.begin(), a.client_links.end(), [&](const auto& l) { return &l->endpoint() == &ep; });
  if (it == a.client_links.end()) return;
  router_.remove_link(**it);
  retire_counters(**it);
  a.client_links.erase(it);
}

std::vector<const EndpointLink*> EndpointHub::links() const {
  std::vector<const EndpointLink*> out;
  for (const auto& a : attached_) {
    if (a->link) out.push_back(a->link.get());
    for (const auto& l : a->client_links) out.push_back(l.get());
  }
  return out;
}

mavlink::ParserCounters EndpointHub::parser_totals() const {
  mavlink::ParserCounters sum = gone_;
  for (const EndpointLink* l : links()) add_counters(sum, l->parser.counters());
  return sum;
}

std::string EndpointHub::format_stats() const {
  std::string out;
  char line[400];
  for (const auto& a : attached_) {
    const io::EndpointStats& s = a->endpoint->stats();
    mavlink::ParserCounters p{};
    if (a->link) add_counters(p, a->link->parser.counters());
    for (const auto& l : a->client_links) add_counters(p, l->parser.counters());
    std::snprintf(line, sizeof line,
                  "  %-20s %-34s rx %llu frames (%llu B, crc errors %llu, garbage %llu B)  tx %llu frames, "
                  "queued %llu, dropped %llu full / %llu no peer\n",
                  a->endpoint->name().c_str(), a->endpoint->description().c_str(),
                  static_cast<unsigned long long>(p.frames_ok), static_cast<unsigned long long>(s.rx_bytes),
                  static_cast<unsigned long long>(p.crc_errors), static_cast<unsigned long long>(p.garbage_bytes),
                  static_cast<unsigned long long>(s.tx_frames), static_cast<unsigned long long>(s.tx_queued),
                  static_cast<unsigned long long>(s.tx_dropped_full),
                  static_cast<unsigned long long>(s.tx_dropped_no_peer));
    out += line;
    auto impaired = [&](const char* way, const ImpairedPath* path) {
      if (!path) return;
      std::snprintf(line, sizeof line, "  %-20s %s\n", "", path->summary(way).c_str());
      out += line;
    };
    if (a->link) {
      impaired("in", a->link->rx_impaired.get());
      impaired("out", a->link->tx_impaired.get());
      if (const LinkSigning* sg = a->link->signing.get()) {
        const mavlink::SignatureCounters& v = sg->verifier().counters();
        std::snprintf(line, sizeof line,
                      "  %-20s signed (%s): in %llu accepted, %llu unsigned rejected, %llu bad signature, %llu "
                      "replayed; out %llu signed, %llu unsignable\n",
                      "", sg->config().require ? "required" : "optional", static_cast<unsigned long long>(v.accepted),
                      static_cast<unsigned long long>(v.unsigned_rejected),
                      static_cast<unsigned long long>(v.bad_signature), static_cast<unsigned long long>(v.replayed),
                      static_cast<unsigned long long>(sg->counters().signed_out),
                      static_cast<unsigned long long>(sg->counters().unsignable));
        out += line;
      }
    }
  }
  return out;
}

}  // namespace hilsim::router
