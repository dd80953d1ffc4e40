#include "sim/atmosphere.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "math/types.h"

namespace hilsim::sim {
namespace {

// one ISA layer: base geopotential altitude, base temperature, base pressure, lapse rate
struct IsaLayer {
  double base_alt_m;
  double base_temperature_k;
  double base_pressure_pa;
  double lapse_k_m;
};

// ICAO standard atmosphere base values (the published table)
constexpr std::array<IsaLayer, 7> kLayers{{
    {0.0, 288.15, 101325.0, -0.0065},
    {11000.0, 216.65, 22632.06, 0.0},
    {20000.0, 216.65, 5474.889, 0.001},
    {32000.0, 228.65, 868.0187, 0.0028},
    {47000.0, 270.65, 110.9063, 0.0},
    {51000.0, 270.65, 66.93887, -0.0028},
    {71000.0, 214.65, 3.956420, -0.002},
}};
constexpr double kMinAltM = -5000.0;
constexpr double kMaxAltM = 84852.0;
constexpr double kHeatRatio = 1.4;

std::size_t layer_for_altitude(double alt_m) {
  std::size_t i = 0;
  while (i + 1 < kLayers.size() && alt_m >= kLayers[i + 1].base_alt_m) ++i;
  return i;
}

}  // namespace

double isa_geopotential_from_geometric_m(double geometric_alt_m) {
  return kIsaEarthRadiusM * geometric_alt_m / (kIsaEarthRadiusM + geometric_alt_m);
}

double isa_geometric_from_geopotential_m(double geopotential_alt_m) {
  return kIsaEarthRadiusM * geopotential_alt_m / (kIsaEarthRadiusM - geopotential_alt_m);
}

AtmosphereSample isa_at_geopotential(double geopotential_alt_m) {
  const double alt_m = std::clamp(geopotential_alt_m, kMinAltM, kMaxAltM);
  const IsaLayer& layer = kLayers[layer_for_altitude(alt_m)];
  const double dh = alt_m - layer.base_alt_m;

  AtmosphereSample out;
  out.temperature_k = layer.base_temperature_k + layer.lapse_k_m * dh;
  // hydrostatic equation integrated over the layer: power law, or exponential when isothermal
  if (layer.lapse_k_m != 0.0) {
    const double exponent = -kStandardGravity / (layer.lapse_k_m * kIsaGasConstantJ_kgK);
    out.pressure_pa = layer.base_pressure_pa * std::pow(out.temperature_k / layer.base_temperature_k, exponent);
  } else {
    out.pressure_pa =
        layer.base_pressure_pa * std::exp(-kStandardGravity * dh / (kIsaGasConstantJ_kgK * layer.base_temperature_k));
  }
  out.density_kg_m3 = out.pressure_pa / (kIsaGasConstantJ_kgK * out.temperature_k);
  out.speed_of_sound_m_s = std::sqrt(kHeatRatio * kIsaGasConstantJ_kgK * out.temperature_k);
  return out;
}

AtmosphereSample isa_at_geometric(double geometric_alt_m) {
  return isa_at_geopotential(isa_geopotential_from_geometric_m(geometric_alt_m));
}

double isa_pressure_altitude_m(double pressure_pa) {
  if (!(pressure_pa > 0.0)) return kMaxAltM;
  // the highest layer whose base pressure is at or above this pressure
  std::size_t i = 0;
  while (i + 1 < kLayers.size() && pressure_pa <= kLayers[i + 1].base_pressure_pa) ++i;
  const IsaLayer& layer = kLayers[i];
  double alt_m;
  if (layer.lapse_k_m != 0.0) {
    const double exponent = -layer.lapse_k_m * kIsaGasConstantJ_kgK / kStandardGravity;
    alt_m = layer.base_alt_m + layer.base_temperature_k / layer.lapse_k_m *
                                   (std::pow(pressure_pa / layer.base_pressure_pa, exponent) - 1.0);
  } else {
    alt_m = layer.base_alt_m - kIsaGasConstantJ_kgK * layer.base_temperature_k / kStandardGravity *
                                   std::log(pressure_pa / layer.base_pressure_pa);
  }
  return std::clamp(alt_m, kMinAltM, kMaxAltM);
}

}  // namespace hilsim::sim
