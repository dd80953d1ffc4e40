#pragma once
// Helpers for the services tests: a ground station that packs frames as
// QGroundControl would (sysid 255, compid 190) and readers that pick typed
// messages out of an outbox. Frames are sent through a real Parser so the
// services see exactly what the wire would give them.

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "autopilot/mavlink_services_outbox.h"
#include "mavlink/encoder.h"
#include "mavlink/frame.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"

namespace hilsim::autopilot::testing {

class TestGcs {
 public:
  explicit TestGcs(std::uint8_t sysid = 255, std::uint8_t compid = 190) : sysid_(sysid), compid_(compid) {}

  template <class T>
  mavlink::Frame frame(const T& msg) {
    const mavlink::Frame packed = mavlink::pack(msg, sysid_, compid_, seq_++);
    // through a parser, as a link would deliver it
    mavlink::Frame out;
    int n = 0;
    parser_.feed(packed.data(), packed.size(), [&](const mavlink::Frame& f) {
      out = f;
      ++n;
    });
    if (n != 1) throw std::runtime_error("TestGcs: the parser did not return the frame");
    return out;
  }
  // a frame of a message outside the typed set (e.g. MISSION_SET_CURRENT, id 41)
  mavlink::Frame raw_frame(std::uint32_t msgid, std::uint8_t crc_extra, const std::vector<std::uint8_t>& payload) {
    const mavlink::RawMessageSpec spec{msgid, crc_extra, static_cast<std::uint8_t>(payload.size())};
    const mavlink::Frame packed = mavlink::encode_frame(spec, payload.data(), payload.size(), sysid_, compid_, seq_++);
    mavlink::Frame out;
    parser_.feed(packed.data(), packed.size(), [&](const mavlink::Frame& f) { out = f; });
    return out;
  }

  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }

 private:
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
  mavlink::Parser parser_;
};

// all messages of type T in a list of frames
template <class T>
std::vector<T> messages(const std::vector<mavlink::Frame>& frames) {
  std::vector<T> out;
  for (const mavlink::Frame& f : frames) {
    T m;
    if (mavlink::unpack(f, m)) out.push_back(m);
  }
  return out;
}
template <class T>
std::vector<T> messages(const LinkOutbox& box) {
  return messages<T>(box.frames());
}
template <class T>
std::size_t count(const LinkOutbox& box) {
  return messages<T>(box).size();
}

}  // namespace hilsim::autopilot::testing
