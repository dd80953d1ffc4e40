// libFuzzer target for the Data Router: a byte stream per link (the input
// is cut into records [link][len][bytes...]) parsed and routed among four
// links, two with filters, with links removed and added again on the way
// (a TCP client gone and back). Checks: a frame never goes back out on the
// link it came in on; a link's out-filter is obeyed; nothing crashes.
// (cmake --preset fuzz: router_fuzz; ctest: fuzz_smoke.router_fuzz)
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mavlink/parser.h"
#include "router/router.h"

namespace {

using namespace hilsim;

void check(bool ok) {
  if (!ok) std::abort();
}

class TestLink final : public router::Link {
 public:
  explicit TestLink(std::string name) : Link(std::move(name)) {}
  bool send_frame(const mavlink::Frame& frame) override {
    check(!routing_from_here);  // never echoed to its source
    check(out_filter.pass(frame));
    ++sent;
    return true;
  }
  bool routing_from_here = false;
  std::uint64_t sent = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  router::Router r([] { return TimeNs{0}; });
  std::array<TestLink, 4> links{TestLink("gcs"), TestLink("vehicle1"), TestLink("vehicle2"), TestLink("companion")};
  links[1].out_filter.block_source(3);  // a vehicle does not hear the other vehicle
  links[3].out_filter.allow_source(2);  // a companion hears its own vehicle only
  std::array<bool, 4> added{};
  std::array<mavlink::Parser, 4> parsers;
  for (std::size_t i = 0; i < links.size(); ++i) {
    r.add_link(links[i]);
    added[i] = true;
  }
  std::size_t at = 0;
  while (at + 2 <= size) {
    const std::size_t li = data[at] & 3;
    const std::uint8_t op = data[at] >> 2;
    const std::size_t len = std::min<std::size_t>(data[at + 1], size - at - 2);
    at += 2;
    if (op == 63) {  // the link goes away, or comes back
      if (added[li])
        r.remove_link(links[li]);
      else
        r.add_link(links[li]);
      added[li] = !added[li];
      parsers[li].reset();
    } else if (added[li]) {
      links[li].routing_from_here = true;
      parsers[li].feed(data + at, len, [&](const mavlink::Frame& f) { r.route(links[li], f, 0); });
      links[li].routing_from_here = false;
    }
    at += len;
  }
  for (std::size_t i = 0; i < links.size(); ++i)
    if (added[i]) r.remove_link(links[i]);
  return 0;
}
