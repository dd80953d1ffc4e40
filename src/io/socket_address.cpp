#include "io/socket_address.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <cstring>

#include "io/io_error.h"

namespace hilsim::io {

sockaddr_in resolve_ipv4(const std::string& host, std::uint16_t port, const std::string& context) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  const std::string h = host.empty() ? std::string(kDefaultHost) : host;
  if (inet_pton(AF_INET, h.c_str(), &addr.sin_addr) == 1) return addr;

  // a name: letters, digits, '-' and '.' only (no lookup for obvious garbage)
  for (char c : h) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '.';
    if (!ok) throw IoError(context + ": bad host name '" + h + "'");
  }
  // resolve once, IPv4 only
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* result = nullptr;
  const int rc = getaddrinfo(h.c_str(), nullptr, &hints, &result);
  if (rc != 0 || result == nullptr) throw IoError(context + ": cannot resolve host '" + h + "': " + gai_strerror(rc));
  std::memcpy(&addr.sin_addr, &reinterpret_cast<const sockaddr_in*>(result->ai_addr)->sin_addr, sizeof addr.sin_addr);
  freeaddrinfo(result);
  return addr;
}

std::string format_address(const sockaddr_in& addr) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(addr.sin_port));
}

bool same_address(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  return ntohs(addr.sin_port);
}

}  // namespace hilsim::io
