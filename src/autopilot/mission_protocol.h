#pragma once
// MissionProtocol: the vehicle side of the MAVLink mission protocol
// (mavlink.io "Mission Protocol") for mission_type MISSION, over the
// FlightController's stored mission.
//
//   upload    MISSION_COUNT -> MISSION_REQUEST_INT(0) -> MISSION_ITEM_INT(0) -> ...
//             -> MISSION_ACK(ACCEPTED), then FlightController::set_mission. An item
//             that does not arrive within item_timeout_us is re-requested, up to
//             max_retries times; then the upload is given up with
//             MISSION_ACK(MAV_MISSION_OPERATION_CANCELLED). Defaults are the spec's:
//             250 ms for items, 5 retries. Duplicates of items already stored are
//             ignored; an item ahead of its turn gets the expected one requested again.
//             A repeated MISSION_COUNT from the same peer with the same count re-sends
//             the first request (if that is still outstanding) and is otherwise
//             ignored; a different count restarts the upload; a COUNT from another
//             peer is refused (DENIED) while an upload is in progress. COUNT 0 clears
//             the mission.
//   download  MISSION_REQUEST_LIST -> MISSION_COUNT; each MISSION_REQUEST_INT(seq)
//             -> MISSION_ITEM_INT(seq) (stateless, so any re-request is answered);
//             out of range -> MISSION_ACK(INVALID_SEQUENCE)
//   clear     MISSION_CLEAR_ALL -> MISSION_ACK(ACCEPTED)
//   fence / rally: uploads refused with MAV_MISSION_UNSUPPORTED, downloads
//             answered with an empty MISSION_COUNT, clears accepted.
//
// Items: global frames (GLOBAL, GLOBAL_RELATIVE_ALT, their _INT variants, TERRAIN)
// carry degE7 in x/y; local frames carry metres * 1e4; MISSION (2) carries raw
// integers. Frames accepted on upload: GLOBAL (0), LOCAL_NED (1), MISSION (2),
// GLOBAL_RELATIVE_ALT (3), GLOBAL_INT (5), GLOBAL_RELATIVE_ALT_INT (6); others are
// refused with MAV_MISSION_UNSUPPORTED_FRAME. The frame is stored as sent.
//
// Time: t_us is the autopilot's clock. A ground station works on its own
// (wall) clock, so when the autopilot's clock runs faster than real time
// (lockstep) the node also sets a peer clock: an item is then re-requested
// only once item_timeout_us has passed on both clocks, and a real-time GCS is
// not timed out by a simulation running at 50x. Without a peer clock only
// t_us counts (fully deterministic).
// Thread safety: none; the services' thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "autopilot/flight_controller.h"
#include "autopilot/mavlink_services_outbox.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {

struct MissionProtocolConfig {
  std::uint64_t item_timeout_us = 250000;  // mavlink.io: "Timeout (mission items): 250 ms"
  int max_retries = 5;  // mavlink.io: "Retries (max): 5"
  std::size_t max_items = 1000;  // larger uploads: MAV_MISSION_NO_SPACE
};

// the other end of a mission transfer
struct MissionPeer {
  int link = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  bool operator==(const MissionPeer&) const = default;
};

class MissionProtocol {
 public:
  using PeerClock = std::function<std::uint64_t()>;  // microseconds, monotonic

  MissionProtocol(FlightController& controller, const MissionProtocolConfig& config);

  // the clock the ground station's own timeouts run on (null: none)
  void set_peer_clock(PeerClock clock) { peer_clock_ = std::move(clock); }

  void on_count(const mavlink::MissionCount& msg, const MissionPeer& peer, std::uint64_t t_us, LinkOutbox& out);
  void on_item(const mavlink::MissionItemInt& msg, const MissionPeer& peer, std::uint64_t t_us, LinkOutbox& out);
  void on_request_list(const mavlink::MissionRequestList& msg, const MissionPeer& peer, LinkOutbox& out);
  void on_request(const mavlink::MissionRequestInt& msg, const MissionPeer& peer, LinkOutbox& out);
  void on_clear_all(const mavlink::MissionClearAll& msg, const MissionPeer& peer, LinkOutbox& out);

  // re-request an overdue item of the upload in progress, or give up; `out`
  // must be the outbox of upload_link()
  void poll(std::uint64_t t_us, LinkOutbox& out);

  bool uploading() const { return uploading_; }
  int upload_link() const { return peer_.link; }

  // MISSION_ITEM_INT <-> stored item
  static MissionItem item_from_message(const mavlink::MissionItemInt& msg);
  static mavlink::MissionItemInt message_from_item(const MissionItem& item, std::uint8_t target_sysid,
                                                   std::uint8_t target_compid, bool current);
  static bool frame_supported(int frame);

  struct Counters {
    std::uint64_t uploads_accepted = 0;
    std::uint64_t uploads_failed = 0;  // refused items or given up
    std::uint64_t rerequests = 0;  // items requested again after a timeout
    std::uint64_t items_sent = 0;  // MISSION_ITEM_INT answered on download
  };
  const Counters& counters() const { return counters_; }

 private:
  void send_ack(const MissionPeer& peer, std::uint8_t result, std::uint8_t mission_type, LinkOutbox& out);
  void request(std::uint64_t t_us, LinkOutbox& out);

  FlightController& fc_;
  MissionProtocolConfig config_;
  bool uploading_ = false;
  MissionPeer peer_;
  std::uint16_t expected_count_ = 0;
  std::uint16_t next_seq_ = 0;
  int retries_ = 0;
  std::uint64_t last_request_us_ = 0;
  std::uint64_t last_request_peer_us_ = 0;
  PeerClock peer_clock_;
  std::vector<MissionItem> pending_;
  Counters counters_;
};

}  // namespace hilsim::autopilot
