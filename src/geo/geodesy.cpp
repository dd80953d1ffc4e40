#include "geo/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hilsim::geo {

struct Geodesy::LocalFrame {
  GeographicLib::LocalCartesian enu;
};

Geodesy::Geodesy(const GeodeticPosition& origin) : origin_(origin) {
  if (!std::isfinite(origin.lat_deg) || std::abs(origin.lat_deg) > 90.0 || !std::isfinite(origin.lon_deg) ||
      !std::isfinite(origin.alt_m))
    throw std::invalid_argument("Geodesy: origin latitude must be in [-90, 90] deg and all values finite, got lat " +
                                std::to_string(origin.lat_deg) + ", lon " + std::to_string(origin.lon_deg));
  auto frame = std::make_shared<LocalFrame>();
  frame->enu.Reset(origin.lat_deg, origin.lon_deg, origin.alt_m);
  enu_ = std::move(frame);
  origin_ecef_m_ = ecef_from_geodetic(origin);
  // NED axes at the origin expressed in ECEF (columns: north, east, down)
  const double lat = origin.lat_deg * kDegToRad;
  const double lon = origin.lon_deg * kDegToRad;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  // clang-format off
  r_ecef_ned_ << -sl * co, -so, -cl * co,
                 -sl * so, co, -cl * so,
                 cl, 0.0, -sl;
  // clang-format on
}

Vec3 Geodesy::ned_from_geodetic(const GeodeticPosition& position) const {
  double e, n, u;
  enu_->enu.Forward(position.lat_deg, position.lon_deg, position.alt_m, e, n, u);
  return Vec3(n, e, -u);
}

GeodeticPosition Geodesy::geodetic_from_ned(const Vec3& p_ned_m) const {
  GeodeticPosition out;
  enu_->enu.Reverse(p_ned_m.y(), p_ned_m.x(), -p_ned_m.z(), out.lat_deg, out.lon_deg, out.alt_m);
  return out;
}

Vec3 Geodesy::ecef_from_ned(const Vec3& p_ned_m) const { return origin_ecef_m_ + r_ecef_ned_ * p_ned_m; }

Vec3 Geodesy::ned_from_ecef(const Vec3& p_ecef_m) const {
  return r_ecef_ned_.transpose() * (p_ecef_m - origin_ecef_m_);
}

Vec3 Geodesy::ecef_from_geodetic(const GeodeticPosition& position) {
  Vec3 out;
  GeographicLib::Geocentric::WGS84().Forward(position.lat_deg, position.lon_deg, position.alt_m, out.x(), out.y(),
                                             out.z());
  return out;
}

GeodeticPosition Geodesy::geodetic_from_ecef(const Vec3& p_ecef_m) {
  GeodeticPosition out;
  GeographicLib::Geocentric::WGS84().Reverse(p_ecef_m.x(), p_ecef_m.y(), p_ecef_m.z(), out.lat_deg, out.lon_deg,
                                             out.alt_m);
  return out;
}

double normal_gravity_m_s2(double lat_deg, double height_m) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_deg, height_m, gamma_north, gamma_up);
  return std::hypot(gamma_north, gamma_up);
}

}  // namespace hilsim::geo
