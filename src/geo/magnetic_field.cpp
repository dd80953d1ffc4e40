#include "geo/magnetic_field.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hilsim::geo {
namespace {

// WGS-84 ellipsoid and the WMM reference radius
constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84F = 1.0 / 298.257223563;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);
constexpr double kWmmRadiusM = 6371200.0;

constexpr int kN = MagneticModelCoefficients::kMaxDegree;

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

}  // namespace

MagneticModelCoefficients parse_wmm_cof(const std::string& text, const std::string& source_name) {
  MagneticModelCoefficients c;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    // the file ends with lines of 9s
    if (line.find("9999999999") != std::string::npos) break;
    std::istringstream fields(line);
    if (!have_header) {
      // header: epoch, model name, release date
      if (!(fields >> c.epoch_year >> c.model_name)) fail("expected a header 'epoch model-name date'");
      fields >> c.release_date;
      if (c.epoch_year < 1900.0 || c.epoch_year > 2200.0) fail("epoch year out of range");
      have_header = true;
      continue;
    }
    int n = 0, m = 0;
    double g = 0, h = 0, gd = 0, hd = 0;
    if (!(fields >> n >> m >> g >> h >> gd >> hd)) fail("expected 'n m g h g_dot h_dot'");
    if (n < 1 || n > kN || m < 0 || m > n)
      fail("degree/order (" + std::to_string(n) + ", " + std::to_string(m) +
           ") out of range (n in [1, 12], 0 <= m <= n)");
    c.g_nt[n][m] = g;
    c.h_nt[n][m] = h;
    c.g_dot_nt_yr[n][m] = gd;
    c.h_dot_nt_yr[n][m] = hd;
    if (n > c.max_degree) c.max_degree = n;
  }
  if (!have_header) throw std::runtime_error(source_name + ": empty coefficient file");
  if (c.max_degree == 0) throw std::runtime_error(source_name + ": no coefficients");
  return c;
}

MagneticModelCoefficients load_wmm_cof_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open magnetic model coefficient file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_wmm_cof(text.str(), path);
}

