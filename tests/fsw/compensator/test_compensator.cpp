// Compensator cycle (docs/design/compensator.md, CMP-xxx). Inputs are built by hand from
// Eigen/libm truth; expected outputs are computed independently of the compensator's own path.
#include <cmath>
#include <cstring>

#include "attitude/attitude.hpp"
#include "compensator/compensator.hpp"
#include "math/rotation.hpp"
#include "table/table.hpp"

// CppUTest last: its leak-detection macros redefine new for what follows.
#include <CppUTest/TestHarness.h>

using lfe::Quat;
using lfe::Vec3;

namespace {

constexpr double kArcsec = M_PI / 648000.0;
constexpr double kT0 = 1400000000.0;

Quat aa(double a, const Vec3& axis) { return Quat(Eigen::AngleAxisd(a, axis.normalized())); }
Quat install(double tilt, double az, double roll) {
  return aa(az, Vec3::UnitZ()) * aa(M_PI - tilt, Vec3::UnitY()) * aa(roll, Vec3::UnitZ());
}

struct Rig {
  lfe::Compensator comp;
  Quat inst[3] = {install(0.7, 0.0, 0.3), install(0.7, 1.9, -0.5), install(0.7, 4.1, 1.0)};
  // Truth: the body turns about y at the orbit rate.
  double rate = 2.0 * M_PI / 5670.0;

  Rig() {
    lfe::CompensatorConfig c = lfe::defaultCompensatorConfig();
    for (int h = 0; h < 3; ++h) c.q_body_from_sensor[h] = lfe::math::toWire(inst[h]);
    CHECK(comp.configure(c) == lfe::ConfigStatus::Ok);
  }
  Quat body(double t) const { return aa(rate * (t - kT0), Vec3::UnitY()) * aa(0.3, Vec3(1, 0, 1)); }
  lfe::Reject feed(int h, double t, uint16_t status = lfe::star_status::kAttitudeValid) {
    Quat q = (body(t) * inst[h]).normalized();
    lfe::StarSample s{static_cast<lfe::Head>(h), 0, t, lfe::math::toWire(q), status, 10};
    return comp.ingestStar(s);
  }
  void feedAll(double t0, double t1, unsigned heads = 7u) {
    for (int i = 0; t0 + 0.1 * i < t1 + 1e-9; ++i)
      for (int h = 0; h < 3; ++h)
        if ((heads >> h) & 1u) feed(h, t0 + 0.1 * i + 0.01 * h);
  }
};

lfe::CoefficientTable constTable(lfe::SetId id, double yaw, double roll, double pitch) {
  lfe::CoefficientTable t{};
  t.table_id = 9;
  t.valid_from_gps_s = static_cast<uint32_t>(kT0 - 100);
  t.valid_until_gps_s = static_cast<uint32_t>(kT0 + 1000);
  t.reference = lfe::Pair::BC;
  t.phase_source = lfe::PhaseSource::Time;
  t.t0_gps_s = kT0;
  t.omega0_rad_s = 2.0 * M_PI / 5670.0;
  t.harmonics = 0;
  t.ext_cover_length_rad = 2.0 * M_PI;
  t.set_mask = static_cast<uint8_t>(1u << static_cast<unsigned>(id));
  t.sets[static_cast<int>(id)].axis[0].a0_arcsec = yaw;
  t.sets[static_cast<int>(id)].axis[1].a0_arcsec = roll;
  t.sets[static_cast<int>(id)].axis[2].a0_arcsec = pitch;
  return t;
}

void install(lfe::Compensator& c, const lfe::CoefficientTable& t) {
  uint8_t img[lfe::kMaxTableImageSize];
  const size_t n = lfe::encodeTable(t, img, sizeof img);
  CHECK(n > 0);
  CHECK(c.installTable(img, n) == lfe::TableStatus::Ok);
}

double errorArcsec(const lfe::CycleOutput& o, const Quat& truth) {
  return lfe::math::angleBetween(lfe::math::toEigen(o.q_j2000_from_cam), truth) / kArcsec;
}

}  // namespace

TEST_GROUP(Compensator){};

