#pragma once
// WGS-84 geodesy for one scenario: geodetic (latitude, longitude, height)
// <-> the local NED frame whose origin is the scenario origin, and
// geodetic <-> ECEF. Built on GeographicLib (LocalCartesian, which is ENU;
// this class turns it into NED).
//
// The local frame is the exact tangent plane at the origin: a point 10 km
// away on the plane z = 0 lies about 7.8 m above the ellipsoid. Heights are
// above the WGS-84 ellipsoid; hilsim ships no geoid, so they stand in for
// mean-sea-level altitudes (the geoid undulation is taken as zero).
//
// GeographicLib stays behind this header (the flight software includes it).
//
// Cost: about a microsecond per conversion; call it at GPS rate, not per step.
// Thread safety: immutable after construction (copies share the immutable
// GeographicLib state); const methods are thread-safe.

#include <memory>

#include "math/types.h"

namespace hilsim::geo {

struct GeodeticPosition {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_m = 0.0;  // above the WGS-84 ellipsoid (used as MSL, see above)
};

class Geodesy {
 public:
  explicit Geodesy(const GeodeticPosition& origin);

  const GeodeticPosition& origin() const { return origin_; }

  Vec3 ned_from_geodetic(const GeodeticPosition& position) const;
  GeodeticPosition geodetic_from_ned(const Vec3& p_ned_m) const;
  Vec3 ecef_from_ned(const Vec3& p_ned_m) const;
  Vec3 ned_from_ecef(const Vec3& p_ecef_m) const;
  // rotation taking vectors from the local NED frame into ECEF
  const Mat3& r_ecef_ned() const { return r_ecef_ned_; }

  static Vec3 ecef_from_geodetic(const GeodeticPosition& position);
  static GeodeticPosition geodetic_from_ecef(const Vec3& p_ecef_m);

 private:
  struct LocalFrame;  // GeographicLib::LocalCartesian at the origin
  GeodeticPosition origin_;
  std::shared_ptr<const LocalFrame> enu_;
  Vec3 origin_ecef_m_;
  Mat3 r_ecef_ned_;
};

// magnitude of WGS-84 normal gravity (ellipsoid plus centrifugal) at a
// geodetic latitude and height above the ellipsoid, m/s^2
double normal_gravity_m_s2(double lat_deg, double height_m);

}  // namespace hilsim::geo
