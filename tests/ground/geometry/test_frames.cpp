// Earth frames and the sun through ERFA (ground/geometry/frames; docs/design/camera.md CAM-003,
// docs/design/simulator.md GEN-003, GEN-004): WGS84 and geodetic conversions and the ITRF
// transformation against ERFA called directly, the split time's Earth rotation, the tabulated C2I
// against eraC2t06a between its nodes, the time scales, and the sun at a known equinox.
#include <algorithm>
#include <cmath>

#include <erfa.h>
#include <erfam.h>

#include "geometry/frames.hpp"
#include "geometry/geometry.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

using lfe::Mat3;
using lfe::Vec3;
constexpr double kDeg = lfe::sim::kDegHost;
constexpr double kAs = lfe::sim::kArcsecHost;
constexpr double kStart = 1400000000.0;  // GPS s (2024-05-18)
constexpr double kT0 = kStart + 600.0;

}  // namespace

TEST_GROUP(Frames){};

// CAM-003: WGS84 and geodetic conversions against ERFA called directly; the ITRF transformation
// against eraC2t06a and the split time's Earth rotation against ERFA's two-part ERA.
TEST(Frames, AgreeWithErfaCalledDirectly) {
  double a = 0.0, fl = 0.0;
  CHECK(eraEform(ERFA_WGS84, &a, &fl) == 0);
  DOUBLES_EQUAL(a, lfe::sim::kWgs84A_m, 0.0);
  DOUBLES_EQUAL(fl, lfe::sim::kWgs84F, 1e-18);
  for (double lat : {-89.9, -45.0, 0.0, 29.65, 60.0, 90.0}) {
    for (double lon : {-179.0, 0.0, 91.1, 180.0}) {
      for (double h : {-400.0, 0.0, 3650.0, 490e3}) {
        double xyz[3];
        CHECK(eraGd2gc(ERFA_WGS84, lon * kDeg, lat * kDeg, h, xyz) == 0);
        const Vec3 r = lfe::sim::geodeticToItrf(lat * kDeg, lon * kDeg, h);
        CHECK((r - Vec3(xyz[0], xyz[1], xyz[2])).norm() == 0.0);
        double la = 0.0, lo = 0.0, hh = 0.0, elong = 0.0, phi = 0.0, height = 0.0;
        lfe::sim::itrfToGeodetic(r, la, lo, hh);
        CHECK(eraGc2gd(ERFA_WGS84, xyz, &elong, &phi, &height) == 0);
        DOUBLES_EQUAL(phi, la, 0.0);
        DOUBLES_EQUAL(elong, lo, 0.0);
        DOUBLES_EQUAL(height, hh, 0.0);
        DOUBLES_EQUAL(lat * kDeg, la, 1e-13);  // the round trip (ERFA's own: 7.7e-14 rad at 490 km)
        DOUBLES_EQUAL(h, hh, 1e-8);
        if (std::fabs(lat) < 90.0 && std::fabs(lon) < 180.0) DOUBLES_EQUAL(lon * kDeg, lo, 1e-13);
      }
    }
  }

  // A satellite position GCRS -> ITRF: EarthFrames vs eraC2t06a with dates formed here (TT = GPS +
  // 51.184 s; UT1 = UTC = GPS - 18 s in 2024; polar motion zero).
  const lfe::sim::EarthFrames frames(kT0 - 100.0, kT0 + 4000.0);
  const Vec3 r_gcrs(-2.1e6, 4.3e6, 4.9e6);
  for (double t : {kT0, kT0 + 1234.5678, kT0 + 3599.9}) {
    const double d1 = 2444244.5;  // 1980-01-06
    double rc2t[3][3];
    eraC2t06a(d1, (t + 51.184) / 86400.0, d1, (t - 18.0) / 86400.0, 0.0, 0.0, rc2t);
    Vec3 erfa;
    for (int i = 0; i < 3; ++i) erfa[i] = rc2t[i][0] * r_gcrs.x() + rc2t[i][1] * r_gcrs.y() + rc2t[i][2] * r_gcrs.z();
    const double err = (frames.itrfFromGcrs(t) * r_gcrs - erfa).norm();
    CHECK_TEXT(err < 0.1e-3 / 206265.0 * r_gcrs.norm(), "more than 0.1 mas from eraC2t06a");  // 3.4 mm
  }

  // The split time: itrfFromGcrs(t0, dt) rotates by ERFA's ERA difference over dt (two-part dates,
  // no rounding of t0 + dt) to 5e-14 rad, 0.3 um on the equator: the limit is ERFA's own, its
  // 0.0027 t term resolves t = 8903 days to 1.8e-12 day (3e-14 rad in two calls). Rounding
  // t0 + dt to a double GPS time instead would err by up to 0.12 us, 8.7e-12 rad.
  const double whole = 2451545.0 + 8903.0;           // a UT1 Julian day near kT0
  const double frac = (kT0 - 18.0) / 86400.0 + 2444244.5 - whole;
  for (double dt : {1e-3, 1.234567e-3}) {
    const Mat3 M = frames.itrfFromGcrs(kT0, dt) * frames.itrfFromGcrs(kT0).transpose();
    const double turned = std::atan2(M(0, 1), M(0, 0));
    const double expect = eraEra00(whole, frac + dt / 86400.0) - eraEra00(whole, frac);
    DOUBLES_EQUAL(expect, turned, 5e-14);
  }
}

