#pragma once
// Endpoint specs: the one-line strings users write for links, and a
// factory that turns them into endpoints.
//
//   udp-server:HOST:PORT   bind, learn peers (GCS style)     port 0..65535
//   udp:HOST:PORT          send to a fixed peer              port 1..65535
//   tcp-server:HOST:PORT   listen, keep accepted clients     port 0..65535
//   tcp:HOST:PORT          connect, reconnect with back-off  port 1..65535
//   serial:DEVICE:BAUD     raw 8N1 tty; DEVICE may contain '/' and ':'
//
// An optional "NAME=" prefix names the endpoint ("gcs=udp-server:127.0.0.1:14550");
// without it the name is the spec text. HOST is an IPv4 address or a host
// name; an empty HOST ("udp-server::14550") means 127.0.0.1.
// Errors throw std::invalid_argument naming the spec and the bad part:
//   endpoint spec 'udp:127.0.0.1:70000': port '70000' is not a number in 1..65535
//
// Thread safety: free functions, any thread.

#include <cstdint>
#include <memory>
#include <string>

#include "io/endpoint.h"

namespace hilsim::io {

class Reactor;

enum class EndpointKind { kUdpServer, kUdpClient, kTcpServer, kTcpClient, kSerial };

struct EndpointSpec {
  EndpointKind kind = EndpointKind::kUdpServer;
  std::string host;  // network kinds
  std::uint16_t port = 0;  // network kinds
  std::string device;  // serial
  std::uint32_t baud = 0;  // serial
  std::string name;
};

// "udp-server", "udp", "tcp-server", "tcp", "serial"
const char* to_string(EndpointKind kind);
// throws std::invalid_argument (see above)
EndpointSpec parse_endpoint_spec(const std::string& text);
// back to the canonical text (without the name)
std::string format_endpoint_spec(const EndpointSpec& spec);
// make the endpoint (a TcpServerEndpoint for tcp-server); throws IoError
std::unique_ptr<Endpoint> make_endpoint(Reactor& reactor, const EndpointSpec& spec, const EndpointConfig& config = {});

}  // namespace hilsim::io