// CMP-001: mode is the set of heads that can be aligned; three heads fuse to the truth.
TEST(Compensator, ModeSelection) {
  Rig r;
  r.feedAll(kT0, kT0 + 2.0, 7u);  // the compensator keeps the newest 4 samples per head
  lfe::CycleOutput o;
  r.comp.step(kT0 + 1.85, o);
  CHECK(o.mode == lfe::Mode::ABC);
  CHECK(errorArcsec(o, r.body(kT0 + 1.85)) < 1e-6);
  CHECK(o.flags & lfe::out_flags::kAttitudeValid);
  CHECK(o.flags & lfe::out_flags::kNoTable);
  CHECK_EQUAL(7, o.iba_valid_mask);
  for (unsigned heads : {1u, 2u, 3u, 4u, 5u, 6u}) {
    Rig s;
    s.feedAll(kT0, kT0 + 2.0, heads);
    s.comp.step(kT0 + 1.85, o);
    CHECK_EQUAL(heads, static_cast<unsigned>(o.mode));
    CHECK(errorArcsec(o, s.body(kT0 + 1.85)) < 1e-6);
    CHECK(o.flags & lfe::out_flags::kDegraded);
  }
  Rig none;
  none.comp.step(kT0, o);
  CHECK(o.mode == lfe::Mode::None);
  CHECK_FALSE(o.flags & lfe::out_flags::kAttitudeValid);
}

// CMP-002: interpolation between bracketing samples; bounded extrapolation, flagged; beyond the
// bound or across a too-long gap the head is unavailable.
TEST(Compensator, AlignmentBounds) {
  Rig r;
  for (int i = 0; i < 10; ++i) r.feed(0, kT0 + 0.1 * i), r.feed(1, kT0 + 0.1 * i);  // newest: +0.9 s
  lfe::CycleOutput o;
  r.comp.step(kT0 + 0.75, o);  // between samples: interpolated
  CHECK(o.mode == lfe::Mode::AB);
  CHECK(errorArcsec(o, r.body(kT0 + 0.75)) < 1e-5);
  CHECK_EQUAL(0, o.extrapolated_mask);
  r.comp.step(kT0 + 0.9 + 0.2, o);  // 0.2 s past the newest: extrapolated (limit 0.3 s)
  CHECK(o.mode == lfe::Mode::AB);
  CHECK_EQUAL(3, o.extrapolated_mask);
  CHECK(o.flags & lfe::out_flags::kExtrapolated);
  CHECK(errorArcsec(o, r.body(kT0 + 1.1)) < 1e-4);
  r.comp.step(kT0 + 0.9 + 0.35, o);  // beyond the bound
  CHECK(o.mode == lfe::Mode::None);

  Rig g;  // a 1 s gap (limit 0.6 s) is not interpolated
  g.feed(0, kT0);
  g.feed(0, kT0 + 1.0);
  g.comp.step(kT0 + 0.5, o);
  CHECK(o.mode == lfe::Mode::None);
}

// CMP-003: every input is counted once, rejected inputs by reason.
TEST(Compensator, RejectCounting) {
  Rig r;
  CHECK(r.feed(0, kT0) == lfe::Reject::None);
  CHECK(r.feed(0, kT0) == lfe::Reject::OutOfOrder);        // duplicate
  CHECK(r.feed(0, kT0 - 0.1) == lfe::Reject::OutOfOrder);  // back in time
  CHECK(r.feed(1, kT0, 0) == lfe::Reject::SensorInvalid);
  lfe::CycleOutput o;
  r.comp.step(kT0 + 10.0, o);
  CHECK(r.feed(2, kT0 + 5.0) == lfe::Reject::Stale);       // older than epoch - 2 s
  CHECK(r.feed(2, kT0 + 100.0) == lfe::Reject::OutOfRange);  // far future
  lfe::GpsFix bad{};
  bad.t_s = kT0 + 10.0;
  CHECK(r.comp.ingestGps(bad) == lfe::Reject::SensorInvalid);
  bad.status = lfe::gps_status::kFixValid;  // |r| = 0: no orbit plane
  CHECK(r.comp.ingestGps(bad) == lfe::Reject::OutOfRange);
  r.comp.countRejected(lfe::Source::Unknown, lfe::Reject::BadCrc);
  const auto& c = r.comp.counters();
  CHECK_EQUAL(1u, c.accepted[0]);
  CHECK_EQUAL(2u, c.rejected[0][static_cast<int>(lfe::Reject::OutOfOrder)]);
  CHECK_EQUAL(1u, c.rejected[1][static_cast<int>(lfe::Reject::SensorInvalid)]);
  CHECK_EQUAL(1u, c.rejected[2][static_cast<int>(lfe::Reject::Stale)]);
  CHECK_EQUAL(1u, c.rejected[2][static_cast<int>(lfe::Reject::OutOfRange)]);
  CHECK_EQUAL(1u, c.rejected[3][static_cast<int>(lfe::Reject::SensorInvalid)]);
  CHECK_EQUAL(1u, c.rejected[3][static_cast<int>(lfe::Reject::OutOfRange)]);
  CHECK_EQUAL(1u, c.rejected[4][static_cast<int>(lfe::Reject::BadCrc)]);
}

