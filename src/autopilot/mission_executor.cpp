#include "autopilot/mission_executor.h"

#include <cmath>

namespace hilsim::autopilot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_global(int frame) {
  return frame == mav_frame::kGlobal || frame == mav_frame::kGlobalInt || frame == mav_frame::kGlobalRelativeAlt ||
         frame == mav_frame::kGlobalRelativeAltInt || frame == mav_frame::kGlobalTerrainAlt ||
         frame == mav_frame::kGlobalTerrainAltInt;
}

bool is_relative(int frame) {
  return frame == mav_frame::kGlobalRelativeAlt || frame == mav_frame::kGlobalRelativeAltInt ||
         frame == mav_frame::kGlobalTerrainAlt || frame == mav_frame::kGlobalTerrainAltInt;
}

bool here_allowed(std::uint16_t command) {
  return command == mav_cmd::kNavTakeoff || command == mav_cmd::kNavLand || command == mav_cmd::kNavLoiterUnlim ||
         command == mav_cmd::kNavLoiterTime;
}

}  // namespace

bool mission_item_has_position(const MissionItem& item) {
  switch (item.command) {
    case mav_cmd::kNavWaypoint:
    case mav_cmd::kNavLoiterUnlim:
    case mav_cmd::kNavLoiterTime:
    case mav_cmd::kNavLand:
    case mav_cmd::kNavTakeoff:
      return true;
    default:
      return false;
  }
}

std::optional<Vec3> mission_item_position_ned(const MissionItem& item, const MissionFrame& frame) {
  Vec3 p;
  if (is_global(item.frame)) {
    if (!frame.geodesy) return std::nullopt;
    const bool here = !std::isfinite(item.lat_deg) || !std::isfinite(item.lon_deg) ||
                      (item.lat_deg == 0.0 && item.lon_deg == 0.0 && here_allowed(item.command));
    const double alt_msl = is_relative(item.frame) ? frame.home_alt_msl_m + item.alt_m : item.alt_m;
    if (here) {
      p = frame.current_ned_m;
      // the altitude alone: the local z of that altitude at the origin
      if (std::isfinite(alt_msl)) p.z() = frame.geodesy->origin().alt_m - alt_msl;
    } else {
      const double alt = std::isfinite(alt_msl) ? alt_msl : frame.geodesy->origin().alt_m - frame.current_ned_m.z();
      p = frame.geodesy->ned_from_geodetic({item.lat_deg, item.lon_deg, alt});
      if (!std::isfinite(alt_msl)) p.z() = frame.current_ned_m.z();
    }
  } else if (item.frame == mav_frame::kLocalNed) {
    p = Vec3(item.lat_deg, item.lon_deg, item.alt_m);
  } else if (item.frame == mav_frame::kLocalEnu) {
    p = Vec3(item.lon_deg, item.lat_deg, -item.alt_m);
  } else {
    return std::nullopt;
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p(i))) p(i) = frame.current_ned_m(i);
  }
  return p;
}

void MissionExecutor::set_items(std::vector<MissionItem> items) {
  items_ = std::move(items);
  for (std::size_t i = 0; i < items_.size(); ++i) items_[i].seq = static_cast<std::uint16_t>(i);
  active_ = false;
  finished_ = false;
  current_ = 0;
  phase_ = Phase::kEnter;
  cruise_speed_m_s_ = kNaN;
}

bool MissionExecutor::start(int first, const MissionFrame& frame, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (items_.empty()) return fail("Mission rejected: no mission");
  if (first < 0 || first >= count()) return fail("Mission rejected: item " + std::to_string(first) + " out of range");
  for (const MissionItem& item : items_) {
    if (!mission_item_has_position(item)) continue;
    if (!mission_item_position_ned(item, frame)) {
      return fail("Mission rejected: item " + std::to_string(item.seq) + " has unsupported frame " +
                  std::to_string(item.frame));
    }
  }
  active_ = true;
  finished_ = false;
  current_ = first;
  phase_ = Phase::kEnter;
  cruise_speed_m_s_ = kNaN;
  return true;
}

bool MissionExecutor::set_current(int seq) {
  if (seq < 0 || seq >= count()) return false;
  current_ = seq;
  phase_ = Phase::kEnter;
  finished_ = false;
  return true;
}

void MissionExecutor::advance(const MissionContext& ctx, MissionStepEvents* events) {
  ++current_;
  phase_ = Phase::kEnter;
  if (current_ >= count()) {
    current_ = count() - 1;
    finish(ctx, events);
    return;
  }
  events->current = current_;
}

void MissionExecutor::finish(const MissionContext& ctx, MissionStepEvents* events) {
  finished_ = true;
  events->finished = true;
  finish_point_ = ctx.p_ned_m;
}

