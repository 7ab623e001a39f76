// Configuration limits and GPS input checks of the compensator, one condition at a time
// (docs/design/compensator.md; reasons as documented in common/types.hpp). Each check is
// exercised alone, with every other field valid, so that a check that was dropped or reordered
// shows up as a wrong status here.
#include <cmath>

#include "compensator/compensator.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

namespace {

constexpr double kT0 = 1400000000.0;  // [s GPS]
constexpr double kS = 0.7071067811865476;  // sin 45 deg = cos 45 deg

// Three heads with boresights along body z, -y and x: no pair is degenerate.
lfe::CompensatorConfig validConfig() {
  lfe::CompensatorConfig c = lfe::defaultCompensatorConfig();
  c.q_body_from_sensor[0] = lfe::WireQuat{1.0, 0.0, 0.0, 0.0};
  c.q_body_from_sensor[1] = lfe::WireQuat{kS, kS, 0.0, 0.0};
  c.q_body_from_sensor[2] = lfe::WireQuat{kS, 0.0, kS, 0.0};
  return c;
}

lfe::GpsFix fix(double t_s) {
  lfe::GpsFix g{};
  g.t_s = t_s;
  g.r_ecef_m[0] = 6.9e6;    // [m] on the equator
  g.v_ecef_m_s[1] = 1.3e3;  // [m/s] inclined about 80 deg (an equatorial orbit has no node,
  g.v_ecef_m_s[2] = 7.5e3;  //       so no argument of latitude)
  g.status = lfe::gps_status::kFixValid;
  g.sats_used = 8;
  return g;
}

uint32_t gpsRejected(const lfe::Compensator& c, lfe::Reject r) {
  return c.counters().rejected[static_cast<int>(lfe::Source::Gps)][static_cast<int>(r)];
}

}  // namespace

TEST_GROUP(CompensatorChecks){};

// CMP-007: every limit on its own: zero (or below zero where zero is allowed),
// negative and NaN are BadLimit; the valid configuration is accepted before and after.
TEST(CompensatorChecks, EveryLimitOnItsOwn) {
  struct Limit {
    double lfe::CompensatorConfig::*field;
    bool zero_allowed;
  };
  const Limit limits[] = {
      {&lfe::CompensatorConfig::max_interpolation_gap_s, false},
      {&lfe::CompensatorConfig::max_extrapolation_s, true},
      {&lfe::CompensatorConfig::min_extrapolation_base_s, false},
      {&lfe::CompensatorConfig::max_sample_age_s, false},
      {&lfe::CompensatorConfig::max_future_s, false},
      {&lfe::CompensatorConfig::gps_max_age_s, false},
      {&lfe::CompensatorConfig::gps_fresh_s, false},
      {&lfe::CompensatorConfig::iba_alarm_rad, false},
  };
  lfe::Compensator c;
  CHECK(c.configure(validConfig()) == lfe::ConfigStatus::Ok);
  for (const Limit& l : limits) {
    lfe::CompensatorConfig cfg = validConfig();
    cfg.*l.field = 0.0;
    CHECK(c.configure(cfg) == (l.zero_allowed ? lfe::ConfigStatus::Ok : lfe::ConfigStatus::BadLimit));
    cfg.*l.field = -1e-9;
    CHECK(c.configure(cfg) == lfe::ConfigStatus::BadLimit);
    cfg.*l.field = std::nan("");
    CHECK(c.configure(cfg) == lfe::ConfigStatus::BadLimit);
  }
  CHECK(c.configure(validConfig()) == lfe::ConfigStatus::Ok);
}

// CMP-007: installation quaternions not finite (NaN, infinity) or off unit norm, per head.
TEST(CompensatorChecks, InstallationQuaternionChecked) {
  lfe::Compensator c;
  for (int h = 0; h < lfe::kHeadCount; ++h) {
    lfe::CompensatorConfig cfg = validConfig();
    cfg.q_body_from_sensor[h].x = std::nan("");
    CHECK(c.configure(cfg) == lfe::ConfigStatus::BadQuaternion);
    cfg.q_body_from_sensor[h].x = HUGE_VAL;
    CHECK(c.configure(cfg) == lfe::ConfigStatus::BadQuaternion);
    cfg = validConfig();
    cfg.q_body_from_sensor[h].w *= 1.001;  // |q|^2 off by 2e-3
    CHECK(c.configure(cfg) == lfe::ConfigStatus::BadQuaternion);
  }
}

// CMP-003, CMP-012 (GPS input): the reasons in check order: fix invalid (SensorInvalid), time not finite
// (OutOfRange), not later than the last accepted fix (OutOfOrder), older than the last epoch by
// more than gps_max_age_s (Stale), newer by more than max_future_s (OutOfRange). Each rejection
// is counted once under GPS and leaves the accepted fix in place.
TEST(CompensatorChecks, GpsReasonsInOrder) {
  lfe::Compensator c;
  const lfe::CompensatorConfig cfg = validConfig();
  CHECK(c.configure(cfg) == lfe::ConfigStatus::Ok);
  CHECK(c.ingestGps(fix(kT0)) == lfe::Reject::None);
  CHECK(c.ingestGps(fix(std::nan(""))) == lfe::Reject::OutOfRange);
  CHECK(c.ingestGps(fix(HUGE_VAL)) == lfe::Reject::OutOfRange);
  CHECK(c.ingestGps(fix(kT0)) == lfe::Reject::OutOfOrder);        // duplicate
  CHECK(c.ingestGps(fix(kT0 - 1.0)) == lfe::Reject::OutOfOrder);  // back in time
  lfe::GpsFix invalid = fix(kT0 + 1.0);
  invalid.status = 0;
  CHECK(c.ingestGps(invalid) == lfe::Reject::SensorInvalid);
  lfe::CycleOutput out;
  const double epoch = kT0 + 1000.0;
  c.step(epoch, out);
  CHECK(c.ingestGps(fix(epoch - cfg.gps_max_age_s - 1.0)) == lfe::Reject::Stale);
  CHECK(c.ingestGps(fix(epoch + cfg.max_future_s + 1.0)) == lfe::Reject::OutOfRange);
  CHECK(c.ingestGps(fix(epoch)) == lfe::Reject::None);
  const lfe::CompensatorCounters& n = c.counters();
  CHECK_EQUAL(2u, n.accepted[static_cast<int>(lfe::Source::Gps)]);
  CHECK_EQUAL(3u, gpsRejected(c, lfe::Reject::OutOfRange));
  CHECK_EQUAL(2u, gpsRejected(c, lfe::Reject::OutOfOrder));
  CHECK_EQUAL(1u, gpsRejected(c, lfe::Reject::SensorInvalid));
  CHECK_EQUAL(1u, gpsRejected(c, lfe::Reject::Stale));
}
