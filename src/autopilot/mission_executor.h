#pragma once
// MissionExecutor: steps through a stored mission (MISSION_ITEM_INT list) as
// PX4's navigator does and says, each control cycle, what the vehicle should
// do next (NavCommand); the flight controller flies it.
//
// Items: NAV_WAYPOINT (param1 hold s, param2 acceptance radius m (0: NAV_ACC_RAD),
// param4 yaw deg (NaN: face the direction of travel)), NAV_LOITER_UNLIM,
// NAV_LOITER_TIME (param1 s), NAV_RETURN_TO_LAUNCH, NAV_LAND (param2
// precision-land mode: 0 off, 1 opportunistic, 2 required), NAV_TAKEOFF,
// DO_CHANGE_SPEED (param2 m/s). Other DO_ items and unknown NAV items are
// skipped with a warning. A waypoint is reached within its acceptance radius
// horizontally and NAV_MC_ALT_RAD vertically; a mission begun on the ground
// without a takeoff item climbs to the first item's altitude (at least
// MIS_TAKEOFF_ALT) first. After the last item the vehicle holds where it is
// (or stays landed).
// Frames: GLOBAL / GLOBAL_INT (altitude MSL), GLOBAL_RELATIVE_ALT(_INT)
// (above home), GLOBAL_TERRAIN_ALT(_INT) (taken as above home: flat world),
// LOCAL_NED (x = lat_deg, y = lon_deg, z = alt_m, in metres) and LOCAL_ENU;
// latitude = longitude = 0 (or NaN) on takeoff, land and loiter items means
// "here", a NaN altitude "at the present altitude".
//
// Units: SI, seconds. Hot path: update() allocates nothing.
// Thread safety: none.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "autopilot/flight_controller.h"
#include "geo/geodesy.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {

// the MAVLink values the mission code compares with, by short names (values from mavlink/enums.h)
namespace mav_cmd {
inline constexpr std::uint16_t kNavWaypoint = mavlink::MAV_CMD_NAV_WAYPOINT;
inline constexpr std::uint16_t kNavLoiterUnlim = mavlink::MAV_CMD_NAV_LOITER_UNLIM;
inline constexpr std::uint16_t kNavLoiterTurns = mavlink::MAV_CMD_NAV_LOITER_TURNS;
inline constexpr std::uint16_t kNavLoiterTime = mavlink::MAV_CMD_NAV_LOITER_TIME;
inline constexpr std::uint16_t kNavReturnToLaunch = mavlink::MAV_CMD_NAV_RETURN_TO_LAUNCH;
inline constexpr std::uint16_t kNavLand = mavlink::MAV_CMD_NAV_LAND;
inline constexpr std::uint16_t kNavTakeoff = mavlink::MAV_CMD_NAV_TAKEOFF;
inline constexpr std::uint16_t kNavLast = mavlink::MAV_CMD_NAV_LAST;  // NAV commands are 16..95
inline constexpr std::uint16_t kDoChangeSpeed = mavlink::MAV_CMD_DO_CHANGE_SPEED;
}  // namespace mav_cmd

namespace mav_frame {
inline constexpr int kGlobal = mavlink::MAV_FRAME_GLOBAL;
inline constexpr int kLocalNed = mavlink::MAV_FRAME_LOCAL_NED;
inline constexpr int kMission = mavlink::MAV_FRAME_MISSION;
inline constexpr int kGlobalRelativeAlt = mavlink::MAV_FRAME_GLOBAL_RELATIVE_ALT;
inline constexpr int kLocalEnu = mavlink::MAV_FRAME_LOCAL_ENU;
inline constexpr int kGlobalInt = mavlink::MAV_FRAME_GLOBAL_INT;
inline constexpr int kGlobalRelativeAltInt = mavlink::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT;
inline constexpr int kLocalOffsetNed = mavlink::MAV_FRAME_LOCAL_OFFSET_NED;
inline constexpr int kBodyNed = mavlink::MAV_FRAME_BODY_NED;
inline constexpr int kBodyOffsetNed = mavlink::MAV_FRAME_BODY_OFFSET_NED;
inline constexpr int kGlobalTerrainAlt = mavlink::MAV_FRAME_GLOBAL_TERRAIN_ALT;
inline constexpr int kGlobalTerrainAltInt = mavlink::MAV_FRAME_GLOBAL_TERRAIN_ALT_INT;
inline constexpr int kBodyFrd = mavlink::MAV_FRAME_BODY_FRD;
}  // namespace mav_frame

