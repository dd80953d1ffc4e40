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