// GEN-003: our GCRS -> ITRF (tabulated C2I, exact ERA) equals ERFA's one-call eraC2t06a (zero
// polar motion) to 0.1 mas at instants between the nodes.
TEST(Frames, MatchErfaC2t06a) {
  const double t0 = 1400000000.0;
  const lfe::sim::EarthFrames f(t0, t0 + 86400.0);
  for (double dt : {0.0, 1234.5, 1800.0, 43210.7, 86399.0}) {
    const double t = t0 + dt;
    const lfe::sim::JulianDates d = lfe::sim::julianDates(t);
    double rc2t[3][3];
    eraC2t06a(d.tt1, d.tt2, d.ut11, d.ut12, 0.0, 0.0, rc2t);
    const lfe::Mat3 R = f.itrfFromGcrs(t);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) worst = std::max(worst, std::fabs(R(i, j) - rc2t[i][j]));
    }
    CHECK_TRUE_TEXT(worst < 0.1e-3 * kAs, "C2T differs from eraC2t06a");
  }
  // Time scales: 2024-05-18 has TAI - UTC = 37 s, so UTC = GPS - 18 s.
  DOUBLES_EQUAL(37.0, lfe::sim::taiMinusUtc(t0), 0.0);
}

// GEN-004: the sun at the March 2024 equinox (2024-03-20 03:06 UTC, USNO) is on the true equator
// of date at right ascension 0 (equinox of date: GCRS rotated by ERFA's eraPnm06a), within 0.02 deg.
TEST(Frames, SunAtEquinox) {
  // GPS time of 2024-03-20 03:06:00 UTC: days from 1980-01-06 plus 18 leap seconds.
  double jd1 = 0.0, jd2 = 0.0;
  eraCal2jd(2024, 3, 20, &jd1, &jd2);
  const double t_gps = (jd1 + jd2 - 2444244.5) * 86400.0 + 3 * 3600.0 + 6 * 60.0 + 18.0;
  const Vec3 g = lfe::sim::sunDirectionDirect(t_gps);
  const lfe::sim::JulianDates d = lfe::sim::julianDates(t_gps);
  double npb[3][3];
  eraPnm06a(d.tt1, d.tt2, npb);
  Vec3 s;
  for (int i = 0; i < 3; ++i) s[i] = npb[i][0] * g.x() + npb[i][1] * g.y() + npb[i][2] * g.z();
  DOUBLES_EQUAL(0.0, std::asin(s.z()) / kDeg, 0.02);
  DOUBLES_EQUAL(0.0, std::atan2(s.y(), s.x()) / kDeg, 0.02);
}