// CMP-004: a mode's datum set is applied as q_j2000_from_ref = q_j2000_from_pair * conj(R(angles)),
// the external set as q_j2000_from_cam = q_j2000_from_ref * conj(R(angles)).
TEST(Compensator, CorrectionsApplied) {
  Rig r;
  install(r.comp, constTable(lfe::SetId::AB, 12.0, -8.0, 5.0));
  r.feedAll(kT0, kT0 + 2.0, 3u);  // heads A and B: mode AB
  lfe::CycleOutput o;
  r.comp.step(kT0 + 1.85, o);
  CHECK(o.mode == lfe::Mode::AB);
  CHECK(o.flags & lfe::out_flags::kInternalCorrected);
  const double a[3] = {12.0 * kArcsec, -8.0 * kArcsec, 5.0 * kArcsec};
  // Expected with Eigen + libm: truth body * conj(Rz Rx Ry).
  const Quat R = aa(a[0], Vec3::UnitZ()) * aa(a[1], Vec3::UnitX()) * aa(a[2], Vec3::UnitY());
  CHECK(errorArcsec(o, r.body(kT0 + 1.85) * R.conjugate()) < 1e-6);
  DOUBLES_EQUAL(a[1], o.internal_correction_rad[1], 1e-18);

  Rig e;  // external set only, mode BC (the reference pair needs no internal set)
  install(e.comp, constTable(lfe::SetId::Ext, 0.0, 0.0, 30.0));
  e.feedAll(kT0, kT0 + 2.0, 6u);  // B and C: the reference pair itself
  e.comp.step(kT0 + 1.85, o);
  CHECK(o.mode == lfe::Mode::BC);
  CHECK(o.flags & lfe::out_flags::kInternalCorrected);
  CHECK(o.flags & lfe::out_flags::kExternalCorrected);
  CHECK(errorArcsec(o, e.body(kT0 + 1.85) * aa(30.0 * kArcsec, Vec3::UnitY()).conjugate()) < 1e-6);
  e.feedAll(kT0 + 2.1, kT0 + 4.0, 7u);
  e.comp.step(kT0 + 3.85, o);  // ABC without AB/AC sets: flagged uncalibrated
  CHECK(o.mode == lfe::Mode::ABC);
  CHECK(o.flags & lfe::out_flags::kModeUncalibrated);
  CHECK_FALSE(o.flags & lfe::out_flags::kInternalCorrected);
}

