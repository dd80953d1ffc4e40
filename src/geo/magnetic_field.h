#pragma once
// The Earth's magnetic field for the simulation: either a fixed NED vector or
// the World Magnetic Model (WMM, NOAA NCEI / BGS; coefficients public domain)
// evaluated by spherical-harmonic synthesis written here: WGS-84 geodetic
// -> geocentric spherical coordinates, Schmidt semi-normalised associated
// Legendre functions, secular variation linear in decimal years, rotation of
// the geocentric components back to the geodetic NED frame.
//
// The built-in coefficients are WMM2025 (src/geo/data/WMM.COF, compiled in);
// another .COF file in the same format can be loaded.
//
// Units: the model works in nanotesla; 1 gauss = 1e5 nT.
// Thread safety: WorldMagneticModel is immutable; const methods are thread-safe.

#include <array>
#include <string>

#include "math/types.h"

namespace hilsim::geo {

inline constexpr double kNanoteslaPerGauss = 1e5;

// Gauss coefficients of one model epoch, as a .COF file lists them.
struct MagneticModelCoefficients {
  static constexpr int kMaxDegree = 12;
  using Table = std::array<std::array<double, kMaxDegree + 1>, kMaxDegree + 1>;  // [n][m]
  std::string model_name;  // e.g. "WMM-2025"
  std::string release_date;  // as in the header line
  double epoch_year = 0.0;  // decimal year of the coefficients
  int max_degree = 0;
  Table g_nt{}, h_nt{};  // main field (nT)
  Table g_dot_nt_yr{}, h_dot_nt_yr{};  // secular variation (nT/year)
};

// Parses WMM.COF text; throws std::runtime_error naming `source_name` and the line.
MagneticModelCoefficients parse_wmm_cof(const std::string& text, const std::string& source_name);
MagneticModelCoefficients load_wmm_cof_file(const std::string& path);
// the compiled-in WMM2025 coefficient file text
const char* builtin_wmm_cof_text();

// Decimal year as the WMM defines it: year + (day_of_year - 1) / days_in_year.
double decimal_year(int year, int month, int day);

// Declination, inclination and intensities derived from an NED field vector.
struct MagneticFieldElements {
  double declination_deg = 0.0;  // east of true north
  double inclination_deg = 0.0;  // positive down
  double horizontal_intensity = 0.0;
  double total_intensity = 0.0;
};
MagneticFieldElements magnetic_elements(const Vec3& field_ned);

class WorldMagneticModel {
 public:
  explicit WorldMagneticModel(MagneticModelCoefficients coefficients);
  // WMM2025 from the built-in coefficients
  static WorldMagneticModel builtin();

  // field at a geodetic point (height above the WGS-84 ellipsoid) and decimal
  // year, NED, nT. Outside [epoch, epoch + 5) the model extrapolates.
  Vec3 field_ned_nt(double lat_deg, double lon_deg, double height_m, double decimal_year) const;
  Vec3 field_ned_gauss(double lat_deg, double lon_deg, double height_m, double decimal_year) const {
    return field_ned_nt(lat_deg, lon_deg, height_m, decimal_year) / kNanoteslaPerGauss;
  }
  bool within_validity(double decimal_year) const {
    return decimal_year >= c_.epoch_year && decimal_year < c_.epoch_year + 5.0;
  }
  const MagneticModelCoefficients& coefficients() const { return c_; }

 private:
  MagneticModelCoefficients c_;
};

}  // namespace hilsim::geo
