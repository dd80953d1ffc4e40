#include "render/lighting.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "world/world_config.h"

namespace hilsim::render {
namespace {

TEST(Lighting, EveryNameTheScenarioReaderAcceptsIsAPreset) {
  for (const char* name : world::kLightingPresets) {
    if (std::string(name) == "as-is") {
      EXPECT_FALSE(lighting_preset(name));
    } else {
      EXPECT_TRUE(lighting_preset(name)) << name;
    }
  }
  EXPECT_THROW(lighting_preset("sunny"), std::invalid_argument);
}

TEST(Lighting, PresetsDifferWhereTheyShould) {
  const Lighting noon = *lighting_preset("noon"), dusk = *lighting_preset("dusk"), night = *lighting_preset("night");
  const Lighting overcast = *lighting_preset("overcast"), fog = *lighting_preset("fog");
  // a low sun at dusk: its direction is mostly horizontal
  EXPECT_LT(-dusk.sun_dir_enu.normalized().z(), 0.3);
  EXPECT_GT(-noon.sun_dir_enu.normalized().z(), 0.9);
  EXPECT_LT(night.sun_diffuse.sum() + night.ambient.sum(), 0.2 * (noon.sun_diffuse.sum() + noon.ambient.sum()));
  EXPECT_FALSE(overcast.shadows);
  EXPECT_GT(fog.fog_end_m, fog.fog_start_m);
  EXPECT_EQ(noon.fog_end_m, 0.0);
}

}  // namespace
}  // namespace hilsim::render

namespace hilsim::render {
namespace {

TEST(Lighting, TheSunStandsWhereTheAlmanacPutsIt) {
  // Zurich (47.4 N) at the June solstice: solar noon 90 - 47.4 + 23.44 = 66.0 degrees up, due south
  SunPosition p = sun_position(47.4, 172, 12.0);
  EXPECT_NEAR(p.elevation_deg, 66.0, 0.5);
  EXPECT_NEAR(p.azimuth_deg, 180.0, 0.5);
  // equinox at 06:00 solar: rising due east; 18:00: setting due west
  p = sun_position(47.4, 80, 6.0);
  EXPECT_NEAR(p.elevation_deg, 0.0, 1.0);
  EXPECT_NEAR(p.azimuth_deg, 90.0, 1.5);
  p = sun_position(47.4, 80, 18.0);
  EXPECT_NEAR(p.azimuth_deg, 270.0, 1.5);
  // midnight is dark; the southern hemisphere's noon sun is in the north
  EXPECT_LT(sun_position(47.4, 172, 0.0).elevation_deg, -15.0);
  EXPECT_NEAR(sun_position(-33.9, 172, 12.0).azimuth_deg, 0.0, 0.5);
  EXPECT_NEAR(sun_position(-33.9, 172, 12.0).elevation_deg, 90 - 33.9 - 23.44, 0.5);
}

TEST(Lighting, DaylightDimsAndWarmsAsTheSunSinks) {
  const Lighting high = daylight({66, 180}), low = daylight({10, 270}), dusk = daylight({-3, 290}),
                 dark = daylight({-20, 0});
  const auto brightness = [](const Lighting& l) { return l.sun_diffuse.sum() + l.ambient.sum(); };
  EXPECT_GT(brightness(high), brightness(low));
  EXPECT_GT(brightness(low), brightness(dusk));
  EXPECT_GT(brightness(dusk), brightness(dark));
  EXPECT_NEAR(brightness(dark), brightness(*lighting_preset("night")), 1e-9);
  EXPECT_GT(low.sun_diffuse.x(), low.sun_diffuse.z()) << "a low sun is warm";
  // the light travels away from the sun: a western sun lights towards the east (ENU +x), downwards
  EXPECT_GT(low.sun_dir_enu.x(), 0.9 * low.sun_dir_enu.norm());
  EXPECT_LT(low.sun_dir_enu.z(), 0.0);
  // a southern sun at noon lights towards the north
  EXPECT_GT(high.sun_dir_enu.y(), 0.0);
}

}  // namespace
}  // namespace hilsim::render
