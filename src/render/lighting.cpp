#include "render/lighting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hilsim::render {

std::optional<Lighting> lighting_preset(const std::string& name) {
  Lighting l;
  if (name == "as-is") return std::nullopt;
  if (name == "noon") return l;
  if (name == "morning" || name == "dusk") {
    // the sun 15 degrees above the horizon (east in the morning, west at dusk)
    l.sun_dir_enu = Vec3(name == "morning" ? -0.966 : 0.966, 0.0, -0.259);
    l.sun_diffuse = Vec3(0.75, 0.6, 0.45);
    l.ambient = Vec3(0.22, 0.2, 0.2);
    l.headlight_diffuse = Vec3::Constant(0.15);
    return l;
  }
  if (name == "overcast") {
    l.sun_diffuse = Vec3::Constant(0.15);
    l.shadows = false;
    l.ambient = Vec3::Constant(0.55);
    l.headlight_diffuse = Vec3::Constant(0.25);
    return l;
  }
  if (name == "fog") {
    l.sun_diffuse = Vec3::Constant(0.3);
    l.shadows = false;
    l.ambient = Vec3::Constant(0.5);
    l.headlight_diffuse = Vec3::Constant(0.2);
    l.fog_start_m = 4.0;
    l.fog_end_m = 40.0;
    return l;
  }
  if (name == "night") {
    // moonlight: dim, cold, weak shadows
    l.sun_diffuse = Vec3(0.08, 0.09, 0.12);
    l.ambient = Vec3(0.05, 0.05, 0.07);
    l.headlight_diffuse = Vec3::Constant(0.05);
    l.vehicle_lights = true;
    return l;
  }
  throw std::invalid_argument("unknown lighting preset '" + name + "'");
}

SunPosition sun_position(double latitude_deg, int day_of_year, double solar_hours) {
  constexpr double kDeg = M_PI / 180.0;
  const double decl = -23.44 * kDeg * std::cos(2.0 * M_PI * (day_of_year + 10) / 365.0);
  const double h = 15.0 * kDeg * (solar_hours - 12.0);
  const double lat = latitude_deg * kDeg;
  // the direction to the sun in local east, north, up
  const double e = -std::cos(decl) * std::sin(h);
  const double n = std::cos(lat) * std::sin(decl) - std::sin(lat) * std::cos(decl) * std::cos(h);
  const double u = std::sin(lat) * std::sin(decl) + std::cos(lat) * std::cos(decl) * std::cos(h);
  SunPosition p;
  p.elevation_deg = std::asin(std::clamp(u, -1.0, 1.0)) / kDeg;
  p.azimuth_deg = std::fmod(std::atan2(e, n) / kDeg + 360.0, 360.0);
  return p;
}

Lighting daylight(const SunPosition& sun) {
  const Lighting noon = *lighting_preset("noon"), low = *lighting_preset("morning"), night = *lighting_preset("night");
  const auto mix = [](const Lighting& a, const Lighting& b, double t) {
    Lighting l = a;
    l.sun_diffuse = a.sun_diffuse + t * (b.sun_diffuse - a.sun_diffuse);
    l.ambient = a.ambient + t * (b.ambient - a.ambient);
    l.headlight_diffuse = a.headlight_diffuse + t * (b.headlight_diffuse - a.headlight_diffuse);
    return l;
  };
  const double el = sun.elevation_deg;
  Lighting l;
  if (el >= 15.0) {
    l = mix(low, noon, std::clamp((el - 15.0) / 35.0, 0.0, 1.0));
  } else if (el >= 0.0) {
    // towards the horizon the sun dims to a third of the low sun's; the sky less
    Lighting horizon = low;
    horizon.sun_diffuse = low.sun_diffuse / 3.0;
    horizon.ambient = 0.5 * (low.ambient + night.ambient);
    l = mix(horizon, low, el / 15.0);
  } else {
    Lighting horizon = low;
    horizon.sun_diffuse = low.sun_diffuse / 3.0;
    horizon.ambient = 0.5 * (low.ambient + night.ambient);
    l = mix(horizon, night, std::clamp(-el / 6.0, 0.0, 1.0));
  }
  // the light goes away from the sun (MuJoCo ENU); below the horizon the moon stands high in the south
  const double el_light = el > 0 ? el : 60.0, az = (el > 0 ? sun.azimuth_deg : 180.0) * M_PI / 180.0;
  const double c = std::cos(el_light * M_PI / 180.0);
  l.sun_dir_enu = -Vec3(c * std::sin(az), c * std::cos(az), std::sin(el_light * M_PI / 180.0));
  l.shadows = el > 2.0 || el <= -6.0;
  l.vehicle_lights = el < -3.0;  // lights on in the second half of civil twilight
  return l;
}

}  // namespace hilsim::render
