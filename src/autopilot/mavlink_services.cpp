#include "autopilot/mavlink_services.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"
#include "mavlink/wire.h"

namespace hilsim::autopilot {

namespace {

// a command's float parameter that names a message: a whole number in MAVLink 2's 24-bit id range
// (anything else, a huge float included, is refused before it is converted)
bool message_id(double id) { return std::isfinite(id) && id >= 0 && id < 16777216.0; }

constexpr std::uint32_t kMsgIdMissionSetCurrent = 41;  // not in the message set; payload: seq u16, target sys, comp
constexpr std::size_t kStatusTextChunk = 50;

bool int16_valid(std::int16_t v) { return v != std::numeric_limits<std::int16_t>::max(); }

double axis(std::int16_t v, double centre) {
  if (!int16_valid(v)) return centre;
  return std::clamp(v / 1000.0, -1.0, 1.0);
}

const char* result_name(CommandResult r) {
  switch (r) {
    case CommandResult::kAccepted:
      return "accepted";
    case CommandResult::kTemporarilyRejected:
      return "temporarily rejected";
    case CommandResult::kDenied:
      return "denied";
    case CommandResult::kUnsupported:
      return "unsupported";
    case CommandResult::kFailed:
      return "failed";
  }
  return "?";
}

}  // namespace

bool should_forward(const mavlink::Frame& frame, const VehicleIdentity& self) {
  if (frame.sysid == self.sysid && frame.compid == self.compid) return false;
  const std::uint8_t sys = mavlink::target_system(frame);
  const std::uint8_t comp = mavlink::target_component(frame);
  return !(sys == self.sysid && comp == self.compid);
}

MavlinkServices::MavlinkServices(FlightController& controller, const MavlinkServicesConfig& config)
    : fc_(controller),
      config_(config),
      params_(controller.parameters(), config.params),
      mission_(controller, config.mission),
      commands_(controller) {
  events_.reserve(16);
}

int MavlinkServices::add_link(std::string name, LinkProfile profile) {
  links_.push_back(Link{std::move(name), profile, TelemetryStreams(profile),
                        LinkOutbox(config_.identity.sysid, config_.identity.compid, config_.outbox_reserve_frames),
                        false});
  params_.add_link();
  return static_cast<int>(links_.size()) - 1;
}

TelemetryInput MavlinkServices::telemetry_input(std::uint64_t t_us) const {
  return TelemetryInput{&fc_.status(), have_gps_ ? &gps_ : nullptr, t_us};
}

void MavlinkServices::log(std::string_view line) {
  if (logger_) logger_(line);
}

void MavlinkServices::statustext(int severity, std::string_view text, int link) {
  // one chunk, or several joined by a shared id; an exact multiple of 50 gets
  // an empty last chunk so the receiver knows it is complete
  const bool chunked = text.size() > kStatusTextChunk;
  if (chunked && ++statustext_id_ == 0) statustext_id_ = 1;
  const std::uint16_t id = chunked ? statustext_id_ : 0;
  std::size_t at = 0;
  std::uint8_t chunk = 0;
  do {
    mavlink::Statustext m;
    m.severity = static_cast<std::uint8_t>(std::clamp(severity, 0, 7));
    const std::size_t n = std::min(kStatusTextChunk, text.size() - at);
    std::copy_n(text.data() + at, n, m.text.begin());
    m.id = id;
    m.chunk_seq = chunk++;
    at += n;
    for (std::size_t i = 0; i < links_.size(); ++i) {
      if (link < 0 || static_cast<std::size_t>(link) == i) links_[i].out.send(m);
    }
    if (!chunked) break;
    if (at == text.size() && n < kStatusTextChunk) break;
  } while (true);
}

void MavlinkServices::handle(int link, const mavlink::Frame& frame, std::uint64_t t_us) {
  ++counters_.frames_in;
  now_us_ = t_us;
  const VehicleIdentity& me = config_.identity;
  if (frame.sysid == me.sysid && frame.compid == me.compid) {
    ++counters_.not_for_us;
    return;
  }
  const std::uint8_t ts = mavlink::target_system(frame);
  const std::uint8_t tc = mavlink::target_component(frame);
  if ((ts != 0 && ts != me.sysid) || (tc != 0 && tc != me.compid)) {
    ++counters_.not_for_us;
    return;
  }
  LinkOutbox& out = outbox(link);
  const MissionPeer peer{link, frame.sysid, frame.compid};
  switch (frame.msgid) {
    case mavlink::Heartbeat::kId: {
      Link& l = links_.at(static_cast<std::size_t>(link));
      if (!l.peer_seen) {
        l.peer_seen = true;
        log("link " + l.name + ": first heartbeat from " + std::to_string(frame.sysid) + "/" +
            std::to_string(frame.compid));
      }
      return;
    }
    case mavlink::ParamRequestList::kId:
      params_.on_request_list(link);
      return;
    case mavlink::ParamRequestRead::kId: {
      mavlink::ParamRequestRead m;
      mavlink::unpack(frame, m);
      params_.on_request_read(m, out);
      return;
    }
    case mavlink::ParamSet::kId: {
      mavlink::ParamSet m;
      mavlink::unpack(frame, m);
      handle_param_set(link, m);
      return;
    }
    case mavlink::MissionCount::kId: {
      mavlink::MissionCount m;
      mavlink::unpack(frame, m);
      mission_.on_count(m, peer, t_us, out);
      return;
    }
    case mavlink::MissionItemInt::kId: {
      mavlink::MissionItemInt m;
      mavlink::unpack(frame, m);
      const auto accepted_before = mission_.counters().uploads_accepted;
      const auto failed_before = mission_.counters().uploads_failed;
      mission_.on_item(m, peer, t_us, out);
      if (mission_.counters().uploads_accepted != accepted_before) {
        log("mission: " + std::to_string(fc_.mission().size()) + " items uploaded on link " + link_name(link));
        broadcast_mission_current(0);
      } else if (mission_.counters().uploads_failed != failed_before) {
        log("mission: upload on link " + link_name(link) + " refused (item " + std::to_string(m.seq) + ")");
      }
      return;
    }
    case mavlink::MissionRequestList::kId: {
      mavlink::MissionRequestList m;
      mavlink::unpack(frame, m);
      mission_.on_request_list(m, peer, out);
      return;
    }
    case mavlink::MissionRequestInt::kId: {
      mavlink::MissionRequestInt m;
      mavlink::unpack(frame, m);
      mission_.on_request(m, peer, out);
      return;
    }
    case mavlink::MissionClearAll::kId: {
      mavlink::MissionClearAll m;
      mavlink::unpack(frame, m);
      mission_.on_clear_all(m, peer, out);
      if (m.mission_type == mavlink::MAV_MISSION_TYPE_MISSION || m.mission_type == mavlink::MAV_MISSION_TYPE_ALL) {
        log("mission: cleared from link " + link_name(link));
        broadcast_mission_current(0);
      }
      return;
    }
    case mavlink::MissionAck::kId:
      return;  // end of a download; downloads keep no state
    case kMsgIdMissionSetCurrent:
      handle_set_current(link, frame);
      return;
    case mavlink::CommandLong::kId: {
      mavlink::CommandLong m;
      mavlink::unpack(frame, m);
      handle_command(link, CommandRequest::from_long(m), frame.sysid, frame.compid, t_us);
      return;
    }
    case mavlink::CommandInt::kId: {
      mavlink::CommandInt m;
      mavlink::unpack(frame, m);
      handle_command(link, CommandRequest::from_int(m), frame.sysid, frame.compid, t_us);
      return;
    }
    case mavlink::SetPositionTargetLocalNed::kId: {
      mavlink::SetPositionTargetLocalNed m;
      mavlink::unpack(frame, m);
      PositionTarget p;
      p.t_us = t_us;
      p.frame = m.coordinate_frame;
      p.type_mask = m.type_mask;
      p.p_ned_m = Vec3(m.x, m.y, m.z);
      p.v_ned_m_s = Vec3(m.vx, m.vy, m.vz);
      p.a_ned_m_s2 = Vec3(m.afx, m.afy, m.afz);
      p.yaw_rad = m.yaw;
      p.yaw_rate_rad_s = m.yaw_rate;
      fc_.on_position_target(p);
      return;
    }
    case mavlink::LandingTarget::kId: {
      mavlink::LandingTarget m;
      mavlink::unpack(frame, m);
      LandingTargetInput in;
      in.t_us = t_us;
      in.position_valid = m.position_valid != 0;
      in.p_m = Vec3(m.x, m.y, m.z);
      in.frame = m.frame;
      in.angle_x_rad = m.angle_x;
      in.angle_y_rad = m.angle_y;
      in.distance_m = m.distance;
      fc_.on_landing_target(in);
      return;
    }
    case mavlink::ManualControl::kId: {
      mavlink::ManualControl m;
      mavlink::unpack(frame, m);
      ManualInput in;
      in.t_us = t_us;
      in.x = axis(m.x, 0.0);
      in.y = axis(m.y, 0.0);
      in.r = axis(m.r, 0.0);
      in.z = int16_valid(m.z) ? std::clamp(m.z / 1000.0, 0.0, 1.0) : 0.5;
      fc_.on_manual(in);
      return;
    }
    case mavlink::Timesync::kId: {
      mavlink::Timesync m;
      mavlink::unpack(frame, m);
      if (m.tc1 != 0) return;  // a reply to someone else's request
      mavlink::Timesync reply;
      reply.tc1 = static_cast<std::int64_t>(t_us) * 1000;
      reply.ts1 = m.ts1;
      reply.target_system = frame.sysid;
      reply.target_component = frame.compid;
      out.send(reply);
      return;
    }
    default:
      ++counters_.unhandled;
      return;
  }
}

void MavlinkServices::handle_param_set(int link, const mavlink::ParamSet& msg) {
  const ParameterProtocol::SetResult r = params_.on_set(msg);
  if (r.index < 0) {
    statustext(mavlink::MAV_SEVERITY_WARNING, "Param set refused: " + r.error, link);
    return;
  }
  const auto index = static_cast<std::size_t>(r.index);
  if (!r.applied) {
    outbox(link).send(params_.value_message(index));
    statustext(mavlink::MAV_SEVERITY_WARNING, "Param set refused: " + r.error, link);
    log("parameter " + r.error + " (refused)");
    return;
  }
  // the value actually set, to everyone
  const mavlink::ParamValue v = params_.value_message(index);
  for (Link& l : links_) l.out.send(v);
  const Parameter& p = fc_.parameters().at(index);
  log("parameter " + p.name + " = " + std::to_string(p.value));
  if (param_changed_) param_changed_(p);
}

void MavlinkServices::handle_set_current(int link, const mavlink::Frame& frame) {
  std::uint8_t p[4] = {0, 0, 0, 0};
  std::copy_n(frame.payload(), std::min<std::size_t>(frame.payload_len, 4), p);
  const auto seq = mavlink::wire::get_le<std::uint16_t>(p);
  const std::uint8_t ts = p[2], tc = p[3];
  if ((ts != 0 && ts != config_.identity.sysid) || (tc != 0 && tc != config_.identity.compid)) {
    ++counters_.not_for_us;
    return;
  }
  const CommandOutcome o = fc_.set_current_mission_item(seq);
  if (!o.accepted() && !o.reason.empty()) statustext(mavlink::MAV_SEVERITY_WARNING, o.reason, link);
  broadcast_mission_current(o.accepted() ? seq : -1);
}

void MavlinkServices::broadcast_mission_current(int seq) {
  // the status is refreshed by the next control cycle: take seq and total from what just changed
  mavlink::MissionCurrent m = make_mission_current(fc_.status());
  m.total = static_cast<std::uint16_t>(fc_.mission().size());
  if (seq >= 0) m.seq = static_cast<std::uint16_t>(seq);
  if (m.total == 0) m.mission_state = 1;  // MISSION_STATE_NO_MISSION
  for (Link& l : links_) l.out.send(m);
}

void MavlinkServices::handle_command(int link, const CommandRequest& req, std::uint8_t sysid, std::uint8_t compid,
                                     std::uint64_t t_us) {
  ++counters_.commands;
  LinkOutbox& out = outbox(link);
  Link& l = links_.at(static_cast<std::size_t>(link));
  CommandOutcome outcome;
  switch (req.command) {
    case mavlink::MAV_CMD_SET_MESSAGE_INTERVAL: {
      const double id = req.param[0], interval = req.param[1];
      const bool ok = message_id(id) && std::isfinite(interval) && std::abs(interval) < 1e15 &&
                      l.streams.set_interval(static_cast<std::uint32_t>(id), std::llround(interval), t_us);
      outcome.result = ok ? CommandResult::kAccepted : CommandResult::kUnsupported;
      break;
    }
    case mavlink::MAV_CMD_REQUEST_MESSAGE: {
      const double id = req.param[0];
      if (!message_id(id) || !TelemetryStreams::streamable(static_cast<std::uint32_t>(id))) {
        outcome.result = CommandResult::kUnsupported;
      } else if (!write_telemetry(static_cast<std::uint32_t>(id), telemetry_input(t_us), config_.identity, out)) {
        outcome.result = CommandResult::kFailed;
      }
      break;
    }
    case mavlink::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
      if (req.param[0] == 1.0) {
        out.send(make_autopilot_version(config_.identity));
      } else {
        outcome.result = CommandResult::kDenied;
      }
      break;
    default:
      outcome = commands_.execute(req);
      if (req.command == kMavCmdDoSetMissionCurrent) {
        broadcast_mission_current(outcome.accepted() ? static_cast<int>(req.param[0]) : -1);
      }
      break;
  }
  // answer the sender
  mavlink::CommandAck ack;
  ack.command = req.command;
  ack.result = static_cast<std::uint8_t>(outcome.result);
  ack.target_system = sysid;
  ack.target_component = compid;
  out.send(ack);
  if (outcome.result != CommandResult::kAccepted) {
    ++counters_.commands_refused;
    if (!outcome.reason.empty()) {
      const int severity = req.command == mavlink::MAV_CMD_COMPONENT_ARM_DISARM ? mavlink::MAV_SEVERITY_CRITICAL
                                                                                : mavlink::MAV_SEVERITY_WARNING;
      statustext(severity, outcome.reason, link);
    }
    if (outcome.result != CommandResult::kUnsupported || !outcome.reason.empty()) {
      log("command " + std::to_string(req.command) + " from " + std::to_string(sysid) + "/" + std::to_string(compid) +
          " " + result_name(outcome.result) + (outcome.reason.empty() ? std::string() : ": " + outcome.reason));
    }
  }
}

void MavlinkServices::update(std::uint64_t t_us) {
  now_us_ = t_us;
  // controller events -> every link
  events_ = fc_.take_events();
  for (const Event& e : events_) {
    switch (e.kind) {
      case Event::kStatusText:
        statustext(e.severity, e.text);
        break;
      case Event::kMissionItemReached: {
        mavlink::MissionItemReached m;
        m.seq = static_cast<std::uint16_t>(std::max(0, e.seq));
        for (Link& l : links_) l.out.send(m);
        break;
      }
      case Event::kMissionCurrent:
        broadcast_mission_current(e.seq);
        break;
      case Event::kLanded:
      case Event::kArmed:
      case Event::kDisarmed:
        if (!e.text.empty()) statustext(e.severity, e.text);
        break;
    }
  }
  // streams and parameter lists, per link
  const TelemetryInput in = telemetry_input(t_us);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    Link& l = links_[i];
    l.streams.poll(t_us, [&](std::uint32_t msgid) { write_telemetry(msgid, in, config_.identity, l.out); });
    params_.poll(static_cast<int>(i), l.out);
  }
  // mission upload timeouts
  if (mission_.uploading()) {
    const auto failed_before = mission_.counters().uploads_failed;
    mission_.poll(t_us, outbox(mission_.upload_link()));
    if (mission_.counters().uploads_failed != failed_before) log("mission: upload timed out, given up");
  }
}

}  // namespace hilsim::autopilot
