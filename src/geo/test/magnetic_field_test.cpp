#include "geo/magnetic_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hilsim::geo {
namespace {

// WMM2025 official test values (WMM2025_TEST_VALUES.txt, NOAA NCEI / BGS):
// year, height (km), lat, lon, X, Y, Z (nT), H, F (nT), I, D (deg), Xdot, Ydot, Zdot (nT/yr)
struct WmmTestValue {
  double year, height_km, lat, lon, x, y, z, h, f, incl, decl, x_dot, y_dot, z_dot;
};
constexpr WmmTestValue kWmm2025[] = {
    {2025.0, 0, 80, 0, 6521.6, 145.9, 54791.5, 6523.2, 55178.5, 83.21, 1.28, -8.3, 59.5, 31.1},
    {2025.0, 0, 0, 120, 39677.8, -109.6, -10580.2, 39677.9, 41064.3, -14.93, -0.16, 9.5, -23.1, 79.4},
    {2025.0, 0, -80, 240, 6117.5, 15751.9, -52022.5, 16898.1, 54698.2, -72.00, 68.78, 33.3, -8.6, 95.5},
    {2025.0, 100, 80, 0, 6216.0, 92.4, 52598.8, 6216.7, 52964.9, 83.26, 0.85, -7.7, 56.5, 28.7},
    {2025.0, 100, 0, 120, 37688.6, -96.2, -10152.1, 37688.7, 39032.1, -15.08, -0.15, 9.2, -21.0, 72.9},
    {2025.0, 100, -80, 240, 5907.6, 14780.3, -49540.7, 15917.1, 52035.0, -72.19, 68.21, 30.6, -8.0, 89.2},
    {2027.5, 0, 80, 0, 6500.8, 294.5, 54869.4, 6507.5, 55253.9, 83.24, 2.59, -8.3, 59.5, 31.1},
    {2027.5, 0, 0, 120, 39701.6, -167.4, -10381.8, 39702.0, 41036.9, -14.65, -0.24, 9.5, -23.1, 79.4},
    {2027.5, 0, -80, 240, 6200.7, 15730.3, -51783.7, 16908.3, 54474.2, -71.92, 68.49, 33.3, -8.6, 95.5},
    {2027.5, 100, 80, 0, 6196.7, 233.8, 52670.5, 6201.1, 53034.3, 83.29, 2.16, -7.7, 56.5, 28.7},
    {2027.5, 100, 0, 120, 37711.5, -148.7, -9969.8, 37711.8, 39007.4, -14.81, -0.23, 9.2, -21.0, 72.9},
    {2027.5, 100, -80, 240, 5984.0, 14760.1, -49317.7, 15927.0, 51825.7, -72.10, 67.93, 30.6, -8.0, 89.2},
};

TEST(WorldMagneticModel, BuiltInCoefficientsAreWmm2025) {
  const WorldMagneticModel wmm = WorldMagneticModel::builtin();
  const MagneticModelCoefficients& c = wmm.coefficients();
  EXPECT_EQ(c.model_name, "WMM-2025");
  EXPECT_DOUBLE_EQ(c.epoch_year, 2025.0);
  EXPECT_EQ(c.max_degree, 12);
  EXPECT_DOUBLE_EQ(c.g_nt[1][0], -29351.8);
  EXPECT_DOUBLE_EQ(c.h_nt[1][1], 4545.4);
  EXPECT_DOUBLE_EQ(c.g_dot_nt_yr[1][0], 12.0);
  EXPECT_DOUBLE_EQ(c.h_dot_nt_yr[12][12], -0.1);
  EXPECT_TRUE(wmm.within_validity(2029.9));
  EXPECT_FALSE(wmm.within_validity(2030.0));
}

TEST(WorldMagneticModel, MatchesTheOfficialTestValues) {
  const WorldMagneticModel wmm = WorldMagneticModel::builtin();
  for (const WmmTestValue& t : kWmm2025) {
    const Vec3 b = wmm.field_ned_nt(t.lat, t.lon, t.height_km * 1000.0, t.year);
    SCOPED_TRACE(testing::Message() << t.year << " " << t.height_km << " km " << t.lat << " " << t.lon);
    // the table is rounded to 0.1 nT and 0.01 deg
    EXPECT_NEAR(b.x(), t.x, 0.11);
    EXPECT_NEAR(b.y(), t.y, 0.11);
    EXPECT_NEAR(b.z(), t.z, 0.11);
    const MagneticFieldElements e = magnetic_elements(b);
    EXPECT_NEAR(e.horizontal_intensity, t.h, 0.11);
    EXPECT_NEAR(e.total_intensity, t.f, 0.11);
    EXPECT_NEAR(e.inclination_deg, t.incl, 0.006);
    EXPECT_NEAR(e.declination_deg, t.decl, 0.006);
    // secular variation: the field is linear in time at a fixed point
    const Vec3 rate = wmm.field_ned_nt(t.lat, t.lon, t.height_km * 1000.0, t.year + 0.5) -
                      wmm.field_ned_nt(t.lat, t.lon, t.height_km * 1000.0, t.year - 0.5);
    EXPECT_NEAR(rate.x(), t.x_dot, 0.06);
    EXPECT_NEAR(rate.y(), t.y_dot, 0.06);
    EXPECT_NEAR(rate.z(), t.z_dot, 0.06);
  }
}

TEST(WorldMagneticModel, AgreesWithJmavsimAtZurich) {
  // jMAVSim's field at PX4's default home: (0.215, 0.010, 0.430) gauss NED (an older epoch)
  const Vec3 b = WorldMagneticModel::builtin().field_ned_gauss(47.397742, 8.545594, 488.0, 2026.0);
  const Vec3 jmavsim(0.215, 0.010, 0.430);
  EXPECT_LT((b - jmavsim).norm() / jmavsim.norm(), 0.03) << b.transpose();
  // declination near Zurich is a few degrees east
  const MagneticFieldElements e = magnetic_elements(b);
  EXPECT_GT(e.declination_deg, 1.0);
  EXPECT_LT(e.declination_deg, 6.0);
  EXPECT_NEAR(e.inclination_deg, 63.5, 1.5);
}

TEST(WorldMagneticModel, IsFiniteAtThePoles) {
  const WorldMagneticModel wmm = WorldMagneticModel::builtin();
  for (double lat : {90.0, -90.0}) {
    const Vec3 b = wmm.field_ned_nt(lat, 0.0, 0.0, 2026.0);
    EXPECT_TRUE(b.allFinite());
    EXPECT_GT(b.norm(), 40000.0);
  }
}

TEST(WorldMagneticModel, LoadsTheShippedFile) {
  const MagneticModelCoefficients file = load_wmm_cof_file(HILSIM_SOURCE_DIR "/src/geo/data/WMM.COF");
  const MagneticModelCoefficients builtin = WorldMagneticModel::builtin().coefficients();
  EXPECT_EQ(file.model_name, builtin.model_name);
  EXPECT_EQ(file.g_nt, builtin.g_nt);
  EXPECT_EQ(file.h_dot_nt_yr, builtin.h_dot_nt_yr);
}

TEST(WorldMagneticModel, ParseErrorsNameTheSourceAndLine) {
  try {
    parse_wmm_cof("    2025.0  WMM-2025  11/13/2024\n  1  0  -29351.8  0.0  12.0\n", "bad.COF");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.COF:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_wmm_cof("  2025.0 WMM\n 13 0 1 2 3 4\n", "x"), std::runtime_error);
  EXPECT_THROW(parse_wmm_cof("", "x"), std::runtime_error);
  EXPECT_THROW(load_wmm_cof_file("/nonexistent/WMM.COF"), std::runtime_error);
}

TEST(WorldMagneticModel, DecimalYear) {
  EXPECT_DOUBLE_EQ(decimal_year(2025, 1, 1), 2025.0);
  EXPECT_DOUBLE_EQ(decimal_year(2024, 7, 2), 2024.5);  // leap year: day 184 of 366
  EXPECT_NEAR(decimal_year(2026, 12, 31), 2026.0 + 364.0 / 365.0, 1e-12);
  EXPECT_THROW(decimal_year(2025, 13, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::geo