double decimal_year(int year, int month, int day) {
  static constexpr int kDaysBefore[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  if (month < 1 || month > 12 || day < 1 || day > 31)
    throw std::invalid_argument("decimal_year: month must be 1..12 and day 1..31");
  const bool leap = is_leap(year);
  const int day_of_year = kDaysBefore[month - 1] + day + ((leap && month > 2) ? 1 : 0);
  return year + (day_of_year - 1) / (leap ? 366.0 : 365.0);
}

MagneticFieldElements magnetic_elements(const Vec3& field_ned) {
  MagneticFieldElements e;
  e.horizontal_intensity = std::hypot(field_ned.x(), field_ned.y());
  e.total_intensity = field_ned.norm();
  e.declination_deg = std::atan2(field_ned.y(), field_ned.x()) * kRadToDeg;
  e.inclination_deg = std::atan2(field_ned.z(), e.horizontal_intensity) * kRadToDeg;
  return e;
}

WorldMagneticModel::WorldMagneticModel(MagneticModelCoefficients coefficients) : c_(std::move(coefficients)) {}

WorldMagneticModel WorldMagneticModel::builtin() {
  return WorldMagneticModel(parse_wmm_cof(builtin_wmm_cof_text(), "built-in WMM.COF"));
}

Vec3 WorldMagneticModel::field_ned_nt(double lat_deg, double lon_deg, double height_m, double year) const {
  // geodetic -> geocentric spherical (radius, geocentric latitude)
  const double lat = lat_deg * kDegToRad;
  const double lon = lon_deg * kDegToRad;
  const double sin_lat = std::sin(lat), cos_lat = std::cos(lat);
  const double rc = kWgs84A / std::sqrt(1.0 - kWgs84E2 * sin_lat * sin_lat);
  const double p = (rc + height_m) * cos_lat;
  const double z = (rc * (1.0 - kWgs84E2) + height_m) * sin_lat;
  const double r = std::hypot(p, z);
  const double lat_gc = std::asin(z / r);

  // Legendre functions in colatitude: x = cos(theta) = sin(lat_gc), s = sin(theta) = cos(lat_gc)
  const int nmax = c_.max_degree;
  const double x = std::sin(lat_gc);
  double s = std::cos(lat_gc);
  if (s < 1e-10) s = 1e-10;  // at the pole the east term's 1/s is taken in the limit
  double pnm[kN + 1][kN + 1] = {};
  double dpnm[kN + 1][kN + 1] = {};  // dP/dtheta
  pnm[0][0] = 1.0;
  for (int n = 1; n <= nmax; ++n) {
    // sectoral term from the previous diagonal (Schmidt normalisation: P11 = s)
    if (n == 1) {
      pnm[1][1] = s;
      dpnm[1][1] = x;
    } else {
      const double k = std::sqrt((2.0 * n - 1.0) / (2.0 * n));
      pnm[n][n] = k * s * pnm[n - 1][n - 1];
      dpnm[n][n] = k * (x * pnm[n - 1][n - 1] + s * dpnm[n - 1][n - 1]);
    }
    // the other orders by the three-term recursion in degree
    for (int m = 0; m < n; ++m) {
      const double a = std::sqrt(static_cast<double>(n * n - m * m));
      const double b = (n >= 2) ? std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m)) : 0.0;
      const double p2 = (n >= 2 && m <= n - 2) ? pnm[n - 2][m] : 0.0;
      const double dp2 = (n >= 2 && m <= n - 2) ? dpnm[n - 2][m] : 0.0;
      pnm[n][m] = ((2.0 * n - 1.0) * x * pnm[n - 1][m] - b * p2) / a;
      dpnm[n][m] = ((2.0 * n - 1.0) * (x * dpnm[n - 1][m] - s * pnm[n - 1][m]) - b * dp2) / a;
    }
  }

  // cos(m lon), sin(m lon) by angle addition
  double cos_ml[kN + 1], sin_ml[kN + 1];
  cos_ml[0] = 1.0;
  sin_ml[0] = 0.0;
  const double cl = std::cos(lon), sl = std::sin(lon);
  for (int m = 1; m <= nmax; ++m) {
    cos_ml[m] = cos_ml[m - 1] * cl - sin_ml[m - 1] * sl;
    sin_ml[m] = sin_ml[m - 1] * cl + cos_ml[m - 1] * sl;
  }

  // sum the series for the geocentric north, east, down components
  const double dt = year - c_.epoch_year;
  const double ratio = kWmmRadiusM / r;
  double ratio_pow = ratio * ratio;  // (a/r)^(n+2) starts at n = 0
  double north = 0.0, east = 0.0, down = 0.0;
  for (int n = 1; n <= nmax; ++n) {
    ratio_pow *= ratio;
    double sum_n = 0.0, sum_e = 0.0, sum_d = 0.0;
    for (int m = 0; m <= n; ++m) {
      const double g = c_.g_nt[n][m] + dt * c_.g_dot_nt_yr[n][m];
      const double h = c_.h_nt[n][m] + dt * c_.h_dot_nt_yr[n][m];
      const double gh_cos = g * cos_ml[m] + h * sin_ml[m];
      const double gh_sin = g * sin_ml[m] - h * cos_ml[m];
      sum_n += gh_cos * dpnm[n][m];
      sum_e += m * gh_sin * pnm[n][m];
      sum_d += gh_cos * pnm[n][m];
    }
    north += ratio_pow * sum_n;
    east += ratio_pow * sum_e;
    down -= ratio_pow * (n + 1) * sum_d;
  }
  east /= s;

  // rotate from the geocentric to the geodetic vertical
  const double psi = lat_gc - lat;
  const double cp = std::cos(psi), sp = std::sin(psi);
  return Vec3(north * cp - down * sp, east, north * sp + down * cp);
}

}  // namespace hilsim::geo
