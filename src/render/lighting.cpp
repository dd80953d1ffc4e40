#include "render/lighting.h"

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
    return l;
  }
  throw std::invalid_argument("unknown lighting preset '" + name + "'");
}

}  // namespace hilsim::render
