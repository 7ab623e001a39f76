// GPS position jumps (docs/design/compensator.md, CMP-013). Found by the fault campaign
// (docs/design/faults.md, gps_position_jump): a fix 1000 km along track from the truth is a
// plausible ECEF state, the board took its argument of latitude, and the camera attitude was
// 2.5" off for 60 s without a flag.
#include <cmath>

#include "compensator/compensator.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

constexpr double kT0 = 1400000000.0;  // [s GPS]
constexpr double kMu = 3.986004418e14;         // [m^3/s^2]
constexpr double kA = 6.868e6;                 // [m] circular orbit radius (490 km)
constexpr double kOmegaE = 7.2921151467e-5;    // [rad/s]
constexpr double kIncl = 97.4 * M_PI / 180.0;  // [rad]
constexpr double kRaan = 30.0 * M_PI / 180.0;  // [rad]
constexpr double kU0 = 0.3;                    // [rad] argument of latitude at kT0

double meanMotion() { return std::sqrt(kMu / (kA * kA * kA)); }
double trueU(double t_s) { return kU0 + meanMotion() * (t_s - kT0); }

// The fix of a circular inclined orbit at t, in a frame rotating with the Earth (angle omega_E
// (t - kT0) from the inertial one): the argument of latitude is trueU(t) exactly.
lfe::GpsFix fixAt(double t_s, double jump_along_track_m) {
  const double u = trueU(t_s), n = meanMotion(), th = kOmegaE * (t_s - kT0);
  const double ci = std::cos(kIncl), si = std::sin(kIncl), cO = std::cos(kRaan), sO = std::sin(kRaan);
  const double r_i[3] = {kA * (cO * std::cos(u) - sO * std::sin(u) * ci), kA * (sO * std::cos(u) + cO * std::sin(u) * ci),
                         kA * std::sin(u) * si};
  const double v_i[3] = {kA * n * (-cO * std::sin(u) - sO * std::cos(u) * ci),
                         kA * n * (-sO * std::sin(u) + cO * std::cos(u) * ci), kA * n * std::cos(u) * si};
  lfe::GpsFix g{};
  g.t_s = t_s;
  const double c = std::cos(th), s = std::sin(th);
  g.r_ecef_m[0] = c * r_i[0] + s * r_i[1];
  g.r_ecef_m[1] = -s * r_i[0] + c * r_i[1];
  g.r_ecef_m[2] = r_i[2];
  // v_ecef = R v_inertial - omega_E z x r_ecef
  g.v_ecef_m_s[0] = c * v_i[0] + s * v_i[1] + kOmegaE * g.r_ecef_m[1];
  g.v_ecef_m_s[1] = -s * v_i[0] + c * v_i[1] - kOmegaE * g.r_ecef_m[0];
  g.v_ecef_m_s[2] = v_i[2];
  const double v = std::sqrt(g.v_ecef_m_s[0] * g.v_ecef_m_s[0] + g.v_ecef_m_s[1] * g.v_ecef_m_s[1] +
                             g.v_ecef_m_s[2] * g.v_ecef_m_s[2]);
  for (int k = 0; k < 3; ++k) g.r_ecef_m[k] += jump_along_track_m * g.v_ecef_m_s[k] / v;
  g.status = lfe::gps_status::kFixValid;
  g.sats_used = 9;
  return g;
}

// |a - b| on the circle (no fmod: the tests' libm use on the PowerPC target is sin/cos/sqrt only).
double wrapDiff(double a, double b) {
  double d = a - b;
  while (d > M_PI) d -= 2.0 * M_PI;
  while (d < -M_PI) d += 2.0 * M_PI;
  return std::fabs(d);
}

}  // namespace

TEST_GROUP(CompensatorGpsJump){};

// CMP-013: a fix whose argument of latitude disagrees with the last accepted fix's propagated to
// it by more than 1e-3 rad (about 7 km along track) is refused as out_of_range while that fix is
// usable (gps_max_age_s); the phase stays the propagated one (flagged as propagated). A step
// below the limit (1 km) is accepted. Once the last fix is too old, a fix is accepted whatever its
// phase: the board cannot tell which of the two was wrong, and has flagged the gap meanwhile.
TEST(CompensatorGpsJump, PositionJumpRefusedWhileTheLastFixIsUsable) {
  lfe::Compensator c;  // the default limits (gps_max_age_s 60 s); no heads needed for the phase
  for (int k = 0; k < 10; ++k) {
    CHECK(c.ingestGps(fixAt(kT0 + k, k == 5 ? 1000.0 : 0.0)) == lfe::Reject::None);
  }
  lfe::CycleOutput out{};
  c.step(kT0 + 9.5, out);
  CHECK(wrapDiff(out.phase_rad, trueU(kT0 + 9.5)) < 1e-9);
  for (int k = 10; k < 70; ++k) {  // 60 s of fixes 1000 km ahead
    CHECK(c.ingestGps(fixAt(kT0 + k, 1000e3)) == lfe::Reject::OutOfRange);
    c.step(kT0 + k + 0.5, out);
    if (k == 60) {  // 51.5 s after the last accepted fix: still the true phase, propagated
      CHECK(wrapDiff(out.phase_rad, trueU(kT0 + k + 0.5)) < 1e-9);
      CHECK(out.flags & lfe::out_flags::kPhasePropagated);
    }
  }
  CHECK(out.flags & lfe::out_flags::kPhaseUnavailable);  // 60.5 s: beyond gps_max_age_s
  CHECK_EQUAL(60u, c.counters().rejected[static_cast<int>(lfe::Source::Gps)][static_cast<int>(lfe::Reject::OutOfRange)]);
  CHECK_EQUAL(10u, c.counters().accepted[static_cast<int>(lfe::Source::Gps)]);
  // 61 s after the last accepted fix: accepted, and its phase is used.
  CHECK(c.ingestGps(fixAt(kT0 + 70.0, 1000e3)) == lfe::Reject::None);
  c.step(kT0 + 70.0, out);
  CHECK(wrapDiff(out.phase_rad, trueU(kT0 + 70.0)) > 0.1);
  // The phase of fixes that agree is used again at once.
  CHECK(c.ingestGps(fixAt(kT0 + 71.0, 1000e3)) == lfe::Reject::None);
}