// CMP-004: the correction depends on the angles of this cycle only, not on what else a set could
// reach: a table whose sets add a 600" sine term that is exactly 0 at the epoch's phase u = 0
// (sin 0 = 0) gives the same bits. The three-head mode's list of sets is made once per installed
// table: a compensator given only the last table against one that had others (and a refused
// image) first. The corrections by hand.
TEST(Compensator, PlanFollowsTheTable) {
  using lfe::SetId;
  const auto bitOf = [](SetId id) { return static_cast<unsigned>(1u << static_cast<unsigned>(id)); };
  lfe::CoefficientTable t = constTable(SetId::AB, 12.0, -8.0, 5.0);
  t.harmonics = 1;
  t.set_mask = static_cast<uint8_t>(t.set_mask | bitOf(SetId::AC) | bitOf(SetId::Ext));
  t.sets[static_cast<int>(SetId::AC)].axis[2].a0_arcsec = -7.0f;
  t.sets[static_cast<int>(SetId::Ext)].axis[0].a0_arcsec = 20.0f;
  lfe::CoefficientTable wide = t;
  for (SetId id : {SetId::AB, SetId::AC, SetId::Ext}) {
    wide.sets[static_cast<int>(id)].axis[1].b_arcsec[0] = 600.0f;
  }
  const double epoch = kT0;  // t0: u = 0
  lfe::CycleOutput o[2]{};  // padding zero: compared as bytes below
  for (int k = 0; k < 2; ++k) {
    Rig r;
    install(r.comp, k == 0 ? t : wide);
    r.feedAll(kT0 - 2.0, kT0 + 0.3, 7u);
    r.comp.step(epoch, o[k]);
    CHECK(o[k].mode == lfe::Mode::ABC);
    CHECK(o[k].flags & lfe::out_flags::kInternalCorrected);
    CHECK(o[k].flags & lfe::out_flags::kExternalCorrected);
  }
  CHECK(std::memcmp(&o[0], &o[1], sizeof o[0]) == 0);
  // The fused datum moves by the mean of the AB and AC corrections (BC, the reference, by 0).
  DOUBLES_EQUAL((12.0 + 0.0 + 0.0) / 3.0 * kArcsec, o[0].internal_correction_rad[0], 1e-18);
  DOUBLES_EQUAL((5.0 - 7.0) / 3.0 * kArcsec, o[0].internal_correction_rad[2], 1e-18);

  // Re-installation: the three-head plan follows the table. A second table with
  // another reference (AC: sets AB and BC, no Ext) after `wide`, then a refused image (bad CRC),
  // must leave the compensator as one that only ever had the second table.
  lfe::CoefficientTable other = constTable(SetId::AB, -4.0, 3.0, 9.0);
  other.reference = lfe::Pair::AC;
  other.set_mask = static_cast<uint8_t>(bitOf(SetId::AB) | bitOf(SetId::BC));
  other.sets[static_cast<int>(SetId::BC)].axis[0].a0_arcsec = 250.0f;  // 250" > 206": tested
  lfe::CycleOutput again[2]{};
  for (int k = 0; k < 2; ++k) {
    Rig r;
    if (k == 1) install(r.comp, wide);
    install(r.comp, other);
    if (k == 1) {
      uint8_t img[lfe::kMaxTableImageSize];
      const size_t n = lfe::encodeTable(t, img, sizeof img);
      img[n - 1] = static_cast<uint8_t>(img[n - 1] ^ 0x01u);
      CHECK(r.comp.installTable(img, n) != lfe::TableStatus::Ok);
    }
    r.feedAll(kT0 - 2.0, kT0 + 0.3, 7u);
    r.comp.step(epoch + 0.05, again[k]);
    CHECK(again[k].mode == lfe::Mode::ABC);
    CHECK(again[k].flags & lfe::out_flags::kInternalCorrected);
    CHECK_FALSE(again[k].flags & lfe::out_flags::kExternalCorrected);
  }
  CHECK(std::memcmp(&again[0], &again[1], sizeof again[0]) == 0);
  // Reference AC: the AB and BC pairs corrected, AC not: yaw (-4 + 250) / 3.
  DOUBLES_EQUAL((-4.0 + 250.0) / 3.0 * kArcsec, again[0].internal_correction_rad[0], 1e-17);
}

// CMP-005: outside the validity window, or without a phase, no correction is applied, flagged.
TEST(Compensator, WindowAndPhase) {
  Rig r;
  lfe::CoefficientTable t = constTable(lfe::SetId::AB, 12.0, 0.0, 0.0);
  t.valid_from_gps_s = static_cast<uint32_t>(kT0 + 500);
  install(r.comp, t);
  r.feedAll(kT0, kT0 + 2.0, 3u);
  lfe::CycleOutput o;
  r.comp.step(kT0 + 1.85, o);
  CHECK(o.flags & lfe::out_flags::kTableOutOfWindow);
  CHECK_FALSE(o.flags & lfe::out_flags::kInternalCorrected);
  CHECK(errorArcsec(o, r.body(kT0 + 1.85)) < 1e-6);

  Rig p;  // argument-of-latitude table and no GPS: phase unavailable
  t = constTable(lfe::SetId::AB, 12.0, 0.0, 0.0);
  t.phase_source = lfe::PhaseSource::ArgumentOfLatitude;
  t.t0_gps_s = 0.0;
  t.omega0_rad_s = 0.0;
  install(p.comp, t);
  p.feedAll(kT0, kT0 + 2.0, 3u);
  p.comp.step(kT0 + 1.85, o);
  CHECK(o.flags & lfe::out_flags::kPhaseUnavailable);
  CHECK_FALSE(o.flags & lfe::out_flags::kInternalCorrected);
  CHECK_EQUAL(0, o.table_id);
}

