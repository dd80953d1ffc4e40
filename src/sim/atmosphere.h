#pragma once
// The International Standard Atmosphere (ISA, ICAO Doc 7488 / ISO 2533):
// pressure, temperature, density and speed of sound against altitude, and
// the inverse (pressure altitude). Layers from -5 km to 84.852 km
// geopotential; outside that range the altitude is clamped to its ends.
//
// Geopotential altitude H is what the ISA tables use; geometric altitude h
// (height above mean sea level) is what a vehicle has. H = r0 h / (r0 + h)
// with r0 = 6356766 m. Pure functions; thread-safe.

namespace hilsim::sim {

struct AtmosphereSample {
  double pressure_pa = 101325.0;
  double temperature_k = 288.15;
  double density_kg_m3 = 1.225;
  double speed_of_sound_m_s = 340.294;
};

// ISA constants (ICAO)
inline constexpr double kIsaSeaLevelPressurePa = 101325.0;
inline constexpr double kIsaSeaLevelTemperatureK = 288.15;
inline constexpr double kIsaGasConstantJ_kgK = 287.05287;  // specific gas constant of dry air
inline constexpr double kIsaEarthRadiusM = 6356766.0;  // radius used for geopotential altitude
inline constexpr double kKelvinToCelsiusOffset = 273.15;

double isa_geopotential_from_geometric_m(double geometric_alt_m);
double isa_geometric_from_geopotential_m(double geopotential_alt_m);

// the atmosphere at a geopotential altitude (m)
AtmosphereSample isa_at_geopotential(double geopotential_alt_m);
// the atmosphere at a geometric altitude above mean sea level (m)
AtmosphereSample isa_at_geometric(double geometric_alt_m);
// pressure altitude: the geopotential altitude at which the ISA has this pressure
double isa_pressure_altitude_m(double pressure_pa);

}  // namespace hilsim::sim
