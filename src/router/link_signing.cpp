#include "router/link_signing.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hilsim::router {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

mavlink::SigningKey load_signing_key(const std::string& path, std::uint8_t link_id) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw std::runtime_error("signing key '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("signing key '" + path + "': not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("signing key '" + path + "' can be read or changed by others (mode " + mode +
                             "): a key is a password; chmod 600 '" + path + "'");
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  if (!in && line.empty()) throw std::runtime_error("signing key '" + path + "': cannot read it");
  if (line.empty())
    throw std::runtime_error("signing key '" + path + "': empty (one line: 64 hex digits or a passphrase)");
  mavlink::SigningKey key;
  key.link_id = link_id;
  bool hex = line.size() == 64;
  for (char c : line) hex = hex && hex_value(c) >= 0;
  if (hex) {
    for (std::size_t i = 0; i < 32; ++i)
      key.secret[i] = static_cast<std::uint8_t>(hex_value(line[2 * i]) * 16 + hex_value(line[2 * i + 1]));
  } else {
    key.secret = mavlink::secret_from_passphrase(line);
  }
  return key;
}

LinkSigning::LinkSigning(const SigningConfig& config)
    : config_(config), signer_(load_signing_key(config.key_file, config.link_id)) {
  mavlink::SignatureVerifier::Config vc;
  vc.require_signing = config.require;
  vc.max_streams = 256;
  verifier_ = std::make_unique<mavlink::SignatureVerifier>(std::vector<mavlink::SigningKey>{signer_.key()}, vc);
}

void LinkSigning::advance_time(std::uint64_t unix_us) {
  verifier_->advance_time(mavlink::signing_timestamp_from_unix_us(unix_us));
}

bool LinkSigning::sign(const mavlink::Frame& frame, std::uint64_t unix_us, mavlink::Frame& out) {
  if (frame.version != 2) {
    ++counters_.unsignable;
    return false;
  }
  // strictly increasing on this link, even for frames within one 10 us tick
  std::uint64_t t = mavlink::signing_timestamp_from_unix_us(unix_us);
  if (t <= last_timestamp_) t = last_timestamp_ + 1;
  out = frame;
  try {
    signer_.sign(out, t);
  } catch (const std::invalid_argument&) {
    ++counters_.unsignable;
    return false;
  }
  last_timestamp_ = t;
  ++counters_.signed_out;
  return true;
}

}  // namespace hilsim::router
