#include "io/endpoint_spec.h"

#include <stdexcept>

#include "io/io_error.h"
#include "io/serial.h"
#include "io/socket_address.h"
#include "io/tcp.h"
#include "io/udp.h"

namespace hilsim::io {

namespace {

struct KindName {
  const char* text;
  EndpointKind kind;
};

constexpr KindName kKinds[] = {
    {"udp-server", EndpointKind::kUdpServer}, {"udp", EndpointKind::kUdpClient},
    {"tcp-server", EndpointKind::kTcpServer}, {"tcp", EndpointKind::kTcpClient},
    {"serial", EndpointKind::kSerial},
};

bool is_server(EndpointKind kind) { return kind == EndpointKind::kUdpServer || kind == EndpointKind::kTcpServer; }

// digits only, at most `max`; nullopt-like false on anything else
bool parse_unsigned(const std::string& s, std::uint64_t max, std::uint64_t& out) {
  if (s.empty() || s.size() > 10) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > max) return false;
  out = v;
  return true;
}

[[noreturn]] void spec_error(const std::string& text, const std::string& what) {
  throw std::invalid_argument("endpoint spec '" + text + "': " + what);
}

}  // namespace

const char* to_string(EndpointKind kind) {
  for (const KindName& k : kKinds)
    if (k.kind == kind) return k.text;
  return "?";
}

EndpointSpec parse_endpoint_spec(const std::string& text) {
  auto fail = [&](const std::string& what) { spec_error(text, what); };
  EndpointSpec spec;
  std::string body = text;

  // optional NAME= before the kind
  const auto eq = text.find('=');
  if (eq != std::string::npos && eq < text.find(':')) {
    spec.name = text.substr(0, eq);
    if (spec.name.empty()) fail("empty name before '='");
    body = text.substr(eq + 1);
  }

  // KIND:
  const auto colon = body.find(':');
  if (colon == std::string::npos)
    fail("expected KIND:HOST:PORT or serial:DEVICE:BAUD (KIND is udp-server, udp, tcp-server, tcp)");
  const std::string kind_text = body.substr(0, colon);
  bool known = false;
  for (const KindName& k : kKinds) {
    if (kind_text == k.text) {
      spec.kind = k.kind;
      known = true;
    }
  }
  if (!known) fail("unknown kind '" + kind_text + "' (expected udp-server, udp, tcp-server, tcp or serial)");

  // the last ':' separates HOST/DEVICE from PORT/BAUD
  const std::string rest = body.substr(colon + 1);
  const auto last = rest.rfind(':');
  if (last == std::string::npos) {
    if (spec.kind == EndpointKind::kSerial) fail("expected serial:DEVICE:BAUD, got no ':' after the device");
    fail(std::string("expected ") + kind_text + ":HOST:PORT, got no ':' before the port");
  }
  const std::string where = rest.substr(0, last);
  const std::string number = rest.substr(last + 1);

  if (spec.kind == EndpointKind::kSerial) {
    if (where.empty()) fail("empty device");
    std::uint64_t baud = 0;
    if (!parse_unsigned(number, 0xFFFFFFFFu, baud)) fail("baud '" + number + "' is not a number");
    if (!SerialEndpoint::is_supported_baud(static_cast<std::uint32_t>(baud)))
      fail("unsupported baud rate '" + number + "'");
    spec.device = where;
    spec.baud = static_cast<std::uint32_t>(baud);
  } else {
    if (where.find(':') != std::string::npos) fail("host '" + where + "' contains ':' (only IPv4 hosts)");
    const std::uint64_t min_port = is_server(spec.kind) ? 0 : 1;
    std::uint64_t port = 0;
    if (!parse_unsigned(number, 65535, port) || port < min_port)
      fail("port '" + number + "' is not a number in " + std::to_string(min_port) + "..65535");
    spec.host = where.empty() ? std::string(kDefaultHost) : where;
    spec.port = static_cast<std::uint16_t>(port);
  }
  if (spec.name.empty()) spec.name = body;
  return spec;
}

std::string format_endpoint_spec(const EndpointSpec& spec) {
  if (spec.kind == EndpointKind::kSerial) return "serial:" + spec.device + ":" + std::to_string(spec.baud);
  return std::string(to_string(spec.kind)) + ":" + spec.host + ":" + std::to_string(spec.port);
}

std::unique_ptr<Endpoint> make_endpoint(Reactor& reactor, const EndpointSpec& spec, const EndpointConfig& config) {
  switch (spec.kind) {
    case EndpointKind::kUdpServer:
      return std::make_unique<UdpServerEndpoint>(reactor, spec.name, spec.host, spec.port, config);
    case EndpointKind::kUdpClient:
      return std::make_unique<UdpClientEndpoint>(reactor, spec.name, spec.host, spec.port, config);
    case EndpointKind::kTcpServer:
      return std::make_unique<TcpServerEndpoint>(reactor, spec.name, spec.host, spec.port, config);
    case EndpointKind::kTcpClient:
      return std::make_unique<TcpClientEndpoint>(reactor, spec.name, spec.host, spec.port, config);
    case EndpointKind::kSerial:
      return std::make_unique<SerialEndpoint>(reactor, spec.name, spec.device, spec.baud, config);
  }
  throw IoError("make_endpoint: unknown endpoint kind");
}

}  // namespace hilsim::io