// where mission coordinates are resolved
struct MissionFrame {
  const geo::Geodesy* geodesy = nullptr;  // local origin; null: no global frames
  double home_alt_msl_m = 0.0;
  Vec3 home_ned_m = Vec3::Zero();
  Vec3 current_ned_m = Vec3::Zero();  // for "here" coordinates
};

// the local NED position of an item; nullopt for an unsupported frame (or a
// global frame without an origin)
std::optional<Vec3> mission_item_position_ned(const MissionItem& item, const MissionFrame& frame);
// whether an item's command has a position
bool mission_item_has_position(const MissionItem& item);

struct NavCommand {
  enum class Kind { kNone, kTakeoff, kGoto, kLoiter, kLand, kReturn };
  Kind kind = Kind::kNone;
  Vec3 p_ned_m = Vec3::Zero();
  double yaw_rad = std::numeric_limits<double>::quiet_NaN();  // NaN: along the track
  double speed_m_s = std::numeric_limits<double>::quiet_NaN();  // NaN: MPC_XY_CRUISE
  int precision_land = 0;
  int seq = -1;
};

struct MissionParams {
  double acceptance_radius_m = 2.0;  // NAV_ACC_RAD
  double alt_acceptance_m = 0.8;  // NAV_MC_ALT_RAD
  double takeoff_alt_m = 2.5;  // MIS_TAKEOFF_ALT (above home)
};

struct MissionContext {
  double t_s = 0.0;
  Vec3 p_ned_m = Vec3::Zero();
  bool landed = true;
  MissionFrame frame;
};

// what one update() did (for MISSION_ITEM_REACHED, MISSION_CURRENT, STATUSTEXT)
struct MissionStepEvents {
  int reached = -1;  // item reached in this step
  int current = -1;  // new current item
  bool finished = false;  // the mission ended in this step
  int skipped = -1;  // item skipped as unsupported
  const char* skipped_why = "";
};

class MissionExecutor {
 public:
  void set_params(const MissionParams& params) { params_ = params; }
  // replaces the mission; the executor stops
  void set_items(std::vector<MissionItem> items);
  const std::vector<MissionItem>& items() const { return items_; }

  // check the mission and begin at `first`; false with the reason when it cannot be flown
  bool start(int first, const MissionFrame& frame, std::string* error);
  // jump; false when out of range
  bool set_current(int seq);
  void stop() { active_ = false; }

  bool active() const { return active_; }
  bool finished() const { return finished_; }
  int current() const { return current_; }
  int count() const { return static_cast<int>(items_.size()); }
  double cruise_speed_m_s() const { return cruise_speed_m_s_; }  // NaN: default

  NavCommand update(const MissionContext& ctx, MissionStepEvents* events);

 private:
  enum class Phase { kEnter, kTakeoffFirst, kApproach, kHold, kWaitLanded };
  void advance(const MissionContext& ctx, MissionStepEvents* events);
  void finish(const MissionContext& ctx, MissionStepEvents* events);

  MissionParams params_;
  std::vector<MissionItem> items_;
  bool active_ = false;
  bool finished_ = false;
  int current_ = 0;
  Phase phase_ = Phase::kEnter;
  Vec3 target_ = Vec3::Zero();
  double hold_until_s_ = 0.0;
  bool airborne_in_item_ = false;
  double cruise_speed_m_s_ = std::numeric_limits<double>::quiet_NaN();
  Vec3 finish_point_ = Vec3::Zero();
};

}  // namespace hilsim::autopilot
