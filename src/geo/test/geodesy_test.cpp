#include "geo/geodesy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hilsim::geo {
namespace {

constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);

TEST(Geodesy, EcefMatchesPublishedPoints) {
  // Aalborg GPS Centre (Borre's GPS toolbox / Octave mapping geodetic2ecef example)
  const Vec3 aalborg = Geodesy::ecef_from_geodetic({57.02929569, 9.950248114, 56.95});
  EXPECT_NEAR(aalborg.x(), 3426949.39675307, 1e-3);
  EXPECT_NEAR(aalborg.y(), 601195.852419885, 1e-3);
  EXPECT_NEAR(aalborg.z(), 5327723.99358255, 1e-3);
  // GeographicLib's documented Geocentric example (Mt Everest, rounded to km): 302 5636 2980
  const Vec3 everest = Geodesy::ecef_from_geodetic({27.99, 86.93, 8820.0});
  EXPECT_EQ(std::floor(everest.x() / 1000 + 0.5), 302);
  EXPECT_EQ(std::floor(everest.y() / 1000 + 0.5), 5636);
  EXPECT_EQ(std::floor(everest.z() / 1000 + 0.5), 2980);
  // the axes: equator at Greenwich, and the pole at the semi-minor axis
  const Vec3 equator = Geodesy::ecef_from_geodetic({0.0, 0.0, 0.0});
  EXPECT_NEAR(equator.x(), kA, 1e-6);
  EXPECT_NEAR(equator.norm(), kA, 1e-6);
  const Vec3 pole = Geodesy::ecef_from_geodetic({90.0, 0.0, 0.0});
  EXPECT_NEAR(pole.z(), 6356752.314245, 1e-3);
}

TEST(Geodesy, EcefRoundTrip) {
  const GeodeticPosition p{-33.8688, 151.2093, 1234.5};
  const GeodeticPosition back = Geodesy::geodetic_from_ecef(Geodesy::ecef_from_geodetic(p));
  EXPECT_NEAR(back.lat_deg, p.lat_deg, 1e-11);
  EXPECT_NEAR(back.lon_deg, p.lon_deg, 1e-11);
  EXPECT_NEAR(back.alt_m, p.alt_m, 1e-6);
}

TEST(Geodesy, OriginMapsToZero) {
  const Geodesy g({47.397742, 8.545594, 488.0});
  EXPECT_LT(g.ned_from_geodetic(g.origin()).norm(), 1e-6);
  const GeodeticPosition o = g.geodetic_from_ned(Vec3::Zero());
  EXPECT_NEAR(o.lat_deg, 47.397742, 1e-12);
  EXPECT_NEAR(o.lon_deg, 8.545594, 1e-12);
  EXPECT_NEAR(o.alt_m, 488.0, 1e-6);
}

TEST(Geodesy, OneKilometreNorthAndEastGiveTheCurvatureRadii) {
  const double lat0 = 47.397742;
  const Geodesy g({lat0, 8.545594, 488.0});
  const double s = std::sin(lat0 * kDegToRad);
  const double n_radius = kA / std::sqrt(1.0 - kE2 * s * s);  // prime vertical
  const double m_radius = kA * (1.0 - kE2) / std::pow(1.0 - kE2 * s * s, 1.5);  // meridian
  const GeodeticPosition north = g.geodetic_from_ned(Vec3(1000.0, 0.0, 0.0));
  EXPECT_NEAR((north.lat_deg - lat0) * kDegToRad, 1000.0 / (m_radius + 488.0), 1e-9);
  EXPECT_NEAR(north.lon_deg, 8.545594, 1e-12);
  const GeodeticPosition east = g.geodetic_from_ned(Vec3(0.0, 1000.0, 0.0));
  EXPECT_NEAR((east.lon_deg - 8.545594) * kDegToRad, 1000.0 / ((n_radius + 488.0) * std::cos(lat0 * kDegToRad)), 1e-9);
  // down lowers the altitude one for one
  EXPECT_NEAR(g.geodetic_from_ned(Vec3(0.0, 0.0, 100.0)).alt_m, 388.0, 1e-6);
}

TEST(Geodesy, RoundTripsAtTenKilometres) {
  const Geodesy g({-12.5, -77.0, 150.0});
  for (const Vec3& p : {Vec3(10000, 0, 0), Vec3(0, -10000, 0), Vec3(7071, 7071, -300), Vec3(-10000, 10000, 50)}) {
    const Vec3 back = g.ned_from_geodetic(g.geodetic_from_ned(p));
    EXPECT_LT((back - p).norm(), 1e-6) << p.transpose();
    EXPECT_LT((g.ned_from_ecef(g.ecef_from_ned(p)) - p).norm(), 1e-6);
    EXPECT_LT((g.ecef_from_ned(p) - Geodesy::ecef_from_geodetic(g.geodetic_from_ned(p))).norm(), 1e-6);
  }
  // the tangent plane rises above the ellipsoid by about d^2 / (2 R)
  const double rise = g.geodetic_from_ned(Vec3(10000, 0, 0)).alt_m - 150.0;
  EXPECT_NEAR(rise, 10000.0 * 10000.0 / (2.0 * 6.36e6), 0.1);
}

TEST(Geodesy, RejectsABadOrigin) {
  EXPECT_THROW(Geodesy({91.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Geodesy({0.0, NAN, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::geo