// CMP-006: the inter-boresight monitor reports angle minus nominal per pair, and alarms.
TEST(Compensator, InterBoresightMonitor) {
  Rig r;
  // Head C's true installation tilts 200 arcsec away from the nominal about sensor x.
  const Quat c_true = r.inst[2] * aa(200.0 * kArcsec, Vec3::UnitX());
  for (double t = kT0; t < kT0 + 2.0; t += 0.1) {
    r.feed(0, t);
    r.feed(1, t);
    lfe::StarSample s{lfe::Head::C, 0, t, lfe::math::toWire((r.body(t) * c_true).normalized()),
                      lfe::star_status::kAttitudeValid, 10};
    r.comp.ingestStar(s);
  }
  lfe::CycleOutput o;
  r.comp.step(kT0 + 1.75, o);
  // Independent expectation: acos of the true boresights' dot product minus the nominal one.
  const Vec3 ba = r.inst[0] * Vec3::UnitZ(), bc = c_true * Vec3::UnitZ(), bcn = r.inst[2] * Vec3::UnitZ();
  DOUBLES_EQUAL(std::acos(ba.dot(bc)) - std::acos(ba.dot(bcn)), o.iba_deviation_rad[1], 1e-11);
  DOUBLES_EQUAL(0.0, o.iba_deviation_rad[0], 1e-11);
  CHECK(o.flags & lfe::out_flags::kIbaAlarm);  // > 120 arcsec on at least one pair
}

// CMP-007: a bad configuration is refused with a reason.
TEST(Compensator, ConfigurationChecked) {
  lfe::Compensator c;
  lfe::CompensatorConfig cfg = lfe::defaultCompensatorConfig();
  CHECK(c.configure(cfg) == lfe::ConfigStatus::DegeneratePair);  // all heads identical
  cfg.q_body_from_sensor[0] = lfe::WireQuat{2.0, 0, 0, 0};
  CHECK(c.configure(cfg) == lfe::ConfigStatus::BadQuaternion);
  Rig r;  // a valid installation with one non-positive limit
  cfg = lfe::defaultCompensatorConfig();
  for (int h = 0; h < 3; ++h) cfg.q_body_from_sensor[h] = lfe::math::toWire(r.inst[h]);
  CHECK(c.configure(cfg) == lfe::ConfigStatus::Ok);
  cfg.min_extrapolation_base_s = 0.0;
  CHECK(c.configure(cfg) == lfe::ConfigStatus::BadLimit);
  cfg = lfe::defaultCompensatorConfig();
  for (int h = 0; h < 3; ++h) cfg.q_body_from_sensor[h] = lfe::math::toWire(r.inst[h]);
  cfg.gps_max_age_s = std::nan("");
  CHECK(c.configure(cfg) == lfe::ConfigStatus::BadLimit);
}

