#pragma once
// Lighting presets for the cameras: how the same world looks at noon, in
// the morning or at dusk (a low sun, long shadows, warm and dim), under an
// overcast sky (no direct sun, no shadows, flat light), in fog, or at
// night. The scenario picks one (`world: {lighting: dusk}`); "as-is" keeps
// the world file's own lights. The renderer applies it to its copy of the
// model: the first directional light is the sun, the headlight is the sky's
// ambient light, fog fades the scene between fog_start_m and fog_end_m.
//
// Pure values; thread safety: none needed.

#include <optional>
#include <string>

#include "math/types.h"

namespace hilsim::render {

struct Lighting {
  Vec3 sun_dir_enu = Vec3(-0.3, -0.2, -1.0);  // towards where the light goes (MuJoCo ENU)
  Vec3 sun_diffuse = Vec3::Constant(0.7);
  bool shadows = true;
  Vec3 ambient = Vec3::Constant(0.35);  // headlight ambient
  Vec3 headlight_diffuse = Vec3::Constant(0.4);
  double fog_start_m = 0, fog_end_m = 0;  // no fog when fog_end_m <= 0
  Vec3 fog_rgb = Vec3::Constant(0.75);
};

// nullopt for "as-is"; throws std::invalid_argument for an unknown name
std::optional<Lighting> lighting_preset(const std::string& name);

}  // namespace hilsim::render
