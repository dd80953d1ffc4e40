#pragma once
// ParameterProtocol: MAVLink's parameter protocol over the autopilot's
// ParameterSet, for any number of links.
//
//   PARAM_REQUEST_LIST  -> every PARAM_VALUE (param_index 0..count-1, param_count
//                          = count) on the asking link, values_per_poll of them per
//                          poll() so a link's transmit queue is never flooded
//   PARAM_REQUEST_READ  -> one PARAM_VALUE, by param_index, or by param_id when the
//                          index is -1; unknown ones get no answer (as the spec says)
//   PARAM_SET           -> validated and applied by ParameterSet::set; the caller
//                          broadcasts the PARAM_VALUE with the value actually set, or
//                          answers with the unchanged value and the reason on refusal
//
// Values on the wire: REAL32 as the float; INT32 bytewise (the int32's bits in
// the float field, MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE), as PX4 does.
//
// Thread safety: none; the services' thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "autopilot/mavlink_services_outbox.h"
#include "autopilot/parameters.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {

class ParameterProtocol {
 public:
  struct Config {
    std::size_t values_per_poll = 10;  // PARAM_VALUEs per link per poll() while listing
  };

  ParameterProtocol(ParameterSet& parameters, const Config& config);

  // one more link (links are 0, 1, 2, ... in the order added)
  void add_link();

  // wire encoding of a value, and back (for the parameter's type)
  static float encode_value(const Parameter& p);
  static double decode_value(ParamType type, float wire);
  // the name in a char[16] field (not NUL-terminated when 16 long)
  static std::string_view param_name(const std::array<char, 16>& id);

  // PARAM_VALUE for parameter `index`
  mavlink::ParamValue value_message(std::size_t index) const;

  // start (or restart) streaming the whole list on `link`
  void on_request_list(int link);
  // answer one read; false when no such parameter
  bool on_request_read(const mavlink::ParamRequestRead& msg, LinkOutbox& out) const;

  struct SetResult {
    int index = -1;  // -1: unknown parameter
    bool applied = false;  // ParameterSet::set accepted it
    std::string error;  // why not
  };
  SetResult on_set(const mavlink::ParamSet& msg);

  // send the next values of a list in progress on `link`
  void poll(int link, LinkOutbox& out);
  bool listing(int link) const;

  const ParameterSet& parameters() const { return params_; }

 private:
  ParameterSet& params_;
  Config config_;
  std::vector<std::size_t> next_index_;  // per link; == size(): not listing
  std::vector<bool> active_;
};

}  // namespace hilsim::autopilot