// CMP-011: flags for single head, the validity window's end (exclusive), coverage of the external
// set, and a phase propagated from an old GPS fix.
TEST(Compensator, MoreFlags) {
  // Single head: flagged, corrected with its own set.
  Rig r;
  install(r.comp, constTable(lfe::SetId::A, 0.0, 0.0, 10.0));
  r.feedAll(kT0, kT0 + 2.0, 1u);
  lfe::CycleOutput o;
  r.comp.step(kT0 + 1.85, o);
  CHECK(o.mode == lfe::Mode::A);
  CHECK(o.flags & lfe::out_flags::kSingleHead);
  CHECK(o.flags & lfe::out_flags::kInternalCorrected);
  // valid_until is exclusive: at exactly that second no correction is applied.
  Rig w;
  lfe::CoefficientTable t = constTable(lfe::SetId::AB, 12.0, 0.0, 0.0);
  t.valid_until_gps_s = static_cast<uint32_t>(kT0 + 2);
  install(w.comp, t);
  w.feedAll(kT0 + 1.0, kT0 + 2.2, 3u);
  w.comp.step(kT0 + 1.9, o);
  CHECK(o.flags & lfe::out_flags::kInternalCorrected);
  w.comp.step(kT0 + 2.0, o);
  CHECK(o.flags & lfe::out_flags::kTableOutOfWindow);
  CHECK_FALSE(o.flags & lfe::out_flags::kInternalCorrected);
  // Coverage: the external set observed only on [0, 1) rad of phase; time phase u = omega0 (t - t0).
  Rig c;
  t = constTable(lfe::SetId::Ext, 0.0, 0.0, 20.0);
  t.ext_cover_start_rad = 0.0;
  t.ext_cover_length_rad = 1.0;
  t.valid_until_gps_s = static_cast<uint32_t>(kT0 + 5000);
  install(c.comp, t);
  c.feedAll(kT0, kT0 + 2.0, 6u);
  c.comp.step(kT0 + 1.85, o);  // u ~ 2e-3 rad: inside
  CHECK(o.flags & lfe::out_flags::kExternalCorrected);
  CHECK_FALSE(o.flags & lfe::out_flags::kExternalOutOfCoverage);
  const double t_out = kT0 + 1.5 / t.omega0_rad_s;  // u = 1.5 rad: outside, applied but flagged
  Rig c2;  // a fresh board (a sample 1350 s after the last epoch would be refused as future)
  install(c2.comp, t);
  c2.feedAll(t_out - 1.0, t_out + 0.2, 6u);
  c2.comp.step(t_out, o);
  CHECK(o.flags & lfe::out_flags::kExternalCorrected);
  CHECK(o.flags & lfe::out_flags::kExternalOutOfCoverage);
  // Phase from a GPS fix 10 s old: propagated at the fix's rate, flagged.
  Rig g;
  lfe::GpsFix fix{};
  fix.t_s = kT0;
  fix.r_ecef_m[0] = 6.868e6;
  fix.v_ecef_m_s[2] = 7.6e3;  // polar orbit through the x axis: u = 0 at the fix
  fix.status = lfe::gps_status::kFixValid;
  CHECK(g.comp.ingestGps(fix) == lfe::Reject::None);
  g.feedAll(kT0 + 9.0, kT0 + 10.2, 7u);
  g.comp.step(kT0 + 10.0, o);
  CHECK(o.flags & lfe::out_flags::kPhasePropagated);
  // Hand: u_rate = |h| / |r|^2 with v_inertial = v + omega_E x r (omega_E r adds along y).
  const double vy = 7.2921151467e-5 * 6.868e6;
  const double rate = std::sqrt(7.6e3 * 7.6e3 + vy * vy) / 6.868e6;
  DOUBLES_EQUAL(rate * 10.0, o.phase_rad, 1e-12);
}

// CMP-012: out-of-range inputs: a head index beyond C, non-finite times and epochs, and an
// extrapolation base shorter than the minimum.
TEST(Compensator, BadInputsAreValues) {
  Rig r;
  lfe::StarSample s{static_cast<lfe::Head>(3), 0, kT0, lfe::WireQuat{1, 0, 0, 0}, lfe::star_status::kAttitudeValid, 5};
  CHECK(r.comp.ingestStar(s) == lfe::Reject::WrongApid);
  CHECK_EQUAL(1u, r.comp.counters().rejected[4][static_cast<int>(lfe::Reject::WrongApid)]);
  CHECK(r.feed(0, std::nan("")) == lfe::Reject::OutOfRange);
  CHECK(r.feed(0, kT0) == lfe::Reject::None);  // a NaN did not poison the head's history
  lfe::CycleOutput o;
  r.comp.step(std::nan(""), o);
  CHECK(o.mode == lfe::Mode::None);
  CHECK_EQUAL(1u, r.comp.counters().cycles);
  CHECK(r.feed(0, kT0 + 0.1) == lfe::Reject::None);  // limits untouched by the NaN epoch
  // Two samples 10 ms apart: too short a base to extrapolate 0.2 s from (gain 20).
  Rig e;
  e.feed(1, kT0);
  e.feed(1, kT0 + 0.01);
  e.comp.step(kT0 + 0.2, o);
  CHECK(o.mode == lfe::Mode::None);
  e.feed(1, kT0 + 0.11);  // base 0.1 s: extrapolation allowed
  e.comp.step(kT0 + 0.3, o);
  CHECK(o.mode == lfe::Mode::B);
  CHECK(o.flags & lfe::out_flags::kExtrapolated);
}
