#pragma once
// Lighting presets for the cameras: how the same world looks at noon, in
// the morning or at dusk (a low sun, long shadows, warm and dim), under an
// overcast sky (no direct sun, no shadows, flat light), in fog, or at
// night. The scenario picks one (`world: {lighting: dusk}`); "as-is" keeps
// the world file's own lights. The renderer applies it to its copy of the
// model: the first directional light is the sun, the headlight is the sky's
// ambient light, fog fades the scene between fog_start_m and fog_end_m; at
// night every vehicle's landing light is on (a spot under it, pointing down).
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
  bool vehicle_lights = false;  // every vehicle's downward landing light (on at night)
};

// nullopt for "as-is"; throws std::invalid_argument for an unknown name
std::optional<Lighting> lighting_preset(const std::string& name);

// Where the sun is at a latitude, a day of the year (1 = 1 January) and a
// local solar time (hours; 12 = the sun due south or north, highest): the
// declination from the day (−23.44° cos(2π (day + 10) / 365)), the hour
// angle 15° per hour from noon. Accurate to about a degree, which is what a
// shadow's direction needs (no equation of time: the time is solar).
struct SunPosition {
  double elevation_deg = 0;  // above the horizon
  double azimuth_deg = 0;  // clockwise from true North
};
SunPosition sun_position(double latitude_deg, int day_of_year, double solar_hours);

// the light of a sun at that position: a white high sun (the noon preset at
// 50° and above), warmer and dimmer towards the horizon (the morning preset
// at 15°), civil twilight to −6°, then moonlight (the night preset)
Lighting daylight(const SunPosition& sun);

}  // namespace hilsim::render