NavCommand MissionExecutor::update(const MissionContext& ctx, MissionStepEvents* events) {
  NavCommand cmd;
  if (!active_) return cmd;
  // each pass either returns or moves on by one item; DO items pass at once
  for (int guard = 0; guard <= count() && !finished_; ++guard) {
    const MissionItem& item = items_[static_cast<std::size_t>(current_)];
    cmd.seq = current_;

    if (phase_ == Phase::kEnter) {
      if (item.command == mav_cmd::kDoChangeSpeed) {
        if (item.param2 > 0.0) cruise_speed_m_s_ = item.param2;
        advance(ctx, events);
        continue;
      }
      const bool supported = item.command == mav_cmd::kNavWaypoint || item.command == mav_cmd::kNavLoiterUnlim ||
                             item.command == mav_cmd::kNavLoiterTime || item.command == mav_cmd::kNavReturnToLaunch ||
                             item.command == mav_cmd::kNavLand || item.command == mav_cmd::kNavTakeoff;
      if (!supported) {
        events->skipped = current_;
        events->skipped_why = item.command <= mav_cmd::kNavLast ? "navigation command not supported, skipped"
                                                                : "command not supported, skipped";
        advance(ctx, events);
        continue;
      }
      if (mission_item_has_position(item)) {
        MissionFrame frame = ctx.frame;
        frame.current_ned_m = ctx.p_ned_m;
        const std::optional<Vec3> p = mission_item_position_ned(item, frame);
        if (!p) {
          events->skipped = current_;
          events->skipped_why = "frame not supported, skipped";
          advance(ctx, events);
          continue;
        }
        target_ = *p;
      }
      airborne_in_item_ = !ctx.landed;
      finish_point_ = ctx.p_ned_m;  // where the item began (takeoff point on the ground)
      const bool needs_air = item.command == mav_cmd::kNavWaypoint || item.command == mav_cmd::kNavLoiterUnlim ||
                             item.command == mav_cmd::kNavLoiterTime;
      if (item.command == mav_cmd::kNavReturnToLaunch || item.command == mav_cmd::kNavLand) {
        phase_ = Phase::kWaitLanded;
      } else {
        phase_ = needs_air && ctx.landed ? Phase::kTakeoffFirst : Phase::kApproach;
      }
    }

    const Vec3 d = target_ - ctx.p_ned_m;
    const bool reached_alt = std::abs(d.z()) < params_.alt_acceptance_m;
    switch (phase_) {
      case Phase::kTakeoffFirst: {
        const double z = std::min(target_.z(), ctx.frame.home_ned_m.z() - params_.takeoff_alt_m);
        if (!ctx.landed && std::abs(ctx.p_ned_m.z() - z) < params_.alt_acceptance_m) {
          phase_ = Phase::kApproach;
          continue;
        }
        cmd.kind = NavCommand::Kind::kTakeoff;
        cmd.p_ned_m = Vec3(finish_point_.x(), finish_point_.y(), z);
        return cmd;
      }
      case Phase::kApproach: {
        if (item.command == mav_cmd::kNavTakeoff) {
          if (!ctx.landed && reached_alt) {
            events->reached = current_;
            advance(ctx, events);
            continue;
          }
          cmd.kind = NavCommand::Kind::kTakeoff;
          cmd.p_ned_m = target_;
          return cmd;
        }
        const double radius =
            item.param2 > 0.0 && item.command == mav_cmd::kNavWaypoint ? item.param2 : params_.acceptance_radius_m;
        if (!ctx.landed && std::hypot(d.x(), d.y()) < radius && reached_alt) {
          events->reached = current_;
          if (item.command == mav_cmd::kNavLoiterUnlim) {
            hold_until_s_ = std::numeric_limits<double>::infinity();
          } else {
            hold_until_s_ = ctx.t_s + std::max(item.param1, 0.0);
          }
          phase_ = Phase::kHold;
          continue;
        }
        cmd.kind = NavCommand::Kind::kGoto;
        cmd.p_ned_m = target_;
        cmd.speed_m_s = cruise_speed_m_s_;
        if (item.command == mav_cmd::kNavWaypoint && std::isfinite(item.param4)) cmd.yaw_rad = item.param4 * kDegToRad;
        return cmd;
      }
      case Phase::kHold: {
        if (ctx.t_s >= hold_until_s_ && item.autocontinue) {
          advance(ctx, events);
          continue;
        }
        cmd.kind = NavCommand::Kind::kLoiter;
        cmd.p_ned_m = target_;
        if (item.command == mav_cmd::kNavWaypoint && std::isfinite(item.param4)) cmd.yaw_rad = item.param4 * kDegToRad;
        return cmd;
      }
      case Phase::kWaitLanded: {
        if (!ctx.landed) airborne_in_item_ = true;
        if (ctx.landed && airborne_in_item_) {
          events->reached = current_;
          advance(ctx, events);
          continue;
        }
        if (ctx.landed) {
          // began on the ground: nothing to do
          advance(ctx, events);
          continue;
        }
        if (item.command == mav_cmd::kNavLand) {
          cmd.kind = NavCommand::Kind::kLand;
          cmd.p_ned_m = target_;
          cmd.precision_land = static_cast<int>(item.param2);
        } else {
          cmd.kind = NavCommand::Kind::kReturn;
        }
        return cmd;
      }
      case Phase::kEnter:
        break;
    }
  }
  // finished: hold where it ended, or stay on the ground
  cmd = NavCommand{};
  cmd.seq = current_;
  cmd.kind = ctx.landed ? NavCommand::Kind::kNone : NavCommand::Kind::kLoiter;
  cmd.p_ned_m = finish_point_;
  return cmd;
}

}  // namespace hilsim::autopilot
